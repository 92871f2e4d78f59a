"""Stable Baselines 2's PPO1 and PPO2 updates (drlbench.protocol.sb2.ppo), checked against the update
written out by hand from SB2's formulas, with plain SGD so that every gradient shows."""

import copy

import numpy as np
import pytest
import torch
from helpers import greedy_return, identity

from drlbench.protocol.models import build_model, make_training_env
from drlbench.protocol.sb2.ppo import PPO1, PPO2

pytestmark = pytest.mark.slow

N_STEPS, BATCH = 64, 32


def collected(cls, **kwargs):
    """A model on Pendulum with one rollout collected and not yet trained on."""
    torch.manual_seed(0)
    defaults = dict(
        n_steps=N_STEPS,
        batch_size=BATCH,
        n_epochs=2,
        learning_rate=0.05,
        gae_lambda=0.95,
        ent_coef=0.01,
        policy_kwargs=dict(net_arch=dict(pi=[16], vf=[16]), optimizer_class=torch.optim.SGD, optimizer_kwargs={}),
    )
    model = cls("MlpPolicy", "Pendulum-v1", seed=3, device="cpu", **(defaults | kwargs))
    total, callback = model._setup_learn(10 * N_STEPS, None)
    callback.on_training_start(locals(), globals())
    model.collect_rollouts(model.env, callback, model.rollout_buffer, n_rollout_steps=N_STEPS)
    model._update_current_progress_remaining(model.num_timesteps, total)
    return model


def by_hand(model, value_loss, advantages_of, clip_norm):
    """SB2's minibatch loop with SGD on a copy of the policy: the same shuffled minibatches
    (numpy's global generator, as SB3's buffer draws them), the loss written out by hand."""
    policy = copy.deepcopy(model.policy)
    optimizer = torch.optim.SGD(policy.parameters(), lr=model.lr_schedule(model._current_progress_remaining))
    clip = model.clip_range(model._current_progress_remaining)
    buffer = model.rollout_buffer
    obs = torch.as_tensor(buffer.observations.reshape(N_STEPS, -1))
    actions = torch.as_tensor(buffer.actions.reshape(N_STEPS, -1))
    old_log_prob = torch.as_tensor(buffer.log_probs.reshape(-1))
    old_values = torch.as_tensor(buffer.values.reshape(-1))
    returns = torch.as_tensor(buffer.returns.reshape(-1))
    advantages = advantages_of(torch.as_tensor(buffer.advantages.reshape(-1)), None)
    for _ in range(model.n_epochs):
        for index in torch.as_tensor(np.random.permutation(N_STEPS)).split(BATCH):
            values, log_prob, entropy = policy.evaluate_actions(obs[index], actions[index])
            adv = advantages_of(advantages, index)
            ratio = torch.exp(log_prob - old_log_prob[index])
            surrogate = -torch.min(ratio * adv, torch.clamp(ratio, 1 - clip, 1 + clip) * adv).mean()
            loss = surrogate - model.ent_coef * entropy.mean() + model.vf_coef * value_loss(values.flatten(), old_values[index], returns[index])
            optimizer.zero_grad()
            loss.backward()
            if clip_norm is not None:
                torch.nn.utils.clip_grad_norm_(policy.parameters(), clip_norm)
            optimizer.step()
    return torch.cat([p.detach().flatten() for p in policy.parameters()])


def trained(model):
    model.train()
    return torch.cat([p.detach().flatten() for p in model.policy.parameters()])


def population_standardized(x, epsilon=0.0):
    return (x - x.mean()) / (x.std(correction=0) + epsilon)


def whole_batch(advantages, index):  # PPO1: standardized once, pposgd_simple.py:265
    return population_standardized(advantages) if index is None else advantages[index]


def per_minibatch(advantages, index):  # PPO2: ppo2.py:264-265
    return advantages if index is None else population_standardized(advantages[index], 1e-8)


def squared(values, old_values, returns):
    return ((values - returns) ** 2).mean()


def sb2_clipped(values, old_values, returns, clip=0.2):  # ppo2.py:171-178
    clipped = old_values + torch.clamp(values - old_values, -clip, clip)
    return 0.5 * torch.max((values - returns) ** 2, (clipped - returns) ** 2).mean()


def sb3_clipped(values, old_values, returns, clip=0.2):  # SB3 ppo.py:240-244
    return ((old_values + torch.clamp(values - old_values, -clip, clip) - returns) ** 2).mean()


