"""Stable Baselines 2.10's TD3 networks on Stable-Baselines3's TD3: every layer starts as
TensorFlow 1's `tf.layers.dense` (td3/policies.py:127-153 through common/tf_layers.py:57), Glorot
uniform with zero biases; the update is SB3's, which matches SB2's td3/td3.py."""

from __future__ import annotations

from stable_baselines3 import TD3 as _SB3TD3

from drlbench.sb2.init import tf_dense_init


class TD3(_SB3TD3):
    def _setup_model(self) -> None:
        super()._setup_model()
        for network, target in ((self.actor, self.actor_target), (self.critic, self.critic_target)):
            tf_dense_init(network)
            target.load_state_dict(network.state_dict())
