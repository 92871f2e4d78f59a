"""Performance, measured side by side: each item is a ratio of two commands run in this one
invocation, so that a noisy, shared machine drifts both alike. Prints one table (and a line of
detail per item) to quote with the machine it ran on.

    python workflow/benchmarks/performance.py [--only startup,evaluation,job,scaling,planning,reporting,memory]
        [--repeats 3] [--job-epochs 2] [--synthetic DIR]

Items (the goals are issue 9's; startup's is issue 17's):
  startup     a training job's start (its imports, the embedded default's SB2 SAC built with its three
              optimizers) as it runs, against the same with torch._dynamo imported, as torch.optim's
              first call would have done before drlbench.protocol.sb3_patches.skip_dynamo_import.
  evaluation  one evaluation (16384 steps, 16 environments, the thesis's protocol) on gym/hopper,
              per policy, against stepping the same environments through the same episodes with the
              actions precomputed; and a sequential loop over SB3's `predict` against the same.
  job         one train-and-evaluate job of the pipeline (`snakemake` on one run: 2 epochs at thesis
              scale on gym/hopper) against a plain script: the same model's `learn` for the same
              steps, evaluated by a sequential `predict` loop at the same points. The two run at the
              same time, one core each. The job's fixed cost (start-up, imports, writing: its wall
              time less its own training and evaluation clocks) is set against a thesis-scale job.
  scaling     the embedded default (`snakemake --cores 2`) against `--cores 1`, each from nothing.
  planning    the thesis dry run against a bare Snakefile with as many train jobs and outputs; the
              status command on a half-finished thesis tree against walking that tree.
  reporting   aggregate + statistics + figures + report on a synthetic thesis-size result set
              against reading its Parquet files once (pandas file by file, DuckDB in one pass), one
              figure drawn by matplotlib alone, and every figure's shape drawn by matplotlib
              alone; each job's wall time and the peak memory of its
              process tree (Snakemake's benchmark files); the report's size and time to render.
  memory      each algorithm's job at thesis scale on its largest task (replay buffer prefilled),
              peak resident memory against the mem_mb the SLURM profile requests.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from drlbench.plan.config import ROOT, load_config

BENCHMARKS = Path(__file__).resolve().parent
THESIS = [ROOT / "config.yaml", ROOT / "config" / "thesis.yaml"]
ITEMS = ("startup", "evaluation", "job", "scaling", "planning", "reporting", "memory")
#: The absolute goals (issue 9's), each the baseline of its row and named in its words.
DRY_RUN_GOAL_S = 15.0
REPORTING_GOAL_S = 90.0
JOB_PSS_GOAL_MB = 2048.0
# (algorithm, what its row measures) for the evaluation item: the thesis's networks.
EVALUATED = (
    ("ppo1", "ppo1 (32,32)"),
    ("td3", "td3 (400,300)"),
    ("sac", "sac (400,300), Gaussian entropy"),
    ("sac:squashed", "sac (400,300), squashed entropy, 64 samples"),
)


class Row:
    """One line of the table: `measured` against `baseline` (seconds, or MB for memory)."""

    def __init__(self, item: str, what: str, measured: float, baseline: float, goal: float | None, unit: str = "s", detail: str = ""):
        self.item, self.what, self.measured, self.baseline, self.goal, self.unit, self.detail = item, what, measured, baseline, goal, unit, detail

    @property
    def ratio(self) -> float:
        return self.measured / self.baseline

    def line(self) -> str:
        goal = f"<= {self.goal:.2f}" if self.goal is not None else ""
        met = "" if self.goal is None else ("yes" if self.ratio <= self.goal else "NO")
        return f"| {self.item} | {self.what} | {self.measured:.1f} {self.unit} | {self.baseline:.1f} {self.unit} | {ratio(self.ratio)} | {goal} | {met} |"


def ratio(value: float) -> str:
    return f"{value:.2f}" if value >= 0.1 else f"{value:.4f}"


def alternate(commands: dict[str, callable], repeats: int) -> dict[str, float]:
    """The median seconds of each callable, run in turn `repeats` times (A B A B ...)."""
    times: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(repeats):
        for name, command in commands.items():
            times[name].append(command())
    return {name: statistics.median(values) for name, values in times.items()}


# --- 0. a job's start ----------------------------------------------------------------------------

#: A training job's start, in a fresh process: the imports, and the model with its optimizers.
STARTUP = """
{before}
from pathlib import Path
from drlbench.jobs import train
from drlbench.plan.config import load_config
from drlbench.plan.studies import Label, identity_of
from drlbench.protocol.models import build_model, make_training_env
identity = identity_of(load_config(Path({config!r})), Label("general", "gym", "hopper", "sac", "default", 0))
build_model(identity, make_training_env(identity))
"""


def startup_item(repeats: int) -> list[Row]:
    def start(before: str):
        return lambda: timed([sys.executable, "-c", STARTUP.format(before=before, config=str(ROOT / "config.yaml"))])

    times = alternate({"skipped": start(""), "imported": start("import torch._dynamo")}, repeats)
    return [
        Row(
            "startup",
            "a job's start (imports, SB2 SAC and its optimizers) / the same with torch._dynamo imported",
            times["skipped"],
            times["imported"],
            0.8,
            detail=f"median of {repeats}, alternating",
        )
    ]


# --- 1. evaluation -------------------------------------------------------------------------------


class Recorder:
    """Records what an evaluation asks of one environment: its resets (seeds) and actions."""

    def __init__(self, env):
        self.env, self.calls = env, []

    def reset(self, **kwargs):
        self.calls.append(("reset", kwargs.get("seed")))
        return self.env.reset(**kwargs)

    def step(self, action):
        self.calls[-1] = self.calls[-1] + (np.array(action),)
        return self.env.step(action)


class Clocked:
    """Adds up the seconds spent inside an object's `step` (and `reset`) calls."""

    def __init__(self, inner):
        self.inner, self.seconds, self.calls = inner, 0.0, 0

    def _timed(self, method, *args, **kwargs):
        started = time.perf_counter()
        try:
            return getattr(self.inner, method)(*args, **kwargs)
        finally:
            self.seconds += time.perf_counter() - started
            self.calls += 1

    def step(self, *args):
        return self._timed("step", *args)

    def reset(self, **kwargs):
        return self._timed("reset", **kwargs)


