"""The whole pipeline through Snakemake, on a tiny config: into a report, a rerun seed reproduces
its rows exactly and rebuilds nothing else, a bad config stops before any job, lint is clean."""

import subprocess
import sys

import pandas as pd
import pytest
import yaml

from conftest import ROOT

TINY = {
    "protocol": {"epoch_steps": 128, "eval_steps": 1000, "eval_envs": 4},
    "studies": {
        "general": {
            "environments": ["gym/hopper", "dmc/cheetah"],
            "algorithms": ["a2c", "ddpg", "sac"],
            "variants": ["default"],
            "seeds": 2,
            "epochs": 2,
        }
    },
    "scaling": {"algorithms": {"sac": {"hyperparameters": {"learning_starts": 32}}, "ddpg": {"hyperparameters": {"learning_starts": 32}}}},
}
RUN = "results/runs/general/gym/hopper/ddpg/default"


def snakemake(workdir, *args, config="tiny.yaml", check=True):
    command = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--directory", str(workdir),
               "--configfile", str(ROOT / "config.yaml"), str(workdir / config), *args]
    result = subprocess.run(command, capture_output=True, text=True, cwd=workdir)
    if check and result.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{result.stdout[-4000:]}\n{result.stderr[-4000:]}")
    return result


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    workdir = tmp_path_factory.mktemp("pipeline")
    (workdir / "tiny.yaml").write_text(yaml.safe_dump(TINY))
    snakemake(workdir, "--cores", "2")
    return workdir


def test_report_is_built(workdir):
    report = (workdir / "results/report/report.html").read_text()
    assert report.count("data:image/png;base64,") == 2 * 5 - 1  # hopper: 5 metrics; cheetah: no length
    assert "Hopper-v5" in report and "dm_control/cheetah-run-v0" in report
    assert "105" in report and "111" in report  # Ant's dimensions, measured and the thesis's
    assert "critic.optimizer_learning_rate_at_start" in report  # the full hyperparameter table
    episodes = pd.read_parquet(workdir / "results/general/episodes.parquet")
    expected = {"study", "library", "task", "algo", "variant", "seed", "epoch", "timesteps", "episode", "return",
                "discounted_return", "length", "value_estimate", "entropy"}
    assert expected <= set(episodes.columns)
    assert sorted(episodes["epoch"].unique()) == [0, 1, 2]
    assert episodes.groupby(["library", "algo", "seed", "epoch"])["length"].sum().max() <= 1000
    assert episodes.loc[episodes["algo"] == "ddpg", "entropy"].isna().all()
    assert episodes.loc[episodes["algo"] == "sac", "entropy"].notna().all()
    aggregate = pd.read_parquet(workdir / "results/general/aggregate.parquet")
    assert set(aggregate["n"]) == {2}
    timing = pd.read_parquet(workdir / "results/general/timing.parquet")
    assert timing["eval_cpu_s"].notna().all() and timing.loc[timing["epoch"] > 0, "train_cpu_s"].notna().all()
    log = (workdir / "results/logs/train/general/gym/hopper/a2c/default/0.log").read_text()
    assert "epoch 2/2" in log and "steps/s" in log and "evaluation return" in log and "ETA" in log


def test_final_model_loads_with_sb3_alone(workdir):
    from stable_baselines3 import SAC

    model = SAC.load(workdir / "results/runs/general/dmc/cheetah/sac/default/0/final/model.zip")
    assert model.num_timesteps == 2 * 128
    assert (workdir / RUN / "0/final/vecnormalize.pkl").exists()  # DDPG normalizes observations


def test_snapshots_reproduce_the_in_training_evaluation(workdir):
    """The snapshots on disk are the frozen policies that were evaluated: evaluating them again
    gives the same rows (DDPG: with the snapshot's frozen normalization statistics)."""
    import json

    from drlbench.evaluation import evaluate_snapshots

    for run in (RUN + "/1", "results/runs/general/dmc/cheetah/sac/default/0"):
        spec = json.loads((workdir / run / "hyperparameters.json").read_text())["spec"]
        again = evaluate_snapshots(spec, workdir / run / "snapshots")
        pd.testing.assert_frame_equal(pd.read_parquet(workdir / run / "evaluation.parquet"), again)


def test_rerun_seed_reproduces_rows_and_nothing_else(workdir):
    before = pd.read_parquet(workdir / RUN / "0/evaluation.parquet")
    training_before = pd.read_parquet(workdir / RUN / "0/training_episodes.parquet")
    others = [p for p in (workdir / "results/runs").rglob("*.parquet") if RUN + "/0/" not in str(p)]
    mtimes = {p: p.stat().st_mtime_ns for p in others}
    subprocess.run(["rm", "-r", str(workdir / RUN / "0")], check=True)
    result = snakemake(workdir, "-n", "--quiet", "rules")
    plan = result.stdout + result.stderr
    counts = dict(line.split()[:2] for line in plan.splitlines() if len(line.split()) == 2 and line.split()[1].isdigit())
    assert counts.get("train") == "1" and counts.get("aggregate") == "1"
    snakemake(workdir, "--cores", "2")
    pd.testing.assert_frame_equal(before, pd.read_parquet(workdir / RUN / "0/evaluation.parquet"))
    pd.testing.assert_frame_equal(training_before, pd.read_parquet(workdir / RUN / "0/training_episodes.parquet"))
    assert {p: p.stat().st_mtime_ns for p in others} == mtimes


def test_snakemake_report(workdir):
    snakemake(workdir, "--report", "snakemake-report.html")
    assert (workdir / "snakemake-report.html").stat().st_size > 10000


def test_bad_config_fails_before_any_job(tmp_path):
    bad = dict(TINY, studies={"general": dict(TINY["studies"]["general"], algorithms=["a2c", "dqn"])})
    (tmp_path / "bad.yaml").write_text(yaml.safe_dump(bad))
    result = snakemake(tmp_path, "--cores", "1", config="bad.yaml", check=False)
    assert result.returncode != 0
    output = result.stdout + result.stderr
    assert "studies.general.algorithms[1]" in output and "'dqn'" in output and "'sac'" in output
    assert not (tmp_path / "results").exists()


def test_lint_is_clean(tmp_path):
    (tmp_path / "tiny.yaml").write_text(yaml.safe_dump(TINY))
    result = snakemake(tmp_path, "--lint", check=False)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Congratulations" in result.stdout + result.stderr
