"""Stable Baselines 2.10's TD3 networks on Stable-Baselines3's TD3: every layer starts as
TensorFlow 1's `tf.layers.dense` (td3/policies.py:127-153 through common/tf_layers.py:57), Glorot
uniform with zero biases. The update is SB3's, which differs from SB2's in order (td3/td3.py:250-262,
:386): SB2 runs the critic's and the actor's steps in one session run, so the actor's gradient is
taken at the critic before that step's update, and updates the actor on gradient steps 0, 2, 4, ...;
SB3 steps the critic first and the actor after it, on steps 1, 3, 5, .... Not ported: the report's
table of known differences (drlbench.report.reference, "TD3's update order") states it and its
expected effect."""

from __future__ import annotations

from stable_baselines3 import TD3 as _SB3TD3

from drlbench.protocol.sb2.init import tf_dense_init


class TD3(_SB3TD3):
    def _setup_model(self) -> None:
        super()._setup_model()
        for network, target in ((self.actor, self.actor_target), (self.critic, self.critic_target)):
            tf_dense_init(network)
            target.load_state_dict(network.state_dict())