def replay(envs, calls) -> float:
    """Seconds to step `envs` through the recorded resets and actions, with no policy."""
    started = time.perf_counter()
    for env, recorded in zip(envs, calls):
        for reset, seed, *actions in recorded:
            env.reset(seed=seed)
            for action in actions:
                env.step(action)
    return time.perf_counter() - started


def evaluation_item(repeats: int, policies=EVALUATED) -> list[Row]:
    import torch

    from drlbench.jobs import snapshots
    from drlbench.jobs.measure import general_label
    from drlbench.plan.studies import identity_of
    from drlbench.protocol.algorithm_classes import hyperparameter
    from drlbench.protocol.envs import make_env
    from drlbench.protocol.evaluation import episode_seed, evaluate_snapshot
    from drlbench.protocol.models import build_model, make_training_env
    from drlbench.protocol.policies import ObservationNormalizer, greedy_policy

    torch.set_num_threads(1)
    rows = []
    for name, what in policies:
        algorithm, _, entropy = name.partition(":")
        config = load_config(*THESIS)
        if entropy:
            config["protocol"]["sac_entropy"] = entropy
        identity = identity_of(config, general_label(config, "gym/hopper", algorithm))
        evaluation, seed = identity["evaluation"], identity["seed"]
        budget, n_envs = evaluation["eval_steps"], config["protocol"]["eval_envs"]
        gamma = hyperparameter(identity["algorithm"], "gamma")  # as the pipeline's Evaluator takes it
        model = build_model(identity, make_training_env(identity))
        normalizer = ObservationNormalizer.from_state(snapshots.snapshot_state(model)["observation_normalization"])
        policy = greedy_policy(model, normalizer, identity)
        envs = [make_env(identity["environment"]) for _ in range(n_envs)]
        recorders = [Recorder(env) for env in envs]
        evaluate_snapshot(recorders, policy, seed, 0, budget, gamma)  # what the bare simulator replays
        calls = [recorder.calls for recorder in recorders]
        steps = sum(len(call) - 2 for recorded in calls for call in recorded)

        def pipeline():
            started = time.perf_counter()
            evaluate_snapshot(envs, policy, seed, 0, budget, gamma)
            return time.perf_counter() - started

        def predict_loop():
            env = envs[0]
            started = time.perf_counter()
            done_steps, episode = 0, 0
            while done_steps < budget:
                obs, _ = env.reset(seed=episode_seed(seed, 0, episode))
                done = False
                while not done and done_steps < budget:
                    action, _ = model.predict(obs, deterministic=True)
                    obs, _, terminated, truncated, _ = env.step(action)
                    done, done_steps = terminated or truncated, done_steps + 1
                episode += 1
            return time.perf_counter() - started

        times = alternate({"bare": lambda: replay(envs, calls), "pipeline": pipeline, "predict": predict_loop}, repeats)
        # Where the pipeline's time goes, from one more run with clocks around the simulator and the policy.
        clocked_envs, clocked_policy = [Clocked(env) for env in envs], Clocked(policy)
        started = time.perf_counter()
        evaluate_snapshot(clocked_envs, clocked_policy, seed, 0, budget, gamma)
        total = time.perf_counter() - started
        simulator = sum(env.seconds for env in clocked_envs)
        detail = (
            f"{steps} simulator steps, untrained policy (short episodes, many resets); of the pipeline's time "
            f"{simulator / total:.0%} simulator, {clocked_policy.seconds / total:.0%} policy "
            f"({clocked_policy.calls} batched calls, {clocked_policy.seconds / clocked_policy.calls * 1e6:.0f} us each), "
            f"{(total - simulator - clocked_policy.seconds) / total:.0%} the rest"
        )
        rows.append(Row("evaluation", f"{what}: drlbench evaluation / bare simulator", times["pipeline"], times["bare"], 1.15, detail=detail))
        rows.append(Row("evaluation", f"{what}: sequential SB3 predict / bare simulator", times["predict"], times["bare"], None))
        for env in envs:
            env.close()
    return rows


