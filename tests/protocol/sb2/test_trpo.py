"""drlbench.protocol.sb2.trpo: sb3-contrib's TRPO with Stable Baselines 2.10's update."""

import math

import numpy as np
import pytest
import torch
from helpers import greedy_return
from torch.func import functional_call

from drlbench.protocol.sb2.trpo import TRPO, accept_step, conjugate_gradient, mean_kl

pytestmark = pytest.mark.slow

torch.set_num_threads(1)

NET = {"net_arch": {"pi": [32, 32], "vf": [32, 32]}, "activation_fn": torch.nn.ReLU}


def build(env="Pendulum-v1", seed=0, **kw):
    kw.setdefault("policy_kwargs", NET)
    return TRPO("MlpPolicy", env, seed=seed, device="cpu", verbose=0, **kw)


def actor_names(model):
    return [n for n, _ in model.policy.named_parameters() if "value" not in n]


def actor_vector(model):
    return torch.cat([p.detach().reshape(-1) for p in model._actor_params()]).clone()


def gaussian(model, obs, named=None):
    """Mean and log std of the policy at `obs`, optionally with actor parameters `named`."""
    policy = model.policy
    if named is None:
        named = dict(policy.named_parameters())
    sub = lambda prefix: {k[len(prefix) :]: v for k, v in named.items() if k.startswith(prefix)}
    latent = functional_call(policy.mlp_extractor.policy_net, sub("mlp_extractor.policy_net."), (obs,))
    return functional_call(policy.action_net, sub("action_net."), (latent,)), named["log_std"]


def kl_old_new(mu_o, ls_o, mu_n, ls_n):
    """Mean over samples of KL(old || new) for diagonal Gaussians, summed over dimensions."""
    per_dim = ls_n - ls_o + (torch.exp(2 * ls_o) + (mu_o - mu_n) ** 2) / (2 * torch.exp(2 * ls_n)) - 0.5
    return per_dim.sum(-1).mean()


# 1. acceptance rule (SB2 trpo_mpi.py:402-410)
def test_accept_step_rule():
    max_kl = 0.01
    assert accept_step(0.012, 1e-3, max_kl, True)  # max_kl < kl <= 1.5 max_kl: accepted
    assert accept_step(0.015, 1e-3, max_kl, True)  # boundary: rejected only if kl > 1.5 max_kl
    assert accept_step(0.005, 0.0, max_kl, True)  # SB2 rejects improve < 0, not <= 0
    assert not accept_step(0.0151, 1e-3, max_kl, True)
    assert not accept_step(0.005, -1e-6, max_kl, True)
    assert not accept_step(0.005, 1e-3, max_kl, False)
    assert not accept_step(math.nan, 1e-3, max_kl, True)


def test_kl_direction_and_sum_over_dimensions():
    from stable_baselines3.common.distributions import DiagGaussianDistribution

    torch.manual_seed(0)
    mu_o, mu_n = torch.randn(7, 3), torch.randn(7, 3)
    ls_o, ls_n = torch.randn(3) * 0.3, torch.randn(3) * 0.3
    old = DiagGaussianDistribution(3).proba_distribution(mu_o, ls_o)
    new = DiagGaussianDistribution(3).proba_distribution(mu_n, ls_n)
    expected = kl_old_new(mu_o, ls_o, mu_n, ls_n)
    assert torch.allclose(mean_kl(old, new), expected, atol=1e-6)
    assert not torch.allclose(mean_kl(new, old), expected, atol=1e-3)  # the direction matters here


def test_conjugate_gradient_solves_from_zero():
    rng = np.random.default_rng(0)
    m = rng.normal(size=(6, 6))
    a = torch.tensor(m @ m.T + 6 * np.eye(6))
    b = torch.tensor(rng.normal(size=6))
    x = conjugate_gradient(lambda v: a @ v, b, cg_iters=6)
    assert torch.allclose(x, torch.linalg.solve(a, b), atol=1e-8)
    # one iteration from x = 0 is the exact line minimum along b: x = (b.b / b.Ab) b
    x1 = conjugate_gradient(lambda v: a @ v, b, cg_iters=1)
    assert torch.allclose(x1, (b @ b) / (b @ a @ b) * b)


