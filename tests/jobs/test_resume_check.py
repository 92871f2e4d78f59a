"""`python workflow/check_resume.py ALGO`: a shipped class resumes exactly (exit 0); a user's class
with state of its own that no checkpoint holds is caught, and what differs is named (exit 1)."""

import subprocess
import sys

import pytest
import yaml
from helpers import ROOT, environment_with, install_from_source

pytestmark = pytest.mark.slow

#: A module of its own outside the policy, advanced at every update and feeding the actor: SB3's
#: `save` and the checkpoint's plain attributes leave it out, so a resumed run restarts it.
DRIFTING = """
import torch
from stable_baselines3 import TD3


class Drifting(TD3):
    def _setup_model(self):
        super()._setup_model()
        self.drift = torch.nn.Linear(1, 1)

    def train(self, gradient_steps, batch_size=100):
        with torch.no_grad():
            self.drift.bias.add_(1.0)
            self.actor.mu[0].bias.add_(1e-3 * self.drift.bias)
        super().train(gradient_steps, batch_size)
"""


def check(*args, env=None):
    return subprocess.run([sys.executable, str(ROOT / "workflow" / "check_resume.py"), *args], capture_output=True, text=True, env=env)


def test_a_shipped_class_resumes_exactly():
    done = check("a2c", "--environment", "gym/hopper")
    assert done.returncode == 0, done.stdout + done.stderr
    assert "a2c resumes exactly" in done.stdout


def test_state_no_checkpoint_holds_is_named(tmp_path):
    source, site = install_from_source(tmp_path, DRIFTING)
    entry = {"class": "mypackage.agents.Drifting", "policy_type": "deterministic_actor", "n_envs": 1, "normalize": False}
    entry |= {"time_limits": "bootstrap", "hyperparameters": {"train_freq": 64, "gradient_steps": 8, "policy_kwargs": {"net_arch": [32, 32]}}}
    (tmp_path / "drifting.yaml").write_text(yaml.safe_dump({"algorithms": {"drifting": entry}}))
    done = check("drifting", "--environment", "gym/hopper", "--configfile", str(tmp_path / "drifting.yaml"), env=environment_with(source, site))
    assert done.returncode == 1, done.stdout + done.stderr
    assert "drifting does not resume exactly" in done.stdout
    listed = done.stdout.split("resumed run and the uninterrupted one:")[1]
    assert "evaluation.return" in listed and "snapshots/0000001024.pt.policy.actor.mu.0.bias: differs" in listed
    assert "snapshots/0000000512.pt" not in listed  # the first epoch, before the kill, is the same
    assert "no checkpoint holds (outside its policy and SB3's _get_torch_save_params): drift (torch.nn.modules.linear.Linear)" in done.stdout
