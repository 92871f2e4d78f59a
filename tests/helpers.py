"""Helpers the tests share (fixtures are in conftest.py; no test module imports another):
identities spelled from a config, the distinct runs of a config counted independently of
drlbench.plan, a greedy policy's return, a uniform throughput table, a user's package installed
from source or as a release, a resume test's run and the exact comparison of two runs, the
figures' hand-made tables, and Snakemake on the test configuration."""

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import gymnasium as gym
import numpy as np
import pandas as pd

from drlbench.plan import runs
from drlbench.plan.config import resolve_algorithm
from drlbench.plan.products import net_of
from drlbench.plan.studies import Label, identity_of, labels_of

ROOT = Path(__file__).resolve().parent.parent

__all__ = [
    "ALGORITHMS",
    "EPOCH_STEPS",
    "FIGURE",
    "ROOT",
    "TEST_CONFIG",
    "USER_PACKAGE",
    "assert_same_run",
    "distinct_runs",
    "environment_with",
    "episodes",
    "greedy_return",
    "identity",
    "independent_key",
    "index",
    "install_from_source",
    "outputs",
    "profiles",
    "score_intervals",
    "snakemake",
    "spec_of",
    "timing",
    "uniform_throughput",
    "user_entry",
    "write_user_package",
]


def identity(config, environment, algo, variant="default", seed=0, study="general"):
    """The identity of one label of `study` (which need not list it)."""
    library, task = environment.split("/")
    return identity_of(config, Label(study, library, task, algo, variant, seed))


def independent_key(config, label, total_steps):
    """A run's identity spelled from the config by hand (not through drlbench.plan.runs): what it
    trains on, with which resolved algorithm entry, and its length where a 'linear' schedule
    makes it matter."""
    algorithm = resolve_algorithm(config, label.algo, label.variant)
    linear = any(isinstance(algorithm["hyperparameters"].get(k), dict) for k in ("learning_rate", "clip_range"))
    return (label.environment, repr(sorted(algorithm.items())), label.seed, total_steps if linear else None)


def distinct_runs(config):
    """The set of independent keys of every label of every study."""
    keys = set()
    for name, study in config["studies"].items():
        steps = study["epochs"] * study.get("epoch_steps", config["protocol"]["epoch_steps"])
        keys |= {independent_key(config, label, steps) for label in labels_of(config, name)}
    return keys


def greedy_return(model, env_id, seeds):
    """Mean undiscounted return of the model's deterministic policy over one episode per reset
    seed: the learning checks' measure of a policy."""
    env = gym.make(env_id)
    returns = []
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        total, done = 0.0, False
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, _ = env.step(action)
            total, done = total + float(reward), terminated or truncated
        returns.append(total)
    env.close()
    return float(np.mean(returns))


def uniform_throughput(config, plan, train_rate, eval_rate, snapshot_bytes):
    """A table with one row per (environment, algorithm, network) the plan needs."""
    rows = {}
    for label, key in plan.labels.items():
        net = net_of(plan.specs[key]["identity"]["algorithm"])
        rows[(label.environment, label.algo, net, 1)] = {
            "train_steps_per_s": train_rate,
            "eval_steps_per_s": eval_rate,
            "snapshot_bytes": snapshot_bytes,
            "final_bytes": 1000,
        }
    return pd.DataFrame(rows.values(), index=pd.MultiIndex.from_tuples(rows, names=["environment", "algo", "net", "threads"]))


def install_from_source(tmp_path, agents, editable=True):
    """A package `mypackage` whose `agents` module is the source `agents`, installed as `pip install
    -e` leaves it for importlib.metadata (a dist-info with PEP 610's direct_url.json), its source
    on the path as the editable finder puts it; `editable=False`: as a release from an index (no
    direct_url.json). Returns (source directory, site directory): both go on the path."""
    source, site = tmp_path / "src", tmp_path / "site"
    (source / "mypackage").mkdir(parents=True)
    (source / "mypackage" / "__init__.py").write_text("")
    (source / "mypackage" / "agents.py").write_text(agents)
    info = site / "mypackage-0.1.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: mypackage\nVersion: 0.1\n")
    (info / "top_level.txt").write_text("mypackage\n")
    if editable:
        (info / "direct_url.json").write_text(json.dumps({"url": source.as_uri(), "dir_info": {"editable": True}}))
    return source, site


