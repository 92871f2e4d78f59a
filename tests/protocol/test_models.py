"""Every algorithm's model carries its configured hyperparameters (Table 3.1, Section 3.2.1)."""

import pytest
import torch
from helpers import identity
from stable_baselines3 import DDPG as SB3DDPG
from stable_baselines3.common.vec_env import VecNormalize

from drlbench.protocol.models import build_model, make_training_env, resolved_hyperparameters

pytestmark = pytest.mark.slow


def model_of(config, algo, variant="default"):
    config["scaling"]["enabled"] = False  # the thesis's own values
    run = identity(config, "gym/hopper", algo, variant)
    return build_model(run, make_training_env(run))


def relu_only(module):
    """Every hidden activation is ReLU (a deterministic actor's final Tanh squashes its output)."""
    squash = {id(seq[-1]) for seq in module.modules() if isinstance(seq, torch.nn.Sequential) and isinstance(seq[-1], torch.nn.Tanh)}
    kinds = (torch.nn.ReLU, torch.nn.Tanh, torch.nn.ELU, torch.nn.LeakyReLU)
    activations = [m for m in module.modules() if isinstance(m, kinds) and id(m) not in squash]
    return bool(activations) and all(isinstance(m, torch.nn.ReLU) for m in activations)


def hidden_sizes(sequential):
    return [m.out_features for m in sequential if isinstance(m, torch.nn.Linear)]


@pytest.mark.parametrize("algo", ["a2c", "trpo", "ppo1", "ppo2"])
def test_on_policy_networks(config, algo):
    model = model_of(config, algo)
    extractor = model.policy.mlp_extractor
    assert hidden_sizes(extractor.policy_net) == [32, 32]
    assert hidden_sizes(extractor.value_net) == [32, 32]
    assert not set(map(id, extractor.policy_net.parameters())) & set(map(id, extractor.value_net.parameters()))
    assert relu_only(model.policy)
    assert model.gamma == 0.99
    assert model.n_steps * model.n_envs == (32 if algo == "a2c" else 2048)


def test_a2c(config):
    model = model_of(config, "a2c")
    assert (model.n_envs, model.vf_coef, model.ent_coef) == (1, 0.5, 0.0)
    assert model.lr_schedule(1.0) == pytest.approx(0.001)
    assert model.lr_schedule(0.25) == pytest.approx(0.00025)  # linear to zero


def test_trpo(config):
    model = model_of(config, "trpo")
    assert (model.target_kl, model.n_critic_updates, model.gae_lambda) == (0.01, 5, 0.98)
    assert (model.cg_damping, model.cg_max_steps, model.line_search_shrinking_factor) == (0.01, 10, 0.5)
    assert model.policy.optimizer.param_groups[0]["lr"] == pytest.approx(0.00025)


def test_ppo1_and_ppo2(config):
    ppo1, ppo2 = model_of(config, "ppo1"), model_of(config, "ppo2")
    assert (ppo1.batch_size, ppo1.vf_coef, ppo1.max_grad_norm) == (64, 1.0, None)  # PPO1's own: optim_batchsize, weight 1
    assert (ppo2.batch_size, ppo2.vf_coef, ppo2.max_grad_norm) == (32, 0.5, 0.5)  # Table 3.1's nminibatches 64
    for model in (ppo1, ppo2):
        assert (model.n_epochs, model.gae_lambda, model.ent_coef) == (10, 0.95, 0.0)
        assert model.clip_range(1.0) == 0.2
        assert model.lr_schedule(1.0) == pytest.approx(0.0003)
    assert ppo1.n_envs == 1 and ppo1.clip_range_vf is None
    assert ppo1.clip_range(0.5) == pytest.approx(0.1) and ppo1.lr_schedule(0.5) == pytest.approx(0.00015)  # linear
    assert ppo2.n_envs == 8 and ppo2.clip_range_vf(1.0) == 0.2
    assert ppo2.clip_range(0.5) == 0.2 and ppo2.lr_schedule(0.5) == pytest.approx(0.0003)  # constant


@pytest.mark.parametrize("variant", ["default", "sb3"])
def test_ddpg_two_learning_rates(config, tmp_path, variant):
    model = model_of(config, "ddpg", variant)
    assert isinstance(model.get_env(), VecNormalize)  # DDPG with normalized observations
    assert (model.batch_size, model.tau, model.buffer_size) == (64, 0.001, 500000)
    assert model.learning_starts == {"default": 0, "sb3": 100}[variant]  # SB2: no random warm-up
    assert (model.train_freq.frequency, model.gradient_steps) == (128, 64)  # Stable Baselines' 50 per 100
    assert float(model.action_noise._sigma[0]) == 0.2
    model.learn(200)  # past learning_starts: train() has set the rates from the schedules
    assert model.actor.optimizer.param_groups[0]["lr"] == pytest.approx(1e-4)
    assert model.critic.optimizer.param_groups[0]["lr"] == pytest.approx(1e-3)
    assert relu_only(model.actor) and relu_only(model.critic)
    if variant == "sb3":
        assert hidden_sizes(model.actor.mu) == [400, 300, 3]
        model.save(tmp_path / "ddpg.zip")
        loaded = SB3DDPG.load(tmp_path / "ddpg.zip")  # Stable-Baselines3 alone reads it
        assert loaded.tau == 0.001


def test_td3(config):
    model = model_of(config, "td3")
    assert (model.batch_size, model.learning_rate, model.tau, model.learning_starts) == (128, 0.001, 0.005, 8192)
    assert (model.train_freq.frequency, model.gradient_steps, model.buffer_size) == (1024, 1024, 500000)
    assert float(model.action_noise._sigma[0]) == 0.1
    assert not model.policy.share_features_extractor


def test_sac(config):
    model = model_of(config, "sac")
    assert model.tau == 0.01
    assert (model.batch_size, model.learning_rate, model.learning_starts, model.gradient_steps) == (256, 0.0003, 10000, 1)
    assert model.ent_coef == "auto" and model.log_ent_coef is not None
    assert hidden_sizes(model.actor.latent_pi) == [400, 300]
    assert relu_only(model.actor) and relu_only(model.critic)


def test_recorded_hyperparameters_include_defaults(config):
    recorded = resolved_hyperparameters(model_of(config, "sac"))
    assert recorded["tau"] == 0.01
    assert recorded["target_entropy"] == -3.0  # SB3 default "auto" resolved to -dim(A) for Hopper
    assert recorded["policy.activation_fn"] == "ReLU"
    assert recorded["policy.net_arch"] == {"pi": [400, 300], "qf": [400, 300]}
    ddpg = resolved_hyperparameters(model_of(config, "ddpg"))
    assert ddpg["critic.optimizer_learning_rate_at_start"] == pytest.approx(1e-3)
    assert ddpg["actor.optimizer_learning_rate_at_start"] == pytest.approx(1e-4)


def test_normalization_clips_at_ten(config):
    model = model_of(config, "trpo", "normalized")
    assert isinstance(model.get_env(), VecNormalize) and model.get_env().clip_obs == 10.0  # Section 4.2
    assert not model.get_env().norm_reward
    assert resolved_hyperparameters(model)["observation_normalization"]["clip_obs"] == 10.0