# --- 2. a job against bare Stable-Baselines3 ----------------------------------------------------


def job_config(directory: Path, algorithm: str, epochs: int, epoch_steps: int) -> list[Path]:
    """The thesis's configuration with its general study cut to one run: gym/hopper, seed 0."""
    override = directory / "job.yaml"
    override.write_text(
        yaml.safe_dump(
            {
                "select_studies": ["general"],
                "protocol": {"epoch_steps": epoch_steps},
                "studies": {"general": {"environments": ["gym/hopper"], "algorithms": [algorithm], "seeds": 1, "epochs": epochs}},
            }
        )
    )
    return [*THESIS, override]


def plain_job(algorithm: str, epochs: int, epoch_steps: int, output: Path) -> None:
    """The plain script: SB3's `learn` on the same model, and at each epoch boundary a
    sequential `predict` loop over the evaluation budget (the sequential protocol)."""
    started = time.perf_counter()
    import torch
    from stable_baselines3.common.callbacks import BaseCallback

    from drlbench.jobs.measure import general_label
    from drlbench.plan.studies import identity_of
    from drlbench.protocol.envs import make_env
    from drlbench.protocol.models import build_model, make_training_env

    config = load_config(*THESIS)
    identity = identity_of(config, general_label(config, "gym/hopper", algorithm))
    torch.set_num_threads(identity["threads"])
    budget = config["protocol"]["eval_steps"]
    env = make_env(identity["environment"])
    returns = []

    def evaluate(model):
        obs, _ = env.reset(seed=len(returns))
        total, steps = 0.0, 0
        while steps < budget:
            action, _ = model.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, _ = env.step(action)
            total, steps = total + reward, steps + 1
            if terminated or truncated:
                returns.append(total)
                obs, _ = env.reset()
                total = 0.0

    class Evaluate(BaseCallback):
        def _on_step(self):
            return True

        def _on_rollout_start(self):
            if self.num_timesteps and self.num_timesteps % epoch_steps == 0:
                evaluate(self.model)

    model = build_model(identity, make_training_env(identity))
    evaluate(model)
    model.learn(epoch_steps * epochs, callback=Evaluate())
    evaluate(model)
    output.write_text(json.dumps({"wall_s": time.perf_counter() - started, "episodes": len(returns)}))


