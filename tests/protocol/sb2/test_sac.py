"""drlbench.protocol.sb2.sac.SAC: Stable Baselines 2.10's SAC (V and V_target, Q1-only policy loss,
gradients from one forward pass) inside Stable-Baselines3's SAC."""

import math

import gymnasium as gym
import numpy as np
import pytest
import stable_baselines3
import torch
from helpers import greedy_return
from stable_baselines3.common.buffers import ReplayBufferSamples

from drlbench.protocol.sb2.sac import SAC

pytestmark = pytest.mark.slow

torch.set_num_threads(1)

SMALL = {"net_arch": {"pi": [16], "qf": [32, 24]}, "activation_fn": torch.nn.ReLU}


def make(seed=0, **kwargs):
    kwargs = {"learning_starts": 100, "batch_size": 32, "policy_kwargs": SMALL, **kwargs}
    return SAC("MlpPolicy", gym.make("Pendulum-v1"), seed=seed, device="cpu", verbose=0, **kwargs)


def filled(**kwargs):
    """A model whose buffer holds 300 random transitions and that has not trained yet."""
    model = make(learning_starts=10**6, **kwargs)
    model.learn(300)
    return model


def linears(module):
    return [m for m in module.modules() if isinstance(m, torch.nn.Linear)]


def params(module):
    return [p.detach().clone() for p in module.parameters()]


def test_value_networks_replace_target_critics():
    model = make()
    policy = model.policy
    assert isinstance(model, stable_baselines3.SAC)
    assert not hasattr(policy, "critic_target") and not hasattr(model, "critic_target")
    assert model.value_net is policy.value_net and model.value_target is policy.value_target

    # V has the critics' hidden layers (qf), on the observation alone; V_target is a copy.
    sizes = [(m.in_features, m.out_features) for m in linears(policy.value_net)]
    assert sizes == [(3, 32), (32, 24), (24, 1)]
    assert [(m.in_features, m.out_features) for m in linears(policy.critic.qf0)] == [(4, 32), (32, 24), (24, 1)]
    assert sizes == [(m.in_features, m.out_features) for m in linears(policy.value_target)]
    for v, target in zip(policy.value_net.parameters(), policy.value_target.parameters()):
        assert v is not target and torch.equal(v, target)

    keys = policy.state_dict().keys()
    assert {k.split(".")[0] for k in keys} == {"actor", "critic", "value_net", "value_target"}
    assert {k for k in keys if "_target." in k} == {k for k in keys if k.startswith("value_target.")}

    # tf.layers.dense's initialisation: zero biases, Glorot-uniform kernels.
    for module in (policy.actor, policy.critic, policy.value_net):
        for layer in linears(module):
            bound = math.sqrt(6 / (layer.in_features + layer.out_features))
            assert torch.all(layer.bias == 0)
            assert layer.weight.abs().max() <= bound
            if layer.weight.numel() >= 500:
                assert layer.weight.abs().max() > 0.9 * bound

    # SB2's optimizers: one for pi, one for Q1 + Q2 + V, one for log alpha (alpha starts at 1).
    def ids(optimizer):
        return {id(p) for group in optimizer.param_groups for p in group["params"]}

    assert ids(policy.actor.optimizer) == {id(p) for p in policy.actor.parameters()}
    assert ids(policy.critic.optimizer) == {id(p) for p in [*policy.critic.parameters(), *policy.value_net.parameters()]}
    assert ids(model.ent_coef_optimizer) == {id(model.log_ent_coef)}
    assert model.log_ent_coef.item() == 0.0 and model.target_entropy == -1.0

    # A snapshot (no '_target.' keys) reloads with only V_target missing.
    fresh = make(seed=1)
    weights = {k: v for k, v in policy.state_dict().items() if "_target." not in k}
    missing, unexpected = fresh.policy.load_state_dict(weights, strict=False)
    assert not unexpected and missing and all(k.startswith("value_target.") for k in missing)


