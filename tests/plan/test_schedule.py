"""When a plan ends: allocations per run, the makespan of a small plan against a schedule worked
out by hand, the lower bound, the thread counts that end it soonest, the prices of a thread count
measured, scaled from elsewhere or never measured, and threads per algorithm in a run's identity."""

import copy

import pytest
from helpers import uniform_throughput

from drlbench.plan import schedule
from drlbench.plan.products import rates_of
from drlbench.plan.schedule import Job
from drlbench.plan.studies import plan_of
from drlbench.report.plan_tables import plan_text


def test_allocations_count_the_stop_before_each_end():
    assert schedule.allocations(23.9, 1440, 5) == 1
    assert schedule.allocations(24.0, 1440, 5) == 2  # 23 h 55 min trained per allocation
    assert schedule.allocations(189.9, 1440, 5) == 8
    assert schedule.allocations(0.0, 1440, 5) == 1
    assert schedule.with_requeues(30.0, 1440, 5) == pytest.approx(30.0 + 121 / 3600)


def test_the_makespan_of_a_small_plan_is_the_schedule_worked_out_by_hand():
    # Two cores, longest first: 5 and 4 start at 0; at 4 the 3 (ends 7); at 5 the other 3 (ends 8);
    # at 7 a 2 (ends 9); at 8 the last 2 (ends 10).
    jobs = [Job(h) for h in (2, 3, 5, 2, 4, 3)]
    assert schedule.makespan(jobs, cores=2) == 10
    assert schedule.lower_bound(jobs, cores=2) == 9.5
    # One job slot: one after the other.
    assert schedule.makespan(jobs, cores=2, slots=1) == 19
    # A two-thread job of 6 h first, then the 1-thread ones on 3 cores: at 0 the 6 (2 cores) and
    # the 5; at 5 the 4 (ends 9); at 6 the 3 and the 2 (end 9 and 8); at 8 the 1 (ends 9).
    wide = [Job(6, 2), Job(5), Job(4), Job(3), Job(2), Job(1)]
    assert schedule.makespan(wide, cores=3) == 9
    assert schedule.lower_bound(wide, cores=3) == pytest.approx((12 + 15) / 3)
    # A wide job that does not fit lets a narrower one pass: 2 cores, a 1-thread 4 h job running,
    # the 2-thread 3 h job waits for both cores, the 1-thread 1 h job starts beside the first.
    assert schedule.makespan([Job(4), Job(3, 2), Job(1)], cores=2) == 7
    with pytest.raises(ValueError, match="a job of 4 threads cannot run on 2 cores"):
        schedule.makespan([Job(1, 4)], cores=2)


def test_the_best_threads_trade_core_hours_against_the_longest_run():
    # One long run that 2 threads shorten from 10 h to 6 h, and four 1 h runs.
    walls = {"long": {1: [10.0], 2: [6.0]}, "short": {1: [1.0] * 4, 2: [0.8] * 4}}
    # Plenty of cores: the long run's 2 threads pay (6 h instead of 10).
    choice, ends = schedule.best_threads(walls, {"long": 1, "short": 1}, cores=8, slots=8, limit_minutes=10**6, stop_before_minutes=0)
    assert choice["long"] == 2 and ends == pytest.approx(6.0)
    # One core: nothing is faster than one after the other on one thread each.
    choice, ends = schedule.best_threads(walls, {"long": 1, "short": 1}, cores=1, slots=1, limit_minutes=10**6, stop_before_minutes=0)
    assert choice == {"long": 1, "short": 1} and ends == pytest.approx(14.0)


ROWS = {
    ("gym/hopper", "sac", "400x300", 1): {"train_steps_per_s": 100.0, "eval_steps_per_s": 1000.0},
    ("gym/hopper", "sac", "400x300", 2): {"train_steps_per_s": 150.0, "eval_steps_per_s": 1100.0},
    ("dmc/hopper", "sac", "400x300", 1): {"train_steps_per_s": 80.0, "eval_steps_per_s": 900.0},
    ("dmc/hopper", "sac", "400x300", 2): {"train_steps_per_s": 100.0, "eval_steps_per_s": 1080.0},
    ("gym/ant", "sac", "400x300", 1): {"train_steps_per_s": 50.0, "eval_steps_per_s": 500.0},
}


def test_a_thread_count_is_priced_measured_scaled_or_as_one_thread():
    assert rates_of(ROWS, "gym/hopper", "sac", "400x300", 2) == ({"train_steps_per_s": 150.0, "eval_steps_per_s": 1100.0}, "measured")
    # gym/ant has no 2-thread row: its 1-thread rates times the smallest speedups measured (1.25 and 1.1).
    rates, basis = rates_of(ROWS, "gym/ant", "sac", "400x300", 2)
    assert basis == "scaled" and rates == pytest.approx({"train_steps_per_s": 62.5, "eval_steps_per_s": 550.0})
    assert rates_of(ROWS, "gym/ant", "sac", "400x300", 4) == ({"train_steps_per_s": 50.0, "eval_steps_per_s": 500.0}, "as one thread")
    assert rates_of(ROWS, "pybullet/ant", "sac", "400x300", 1) == (None, "unmeasured")


def test_threads_per_algorithm_enter_the_identity_and_the_plan(default_config):
    config = copy.deepcopy(default_config)
    before = plan_of(config)
    config["algorithms"]["sac"]["threads"] = 2
    after = plan_of(config)
    changed = {key for key in before.specs if key not in after.specs}
    assert changed and all("/SAC-" in key for key in changed)  # only SAC's runs are new runs
    assert {spec["identity"]["threads"] for key, spec in after.specs.items() if "/SAC-" in key} == {2}
    assert all("threads" not in spec["identity"]["algorithm"] for spec in after.specs.values())
    text = plan_text(config, after, uniform_throughput(config, after, 1000.0, 1000.0, 10))
    assert "| sac    | 64x64 |         2 |" in text and "as one thread" in text  # 2 threads never measured: priced as one
    assert "## When it ends" in text and "Makespan:" in text
