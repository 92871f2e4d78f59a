"""The data package (drlbench.analysis.export) from a tiny plan written by hand: two studies on one
task sharing TD3's two runs, the second with SAC's as well. Its descriptor carries each study as
configured and the kinds of CPU behind each study's runs, its runs table each run's kinds, its
scores pool R0 per study, and, in the slow tier, it validates with frictionless in a fresh
environment holding only what docs/statistics.md says to install."""

import copy
import json
import re
import shlex
import subprocess
import sys
import urllib.request

import numpy as np
import pandas as pd
import pytest
from helpers import ROOT

from drlbench.analysis.aggregation import aggregate_study
from drlbench.analysis.export import read_package, score_matrices, write_package
from drlbench.analysis.statistics_tables import statistics_tables
from drlbench.plan import runs
from drlbench.plan.config import with_defaults
from drlbench.plan.thesis_claims import CLAIMS_PATH
from drlbench.store import outputs

EPOCH = 100
R1 = 1010.5  # gym/hopper's reference score here
#: Each run's return at epoch 0 and at epoch 1 (one episode per evaluation point).
RETURNS = {
    "Hopper-v4/TD3-0123456789/0": (10.0, 100.0),
    "Hopper-v4/TD3-0123456789/1": (11.0, 110.0),
    "Hopper-v4/SAC-0123456789/0": (30.0, 200.0),
    "Hopper-v4/SAC-0123456789/1": (31.0, 220.0),
}
AMD, INTEL = "amd-26-17-0-0a1b2c3d", "intel-6-85-7-4e5f6a7b"
#: The kinds each run's training processes ran on (None: a manifest written before kinds were).
KINDS = {
    "Hopper-v4/TD3-0123456789/0": [AMD],
    "Hopper-v4/TD3-0123456789/1": [AMD, INTEL],  # resumed on another kind
    "Hopper-v4/SAC-0123456789/0": [INTEL],
    "Hopper-v4/SAC-0123456789/1": None,
}
STUDIES = {
    "alone": {"environments": ["gym/hopper"], "algorithms": ["td3"], "variants": ["default"], "seeds": 2, "epochs": 1, "epoch_steps": EPOCH},
    "paired": {
        "title": "TD3 and SAC",  # presentation: not in the descriptor
        "environments": ["gym/hopper"],
        "algorithms": ["td3", "sac"],
        "contenders": ["sac"],
        "variants": ["default"],
        "variants_for": {"gym/walker": {"td3": ["normalized"]}},  # as configured, though the study does not run that task
        "contrast": ["default", "normalized"],
        "seeds": [0, 1],
        "epochs": 1,
        "epoch_steps": EPOCH,
    },
}


def algo_of(key):
    return key.split("/")[1].split("-")[0].lower()


def write_run(key):
    paths = runs.run_outputs(key)
    rows = pd.DataFrame(
        {"timesteps": [0, EPOCH], "episode": 0, "episode_seed": 0, "return": RETURNS[key], "discounted_return": 1.0, "length": 5, "value_estimate": 0.5}
    ).assign(entropy=pd.array([None, None], dtype="Float64"))
    outputs.write_table(outputs.with_run_columns(rows, {"key": key}), paths["evaluation"])
    timing = pd.DataFrame({"timesteps": [0, EPOCH], "train_wall_s": 1.0, "train_cpu_s": 1.0, "eval_wall_s": 1.0, "eval_cpu_s": 1.0, "episodes": 1})
    outputs.write_table(outputs.with_run_columns(timing, {"key": key}), paths["training"])
    identity = {"environment": "Hopper-v4", "algorithm": algo_of(key)}
    manifest = {"key": key, "identity": identity, "protocol_version": runs.PROTOCOL_VERSION, "versions": {"python": "3.11"}}
    if KINDS[key] is not None:
        manifest["execution"] = {"allocations": [{"from_step": 0, "slurm_job_id": None, "host": "h", "cpu_kind": {"name": kind}} for kind in KINDS[key]]}
    outputs.write_manifest(manifest, runs.run_outputs(key)["manifest"])


