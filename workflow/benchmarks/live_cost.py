"""What the live record costs: training steps per second with and without it (its TensorBoard
event files, SB3's scalars through its writer and curve.json: drlbench.jobs.live), side by side in
this one invocation, alternating so that the machine's noise shows in the spread. An on-policy
(ppo2) and an off-policy (sac) algorithm on gym/hopper with the thesis's hyperparameters
(config.yaml with config/thesis.yaml, one torch thread), each measurement one run trained through
drlbench.jobs.train for two epochs, its rate the training table's (steps over train_wall_s, and
over train_cpu_s beside it: evaluation, checkpoints and start-up are outside both clocks).

Without: LiveRecord replaced by a stand-in that writes nothing, its logger SB3's own with no
output (what SB3 sets itself up with at verbose=0). Two changes to the thesis's run, the same
with and without: a small evaluation budget (outside the clocks), and SAC learning from step
LEARNING_STARTS rather than 10,000, so that every measured step updates, as nearly all of a
thesis run's do. Each pair runs in turn, its order swapped from pair to pair; the ratio is a
pair's time with over its time without (GOAL: at most that). Beside it, measured within each run
and so free of the machine's drift: the share of training time the live record's writes took in
the training thread (SB3's dumps), the CPU seconds of TensorBoard's writing thread over
training's, and the milliseconds of each evaluation point's record, outside training's clock.

    python workflow/benchmarks/live_cost.py [--algos ppo2 sac] [--pairs 5] [--ppo2-epoch 4096] [--sac-epoch 512]
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import os
import statistics
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pandas as pd

from drlbench.jobs import live, tracking, train
from drlbench.jobs.measure import cpu_name
from drlbench.jobs.resume_check import outputs_in
from drlbench.plan import runs
from drlbench.plan.config import ROOT, load_config
from drlbench.plan.studies import Label, identity_of

#: The goal: a run's training time with the live record at most this many times its time without.
GOAL = 1.02
#: SAC's first learning step here (the thesis's is 10,000), and the evaluation budget of a point.
LEARNING_STARTS, EVAL_STEPS, EVAL_ENVS = 100, 1000, 2


class NoLiveRecord:
    """LiveRecord's stand-in: writes nothing; its logger is SB3's own with no output format."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        from stable_baselines3.common.logger import Logger

        self.logger = Logger(folder=None, output_formats=[])

    def point(self, *args: Any, **kwargs: Any) -> None:
        pass

    def close(self) -> None:
        pass


class TimedLiveRecord(live.LiveRecord):
    """The live record itself, counting the seconds its writes take in the training thread: SB3's
    scalars at each dump (`dumps`, inside training's clock) and each evaluation point's (`points`,
    outside it); and the CPU seconds of TensorBoard's writing thread over its life (`thread_cpu`).
    The last one made is `TimedLiveRecord.last`."""

    last: TimedLiveRecord | None = None

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.dumps = self.points = 0.0
        (writing,) = self.logger.output_formats
        write = writing.write

        def timed_write(*inner: Any, **named: Any) -> None:
            started = time.perf_counter()
            write(*inner, **named)
            self.dumps += time.perf_counter() - started

        writing.write = timed_write
        # TensorBoard's own writing thread (a private attribute, read here alone): its CPU clock.
        self.clock = time.pthread_getcpuclockid(self.writer.file_writer.event_writer._async_writer._worker.ident)
        self.thread_cpu = 0.0
        TimedLiveRecord.last = self

    def point(self, *args: Any, **kwargs: Any) -> None:
        started = time.perf_counter()
        super().point(*args, **kwargs)
        self.points += time.perf_counter() - started

    def close(self) -> None:
        self.thread_cpu = time.clock_gettime(self.clock)  # read before the thread ends, and its clock with it
        super().close()


@contextlib.contextmanager
def record_class(replacement: type) -> Iterator[None]:
    """Training inside runs with `replacement` in LiveRecord's place (drlbench.jobs.train reads it
    from the live module at each run)."""
    real = live.LiveRecord
    live.LiveRecord = replacement
    try:
        yield
    finally:
        live.LiveRecord = real


def spec_for(config: dict[str, Any], algo: str, epoch: int) -> dict[str, Any]:
    """The run spec measured: the general study's gym/hopper label of `algo` under `config`, two
    epochs of `epoch` steps, the small evaluation budget, and SAC learning from LEARNING_STARTS."""
    identity = copy.deepcopy(identity_of(config, Label("general", "gym", "hopper", algo, "default", 0)))
    identity["evaluation"]["eval_steps"] = EVAL_STEPS
    hyper = identity["algorithm"]["hyperparameters"]
    if "learning_starts" in hyper:
        hyper["learning_starts"] = min(hyper["learning_starts"], LEARNING_STARTS)
    return runs.run_spec(runs.run_key(identity), identity, runs.Schedule.of([(epoch, 2 * epoch)]))


