"""The report on the kinds of CPU behind the runs (drlbench.report.cpu_kind_text), from manifests
written by hand: the method chapter lists per study its kinds, their runs, and the runs that ran
on more than one; a study whose runs came from more than one kind says so in one sentence beside
its results, and a study of one kind says nothing; a manifest written before kinds were shows
'unrecorded'."""

import copy
import io

import pandas as pd

from drlbench.analysis.aggregation import AGGREGATE_COLUMNS
from drlbench.analysis.comparisons import COMPARISON_COLUMNS
from drlbench.analysis.cpu_kinds import kinds_table
from drlbench.plan.config import LABELS
from drlbench.report import cpu_kind_text
from drlbench.report.blocks import blocks_of
from drlbench.report.chapters import method, study
from drlbench.report.inputs import Inputs

AMD, INTEL = "amd-26-17-0-0a1b2c3d", "intel-6-85-7-4e5f6a7b"
#: Per study, each seed's run's kinds, one per training process (None: a manifest without them).
STUDIES = {
    "single": [[AMD], [AMD]],
    "mixed": [[AMD], [INTEL], [AMD, INTEL], None],
}
SENTENCE = "Its runs came from {} (see the method chapter): rows of different kinds agree at first and drift apart with training."


def run_key(name, seed):
    return f"Hopper-v4/TD3-{name:0>10}/{seed}"


def manifest(kinds):
    if kinds is None:
        return {"execution": {"allocations": [{"from_step": 0, "slurm_job_id": None, "host": "h"}]}}
    return {"execution": {"allocations": [{"from_step": 0, "slurm_job_id": None, "host": "h", "cpu_kind": {"name": kind}} for kind in kinds]}}


def index(name, seeds):
    rows = [dict(study=name, library="gym", task="hopper", algo="td3", variant="default", seed=seed, run=run_key(name, seed)) for seed in range(seeds)]
    return pd.DataFrame(rows, columns=[*LABELS, "run"]).assign(epochs_done=2, finished=True)


def tables(studies=STUDIES):
    """{study: its cpu_kinds table} of `studies`, as the aggregate makes them."""
    return {
        name: kinds_table(index(name, len(kinds)), {run_key(name, seed): manifest(of_run) for seed, of_run in enumerate(kinds)})
        for name, kinds in studies.items()
    }


def rows_of(block):
    """A table block's rows, as the page shows them."""
    return pd.read_html(io.StringIO(block["html"]))[0].values.tolist()


def test_the_method_chapter_lists_each_studys_kinds_and_the_runs_that_spanned_two():
    section = method.kinds_section(tables())
    [per_study, spanning] = [block for block in section["blocks"] if block["kind"] == "table"]
    assert "not a factor of the design" in section["blocks"][0]["text"]
    assert rows_of(per_study) == [
        ["single", AMD, 2, 0],
        ["mixed", AMD, 2, 1],
        ["mixed", INTEL, 2, 1],
        ["mixed", "unrecorded", 1, 0],
    ]
    assert rows_of(spanning) == [["mixed", run_key("mixed", 2), f"{AMD}, {INTEL}"]]


def test_without_a_run_that_spanned_two_there_is_no_such_table():
    section = method.kinds_section(tables({"single": [[AMD], [AMD]], "old": [None]}))
    [per_study] = [block for block in section["blocks"] if block["kind"] == "table"]
    assert rows_of(per_study) == [["single", AMD, 2, 0], ["old", "unrecorded", 1, 0]]
    assert "No run has finished yet." in [block.get("text") for block in method.kinds_section(tables({"empty": []}))["blocks"]]


def test_the_sentence_says_how_many_kinds_where_there_are_more_than_one():
    assert cpu_kind_text.mixed_sentence(tables()["single"]) is None
    assert cpu_kind_text.mixed_sentence(tables({"old": [None, None]})["old"]) is None  # nothing recorded: nothing to compare
    assert cpu_kind_text.mixed_sentence(None) is None
    two = tables({"two": [[AMD], [INTEL]]})["two"]
    assert cpu_kind_text.mixed_sentence(two) == SENTENCE.format("2 kinds of CPU")
    assert cpu_kind_text.mixed_sentence(tables()["mixed"]) == SENTENCE.format(
        "2 recorded kinds of CPU, with 1 run on more than one and 1 run of a kind not recorded"
    )
    assert cpu_kind_text.mixed_sentence(tables({"half": [[AMD], None, None]})["half"]) == SENTENCE.format(
        "1 recorded kind of CPU, with 2 runs of a kind not recorded"
    )


def study_inputs(default_config):
    """The study chapters' inputs for the two studies, with no results but their runs' kinds."""
    config = copy.deepcopy(default_config)
    config["studies"] = {name: copy.deepcopy(default_config["studies"]["general"]) | {"title": name, "note": None} for name in STUDIES}
    aggregate = pd.DataFrame(columns=AGGREGATE_COLUMNS)
    return Inputs(
        config,
        index={name: index(name, len(kinds)) for name, kinds in STUDIES.items()},
        aggregate=dict.fromkeys(STUDIES, aggregate),
        timing=dict.fromkeys(STUDIES, pd.DataFrame()),
        cpu_kinds=tables(),
        stats={"comparisons": pd.DataFrame(columns=COMPARISON_COLUMNS)},
    )


def test_only_the_study_of_two_kinds_says_so_beside_its_results(default_config):
    chapters = {chapter["id"]: chapter for chapter in study.chapters(study_inputs(default_config))}
    texts = {name: [block["text"] for block in blocks_of(chapter) if block["kind"] in ("text", "note")] for name, chapter in chapters.items()}
    assert not any("kinds of CPU" in words or "kind of CPU" in words for words in texts["study-single"])
    assert [words for words in texts["study-mixed"] if "of CPU" in words] == [cpu_kind_text.mixed_sentence(tables()["mixed"])]