def tiny_package(default_config):
    """The package of the two studies, its scores by the statistics rule's own function, under the
    working directory (where the runs' files are)."""
    config = copy.deepcopy(default_config)
    config["studies"] = copy.deepcopy(STUDIES)
    config["statistics"]["reference_scores"] = {"gym/hopper": {"score": R1, "source": "this test"}}
    for key in RETURNS:
        write_run(key)
    indexes, seeds = {}, {}
    for study, spec in STUDIES.items():
        keys = [key for key in RETURNS if algo_of(key) in spec["algorithms"]]
        records = [dict(study=study, library="gym", task="hopper", algo=algo_of(key), variant="default", seed=int(key[-1]), run=key) for key in keys]
        tables = aggregate_study(records, [runs.run_outputs(key)["evaluation"] for key in keys], EPOCH, spec["epochs"])
        indexes[study], seeds[study] = f"{study}.index.parquet", f"{study}.seeds.parquet"
        outputs.write_table(tables["index"], indexes[study])
        outputs.write_table(tables["seeds"], seeds[study])
    published = ROOT / "workflow" / "resources" / "published.yaml"
    # As the pipeline runs them: the statistics script fills the defaults, the export reads the studies as written.
    scores = statistics_tables(with_defaults(config), seeds, {}, str(CLAIMS_PATH), str(published))["scores"]
    outputs.write_table(scores, "scores.parquet")
    return config, write_package("export", config, indexes, seeds, "scores.parquet")


@pytest.fixture
def package(tmp_path, monkeypatch, default_config):
    monkeypatch.chdir(tmp_path)
    return tiny_package(default_config)


def test_the_descriptor_carries_each_study_as_configured(package):
    config, descriptor = package
    studies = read_package(descriptor).descriptor["drlbench"]["studies"]
    assert studies == {name: {key: value for key, value in spec.items() if key != "title"} for name, spec in config["studies"].items()}
    assert studies["paired"]["variants_for"] == {"gym/walker": {"td3": ["normalized"]}} and studies["paired"]["contenders"] == ["sac"]


def test_the_kinds_of_cpu_are_read_back_per_run_and_per_study(package):
    _, descriptor = package
    exported = read_package(descriptor)
    kinds = exported.tables["runs"].set_index("run")[["cpu_kinds", "spans_kinds"]]
    assert kinds.to_dict("index") == {
        "Hopper-v4/TD3-0123456789/0": {"cpu_kinds": AMD, "spans_kinds": False},
        "Hopper-v4/TD3-0123456789/1": {"cpu_kinds": f"{AMD}, {INTEL}", "spans_kinds": True},
        "Hopper-v4/SAC-0123456789/0": {"cpu_kinds": INTEL, "spans_kinds": False},
        "Hopper-v4/SAC-0123456789/1": {"cpu_kinds": "unrecorded", "spans_kinds": False},
    }
    # Runs per kind, a run of two kinds counted under each; of the package and of each study.
    assert exported.cpu_kinds() == {AMD: 2, INTEL: 2, "unrecorded": 1}
    assert exported.cpu_kinds("alone") == {AMD: 2, INTEL: 1} and exported.cpu_kinds("paired") == {AMD: 2, INTEL: 2, "unrecorded": 1}
    assert exported.descriptor["drlbench"]["cpu_kinds"]["spanning"] == ["Hopper-v4/TD3-0123456789/1"]
    fields = next(resource["schema"]["fields"] for resource in exported.descriptor["resources"] if resource["name"] == "runs")
    assert {field["name"]: field["type"] for field in fields}.items() >= {"cpu_kinds": "string", "spans_kinds": "boolean"}.items()


def test_a_study_without_its_own_epoch_gets_the_protocols(tmp_path, monkeypatch, default_config):
    monkeypatch.chdir(tmp_path)
    config = copy.deepcopy(default_config)
    spec = {key: value for key, value in STUDIES["alone"].items() if key != "epoch_steps"}
    config["studies"] = {"alone": spec}
    write_run("Hopper-v4/TD3-0123456789/0")
    labels = pd.DataFrame(
        [dict(study="alone", library="gym", task="hopper", algo="td3", variant="default", seed=0, run="Hopper-v4/TD3-0123456789/0", finished=True)]
    )
    outputs.write_table(labels, "index.parquet")
    outputs.write_table(pd.DataFrame({"study": ["alone"]}), "seeds.parquet")
    outputs.write_table(pd.DataFrame({"study": ["alone"]}), "scores.parquet")
    descriptor = write_package("export", config, {"alone": "index.parquet"}, {"alone": "seeds.parquet"}, "scores.parquet")
    exported = json.loads(descriptor.read_text())["drlbench"]["studies"]["alone"]
    assert exported == spec | {"epoch_steps": config["protocol"]["epoch_steps"]}