def measure(spec: dict[str, Any], with_live: bool) -> dict[str, float]:
    """One run of `spec` trained from nothing, with the live record (timed) or the stand-in:
    steps per wall second (`wall`) and per CPU second (`cpu`); with it, also the share of the
    training time its writes took in the training thread (`inside`), its writing thread's CPU
    seconds over training's (`thread`), and the milliseconds of each evaluation point's record
    (`point_ms`)."""
    with tempfile.TemporaryDirectory() as tmp, record_class(TimedLiveRecord if with_live else NoLiveRecord):
        out = outputs_in(Path(tmp))
        train.train(spec, out, eval_envs=EVAL_ENVS, keep_snapshots="final", checkpoint_dir=Path(tmp) / "checkpoints")
        timing = pd.read_parquet(out["training"]).dropna(subset=["train_wall_s"])
    steps, wall = spec["schedule"]["total_steps"], timing["train_wall_s"].sum()
    found = {"wall": steps / wall, "cpu": steps / timing["train_cpu_s"].sum()}
    if with_live:
        record = TimedLiveRecord.last
        points = len(timing) + 1  # 0 and each timed one
        found |= {"inside": record.dumps / wall, "thread": record.thread_cpu / timing["train_cpu_s"].sum(), "point_ms": 1000 * record.points / points}
    return found


def spread(values: list[float]) -> str:
    """A list of ratios as its median with its range."""
    return f"{statistics.median(values):.4f} (range {min(values):.4f} to {max(values):.4f})"


def percent(shares: list[float]) -> str:
    """A list of shares as its median percentage with its range."""
    return f"{100 * statistics.median(shares):.3f} % (range {100 * min(shares):.3f} to {100 * max(shares):.3f})"


def compare(spec: dict[str, Any], pairs: int) -> dict[str, list[float]]:
    """Each pair's ratios (time with over time without: `wall`, `cpu`) and each with-run's
    `inside` and `point_ms` (measure), measured in turn; prints each measurement."""
    found: dict[str, list[float]] = {"wall": [], "cpu": [], "inside": [], "thread": [], "point_ms": []}
    for pair in range(pairs):
        order = (True, False) if pair % 2 == 0 else (False, True)  # swapped each pair: neither goes first always
        rates = {}
        for with_live in order:
            started = time.perf_counter()
            rates[with_live] = measure(spec, with_live)
            name = "with" if with_live else "without"
            inside = f"; its writes {100 * rates[True]['inside']:.3f} % of training, its thread {100 * rates[True]['thread']:.3f} %" if with_live else ""
            took = time.perf_counter() - started
            print(
                f"  pair {pair + 1} {name:7}: {rates[with_live]['wall']:8.1f} steps/s wall, {rates[with_live]['cpu']:8.1f} per CPU s{inside} ({took:.0f} s)",
                flush=True,
            )
        found["wall"].append(rates[False]["wall"] / rates[True]["wall"])
        found["cpu"].append(rates[False]["cpu"] / rates[True]["cpu"])
        found["inside"].append(rates[True]["inside"])
        found["thread"].append(rates[True]["thread"])
        found["point_ms"].append(rates[True]["point_ms"])
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algos", nargs="+", default=["ppo2", "sac"])
    parser.add_argument("--pairs", type=int, default=5, help="with/without pairs per algorithm")
    parser.add_argument("--ppo2-epoch", type=int, default=4096, help="steps per epoch (a multiple of the thesis's rollout, 2048)")
    parser.add_argument("--sac-epoch", type=int, default=512)
    args = parser.parse_args()
    os.environ.pop(tracking.PROJECT_VARIABLE, None)  # the event files' cost alone, never W&B's
    config = load_config(ROOT / "config.yaml", ROOT / "config" / "thesis.yaml")
    epochs = {"ppo2": args.ppo2_epoch, "sac": args.sac_epoch}
    print(f"{cpu_name()}, {os.cpu_count()} cores; gym/hopper, the thesis's hyperparameters, one thread; {args.pairs} pairs per algorithm", flush=True)
    print(f"load average at the start: {os.getloadavg()[0]:.2f} (what else the machine runs shows in the spread)", flush=True)
    summary = []
    for algo in args.algos:
        spec = spec_for(config, algo, epochs.get(algo, args.sac_epoch))
        print(f"{algo}: two epochs of {spec['schedule']['total_steps'] // 2} steps per measurement", flush=True)
        summary.append((algo, compare(spec, args.pairs)))
    print(f"load average at the end: {os.getloadavg()[0]:.2f}")
    print(
        "\n| algo | time with / without, wall | the same, CPU | its writes in training's thread | its writing thread's CPU | an evaluation point's record | goal | met |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for algo, found in summary:
        met = "yes" if statistics.median(found["wall"]) <= GOAL else "NO"
        print(
            f"| {algo} | {spread(found['wall'])} | {spread(found['cpu'])} | {percent(found['inside'])} | {percent(found['thread'])} "
            f"| {statistics.median(found['point_ms']):.1f} ms | <= {GOAL:.2f} | {met} |"
        )


if __name__ == "__main__":
    main()
