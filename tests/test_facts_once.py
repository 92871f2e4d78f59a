"""Facts stated in one place: the thesis's tasks and algorithms (drlbench.plan.thesis), the
later epochs' window (drlbench.plan.config.last_k_epochs), an arm's name (arm_names), the
port's differences (drlbench.report.reference.DIFFERENCES) and the pinned versions
(envs/requirements.txt). Where a copy cannot be derived (YAML, Markdown), it is checked here."""

import re

import numpy as np
import pandas as pd
import pytest
from helpers import ROOT

from drlbench.analysis.claims import claim_epochs
from drlbench.analysis.comparisons import arm_names, windows
from drlbench.plan.config import LIBRARY_ORDER, epoch_steps_of, load_config, seeds_of
from drlbench.plan.thesis import THESIS_ALGORITHMS, THESIS_ENVIRONMENTS, THESIS_LIBRARIES, THESIS_STUDIES, THESIS_TASKS
from drlbench.report import reference
from drlbench.report.chapters import method, study
from drlbench.report.chapters.summary import best_table


@pytest.fixture(scope="module")
def thesis_config():
    return load_config(ROOT / "config.yaml", ROOT / "config" / "thesis.yaml")


def test_the_twelve_tasks_and_seven_algorithms_are_the_thesis_modules():
    assert len(THESIS_ENVIRONMENTS) == 12 and len(set(THESIS_ENVIRONMENTS)) == 12
    assert THESIS_ENVIRONMENTS == tuple(f"{library}/{task}" for library in THESIS_LIBRARIES for task in THESIS_TASKS)
    assert LIBRARY_ORDER is THESIS_LIBRARIES
    assert THESIS_STUDIES["general"]["algorithms"] is THESIS_ALGORITHMS and len(THESIS_ALGORITHMS) == 7


def test_config_thesis_yaml_runs_the_thesis_studies_as_drlbench_plan_thesis_states_them(thesis_config):
    """config/thesis.yaml spells the studies in YAML (its `all_twelve` anchor): they must be the
    ones the report compares against."""
    for name, thesis in THESIS_STUDIES.items():
        study = thesis_config["studies"][name]
        assert tuple(study["environments"]) == thesis["environments"], name
        assert tuple(study["algorithms"]) == thesis["algorithms"], name
        assert (len(seeds_of(study)), study["epochs"], epoch_steps_of(thesis_config, study)) == (thesis["seeds"], thesis["epochs"], thesis["epoch_steps"]), name
    # Beyond the thesis: the contenders on the twelve, the port with the seven.
    assert tuple(thesis_config["studies"]["contenders"]["environments"]) == THESIS_ENVIRONMENTS
    assert tuple(thesis_config["studies"]["port"]["algorithms"]) == THESIS_ALGORITHMS
    assert tuple(thesis_config["studies"]["contenders"]["algorithms"][:7]) == THESIS_ALGORITHMS
    assert set(THESIS_ENVIRONMENTS) <= set(thesis_config["environments"])


@pytest.mark.parametrize(("epoch", "last_k"), [(1, 1), (2, 1), (10, 10), (100, 10), (5, 10), (350, 35), (18, 2)])
def test_the_comparisons_and_the_claims_read_one_later_epochs_window(epoch, last_k):
    comparison = windows(epoch, last_k)[f"last {last_k}"]
    claim = claim_epochs({"epochs": "last_k", "study": "general"}, epoch, epoch, last_k)
    assert comparison == claim == list(range(max(1, epoch - last_k + 1), epoch + 1))


def _aggregate(arms):
    """An aggregate of one metric at epoch 1: one row per (environment, algo, variant)."""
    rows = []
    for environment, algo, variant in arms:
        library, task = environment.split("/")
        rows.append(
            {
                "library": library,
                "task": task,
                "algo": algo,
                "variant": variant,
                "metric": "return",
                "epoch": 1,
                "mean": 1.0,
                "ci_low": 0.5,
                "ci_high": 1.5,
                "n": 2,
                "nonfinite_episodes": 1,
                "nonfinite_seeds": 1,
            }
        )
    return pd.DataFrame(rows)


@pytest.mark.parametrize(
    "arms",
    [
        # The general study: a variant per task (the captions' normalization), so the algorithm alone.
        [("gym/hopper", "trpo", "normalized"), ("pybullet/hopper", "trpo", "default"), ("gym/hopper", "sac", "default")],
        # The port study: two arms of one algorithm on one task, so 'algo (variant)', default included.
        [("gym/hopper", "trpo", "default"), ("gym/hopper", "trpo", "sb3")],
    ],
)
def test_every_table_of_a_study_names_an_arm_as_the_figures_and_comparisons_do(arms):
    aggregate = _aggregate(arms)
    names = arm_names(aggregate)
    summary = study.summary_table(aggregate, "return")
    assert sorted(summary["algorithm"]) == sorted(set(names.values()))
    assert set(study.nonfinite_table(aggregate)["algorithm"]) == set(names.values())
    comparisons = pd.DataFrame(columns=["library", "task", "metric", "window", "a", "b", "significant"])
    assert set(best_table(aggregate, comparisons)["best"]) <= set(names.values())
    index = aggregate[["library", "task", "algo", "variant"]].assign(run=[f"run{i}" for i in range(len(aggregate))])
    manifests = {
        run: {
            "identity": {"algorithm": {"class": "x", "n_envs": 1, "normalize": False, "time_limits": "terminal"}, "threads": 1},
            "model": {"gamma": 0.99},
        }
        for run in index["run"]
    }
    assert set(method.hyperparameter_table(manifests, index).columns[1:]) == set(names.values())