def job_item(epochs: int, epoch_steps: int) -> list[Row]:
    from drlbench.jobs.measure import general_label
    from drlbench.plan import runs
    from drlbench.plan.config import selected_studies
    from drlbench.plan.products import run_cost
    from drlbench.plan.studies import plan_of
    from drlbench.report.plan_tables import read_throughput

    rows = []
    thesis = plan_of(load_config(*THESIS))
    throughput = read_throughput()
    for algorithm, goal in (("ppo1", 0.9), ("sac", 1.0)):
        with tempfile.TemporaryDirectory() as tmp:
            tmp = Path(tmp)
            configs = job_config(tmp, algorithm, epochs, epoch_steps)
            config = load_config(*configs)
            config["studies"] = selected_studies(config)
            (key,) = plan_of(config).specs
            manifest = runs.run_outputs(key)["manifest"]
            job = [
                sys.executable,
                "-m",
                "snakemake",
                "-s",
                str(ROOT / "Snakefile"),
                "--directory",
                str(tmp / "job"),
                "--cores",
                "1",
                "--quiet",
                "all",
                "--configfile",
                *map(str, configs),
                "--",
                manifest,
            ]
            plain = [sys.executable, __file__, "--plain-job", algorithm, str(epochs), str(epoch_steps), str(tmp / "plain.json")]
            started = time.perf_counter()
            processes = {"job": subprocess.Popen(job, stdout=subprocess.PIPE, stderr=subprocess.STDOUT), "plain": subprocess.Popen(plain)}
            ended = {}
            while len(ended) < 2:
                for name, process in processes.items():
                    if name not in ended and process.poll() is not None:
                        ended[name] = time.perf_counter() - started
                        if process.returncode:
                            raise SystemExit(f"{name} failed: {process.stdout.read().decode()[-3000:] if process.stdout else ''}")
                time.sleep(0.2)
            timing = pd.read_parquet(tmp / "job" / runs.run_outputs(key)["training"])
            own = float(timing[["train_wall_s", "eval_wall_s"]].fillna(0).to_numpy().sum())
            plain_s = json.loads((tmp / "plain.json").read_text())["wall_s"]
            # The plain script's own start-up (imports) is inside its wall time too, as the job's is.
            rows.append(
                Row(
                    "job",
                    f"{algorithm}: snakemake job / plain SB3 learn + predict loop",
                    ended["job"],
                    ended["plain"],
                    goal,
                    detail=f"{epochs} epochs of {epoch_steps} steps; the plain script's clock from its imports on: {plain_s:.1f} s",
                )
            )
            label = general_label(load_config(*THESIS), "gym/hopper", algorithm)
            thesis_key = thesis.labels[label]
            thesis_s = run_cost(thesis_key, thesis.specs[thesis_key], label, throughput.to_dict("index"), "final")["core_hours"] * 3600
            rows.append(
                Row(
                    "job",
                    f"{algorithm}: job's fixed cost / a thesis-scale job (planner)",
                    ended["job"] - own,
                    thesis_s,
                    0.02,
                    detail=f"fixed cost = job wall {ended['job']:.1f} s - its training and evaluation clocks {own:.1f} s",
                )
            )
    return rows


# --- 3. parallel scaling -------------------------------------------------------------------------


def scaling_item(configfiles: list[Path]) -> list[Row]:
    times = {}
    for cores in (2, 1):
        with tempfile.TemporaryDirectory() as tmp:
            command = [
                sys.executable,
                "-m",
                "snakemake",
                "-s",
                str(ROOT / "Snakefile"),
                "--directory",
                tmp,
                "--cores",
                str(cores),
                "--quiet",
                "all",
                "--configfile",
                *map(str, configfiles),
            ]
            started = time.perf_counter()
            result = subprocess.run(command, capture_output=True, text=True)
            if result.returncode:
                raise SystemExit(f"snakemake --cores {cores} failed:\n{result.stdout[-3000:]}{result.stderr[-3000:]}")
            times[cores] = time.perf_counter() - started
    name = "embedded default" if configfiles == [ROOT / "config.yaml"] else " + ".join(str(path.relative_to(ROOT)) for path in configfiles)
    return [Row("scaling", f"{name}: --cores 2 / --cores 1", times[2], times[1], 0.55)]


# --- 4. planning and reporting -------------------------------------------------------------------


def planning_item(repeats: int) -> list[Row]:
    from benchmarks import status_speed
    from benchmarks.dry_run import bare_snakefile, dry_run
    from drlbench.plan.config import selected_studies
    from drlbench.plan.studies import plan_of

    config = load_config(*THESIS)
    config["studies"] = selected_studies(config)
    keys = list(plan_of(config).specs)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "pipeline").mkdir()
        (tmp / "bare").mkdir()
        snakefile = bare_snakefile(tmp / "bare", keys)
        times = alternate({"bare": lambda: dry_run(tmp / "bare", [], snakefile)[0], "pipeline": lambda: dry_run(tmp / "pipeline", THESIS)[0]}, repeats)
        rows.append(Row("planning", f"thesis dry run ({len(keys)} runs) / bare Snakefile, same jobs", times["pipeline"], times["bare"], None))
        rows.append(Row("planning", f"thesis dry run / the goal of {DRY_RUN_GOAL_S:g} s", times["pipeline"], DRY_RUN_GOAL_S, 1.0))
        tree = tmp / "status"
        status_speed.fabricate(tree, keys)
        status = [sys.executable, str(ROOT / "workflow" / "status.py"), "--configfile", str(ROOT / "config" / "thesis.yaml"), "--directory", str(tree)]
        walk = [sys.executable, "-c", "import os, sys; print(sum(len(f) for _, _, f in os.walk(sys.argv[1])))", str(tree)]
        times = alternate({"walk": lambda: timed(walk), "status": lambda: timed(status)}, repeats)
        rows.append(Row("planning", "status, half-finished thesis tree / a Python process walking it", times["status"], times["walk"], None))
    return rows