def test_value_target_polyak_update():
    model = filled(tau=0.1, target_update_interval=1)
    model.train(3, batch_size=32)  # V and V_target now differ
    v_old, target_old = params(model.value_net), params(model.value_target)
    assert any(not torch.equal(a, b) for a, b in zip(v_old, target_old))
    model.train(1, batch_size=32)
    for v_new, target_prev, target_new in zip(model.value_net.parameters(), target_old, model.value_target.parameters()):
        torch.testing.assert_close(target_new, 0.1 * v_new + 0.9 * target_prev, rtol=0, atol=1e-7)

    # SB2 updates the target when (step + grad_step) % target_update_interval == 0, step being the
    # index of the last environment step (num_timesteps - 1).
    model.target_update_interval = 2
    model.num_timesteps = 302  # step 301: odd, no update
    target_prev, v_prev = params(model.value_target), params(model.value_net)
    model.train(1, batch_size=32)
    assert all(torch.equal(a, b) for a, b in zip(target_prev, model.value_target.parameters()))
    assert any(not torch.equal(a, b) for a, b in zip(v_prev, model.value_net.parameters()))
    model.num_timesteps = 303  # step 302: even
    model.train(1, batch_size=32)
    for v_new, prev, new in zip(model.value_net.parameters(), target_prev, model.value_target.parameters()):
        torch.testing.assert_close(new, 0.1 * v_new + 0.9 * prev, rtol=0, atol=1e-7)


def reference_losses(mean, log_std, noise, q1, q2, q1_pi, q2_pi, v, v_target_next, rewards, dones, gamma, log_alpha, target_entropy):
    """SB2's sac/sac.py:214-250 and sac/policies.py:14-25, 44-64, 212-221, in float64 numpy."""
    std = np.exp(log_std)
    u = mean + noise * std
    logp = np.sum(-0.5 * (((u - mean) / (std + 1e-6)) ** 2 + 2 * log_std + np.log(2 * np.pi)), axis=1)
    logp = (logp - np.sum(np.log(1 - np.tanh(u) ** 2 + 1e-6), axis=1)).reshape(-1, 1)
    alpha = np.exp(log_alpha)
    q_backup = rewards + (1 - dones) * gamma * v_target_next
    v_backup = np.minimum(q1_pi, q2_pi) - alpha * logp
    return {
        "qf1_loss": 0.5 * np.mean((q_backup - q1) ** 2),
        "qf2_loss": 0.5 * np.mean((q_backup - q2) ** 2),
        "policy_loss": np.mean(alpha * logp - q1_pi),
        "value_loss": 0.5 * np.mean((v - v_backup) ** 2),
        "ent_coef_loss": -np.mean(log_alpha * (logp + target_entropy)),
        "logp": logp,
    }


def test_losses_by_hand():
    model = make()
    policy = model.policy
    with torch.no_grad():
        linears(policy.value_target)[-1].bias += 0.7  # V_target differs from V
        linears(policy.critic.qf1)[-1].bias -= 2.0  # Q2 < Q1: min(Q1, Q2) = Q2
        model.log_ent_coef.fill_(math.log(0.5))
    gen = torch.Generator().manual_seed(3)
    n = 5
    obs = torch.randn(n, 3, generator=gen)
    batch = ReplayBufferSamples(
        observations=obs,
        actions=torch.rand(n, 1, generator=gen) * 2 - 1,
        next_observations=torch.randn(n, 3, generator=gen),
        dones=torch.tensor([[0.0], [1.0], [0.0], [0.0], [1.0]]),
        rewards=torch.randn(n, 1, generator=gen),
    )
    torch.manual_seed(11)
    losses = model.losses(batch)
    torch.manual_seed(11)
    noise = torch.randn(n, 1)

    with torch.no_grad():
        mean, log_std, _ = policy.actor.get_action_dist_params(obs)
        actions_pi = torch.tanh(mean + noise * log_std.exp())
        q1, q2 = policy.critic(obs, batch.actions)
        q1_pi, q2_pi = policy.critic(obs, actions_pi)
        v = policy.value_net(obs)
        v_target_next = policy.value_target(batch.next_observations)
        v_next = policy.value_net(batch.next_observations)
    f = lambda t: t.double().numpy()
    ref = reference_losses(
        f(mean),
        f(log_std),
        f(noise),
        f(q1),
        f(q2),
        f(q1_pi),
        f(q2_pi),
        f(v),
        f(v_target_next),
        f(batch.rewards),
        f(batch.dones),
        model.gamma,
        math.log(0.5),
        model.target_entropy,
    )
    for name in ("qf1_loss", "qf2_loss", "policy_loss", "value_loss", "ent_coef_loss"):
        assert losses[name].item() == pytest.approx(ref[name], rel=1e-5, abs=1e-6), name

    # The Q target reads V_target(s'), not V(s'): with V(s') the losses would differ.
    wrong = reference_losses(
        f(mean),
        f(log_std),
        f(noise),
        f(q1),
        f(q2),
        f(q1_pi),
        f(q2_pi),
        f(v),
        f(v_next),
        f(batch.rewards),
        f(batch.dones),
        model.gamma,
        math.log(0.5),
        model.target_entropy,
    )
    assert abs(wrong["qf1_loss"] - ref["qf1_loss"]) > 0.01
    # The policy loss uses Q1, not min(Q1, Q2) (here Q2).
    alpha_logp = 0.5 * ref["logp"]
    assert np.all(f(q2_pi) < f(q1_pi))
    assert abs(np.mean(alpha_logp - f(q2_pi)) - ref["policy_loss"]) > 1.0