def test_sub_sampling_factor_rejected():
    with pytest.raises(ValueError):
        build(sub_sampling_factor=2)


# 3. Fisher-vector product on obs[::5]
def test_fisher_vector_product_uses_every_fifth_sample():
    model = build(cg_damping=0.1)
    names = actor_names(model)
    assert set(names) == {"log_std", "action_net.weight", "action_net.bias"} | {f"mlp_extractor.policy_net.{i}.{w}" for i in (0, 2) for w in ("weight", "bias")}
    params = model._actor_params()
    obs = torch.randn(60, 3, generator=torch.Generator().manual_seed(1)) * 2
    vector = torch.randn(sum(p.numel() for p in params), generator=torch.Generator().manual_seed(2))
    got = model.fisher_vector_product_fn(obs, params)(vector) - 0.1 * vector

    theta0 = actor_vector(model)
    shapes = [p.shape for p in params]

    def hvp(sub_obs):
        mu_o, ls_o = (t.detach() for t in gaussian(model, sub_obs))

        def kl(theta):
            named, start = {}, 0
            for name, shape in zip(names, shapes):
                named[name] = theta[start : start + shape.numel()].view(shape)
                start += shape.numel()
            return kl_old_new(mu_o, ls_o, *gaussian(model, sub_obs, named))

        theta = theta0.clone().requires_grad_(True)
        (g,) = torch.autograd.grad(kl(theta), theta, create_graph=True)
        (hv,) = torch.autograd.grad(g @ vector, theta)
        return hv

    assert torch.allclose(got, hvp(obs[::5]), rtol=1e-4, atol=1e-6)
    assert not torch.allclose(got, hvp(obs), rtol=1e-2, atol=1e-4)
    assert not torch.allclose(got, hvp(obs[1::5]), rtol=1e-2, atol=1e-4)


# 2. a real update accepts a step with max_kl < KL <= 1.5 max_kl
def test_accepts_kl_between_max_kl_and_one_and_a_half(monkeypatch):
    max_kl = 0.01
    model = build(n_steps=512, target_kl=max_kl, seed=0)
    calls = []  # per train(): (tries, actor params before, actor params after, observations)
    tries = []
    monkeypatch.setattr(model, "_line_search_try", lambda *a: tries.append(a))
    train = model.train

    def recording_train():
        before = {n: p.detach().clone() for n, p in model.policy.named_parameters()}
        tries.clear()
        train()
        after = {n: p.detach().clone() for n, p in model.policy.named_parameters()}
        calls.append((list(tries), before, after, model.rollout_buffer.observations.copy()))

    monkeypatch.setattr(model, "train", recording_train)
    model.learn(512 * 6)
    assert len(calls) == 6

    found = 0
    for call_tries, before, after, obs in calls:
        accepted = [t for t in call_tries if t[3]]
        assert len(accepted) <= 1 and (not accepted or call_tries[-1][3])
        obs = torch.as_tensor(obs)
        kl = kl_old_new(*gaussian(model, obs, before), *gaussian(model, obs, after)).item()
        if not accepted:
            assert kl == 0.0  # restored
            continue
        step_size, recorded_kl, improvement, _ = accepted[0]
        assert kl == pytest.approx(recorded_kl, rel=1e-3, abs=1e-7)
        assert kl <= 1.5 * max_kl and improvement >= 0
        if kl > max_kl:
            found += 1
            assert step_size == 1.0 or any(t[1] > 1.5 * max_kl or t[2] < 0 for t in call_tries[:-1])
    assert found >= 1  # sb3-contrib (kl < target_kl) would have rejected these steps