def environment_with(*paths):
    """os.environ with `paths` first on PYTHONPATH (for a subprocess that imports from them)."""
    return os.environ | {"PYTHONPATH": os.pathsep.join([*map(str, paths), os.environ.get("PYTHONPATH", "")])}


# ---- Resume: one run's spec and outputs, and two runs compared -------------------------------

#: A resume test's run: epochs of 512 steps, three of them.
RESUME_EPOCH, RESUME_TOTAL = 512, 1536


def spec_of(config, environment, algo):
    config["protocol"].update(eval_steps=1000 if environment.startswith("dmc") else 300)
    run = identity(config, environment, algo)
    run["algorithm"]["normalize"] = True
    hyper = run["algorithm"]["hyperparameters"]
    if "buffer_size" in hyper:  # small, and still filling at the kill: the filled part is what is saved
        hyper.update(buffer_size=100_000, learning_starts=100)
    return runs.run_spec(runs.run_key(run), run, runs.Schedule.of([(RESUME_EPOCH, RESUME_TOTAL)]))


def outputs(directory):
    """A run's outputs in `directory` (runs.OUTPUTS names to paths), as the resume check lays them out."""
    from drlbench.jobs.resume_check import outputs_in

    return outputs_in(directory)


def assert_same_run(spec, a, b):
    """Two runs' outputs (runs.OUTPUTS names to paths) identical, exactly: rows, snapshots, final
    parameters and optimizer states (drlbench.jobs.resume_check.differences names what differs)."""
    from drlbench.jobs.resume_check import differences

    found = differences(spec, a, b)
    assert not found, "the runs differ:\n  " + "\n  ".join(found[:30])


# ---- Figures: small hand-made tables (libraries gym and pybullet, td3 and sac, seeds 0-2, epochs 0-2) ----

ALGORITHMS = ["td3", "sac"]
LIBRARIES = ["pybullet", "gym"]  # drawn in LIBRARY_ORDER: gym first
SPREAD = [0.0, 3.0, 9.0]  # seed s's return is 10 x epoch + SPREAD[s] (+ 100 for sac)
EPOCH_STEPS = 1000
FIGURE = {"task": "hopper", "metrics": ["return"], "algorithms": ALGORITHMS}


def episodes(nonfinite=None):
    """One episode per label and epoch; V - J = epoch + seed; td3 has no entropy.
    nonfinite: (library, algo, seed, epoch) whose return is inf."""
    rows = []
    for library in LIBRARIES:
        for algo in ALGORITHMS:
            for seed in range(3):
                for epoch in range(3):
                    ret = 10.0 * epoch + SPREAD[seed] + (100.0 if algo == "sac" else 0.0)
                    if (library, algo, seed, epoch) == nonfinite:
                        ret = float("inf")
                    rows.append(
                        {
                            "study": "s",
                            "library": library,
                            "task": "hopper",
                            "algo": algo,
                            "variant": "default",
                            "epoch": epoch,
                            "seed": seed,
                            "timesteps": epoch * EPOCH_STEPS,
                            "return": ret,
                            "discounted_return": 2.0 * seed,
                            "length": 50,
                            "value_estimate": 2.0 * seed + epoch + seed,
                            "entropy": None if algo == "td3" else 1.0,
                        }
                    )
    return pd.DataFrame(rows).astype({"entropy": "Float64"})


def index():
    return pd.DataFrame(
        [
            {
                "study": "s",
                "library": library,
                "task": "hopper",
                "algo": algo,
                "variant": "default",
                "seed": seed,
                "run": f"{library}-{algo}-{seed}",
                "epochs_done": 3,
                "finished": True,
            }
            for library in LIBRARIES
            for algo in ALGORITHMS
            for seed in range(3)
        ]
    )