def test_ppo1_update_is_stable_baselines_2s():
    kwargs = dict(vf_coef=1.0, max_grad_norm=None)
    model = collected(PPO1, **kwargs)
    state = np.random.get_state()
    expected = by_hand(model, squared, whole_batch, clip_norm=None)
    np.random.set_state(state)
    assert torch.allclose(trained(model), expected, atol=1e-6)
    # The test can tell: per-minibatch standardization or SB3's gradient clipping give other parameters.
    for advantages, clip_norm in ((per_minibatch, None), (whole_batch, 0.5)):
        model = collected(PPO1, **kwargs)
        np.random.set_state(state)
        other = by_hand(model, squared, advantages, clip_norm)
        np.random.set_state(state)
        assert not torch.allclose(trained(model), other, atol=1e-4)


def test_ppo2_value_loss_is_half_the_mean_of_the_larger_error():
    kwargs = dict(vf_coef=0.5, max_grad_norm=0.5, clip_range_vf=0.2)
    model = collected(PPO2, **kwargs)
    state = np.random.get_state()
    expected = by_hand(model, sb2_clipped, per_minibatch, clip_norm=0.5)
    np.random.set_state(state)
    assert torch.allclose(trained(model), expected, atol=1e-6)
    model = collected(PPO2, **kwargs)
    np.random.set_state(state)
    other = by_hand(model, sb3_clipped, per_minibatch, clip_norm=0.5)
    np.random.set_state(state)
    assert not torch.allclose(trained(model), other, atol=1e-4)


def test_schedules_are_read_before_the_rollout():
    """SB2 anneals with the progress at the start of the iteration (pposgd_simple.py:240-243):
    the first update runs at the full rate, and the last one at rate x 1/updates, not 0."""
    model = collected(PPO1, learning_rate=lambda progress: progress, vf_coef=1.0, max_grad_norm=None)
    assert model._current_progress_remaining == 1.0
    model.num_timesteps = 10 * N_STEPS
    model._update_current_progress_remaining(model.num_timesteps, 10 * N_STEPS)
    assert model._current_progress_remaining == pytest.approx(0.1)


def test_refuses_settings_stable_baselines_2_lacks():
    with pytest.raises(ValueError, match="clip_range_vf"):
        PPO1("MlpPolicy", "Pendulum-v1", clip_range_vf=0.2, device="cpu")
    with pytest.raises(ValueError, match="target_kl"):
        PPO2("MlpPolicy", "Pendulum-v1", target_kl=0.01, device="cpu")


def test_the_config_builds_them_as_stable_baselines_2(config):
    config["scaling"]["enabled"] = False
    models = {}
    for algo in ("ppo1", "ppo2"):
        run = identity(config, "gym/hopper", algo)
        models[algo] = build_model(run, make_training_env(run))
    ppo1, ppo2 = models["ppo1"], models["ppo2"]
    assert type(ppo1) is PPO1 and type(ppo2) is PPO2
    assert (ppo1.vf_coef, ppo1.max_grad_norm, ppo1.clip_range_vf, ppo1.batch_size) == (1.0, None, None, 64)
    assert (ppo2.vf_coef, ppo2.max_grad_norm, ppo2.batch_size) == (0.5, 0.5, 32) and ppo2.clip_range_vf(1.0) == 0.2


@pytest.mark.parametrize("cls, kwargs", [(PPO1, dict(vf_coef=1.0, max_grad_norm=None)), (PPO2, {})])
def test_learns_inverted_pendulum(cls, kwargs):
    """A few thousand steps lift the greedy return well above the untrained policy's (28 with
    seed 0; 66 to 96 after 4096 steps for seeds 0-2 when written)."""
    torch.set_num_threads(1)
    model = cls(
        "MlpPolicy",
        "InvertedPendulum-v4",
        seed=0,
        device="cpu",
        n_steps=512,
        batch_size=64,
        n_epochs=10,
        learning_rate=1e-3,
        policy_kwargs=dict(net_arch=dict(pi=[32, 32], vf=[32, 32])),
        **kwargs,
    )
    before = greedy_return(model, "InvertedPendulum-v4", range(100, 105))
    model.learn(4096)
    assert greedy_return(model, "InvertedPendulum-v4", range(100, 105)) > 2 * before
