"""drlbench.protocol.sb2.ddpg: Stable Baselines 2.10's DDPG networks and update on SB3's DDPG."""

import copy
import math

import gymnasium as gym
import numpy as np
import pytest
import torch
from helpers import greedy_return
from stable_baselines3 import TD3
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.noise import NormalActionNoise
from stable_baselines3.common.type_aliases import ReplayBufferSamples
from torch import nn

from drlbench.protocol.sb2.ddpg import DDPG, SB2DDPGPolicy
from drlbench.protocol.sb2.optim import MpiAdam

pytestmark = pytest.mark.slow

PENDULUM_SEEDS = (100, 101, 102)

torch.set_num_threads(1)


def make_model(seed=0, hidden=(64, 64), **kw):
    kw.setdefault("policy_kwargs", dict(net_arch=dict(pi=list(hidden), qf=list(hidden)), activation_fn=nn.ReLU))
    return DDPG("MlpPolicy", gym.make("Pendulum-v1"), seed=seed, device="cpu", verbose=0, **kw)


def linears(module):
    return [m for m in module.modules() if isinstance(m, nn.Linear)]


def test_interface():
    model = make_model()
    assert isinstance(model, TD3) and isinstance(model.policy, SB2DDPGPolicy)
    obs = torch.randn(5, 3)
    actions = model.policy.actor(obs)
    q_values = model.policy.critic(obs, actions)
    assert actions.shape == (5, 1) and actions.abs().max() <= 1
    assert isinstance(q_values, tuple) and len(q_values) == 1 and q_values[0].shape == (5, 1)


def test_critic_joins_action_after_first_layer():
    model = make_model(hidden=(16, 8))
    q_net = model.policy.critic.q_networks[0]
    first, second, output = linears(q_net)
    assert (first.in_features, first.out_features) == (3, 16)  # the observation only
    assert second.in_features == 16 + 1  # first hidden layer's output + the action
    assert output.in_features == 8 and output.out_features == 1

    seen = []
    first.register_forward_hook(lambda module, inputs, out: seen.append((inputs[0].clone(), out.clone())))
    obs = torch.randn(4, 3)
    q_a = model.policy.critic(obs, torch.full((4, 1), -0.7))[0]
    q_b = model.policy.critic(obs, torch.full((4, 1), 0.7))[0]
    assert torch.equal(seen[0][0], obs) and torch.equal(seen[1][0], obs)
    assert torch.equal(seen[0][1], seen[1][1])  # the action has not reached the first layer
    assert not torch.allclose(q_a, q_b)  # ...but it changes Q through the later layers

    # The same Q by hand: relu(W0 s + b0), then cat with a, then the rest.
    action = torch.full((4, 1), 0.3)
    hidden = torch.relu(second(torch.cat([torch.relu(first(obs)), action], dim=1)))
    torch.testing.assert_close(model.policy.critic(obs, action)[0], output(hidden))


def test_initialisation():
    model = make_model(hidden=(64, 64))
    policy = model.policy
    for net in (policy.actor.mu, policy.critic.q_networks[0]):
        *hidden, output = linears(net)
        assert output.weight.abs().max() <= 3e-3 and output.weight.abs().max() > 2e-3
        assert torch.count_nonzero(output.bias) == 0
        for layer in hidden:
            bound = math.sqrt(6 / (layer.in_features + layer.out_features))  # Glorot uniform
            assert layer.weight.abs().max() <= bound
            assert layer.weight.abs().max() > 0.9 * bound  # spread over the range, not some smaller init
            assert torch.count_nonzero(layer.bias) == 0
    for online, target in ((policy.actor, policy.actor_target), (policy.critic, policy.critic_target)):
        for p, p_target in zip(online.parameters(), target.parameters(), strict=True):
            assert torch.equal(p, p_target)


def test_mpi_adam_matches_sb2_arithmetic():
    """common/mpi_adam.py:55-62; with gradients near epsilon, torch.optim.Adam differs."""
    lr, beta1, beta2, eps = 1e-2, 0.9, 0.999, 1e-8
    grads = [np.array([3e-8, -1e-7, 2.0], dtype=np.float32) * (k + 1) for k in range(3)]
    param, param_torch = torch.zeros(3, requires_grad=True), torch.zeros(3, requires_grad=True)
    optimizer, torch_adam = MpiAdam([param], lr=lr), torch.optim.Adam([param_torch], lr=lr, eps=eps)
    theta, m, v = np.zeros(3, dtype=np.float64), 0.0, 0.0
    for t, g in enumerate(grads, start=1):
        step_size = lr * np.sqrt(1 - beta2**t) / (1 - beta1**t)
        m = beta1 * m + (1 - beta1) * g
        v = beta2 * v + (1 - beta2) * g * g
        theta = theta - step_size * m / (np.sqrt(v) + eps)
        for p, opt in ((param, optimizer), (param_torch, torch_adam)):
            p.grad = torch.as_tensor(g)
            opt.step()
    np.testing.assert_allclose(param.detach().numpy(), theta, rtol=1e-5)
    assert abs(param_torch[0].item() - theta[0]) > 1e-4