def timing():
    """Seed s trains epoch 1 in (1 + s) hours and epoch 2 in 2 hours, on 4 CPUs."""
    frame = index().drop(columns=["epochs_done", "finished"]).merge(pd.DataFrame({"epoch": range(3)}), how="cross")
    wall = np.where(frame["epoch"] == 0, np.nan, np.where(frame["epoch"] == 1, 3600.0 * (1 + frame["seed"]), 7200.0))
    return frame.assign(timesteps=frame["epoch"] * EPOCH_STEPS, train_wall_s=wall, train_cpu_s=4 * wall, eval_wall_s=1.0, eval_cpu_s=1.0, episodes=1)


def profiles():
    return pd.DataFrame(
        [
            {"scope": scope, "arm": arm, "tau": tau, "fraction": 1 - tau / 2, "low": 0.9 - tau / 2, "high": 1.0 - tau / 3}
            for scope in ["all libraries", "pybullet", "gym"]
            for arm in ["sac", "td3"]
            for tau in [0.0, 0.5, 1.0]
        ]
    )


def score_intervals():
    return pd.DataFrame(
        [
            {"scope": scope, "arm": arm, "statistic": statistic, "value": 0.5 + i / 10, "low": 0.4, "high": 0.7 + i / 10, "tasks": 1, "runs": 3}
            for scope in ["all libraries", "gym"]
            for i, arm in enumerate(["sac", "td3"])
            for statistic in ["mean", "optimality gap", "IQM", "median"]
        ]
    )


# ---- Snakemake on the test configuration, and a user's own package ---------------------------

TEST_CONFIG = ROOT / ".test" / "config.yaml"


def snakemake(workdir, *args, targets=(), overlay=None, check=True):
    configs = [str(ROOT / "config.yaml"), str(TEST_CONFIG)] + ([str(overlay)] if overlay else [])
    command = [
        sys.executable,
        "-m",
        "snakemake",
        "-s",
        str(ROOT / "Snakefile"),
        "--directory",
        str(workdir),
        "--configfile",
        *configs,
        *args,
        *(["--", *targets] if targets else []),
    ]
    result = subprocess.run(command, capture_output=True, text=True, cwd=workdir)
    if check and result.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{result.stdout[-4000:]}\n{result.stderr[-4000:]}")
    return result


USER_PACKAGE = textwrap.dedent(
    '''
    """A user's own algorithm: SAC with one more constructor argument."""
    from stable_baselines3 import SAC


    class MyAgent(SAC):
        def __init__(self, *args, extra_exploration: float = 0.0, **kwargs):
            self.extra_exploration = extra_exploration
            super().__init__(*args, **kwargs)
    '''
)


def write_user_package(directory, version="0.1.0"):
    """A package `myagents` with its distribution's metadata, as `pip install` would leave it."""
    (directory / "myagents").mkdir(parents=True)
    (directory / "myagents" / "__init__.py").write_text(USER_PACKAGE)
    info = directory / f"myagents-{version}.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: myagents\nVersion: {version}\n")
    (info / "top_level.txt").write_text("myagents\n")
    return directory


def user_entry():
    return {
        "class": "myagents.MyAgent",
        "policy_type": "sac",
        "n_envs": 1,
        "normalize": False,
        "time_limits": "bootstrap",
        "hyperparameters": {"learning_starts": 50, "train_freq": 1, "buffer_size": 1000, "extra_exploration": 0.1},
    }


def die_after_the_first_checkpoint(spec, out, directory, monkeypatch):
    """Train `spec` until its first checkpoint is on disk in `directory`, then stop it there, as a
    kill would: the checkpoint's path."""
    import pytest

    from drlbench.jobs import checkpoint_paths, checkpoints, train

    save = checkpoints.save

    def save_then_die(*args, **kwargs):
        save(*args, **kwargs)
        raise KeyboardInterrupt("killed after the first checkpoint")

    monkeypatch.setattr(checkpoints, "save", save_then_die)
    with pytest.raises(KeyboardInterrupt):
        train.train(spec, out, eval_envs=2, keep_snapshots="all", checkpoint_dir=directory)
    monkeypatch.setattr(checkpoints, "save", save)
    ((_, path),) = checkpoint_paths.finished_checkpoints(directory)
    return path