def _section(text, title):
    start = text.index(f"## {title}")
    end = text.find("\n## ", start + 1)
    return text[start : end if end != -1 else None]


def test_docs_list_every_difference_of_the_port_by_its_topic_in_the_report():
    """docs/protocol.md points to the report's differences table and names each of its topics,
    no more and no fewer (reference.DIFFERENCES is the one statement of them)."""
    section = _section((ROOT / "docs" / "protocol.md").read_text(), "Stable Baselines 2.10 → Stable-Baselines3")
    listed = re.findall(r"^- (.+)$", section, flags=re.MULTILINE)
    assert listed == [topic for topic, *_ in reference.DIFFERENCES]


def _pins():
    pins = {}
    for line in (ROOT / "envs" / "requirements.txt").read_text().splitlines():
        if match := re.match(r"([A-Za-z0-9_.-]+)(?:\[[^]]*\])?==(\S+)", line):
            pins[match[1].lower()] = match[2]
    return pins


#: How docs and comments spell a pinned package before its version.
_SPELLINGS = {"Stable-Baselines3": "stable-baselines3", "sb3-contrib": "sb3-contrib", "Gymnasium": "gymnasium", "shimmy": "shimmy"}


def test_a_version_docs_and_the_config_state_is_the_pinned_one():
    pins = _pins()
    files = [ROOT / "README.md", ROOT / "config.yaml", *(ROOT / "config").glob("*.yaml"), *(ROOT / "docs").glob("*.md")]
    stated = []
    for path in files:
        for spelled, package in _SPELLINGS.items():
            stated += [(path.name, package, version) for version in re.findall(rf"{re.escape(spelled)} (\d+\.\d+\.\d+)", path.read_text())]
    wrong = [(name, package, version) for name, package, version in stated if version != pins[package]]
    assert not wrong, f"not the version envs/requirements.txt pins: {wrong}"


def test_the_report_states_the_installed_versions_where_it_names_them():
    """The texts are formatted from drlbench.plan.software.versions (as the versions table is):
    no version of the stack typed into them."""
    texts = [text for _, text in reference.MAPPING] + [text for _, text in reference.KNOWN_DIFFERENCES]
    texts += [d.paper_source for deviations in reference.CONTENDER_DEVIATIONS.values() for d in deviations]
    template = (ROOT / "workflow" / "drlbench" / "report" / "template.html.j2").read_text()
    pins = _pins()
    typed = [text for text in [*texts, template] for package, version in pins.items() if package in _SPELLINGS.values() and f" {version}" in text]
    assert not typed
    versions = {"stable-baselines3": "X", "sb3-contrib": "Y", "gymnasium": "G", "shimmy": "S", "mujoco": "M", "pybullet": "P", "dm-control": "D"}
    assert "sb3-contrib Y" in reference.stack_text(reference.MAPPING[0][1], versions)
    assert np.all([isinstance(reference.stack_text(text, versions), str) for text in texts])


def test_the_measuring_scripts_share_their_helpers_and_import_each_other_as_a_package():
    """ROOT, the CPU name, the memory readers and the general study's label are drlbench's
    (plan.config.ROOT, jobs.measure); a benchmark imports another as `benchmarks.NAME`; a goal
    is a number its words are formatted from."""
    import ast
    import importlib

    scripts = sorted([*(ROOT / "workflow" / "benchmarks").glob("*.py"), *(ROOT / "workflow" / "resources").glob("*.py")])
    siblings = {path.stem for path in scripts}
    for path in scripts:
        text = path.read_text()
        assert "ROOT = " not in text and "/proc/" not in text and "labels_of" not in text, path.name
        assert not re.search(r"goal of \d", text), f"{path.name}: a goal typed into its words"
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.Import):
                assert not {alias.name for alias in node.names} & siblings, f"{path.name}: a sibling imported bare"
            if isinstance(node, ast.ImportFrom) and node.level == 0:
                assert node.module not in siblings, f"{path.name}: from {node.module} (a sibling imported bare)"
    for path in (ROOT / "workflow" / "benchmarks").glob("*.py"):
        importlib.import_module(f"benchmarks.{path.stem}" if path.stem != "__init__" else "benchmarks")