def timed(command: list[str]) -> float:
    started = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True)
    return time.perf_counter() - started


def reporting_item(directory: Path | None) -> list[Row]:
    from benchmarks import report_size
    from benchmarks.reporting_speed import figure_floor, figures_floor, read_once, read_once_duckdb
    from benchmarks.synthetic import fabricate

    with tempfile.TemporaryDirectory() as tmp:
        where = directory or Path(tmp)
        if directory is None or not (where / "results" / "runs").exists():
            fabricate(where, THESIS, 1.0)
        read_s, episodes = read_once(where)
        duck_s = read_once_duckdb(where, os.cpu_count() or 1)
        figure_s = figure_floor()
        figures_s, drawn = figures_floor(THESIS)
        # In a child of its own, so that its peak memory is its jobs' alone, not an earlier item's.
        result = subprocess.run([sys.executable, __file__, "--downstream", str(where)], check=True, capture_output=True, text=True)
        measured = json.loads(result.stdout.splitlines()[-1])
        report = where / "results" / "partial" / "report" / "report.html"
        opened = report_size.measure(report) if report.exists() else None
    pipeline_s, jobs = measured["seconds"], measured["jobs"]
    largest = max(jobs, key=lambda job: job["max_pss_mb"])
    slowest = sorted(jobs, key=lambda job: -job["s"])[:4]
    detail = f"{episodes:,} episode rows; slowest jobs: " + ", ".join(f"{job['job']} {job['s']:.0f} s" for job in slowest)
    rows = [
        Row("reporting", "read every run table once: pandas file by file / DuckDB in one pass", read_s, duck_s, None),
        Row("reporting", "one study-sized figure, matplotlib alone, fixed layout (s)", figure_s, 1.0, None),
        Row(
            "reporting",
            f"the figure jobs' seconds / matplotlib alone drawing their {drawn} figures in one process",
            sum(job["s"] for job in jobs if job["job"].startswith("figures/")),
            figures_s,
            None,
        ),
        Row("reporting", "aggregate + statistics + figures + report / reading once (DuckDB)", pipeline_s, duck_s, None, detail=detail),
        Row("reporting", f"aggregate + statistics + figures + report / the goal of {REPORTING_GOAL_S:g} s", pipeline_s, REPORTING_GOAL_S, 1.0),
        Row(
            "reporting",
            f"largest process tree of one job ({largest['job']}, PSS) / the goal of {JOB_PSS_GOAL_MB / 1024:g} GB",
            largest["max_pss_mb"],
            JOB_PSS_GOAL_MB,
            1.0,
            unit="MB",
        ),
    ]
    if opened:
        rows += [
            Row(
                "reporting",
                f"the thesis-size report's HTML / the goal of {report_size.GOAL_MB:g} MB",
                opened["mb"],
                report_size.GOAL_MB,
                1.0,
                unit="MB",
                detail=f"{opened['pages']} PDF pages",
            ),
            Row(
                "reporting",
                f"the thesis-size report rendered in headless Chromium / the goal of {report_size.GOAL_READY_S:g} s",
                opened["ready_s"],
                report_size.GOAL_READY_S,
                1.0,
            ),
        ]
    return rows


def downstream_child(directory: Path) -> None:
    """The reporting item's child: everything after training, its wall time and each job's
    wall time and peak memory (their `benchmark:` files)."""
    from benchmarks.reporting_speed import downstream, job_benchmarks

    seconds = downstream(directory, THESIS[1], os.cpu_count() or 1)
    print(json.dumps({"seconds": seconds, "jobs": job_benchmarks(directory)}))


# --- 5. memory per job ---------------------------------------------------------------------------