def test_train_step_uses_pre_update_critic_and_soft_updates_targets():
    model = make_model(hidden=(32, 32), learning_rate=0.05, critic_learning_rate=0.5, tau=0.1, gamma=0.9)
    policy = model.policy
    # SGD makes an update proportional to the gradient, so the test sees which gradient was used.
    policy.actor.optimizer = torch.optim.SGD(policy.actor.parameters(), lr=1.0)
    policy.critic.optimizer = torch.optim.SGD(policy.critic.parameters(), lr=1.0)
    model.set_logger(Logger(folder=None, output_formats=[]))
    generator = torch.Generator().manual_seed(1)
    batch = ReplayBufferSamples(
        observations=torch.randn(16, 3, generator=generator),
        actions=torch.rand(16, 1, generator=generator) * 2 - 1,
        next_observations=torch.randn(16, 3, generator=generator),
        dones=(torch.rand(16, 1, generator=generator) < 0.3).float(),
        rewards=torch.randn(16, 1, generator=generator) * 5,
    )
    model.replay_buffer.sample = lambda *args, **kwargs: batch
    before = copy.deepcopy(policy)

    def grads(loss, module):
        return torch.autograd.grad(loss, list(module.parameters()))

    def actor_grads(critic):
        return grads(-critic(batch.observations, before.actor(batch.observations))[0].mean(), before.actor)

    with torch.no_grad():
        next_q = before.critic_target(batch.next_observations, before.actor_target(batch.next_observations))[0]
        target_q = batch.rewards + (1 - batch.dones) * 0.9 * next_q
    critic_loss = ((before.critic(batch.observations, batch.actions)[0] - target_q) ** 2).mean()
    critic_after = copy.deepcopy(before.critic)
    with torch.no_grad():
        for p, g in zip(critic_after.parameters(), grads(critic_loss, before.critic), strict=True):
            p -= 0.5 * g
    pre, post = actor_grads(before.critic), actor_grads(critic_after)

    model.train(gradient_steps=1, batch_size=16)

    actor_step = [(a - b) / -0.05 for a, b in zip(policy.actor.parameters(), before.actor.parameters(), strict=True)]
    for step, g_pre, g_post in zip(actor_step, pre, post, strict=True):
        torch.testing.assert_close(step, g_pre, rtol=1e-3, atol=1e-6)
    # The test can tell: the updated critic's actor gradient is another one (SB3's order).
    assert max((g_pre - g_post).abs().max().item() for g_pre, g_post in zip(pre, post)) > 1e-2
    for p, p_expected in zip(policy.critic.parameters(), critic_after.parameters(), strict=True):
        torch.testing.assert_close(p, p_expected)
    for online, target, target_before in (
        (policy.actor, policy.actor_target, before.actor_target),
        (policy.critic, policy.critic_target, before.critic_target),
    ):
        for p, p_target, p_old in zip(online.parameters(), target.parameters(), target_before.parameters(), strict=True):
            torch.testing.assert_close(p_target, 0.9 * p_old + 0.1 * p)
            assert not torch.equal(p_target, p_old)


def short_run(seed, steps=300):
    model = make_model(seed=seed, hidden=(32, 32), batch_size=32, learning_starts=100, action_noise=NormalActionNoise(np.zeros(1), 0.1 * np.ones(1)))
    return model.learn(steps)


def test_same_seed_is_deterministic():
    a, b, c = short_run(3), short_run(3), short_run(4)
    sa, sb, sc = a.policy.state_dict(), b.policy.state_dict(), c.policy.state_dict()
    assert all(torch.equal(sa[k], sb[k]) for k in sa)
    assert not all(torch.equal(sa[k], sc[k]) for k in sa)


def test_save_load_round_trip(tmp_path):
    model = short_run(5)
    model.save(tmp_path / "model.zip")
    loaded = DDPG.load(tmp_path / "model.zip", device="cpu")
    assert isinstance(loaded.policy, SB2DDPGPolicy) and isinstance(loaded.actor.optimizer, MpiAdam)
    assert loaded.critic_learning_rate == model.critic_learning_rate
    obs, actions = torch.randn(8, 3), torch.rand(8, 1) * 2 - 1
    with torch.no_grad():
        torch.testing.assert_close(loaded.policy.actor(obs), model.policy.actor(obs), rtol=0, atol=0)
        torch.testing.assert_close(loaded.policy.critic(obs, actions)[0], model.policy.critic(obs, actions)[0], rtol=0, atol=0)
        torch.testing.assert_close(loaded.policy.critic_target(obs, actions)[0], model.policy.critic_target(obs, actions)[0], rtol=0, atol=0)
    state, loaded_state = model.actor.optimizer.state_dict()["state"], loaded.actor.optimizer.state_dict()["state"]
    assert all(torch.equal(state[k]["exp_avg_sq"], loaded_state[k]["exp_avg_sq"]) for k in state)


def test_learns_pendulum():
    # Seeds 0-3 all improved by 740+ at this budget; SB2's U(+-3e-3) output layers learn
    # Pendulum more slowly than SB3's init (4000 steps were not enough for every seed).
    model = make_model(
        seed=1,
        hidden=(64, 64),
        batch_size=128,
        learning_rate=1e-3,
        critic_learning_rate=1e-3,
        tau=0.005,
        gamma=0.98,
        buffer_size=8000,
        learning_starts=1000,
        action_noise=NormalActionNoise(np.zeros(1), 0.1 * np.ones(1)),
    )
    untrained = greedy_return(model, "Pendulum-v1", PENDULUM_SEEDS)
    model.learn(8000)
    trained = greedy_return(model, "Pendulum-v1", PENDULUM_SEEDS)
    assert trained > untrained + 500, (untrained, trained)