def test_no_accepted_try_restores_the_actor(monkeypatch):
    import drlbench.protocol.sb2.trpo as sb2_trpo

    model = build(n_steps=128, line_search_max_iter=4, line_search_shrinking_factor=0.5)
    tries = []
    monkeypatch.setattr(model, "_line_search_try", lambda *a: tries.append(a))
    monkeypatch.setattr(sb2_trpo, "accept_step", lambda *a: False)
    before = actor_vector(model)
    model.learn(128)
    assert [t[0] for t in tries] == [1.0, 0.5, 0.25, 0.125]
    assert torch.equal(actor_vector(model), before)


def test_advantages_standardized_with_population_std(monkeypatch):
    model = build(n_steps=64, batch_size=32)
    seen = []
    objective = model._objective
    monkeypatch.setattr(model, "_objective", lambda o, a, adv, *rest: seen.append(adv) or objective(o, a, adv, *rest))
    model.learn(64)
    raw = model.rollout_buffer.advantages.flatten()
    adv = seen[0].numpy()
    assert np.allclose(adv, (raw - raw.mean()) / (raw.std() + 1e-8), atol=1e-5)
    assert abs(adv.std() - 1) < 1e-4  # torch's default unbiased std would give sqrt(63/64)


@pytest.mark.filterwarnings("ignore:You have specified a mini-batch size")  # sb3-contrib's, about its own batching
def test_critic_minibatches_drop_the_partial_batch(monkeypatch):
    model = build(n_steps=300, batch_size=128, n_critic_updates=3)
    steps = []
    step = model.policy.optimizer.step
    monkeypatch.setattr(model.policy.optimizer, "step", lambda *a, **k: steps.append(1) or step(*a, **k))
    model.learn(300)
    assert len(steps) == 3 * 2  # 300 // 128 full minibatches per epoch, the 44 left over dropped


# 4. determinism and save/load
def test_same_seed_determinism_and_save_load(tmp_path):
    kw = dict(n_steps=256, learning_rate=2.5e-4, line_search_shrinking_factor=0.5, ent_coef=0.01, policy_kwargs={**NET, "optimizer_kwargs": {"eps": 1e-8}})
    a, b = build(seed=3, **kw).learn(512), build(seed=3, **kw).learn(512)
    for (n, p), q in zip(a.policy.state_dict().items(), b.policy.state_dict().values()):
        assert torch.equal(p, q), n
    assert not torch.equal(actor_vector(a), actor_vector(build(seed=3, **kw)))  # training moved the actor

    a.save(tmp_path / "trpo")
    loaded = TRPO.load(tmp_path / "trpo", device="cpu")
    assert type(loaded) is TRPO
    assert (loaded.ent_coef, loaded.line_search_shrinking_factor, loaded.n_steps) == (0.01, 0.5, 256)
    assert loaded.policy.optimizer.defaults["eps"] == 1e-8
    obs = np.random.default_rng(0).normal(size=(10, 3)).astype(np.float32)
    assert np.array_equal(a.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0])
    with torch.no_grad():
        t = torch.as_tensor(obs)
        assert torch.equal(a.policy.predict_values(t), loaded.policy.predict_values(t))


# 5. learning check: InvertedPendulum-v5, 32768 steps (about 12 s); untrained greedy return is ~28.
# At 16384 steps the greedy return was 330+ on an Intel Xeon but 101 on an AMD EPYC (the same
# seed, other float rounding); at 32768 it is 1000 on the AMD machine.
def test_learns_inverted_pendulum():
    pytest.importorskip("mujoco")
    model = build("InvertedPendulum-v5", seed=0, n_steps=1024)
    untrained = greedy_return(model, "InvertedPendulum-v5", range(1000, 1003))
    model.learn(32768)
    trained = greedy_return(model, "InvertedPendulum-v5", range(1000, 1003))
    assert untrained < 100
    assert trained > untrained + 300