def memory_item() -> list[Row]:
    from drlbench.jobs.measure import general_label
    from drlbench.plan.resources import mem_mb, read_spaces
    from drlbench.plan.studies import identity_of

    config = load_config(*THESIS)
    spaces = read_spaces()
    rows = []
    for algorithm in config["studies"]["general"]["algorithms"]:
        environments = config["studies"]["general"]["environments"]

        def request(environment):
            identity = identity_of(config, general_label(config, environment, algorithm))
            return mem_mb(identity["algorithm"], spaces[environment], config["protocol"]["eval_envs"])

        largest = max(environments, key=request)
        result = subprocess.run(
            [sys.executable, str(BENCHMARKS / "memory.py"), "--environment", largest, "--algorithm", algorithm, "--json"],
            check=True,
            capture_output=True,
            text=True,
        )
        measured = json.loads(result.stdout.splitlines()[-1])
        peak = max(measured["peak_mb"], measured["resumed_peak_mb"])
        rows.append(
            Row(
                "memory",
                f"{algorithm} on {largest}: peak RSS / mem_mb requested",
                peak,
                measured["request_mb"],
                1.0,
                unit="MB",
                detail=f"{measured['peak_mb']:.0f} MB training and checkpointing, {measured['resumed_peak_mb']:.0f} MB resuming; "
                f"the request is {measured['request_mb'] / peak:.2f}x the peak",
            )
        )
    return rows


def machine() -> str:
    from drlbench.jobs.measure import cpu_name

    cpu = cpu_name()
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    if subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"], capture_output=True, text=True).stdout.strip():
        commit += " with uncommitted changes"
    return f"{cpu}, {os.cpu_count()} cores, {os.sysconf('SC_PAGE_SIZE') * os.sysconf('SC_PHYS_PAGES') / 2**30:.0f} GiB; Python {platform.python_version()}; commit {commit}; {time.strftime('%Y-%m-%d')}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", default=",".join(ITEMS), help="comma-separated items to run")
    parser.add_argument("--repeats", type=int, default=3, help="repeats of the short measurements (medians)")
    parser.add_argument("--job-epochs", type=int, default=2)
    parser.add_argument("--job-epoch-steps", type=int, help="default: the thesis's (32768); fewer for a quick check")
    parser.add_argument("--synthetic", type=Path, help="an existing (or to be written) synthetic result set to reuse")
    parser.add_argument(
        "--scaling-configfile",
        nargs="+",
        type=Path,
        default=[ROOT / "config.yaml"],
        help="the configuration the scaling item runs (default: the embedded default)",
    )
    parser.add_argument("--plain-job", nargs=4, help=argparse.SUPPRESS)  # the job item's plain script
    parser.add_argument("--downstream", type=Path, help=argparse.SUPPRESS)  # the reporting item's child
    args = parser.parse_args()
    if args.downstream:
        return downstream_child(args.downstream)
    if args.plain_job:
        algorithm, epochs, epoch_steps, output = args.plain_job
        return plain_job(algorithm, int(epochs), int(epoch_steps), Path(output))
    chosen = args.only.split(",")
    unknown = sorted(set(chosen) - set(ITEMS))
    if unknown:
        parser.error(f"--only: unknown item(s) {', '.join(unknown)}; choose from {', '.join(ITEMS)}")
    if "job" in chosen and shutil.which("snakemake") is None and not (Path(sys.executable).parent / "snakemake").exists():
        parser.error("the job item runs snakemake: install envs/requirements.txt first")
    print(f"machine: {machine()}", flush=True)
    measure = {
        "startup": lambda: startup_item(args.repeats),
        "evaluation": lambda: evaluation_item(args.repeats),
        "job": lambda: job_item(args.job_epochs, args.job_epoch_steps or load_config(*THESIS)["protocol"]["epoch_steps"]),
        "scaling": lambda: scaling_item([path.resolve() for path in args.scaling_configfile]),
        "planning": lambda: planning_item(args.repeats),
        "reporting": lambda: reporting_item(args.synthetic),
        "memory": memory_item,
    }
    rows = []
    for item in ITEMS:
        if item in chosen:
            started = time.perf_counter()
            new = measure[item]()
            print(f"{item}: measured in {time.perf_counter() - started:.0f} s", flush=True)
            for row in new:
                print(
                    f"  {row.what}: {row.measured:.2f} / {row.baseline:.2f} {row.unit} = {ratio(row.ratio)}" + (f" ({row.detail})" if row.detail else ""),
                    flush=True,
                )
            rows += new
    print("\n| item | what | measured | baseline | ratio | goal | met |\n|---|---|---|---|---|---|---|")
    print("\n".join(row.line() for row in rows))


if __name__ == "__main__":
    main()
