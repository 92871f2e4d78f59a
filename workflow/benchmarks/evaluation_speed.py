"""How much of an evaluation is the simulator? Prints side-by-side timings and ratios, in one
run, of: the bare simulator (random actions), a sequential loop over SB3's `predict`, and
drlbench's evaluation with 1 and with several environments stepped side by side.

    python workflow/benchmarks/evaluation_speed.py [--env gym/hopper] [--algo ppo1] [--steps 16384]

Measured on an untrained policy, so episodes are short and resets frequent (the harder case).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402
import torch  # noqa: E402

from drlbench import runs  # noqa: E402
from drlbench.config import load_config  # noqa: E402
from drlbench.envs import make_env  # noqa: E402
from drlbench.evaluation import episode_seed, run_episodes  # noqa: E402
from drlbench.models import build_model, make_training_env  # noqa: E402
from drlbench.policies import ObservationNormalizer, greedy_policy  # noqa: E402
from drlbench.studies import Label, identity_of  # noqa: E402


class CountingEnv:
    """Counts the simulator steps an evaluation really takes (cut episodes included)."""

    def __init__(self, env):
        self.env, self.steps = env, 0

    def reset(self, **kwargs):
        return self.env.reset(**kwargs)

    def step(self, action):
        self.steps += 1
        return self.env.step(action)

    def close(self):
        self.env.close()


def bare_simulator(entry, steps):
    env = make_env(entry)
    rng = np.random.default_rng(0)
    actions = rng.uniform(env.action_space.low, env.action_space.high, size=(steps, env.action_space.shape[0])).astype(env.action_space.dtype)
    env.reset(seed=0)
    start = time.perf_counter()
    for action in actions:
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
    return time.perf_counter() - start, steps


def sequential_predict(entry, model, steps):
    env = make_env(entry)
    obs, _ = env.reset(seed=0)
    start = time.perf_counter()
    for _ in range(steps):
        action, _ = model.predict(obs, deterministic=True)
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            obs, _ = env.reset()
    return time.perf_counter() - start, steps


def drlbench_evaluation(entry, policy, steps, n_envs):
    envs = [CountingEnv(make_env(entry)) for _ in range(n_envs)]
    start = time.perf_counter()
    run_episodes(envs, policy, lambda i: episode_seed(0, 0, i), steps)
    return time.perf_counter() - start, sum(env.steps for env in envs)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="gym/hopper")
    parser.add_argument("--algo", default="ppo1")
    parser.add_argument("--steps", type=int, default=16384)
    parser.add_argument("--envs", type=int, default=16)
    args = parser.parse_args()
    torch.set_num_threads(1)
    config = load_config(Path(__file__).resolve().parents[2] / "config.yaml")
    config["scaling"]["enabled"] = False
    library, task = args.env.split("/")
    identity = identity_of(config, Label("general", library, task, args.algo, "default", 0))
    model = build_model(identity, make_training_env(identity))
    state = runs.snapshot_state(model)
    policy = greedy_policy(model, ObservationNormalizer.from_state(state["observation_normalization"]), identity["evaluation"])
    entry = identity["environment"]
    rows = [
        ("bare simulator, random actions", *bare_simulator(entry, args.steps)),
        ("sequential SB3 predict loop", *sequential_predict(entry, model, args.steps)),
        ("drlbench evaluation, 1 environment", *drlbench_evaluation(entry, policy, args.steps, 1)),
        (f"drlbench evaluation, {args.envs} environments", *drlbench_evaluation(entry, policy, args.steps, args.envs)),
    ]
    base = rows[0][1] / rows[0][2]
    print(f"{args.env}, {args.algo} (thesis network), budget {args.steps} steps, one torch thread")
    print(f"{'':42s} {'seconds':>8s} {'sim steps':>10s} {'us/step':>8s} {'x bare sim':>10s}")
    for name, seconds, steps in rows:
        per_step = seconds / steps
        print(f"{name:42s} {seconds:8.2f} {steps:10d} {per_step * 1e6:8.0f} {per_step / base:10.2f}")


if __name__ == "__main__":
    main()
