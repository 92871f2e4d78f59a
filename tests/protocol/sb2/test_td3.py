"""drlbench.protocol.sb2.TD3: SB3's TD3 started from TensorFlow's initialization, as Stable Baselines 2's
`tf.layers.dense` layers were (td3/policies.py:127-153)."""

import math

import numpy as np
import pytest
import torch
from helpers import greedy_return
from stable_baselines3.common.noise import NormalActionNoise

from drlbench.protocol.sb2.optim import MpiAdam
from drlbench.protocol.sb2.td3 import TD3

pytestmark = pytest.mark.slow


def model(seed=0, **kwargs):
    return TD3(
        "MlpPolicy",
        "Pendulum-v1",
        seed=seed,
        device="cpu",
        learning_starts=1000,
        batch_size=128,
        gamma=0.98,
        action_noise=NormalActionNoise(np.zeros(1), 0.1 * np.ones(1)),
        policy_kwargs=dict(net_arch=[64, 64], optimizer_class=MpiAdam),
        **kwargs,
    )


def test_layers_start_glorot_uniform_with_zero_biases_and_targets_equal():
    td3 = model()
    linears = [m for net in (td3.actor, td3.critic) for m in net.modules() if isinstance(m, torch.nn.Linear)]
    assert len(linears) == 3 + 2 * 3
    for layer in linears:
        bound = math.sqrt(6 / (layer.in_features + layer.out_features))
        assert layer.weight.abs().max() <= bound and layer.weight.abs().max() > 0.9 * bound
        assert torch.all(layer.bias == 0)  # PyTorch's default draws biases from U(+-1/sqrt(fan_in))
    for net, target in ((td3.actor, td3.actor_target), (td3.critic, td3.critic_target)):
        assert all(torch.equal(a, b) for a, b in zip(net.state_dict().values(), target.state_dict().values()))
    assert isinstance(td3.actor.optimizer, MpiAdam)


def test_learns_pendulum():
    """8000 steps lift the greedy return from about -1700 to about -200 (seeds 0-2: -196, -206,
    -203 when written; 5000 steps were not enough for every seed)."""
    torch.set_num_threads(1)
    td3 = model(seed=0)
    untrained = greedy_return(td3, "Pendulum-v1", (100, 101, 102))
    td3.learn(8000)
    assert greedy_return(td3, "Pendulum-v1", (100, 101, 102)) > untrained + 800
