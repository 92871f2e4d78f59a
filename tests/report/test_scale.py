"""A run below the thesis's scale says so: each study's size against the thesis's, hand-counted,
and every verdict a test reached there labelled 'at this scale'; at the thesis's scale, nothing."""

import pandas as pd
import pytest
from helpers import ROOT

from drlbench.plan.config import deep_merge, load_config
from drlbench.report import scale
from drlbench.report.chapters import method, summary


@pytest.fixture(scope="module")
def miniature():
    return load_config(ROOT / "config.yaml")


@pytest.fixture(scope="module")
def thesis(miniature):
    return deep_merge(miniature, load_config(ROOT / "config" / "thesis.yaml"))


def test_a_miniature_study_is_set_against_the_thesis(miniature):
    study = miniature["studies"]["general"]
    size = scale.study_scale(miniature, "general")
    steps = study["epochs"] * miniature["protocol"]["epoch_steps"]
    assert size["steps"] == steps and size["thesis_steps"] == 100 * 32768 == 3_276_800
    assert size["seeds"] == study["seeds"] and size["thesis_seeds"] == 25 and not size["thesis_scale"]
    assert size["eval_steps"] == 1000 and size["scaled_hyperparameters"]


def test_the_normalization_study_is_set_against_its_own_thesis_length(miniature):
    size = scale.study_scale(miniature, "normalization")
    assert size["thesis_steps"] == 350 * 16384 == 5_734_400


def test_the_first_screen_sentence(miniature, thesis):
    text = scale.miniature_text(miniature)
    steps = sorted({scale.study_scale(miniature, name)["steps"] for name in miniature["studies"]})
    assert text.startswith(f"Each run trains {steps[0]:,} to {steps[-1]:,} steps (the thesis's: 3,276,800 and 5,734,400), over 2 seeds (the thesis's: 25)")
    assert text.endswith("each evaluation over 1,000 steps (the thesis's: 16,384), with hyperparameters scaled down.")
    assert scale.miniature_text(thesis) is None


def test_at_the_thesis_scale_nothing_is_labelled(thesis):
    assert all(scale.study_scale(thesis, name)["thesis_scale"] for name in thesis["studies"] if name != "contenders")
    # the contenders run 10 seeds: their chapter says so, and the thesis's report is no miniature for it
    assert scale.study_scale(thesis, "contenders")["seeds"] == 10 and scale.miniature_text(thesis) is None
    claims = pd.DataFrame({"study": ["general", "general"], "section": ["4.1.1", "4.1.1"], "verdict": ["contradicted", "not run here"]})
    assert scale.scaled_verdict("contradicted", True) == "contradicted"
    assert "contradicted" in summary.verdict_counts(claims, thesis).columns


def test_every_tested_verdict_below_the_thesis_scale_says_so(miniature):
    assert scale.scaled_verdict("contradicted", False) == "contradicted at this scale"
    assert scale.scaled_verdict("not significant", False) == "not significant at this scale"
    assert scale.scaled_verdict("not run here", False) == "not run here"
    claims = pd.DataFrame({"study": ["general"], "section": ["4.1.1"], "verdict": ["confirmed"]})
    counts = summary.verdict_counts(claims, miniature)
    assert counts.loc[counts["thesis section"] == "all", "confirmed at this scale"].item() == 1
    assert "not run here" in counts.columns and "confirmed" not in counts.columns


def test_only_a_tested_verdict_below_the_thesis_scale_is_labelled(miniature):
    """below_thesis_scale decides it once, over the studies of the tested claims: a claim not run
    here has no verdict to qualify, so its study's size labels nothing."""
    untested = pd.DataFrame({"study": ["general"], "section": ["4.1.1"], "verdict": ["not run here"]})
    assert scale.below_thesis_scale(miniature, untested) == []
    assert "confirmed" in summary.verdict_counts(untested, miniature).columns
    tested = pd.DataFrame({"study": ["network", "general", "network"], "section": ["4.3"] * 3, "verdict": ["not significant", "not run here", "confirmed"]})
    assert scale.below_thesis_scale(miniature, tested) == ["network"]


def test_fewer_seeds_alone_is_below_the_thesis_scale(thesis):
    fewer = deep_merge(thesis, {"studies": {"general": {"seeds": 5}}})
    assert not scale.study_scale(fewer, "general")["thesis_scale"]
    assert scale.study_scale(fewer, "network")["thesis_scale"]


def test_the_thesis_configuration_runs_what_the_thesis_ran(thesis):
    """config/thesis.yaml against the thesis's facts (drlbench.plan.thesis): no row of the
    scaling table, so that every row a miniature prints is a real difference."""
    assert method.scaling_rows(thesis).empty


def test_the_scaling_table_says_what_a_miniature_left_out(miniature):
    rows = method.scaling_rows(miniature).set_index("what")
    general = rows.loc["studies.general.environments"]
    assert general["thesis"].startswith("gym/hopper, gym/walker") and "left out: gym/walker" in general["here"]