def test_one_step_gradients_are_from_pre_update_parameters():
    """After the first step, Adam's exp_avg is 0.1 * the gradient it used: every gradient must be
    the one computed from the parameters before any of the three updates (SB2's one sess.run)."""
    model = filled()
    policy = model.policy
    np.random.seed(5)
    data = model.replay_buffer.sample(32)
    torch.manual_seed(6)
    losses = model.losses(data)
    actor_params = list(policy.actor.parameters())
    values_params = [*policy.critic.parameters(), *policy.value_net.parameters()]
    expected = {}
    for loss, group in [
        (losses["policy_loss"], actor_params),
        (losses["qf1_loss"] + losses["qf2_loss"] + losses["value_loss"], values_params),
        (losses["ent_coef_loss"], [model.log_ent_coef]),
    ]:
        expected.update(zip(map(id, group), torch.autograd.grad(loss, group, retain_graph=True)))
    before = {id(p): p.detach().clone() for p in [*actor_params, *values_params]}

    np.random.seed(5)
    torch.manual_seed(6)
    model.train(1, batch_size=32)
    for optimizer in (policy.actor.optimizer, policy.critic.optimizer, model.ent_coef_optimizer):
        for p in optimizer.param_groups[0]["params"]:
            torch.testing.assert_close(optimizer.state[p]["exp_avg"], 0.1 * expected[id(p)], rtol=1e-5, atol=1e-9)
    # The critic's step happened (so a post-update critic would have given another actor gradient).
    assert not torch.equal(before[id(values_params[0])], values_params[0])
    assert not torch.equal(before[id(actor_params[0])], actor_params[0])


def test_save_load_round_trip(tmp_path):
    model = make()
    model.learn(300)
    model.save(tmp_path / "model.zip")
    loaded = SAC.load(tmp_path / "model.zip", device="cpu")
    assert type(loaded) is SAC and type(loaded.policy) is type(model.policy)
    assert not hasattr(loaded.policy, "critic_target")
    state, loaded_state = model.policy.state_dict(), loaded.policy.state_dict()
    assert state.keys() == loaded_state.keys()
    assert all(torch.equal(state[k], loaded_state[k]) for k in state)
    assert torch.equal(model.log_ent_coef, loaded.log_ent_coef)

    obs = torch.randn(7, 3, generator=torch.Generator().manual_seed(0))
    actions = torch.rand(7, 1, generator=torch.Generator().manual_seed(1)) * 2 - 1
    with torch.no_grad():
        for a, b in zip(model.policy.actor.get_action_dist_params(obs)[:2], loaded.policy.actor.get_action_dist_params(obs)[:2]):
            assert torch.equal(a, b)
        for a, b in zip(model.policy.critic(obs, actions), loaded.policy.critic(obs, actions)):
            assert torch.equal(a, b)
        assert torch.equal(model.policy.value_net(obs), loaded.policy.value_net(obs))
    np.testing.assert_array_equal(model.predict(obs.numpy(), deterministic=True)[0], loaded.predict(obs.numpy(), deterministic=True)[0])


def test_same_seed_same_parameters():
    def trained(seed):
        model = make(seed=seed)
        model.learn(400)
        return [*params(model.policy), model.log_ent_coef.detach().clone()]

    first, second, other = trained(0), trained(0), trained(1)
    assert all(torch.equal(a, b) for a, b in zip(first, second))
    assert not all(torch.equal(a, b) for a, b in zip(first, other))


def test_learns_pendulum():
    # Seeds 0-5 by hand: untrained -1390 to -1830, after 3000 steps -250 to -335.
    model = make(
        seed=3,
        learning_starts=500,
        batch_size=128,
        learning_rate=1e-3,
        tau=0.02,
        policy_kwargs={"net_arch": {"pi": [64, 64], "qf": [64, 64]}, "activation_fn": torch.nn.ReLU},
    )
    untrained = greedy_return(model, "Pendulum-v1", (100, 101, 102))
    model.learn(3000)
    trained = greedy_return(model, "Pendulum-v1", (100, 101, 102))
    assert untrained < -1000
    assert trained > -600 and trained > untrained + 700
