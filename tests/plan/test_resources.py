"""A training job's cluster requests: threads from its identity, runtime from the planner's
per-run cost (with the safety factor, growing with the attempt), memory from the replay buffer
as SB3 allocates it and the measured spaces of every configured environment."""

import copy
import math

import numpy as np
import pytest
from helpers import uniform_throughput

from drlbench.plan import resources
from drlbench.plan.products import first_labels, run_cost
from drlbench.plan.resources import JobResources, mem_mb, read_spaces, replay_buffer_bytes
from drlbench.plan.studies import plan_of
from drlbench.report.plan_tables import planned_costs, read_throughput


def key_of(plan, environment, algo):
    return next(key for label, key in plan.labels.items() if (label.environment, label.algo) == (environment, algo))


def test_threads_are_the_runs_torch_threads(config):
    config["protocol"]["threads"] = 3
    plan = plan_of(config)
    jobs = JobResources(config, plan)
    assert {jobs.threads(key) for key in plan.specs} == {3}


def test_runtime_is_the_planners_cost_times_the_safety_factor_and_the_attempt(thesis_config):
    thesis_config = copy.deepcopy(thesis_config)
    thesis_config["cluster"]["max_runtime"] = 10**6  # no cap: the estimate itself
    plan = plan_of(thesis_config)
    throughput = read_throughput()
    costs = planned_costs(thesis_config, plan, throughput).set_index("run")
    jobs = JobResources(thesis_config, plan)
    key = key_of(plan, "gym/ant", "sac")
    minutes = costs.loc[key, "core_hours"] * 60 * resources.RUNTIME_SAFETY
    assert jobs.runtime(key) == math.ceil(minutes)
    assert jobs.runtime(key, attempt=2) == math.ceil(2 * minutes)  # a job killed at its limit asks for twice as long
    # The planner's table and a job's request are one function of the run.
    first = first_labels(plan)
    assert (
        run_cost(key, plan.specs[key], first[key], throughput.to_dict("index"), thesis_config["protocol"]["snapshots"])["core_hours"]
        == costs.loc[key, "core_hours"]
    )


@pytest.mark.parametrize("hours", [24, 48])
def test_no_thesis_job_asks_for_more_than_the_limit_on_any_attempt(thesis_config, hours):
    """Every one of the thesis's 5040 runs, on its first three attempts: a run estimated longer
    asks for the limit, and is trained over several allocations instead."""
    thesis_config = copy.deepcopy(thesis_config)
    thesis_config["cluster"]["max_runtime"] = hours * 60
    plan = plan_of(thesis_config)
    jobs = JobResources(thesis_config, plan)
    asked = {key: [jobs.runtime(key, attempt) for attempt in (1, 2, 3)] for key in plan.specs}
    assert len(asked) == 5040
    assert max(max(minutes) for minutes in asked.values()) == hours * 60
    capped = [key for key, minutes in asked.items() if jobs.seconds(key) / 60 * resources.RUNTIME_SAFETY > hours * 60]
    assert capped and all(asked[key] == [hours * 60] * 3 for key in capped)  # CrossQ's, TQC's, the big SAC's
    assert all(minutes == sorted(minutes) for minutes in asked.values())


def test_a_short_run_asks_for_the_minimum(default_config):
    plan = plan_of(default_config)
    jobs = JobResources(default_config, plan)
    jobs._rows = uniform_throughput(default_config, plan, 1e9, 1e9, 1).to_dict("index")
    assert {jobs.runtime(key) for key in plan.specs} == {resources.MIN_RUNTIME_MINUTES}


def test_an_unmeasured_run_is_priced_at_the_slowest_rate_of_its_algorithm(thesis_config):
    plan = plan_of(thesis_config)
    throughput = read_throughput()
    key = key_of(plan, "gym/ant", "sac")
    label = first_labels(plan)[key]
    measured = run_cost(key, plan.specs[key], label, throughput.to_dict("index"), "final")
    without = throughput.drop(index=[i for i in throughput.index if i[0] == "gym/ant"])
    cost = run_cost(key, plan.specs[key], label, without.to_dict("index"), "final")
    assert not cost["measured"]
    slowest = without.xs(("sac", measured["net"]), level=("algo", "net"))
    hours = (cost["train_steps"] / slowest["train_steps_per_s"].min() + cost["eval_steps"] / slowest["eval_steps_per_s"].min()) / 3600
    assert resources.wall_hours(cost, without.to_dict("index")) == pytest.approx(hours)


def test_replay_buffer_bytes_are_what_sb3_allocates():
    import gymnasium as gym
    from stable_baselines3.common.buffers import ReplayBuffer

    env = gym.make("Hopper-v4")
    space = {"obs_dim": env.observation_space.shape[0], "obs_itemsize": env.observation_space.dtype.itemsize, "act_dim": env.action_space.shape[0]}
    for optimize in (False, True):
        buffer = ReplayBuffer(
            1000, env.observation_space, env.action_space, device="cpu", optimize_memory_usage=optimize, handle_timeout_termination=not optimize
        )
        allocated = sum(array.nbytes for array in vars(buffer).values() if isinstance(array, np.ndarray))
        algorithm = {"hyperparameters": {"buffer_size": 1000, "optimize_memory_usage": optimize}}
        assert replay_buffer_bytes(algorithm, space) == allocated
    env.close()


