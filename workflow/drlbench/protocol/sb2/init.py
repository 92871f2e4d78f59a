"""TensorFlow 1's initializers, as Stable Baselines 2.10's `tf.layers.dense` layers start."""

from __future__ import annotations

import torch
from torch import nn


def tf_dense_init(module: nn.Module) -> None:
    """Every nn.Linear in `module`: weights Glorot-uniform, U(+-sqrt(6 / (fan_in + fan_out))),
    biases zero; `tf.layers.dense`'s defaults (kernel_initializer=None means glorot_uniform,
    bias_initializer=zeros). PyTorch's own default is U(+-1 / sqrt(fan_in)) for both."""
    for layer in module.modules():
        if isinstance(layer, nn.Linear):
            nn.init.xavier_uniform_(layer.weight)
            nn.init.zeros_(layer.bias)


def uniform_output_init(layer: nn.Linear, bound: float = 3e-3) -> None:
    """An output layer's kernel from U(-bound, bound) and a zero bias, as Stable Baselines 2's
    DDPG (`tf.random_uniform_initializer(minval=-3e-3, maxval=3e-3)`, bias left at zeros)."""
    with torch.no_grad():
        nn.init.uniform_(layer.weight, -bound, bound)
        nn.init.zeros_(layer.bias)
