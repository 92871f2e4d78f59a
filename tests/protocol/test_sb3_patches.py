"""drlbench.protocol.sb3_patches and the foreach MpiAdam: the same arithmetic as the per-tensor code
they replace, to the bit, and no training job of the thesis's configuration imports torch._dynamo
(torch.optim's methods would, 5 s of a job's start)."""

import subprocess
import sys

import numpy as np
import pytest
import torch
from stable_baselines3.common import utils as sb3_utils

from drlbench.protocol.sb2.optim import MpiAdam
from drlbench.protocol.sb3_patches import polyak_update


def tensors(seed, shapes=((3, 4), (4,), (2, 3, 2))):
    generator = torch.Generator().manual_seed(seed)
    return [torch.randn(shape, generator=generator) for shape in shapes]


def test_polyak_update_is_sb3s_to_the_bit():
    sources, ours, theirs = tensors(0), tensors(1), tensors(1)
    for _ in range(5):
        polyak_update(sources, ours, 0.005)
        sb3_utils.polyak_update(sources, theirs, 0.005)
    assert all(torch.equal(a, b) for a, b in zip(ours, theirs, strict=True))
    with pytest.raises(ValueError, match="3 parameters for 2 targets"):
        polyak_update(sources, ours[:2], 0.005)


def test_mpi_adam_is_the_per_tensor_formula_to_the_bit():
    """SB2 MpiAdam (common/mpi_adam.py:55-62), one tensor at a time: m <- b1 m + (1 - b1) g,
    v <- b2 v + (1 - b2) g^2, p <- p - lr sqrt(1 - b2^t) / (1 - b1^t) m / (sqrt(v) + eps)."""
    lr, (b1, b2), eps = 1e-3, (0.9, 0.999), 1e-8
    params = [p.requires_grad_() for p in tensors(2)]
    reference = [p.detach().clone() for p in params]
    m, v = [torch.zeros_like(p) for p in reference], [torch.zeros_like(p) for p in reference]
    optimizer = MpiAdam(params, lr=lr, eps=eps)
    for t in range(1, 6):
        grads = tensors(10 + t)
        for param, grad in zip(params, grads, strict=True):
            param.grad = grad.clone()
        optimizer.step()
        for i, grad in enumerate(grads):
            m[i].mul_(b1).add_(grad, alpha=1 - b1)
            v[i].mul_(b2).addcmul_(grad, grad, value=1 - b2)
            reference[i].addcdiv_(m[i], v[i].sqrt().add_(eps), value=-lr * np.sqrt(1 - b2**t) / (1 - b1**t))
    assert all(torch.equal(p.detach(), r) for p, r in zip(params, reference, strict=True))
    assert {optimizer.state[p]["step"] for p in params} == {5}  # the state a checkpoint holds, as before


JOB = """
import sys
from pathlib import Path
from drlbench.plan.config import load_config
from drlbench.plan.studies import Label, identity_of
from drlbench.protocol.models import build_model, make_training_env
config = load_config(Path({config!r}))
for algo, steps in (("a2c", 64), ("trpo", 256), ("ppo1", 256), ("ppo2", 128), ("ddpg", 128), ("td3", 256), ("sac", 96)):
    identity = identity_of(config, Label("general", "gym", "hopper", algo, "normalized" if algo in ("a2c", "trpo", "ppo1", "ppo2") else "default", 0))
    build_model(identity, make_training_env(identity)).learn(steps)
print("torch._dynamo" in sys.modules)
"""


@pytest.mark.slow
def test_no_thesis_job_imports_torch_dynamo():
    """Every algorithm's thesis configuration (Stable Baselines 2.10's behaviour) built and
    trained through an update in a fresh process: torch._dynamo is never imported."""
    from helpers import ROOT

    result = subprocess.run([sys.executable, "-c", JOB.format(config=str(ROOT / "config.yaml"))], capture_output=True, text=True, check=True)
    assert result.stdout.strip().splitlines()[-1] == "False", result.stderr[-2000:]