def test_memory_is_the_base_the_environments_and_two_copies_of_the_buffer(thesis_config):
    space = read_spaces()["gym/ant"]
    on_policy = thesis_config["algorithms"]["ppo2"]
    off_policy = thesis_config["algorithms"]["sac"]
    assert (on_policy["n_envs"], off_policy["n_envs"]) == (8, 1)  # PPO2 trains on 8 environments

    def environments(algorithm):  # 16 evaluation environments and the training ones
        return space["import_mb"] + (16 + algorithm["n_envs"]) * space["env_mb"]

    assert replay_buffer_bytes(on_policy, space) == 0
    assert mem_mb(on_policy, space, 16) == math.ceil((resources.BASE_MB + environments(on_policy)) * resources.MEMORY_MARGIN)
    buffer_mb = replay_buffer_bytes(off_policy, space) / 2**20
    assert mem_mb(off_policy, space, 16) == math.ceil((resources.BASE_MB + environments(off_policy) + 2 * buffer_mb) * resources.MEMORY_MARGIN)


def test_memory_counts_every_environment_a_job_builds(thesis_config):
    """PyBullet's environments hold tens of MB each: 16 of them outweigh the interpreter."""
    spaces = read_spaces()
    ppo2 = thesis_config["algorithms"]["ppo2"]
    assert spaces["pybullet/ant"]["env_mb"] > 10 * spaces["gym/ant"]["env_mb"]
    assert mem_mb(ppo2, spaces["pybullet/ant"], 16) - mem_mb(ppo2, spaces["pybullet/ant"], 1) == pytest.approx(
        15 * spaces["pybullet/ant"]["env_mb"] * resources.MEMORY_MARGIN, abs=1
    )


def test_the_spaces_table_is_every_configured_environment_as_built(default_config):
    from drlbench.protocol.envs import make_env

    spaces = read_spaces()
    assert set(spaces) == set(default_config["environments"])
    for name, entry in default_config["environments"].items():
        env = make_env(entry)
        measured = {k: spaces[name][k] for k in ("obs_dim", "obs_itemsize", "act_dim")}
        assert measured == {
            "obs_dim": int(np.prod(env.observation_space.shape)),
            "obs_itemsize": env.observation_space.dtype.itemsize,
            "act_dim": int(np.prod(env.action_space.shape)),
        }, name
        assert spaces[name]["env_mb"] > 0 and spaces[name]["import_mb"] >= 0, name
        env.close()


def test_an_environment_without_measured_spaces_asks_for_the_largest_measured_tasks_memory(config):
    config["environments"]["gym/swimmer"] = {"id": "Swimmer-v5", "fixed_horizon": True, "kwargs": {}, "wrappers": []}
    config["studies"]["general"]["environments"] = ["gym/swimmer", "gym/hopper"]
    plan = plan_of(config)
    jobs = JobResources(config, plan)
    spaces = read_spaces()
    largest = {column: max(space[column] for space in spaces.values()) for column in ("obs_dim", "obs_itemsize", "act_dim", "import_mb", "env_mb")}
    for label, key in plan.labels.items():
        if label.study == "general" and label.algo == "sac":
            algorithm = plan.specs[key]["identity"]["algorithm"]
            space = largest if label.environment == "gym/swimmer" else spaces[label.environment]
            assert jobs.mem_mb(key) == mem_mb(algorithm, space, config["protocol"]["eval_envs"])
            assert space["obs_dim"] >= spaces["gym/hopper"]["obs_dim"]


def test_the_plan_names_a_task_without_measured_spaces(config):
    from drlbench.report.plan_tables import planned_costs, read_throughput, unmeasured_lines

    config["environments"]["gym/swimmer"] = {"id": "Swimmer-v5", "fixed_horizon": True, "kwargs": {}, "wrappers": []}
    config["studies"]["general"]["environments"] = ["gym/swimmer"]
    plan = plan_of(config)
    lines = unmeasured_lines(planned_costs(config, plan, read_throughput()))
    assert any(line.startswith("No measured spaces for gym/swimmer: their jobs ask for the memory of the largest measured task") for line in lines)
    assert any(line.startswith("No measured throughput for ") and "on gym/swimmer" in line for line in lines)


def test_tables_measured_here_are_read_after_the_shipped_ones(tmp_path):
    from drlbench.plan.products import THROUGHPUT, throughput_rows

    header = "environment,id,obs_dim,obs_itemsize,act_dim,import_mb,env_mb\n"
    (tmp_path / "spaces.csv").write_text(header + "gym/swimmer,Swimmer-v5,8,8,2,24.0,1.1\ngym/hopper,Hopper-v4,11,8,3,99.0,1.1\n")
    shipped, merged = read_spaces(here=None), read_spaces(here=tmp_path / "spaces.csv")
    assert merged["gym/swimmer"] == {"obs_dim": 8, "obs_itemsize": 8, "act_dim": 2, "import_mb": 24.0, "env_mb": 1.1}
    assert merged["gym/hopper"]["import_mb"] == 99.0 != shipped["gym/hopper"]["import_mb"]
    assert {k: v for k, v in merged.items() if k not in ("gym/swimmer", "gym/hopper")} == {k: v for k, v in shipped.items() if k != "gym/hopper"}
    rows = throughput_rows(here=None)
    key = next(iter(rows))
    mine = "environment,algo,net,threads,train_steps_per_s,eval_steps_per_s,snapshot_bytes,final_bytes,cpu,date\n"
    mine += f"{key[0]},{key[1]},{key[2]},{key[3]},1.5,2.5,10,20,here,2026-12-22\ngym/swimmer,mine,64x64,1,3.0,4.0,1,2,here,2026-12-22\n"
    (tmp_path / "throughput.csv").write_text(mine)
    merged = throughput_rows(THROUGHPUT, here=tmp_path / "throughput.csv")
    assert merged[key]["train_steps_per_s"] == 1.5 and merged[("gym/swimmer", "mine", "64x64", 1)]["eval_steps_per_s"] == 4.0
    assert len(merged) == len(rows) + 1