def test_r0_is_pooled_per_study_so_a_shared_run_has_a_score_in_each(package):
    """TD3's runs are in both studies: R0 is the mean epoch-0 return of the study's runs on the
    task, (10 + 11) / 2 alone and (10 + 11 + 30 + 31) / 4 beside SAC's."""
    _, descriptor = package
    exported = read_package(descriptor)
    scores = exported.tables["scores"].set_index(["study", "algo", "seed"])
    assert scores.loc[("alone", "td3", 0), "r0"] == 10.5 and scores.loc[("paired", "td3", 0), "r0"] == 20.5
    assert scores.loc[("alone", "td3", 0), "score"] == pytest.approx((100 - 10.5) / (R1 - 10.5), rel=1e-15)
    assert scores.loc[("paired", "td3", 0), "score"] == pytest.approx((100 - 20.5) / (R1 - 20.5), rel=1e-15)
    assert scores.loc[("paired", "sac", 1), "score"] == pytest.approx((220 - 20.5) / (R1 - 20.5), rel=1e-15)
    # The descriptor says so where a reader of the scores looks: the r0 column's description.
    fields = next(resource["schema"]["fields"] for resource in exported.descriptor["resources"] if resource["name"] == "scores")
    r0 = next(field for field in fields if field["name"] == "r0")
    assert "per study" in r0["description"] and "one score in each" in r0["description"]
    matrices, tasks = score_matrices(exported, "paired")
    assert tasks == ["gym/hopper"] and sorted(matrices) == ["sac", "td3"]
    np.testing.assert_allclose(matrices["td3"], [[(100 - 20.5) / (R1 - 20.5)], [(110 - 20.5) / (R1 - 20.5)]], rtol=1e-15)


# -- the documented install validates the package ---------------------------------------------

DOCS = ROOT / "docs" / "statistics.md"
#: The docs' install line, in the export section; the slow test installs exactly that.
INSTALL = re.compile(r"^pip install (?P<requirements>.*frictionless.*)$", re.MULTILINE)


def documented_install():
    section = DOCS.read_text().split("## The results as a data package", 1)[1].split("\n## ", 1)[0]
    lines = INSTALL.findall(section)
    assert len(lines) == 1, f"{DOCS}: the export section should give one `pip install ...frictionless...` line, not {len(lines)}"
    return shlex.split(lines[0])


def test_the_documented_install_is_pinned_as_the_requirements():
    pinned = {}
    for name in ("requirements.txt", "test-requirements.txt"):
        for line in (ROOT / "envs" / name).read_text().splitlines():
            requirement = line.split("#")[0].strip()
            if "==" in requirement:
                pinned[re.split(r"[\[=]", requirement)[0].lower()] = requirement
    documented = documented_install()
    assert [re.split(r"[\[=]", requirement)[0] for requirement in documented] == ["frictionless", "pandas", "pyarrow"]
    for requirement in documented:
        assert requirement == pinned[re.split(r"[\[=]", requirement)[0].lower()], f"{DOCS}: {requirement}, envs: {pinned}"


def pypi_unreachable():
    try:
        urllib.request.urlopen("https://pypi.org/simple/frictionless/", timeout=10).close()
    except OSError as error:
        return str(error)
    return None


@pytest.mark.slow
def test_the_package_validates_with_only_what_the_docs_say_to_install(package, tmp_path):
    _, descriptor = package
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    install = subprocess.run([str(venv / "bin" / "python"), "-m", "pip", "install", "-q", *documented_install()], capture_output=True, text=True)
    if install.returncode != 0 and (reason := pypi_unreachable()):
        pytest.skip(f"PyPI (https://pypi.org) cannot be reached ({reason}): the documented install cannot be tried")
    assert install.returncode == 0, install.stderr[-3000:]
    result = subprocess.run([str(venv / "bin" / "frictionless"), "validate", "--json", str(descriptor)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    report = json.loads(result.stdout)
    assert report["valid"] and [task["name"] for task in report["tasks"] if task["valid"]] == ["episodes", "seeds", "labels", "runs", "scores"]
