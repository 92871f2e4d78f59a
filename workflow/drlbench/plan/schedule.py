"""When a plan ends on a given cluster: allocations per run and the makespan of the whole plan
under a stated model, from the planner's per-run estimates (drlbench.plan.products.run_cost).

The model (what `snakemake plan` prints):

- a run takes its estimated wall-clock (the estimate, not the padded request) on its torch
  threads, plus REQUEUE_SECONDS for each allocation after its first (SLURM's wait before a
  requeued job may start again: cred_expire + 1 s at its default);
- a run of W hours under a limit of L minutes needs ceil(W / (L - stop_before)) allocations (each
  trains until stop_before minutes before its end: drlbench.jobs.allocation);
- the cluster gives `cores` cores and `jobs` jobs at once; a job holds its threads' cores and one
  job slot for its whole wall-clock (a requeued job waits for nothing else: no queue wait);
- jobs start longest first, as the train rule's priority orders them: whenever a job ends, every
  waiting job that fits starts, in that order (a job too wide for the cores left lets narrower ones
  pass, as Snakemake's scheduler does).

The makespan is then the end of the last job; no schedule beats max(core-hours / cores, the
longest run).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

#: A requeued job's wait before it may start again: SLURM's cred_expire (120 s) + 1 s.
REQUEUE_SECONDS = 121


@dataclass(frozen=True)
class Job:
    """One run to schedule: its estimated wall-clock `hours` on `threads` cores."""

    hours: float
    threads: int = 1


def allocations(hours: float, limit_minutes: float, stop_before_minutes: float) -> int:
    """Allocations of `limit_minutes` a run of `hours` needs, each training until
    `stop_before_minutes` before its end."""
    return max(1, math.ceil(hours * 60 / (limit_minutes - stop_before_minutes)))


def with_requeues(hours: float, limit_minutes: float, stop_before_minutes: float) -> float:
    """A run's wall-clock including the waits between its allocations."""
    return hours + (allocations(hours, limit_minutes, stop_before_minutes) - 1) * REQUEUE_SECONDS / 3600


def makespan(jobs: Sequence[Job], cores: int, slots: int | None = None) -> float:
    """Hours from the first start to the last end when `jobs` run on `cores` cores, at most
    `slots` jobs at once (default: no limit but the cores), started longest first and each
    waiting job that fits started whenever one ends. A job wider than the cluster is an error."""
    if any(job.threads > cores for job in jobs):
        raise ValueError(f"a job of {max(job.threads for job in jobs)} threads cannot run on {cores} cores")
    if slots is not None and slots < 1:
        raise ValueError("at least one job must run at once")
    waiting = sorted(jobs, key=lambda job: -job.hours)
    slots = len(waiting) if slots is None else slots
    running: list[tuple[float, int]] = []  # (end, threads)
    now, free, end = 0.0, cores, 0.0
    while waiting:
        still = []
        for index, job in enumerate(waiting):
            if free == 0 or len(running) == slots:  # nothing more can start now
                still.extend(waiting[index:])
                break
            if job.threads <= free:
                heapq.heappush(running, (now + job.hours, job.threads))
                free -= job.threads
                end = max(end, now + job.hours)
            else:
                still.append(job)
        waiting = still
        if waiting:
            now, threads = heapq.heappop(running)
            free += threads
            while running and running[0][0] == now:  # every job ending at this moment frees its cores
                free += heapq.heappop(running)[1]
    return end


def lower_bound(jobs: Sequence[Job], cores: int) -> float:
    """max(core-hours / cores, the longest job): no schedule ends sooner."""
    return max(sum(job.hours * job.threads for job in jobs) / cores, max((job.hours for job in jobs), default=0.0))


def plan_jobs(costs: Sequence[Mapping], limit_minutes: float, stop_before_minutes: float) -> list[Job]:
    """The schedule's jobs from products.run_cost rows (`wall_hours`, `threads`), with their
    requeue waits; unmeasured runs (NaN hours) are left out."""
    return [
        Job(with_requeues(cost["wall_hours"], limit_minutes, stop_before_minutes), int(cost["threads"]))
        for cost in costs
        if cost["wall_hours"] == cost["wall_hours"]
    ]


def best_threads(
    walls: Mapping[str, Mapping[int, Sequence[float]]],
    start: Mapping[str, int],
    cores: int,
    slots: int,
    limit_minutes: float,
    stop_before_minutes: float,
) -> tuple[dict[str, int], float]:
    """The threads per algorithm, among those `walls` prices, that minimise the makespan (ties:
    the fewer core-hours), searched one algorithm at a time from `start` until no change helps.
    walls: {algo: {threads: each of its runs' wall-clock hours on that many threads}}."""

    def jobs_of(choice: Mapping[str, int]) -> list[Job]:
        return [Job(with_requeues(hours, limit_minutes, stop_before_minutes), threads) for algo, threads in choice.items() for hours in walls[algo][threads]]

    def score(choice: Mapping[str, int]) -> tuple[float, float]:
        jobs = jobs_of(choice)
        return round(makespan(jobs, cores, slots), 6), sum(job.hours * job.threads for job in jobs)

    choice = dict(start)
    best = score(choice)
    changed = True
    while changed:
        changed = False
        for algo in sorted(walls, key=lambda a: -sum(walls[a][choice[a]])):
            for threads in sorted(walls[algo]):
                if threads == choice[algo] or threads > cores:
                    continue
                trial = {**choice, algo: threads}
                result = score(trial)
                if result < best:
                    choice, best, changed = trial, result, True
    return choice, best[0]
