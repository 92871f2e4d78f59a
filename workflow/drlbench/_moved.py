"""The one table of identity names: the modules' paths before the package was split into layers,
mapped onto where they live now.

Everything a person reads or writes names a class by its real path (`drlbench.protocol.sb2.SAC`).
A run's identity still names it by its old path (`drlbench.sb2.SAC`, what the config spelled when
the thesis's runs were keyed), so that finished runs keep their keys: identity_name maps a real path
onto it before the key is hashed (drlbench.plan.studies.identity_of). The models, replay buffers and
checkpoints written before the move pickle classes by the old paths (`drlbench.sb2.sac.SACPolicy`,
`drlbench.models.FlooredVecNormalize`): MovedFinder imports an old path as the module now at its new
path, so that both keep loading."""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys

_SB2 = ("ppo", "trpo", "ddpg", "td3", "sac", "init", "optim")
#: old module -> new module
MOVED = {
    "drlbench.sb2": "drlbench.protocol.sb2",
    **{f"drlbench.sb2.{name}": f"drlbench.protocol.sb2.{name}" for name in _SB2},
    "drlbench.algorithms": "drlbench.protocol.ddpg_two_rates",
    "drlbench.models": "drlbench.protocol.models",
    "drlbench.envs": "drlbench.protocol.envs",
    "drlbench.policies": "drlbench.protocol.policies",
    "drlbench.evaluation": "drlbench.protocol.evaluation",
    # Renamed since (issue 29), after no run was keyed by it: loads only, the identity keeps the first name.
    "drlbench.protocol.algorithms": "drlbench.protocol.ddpg_two_rates",
}
_OLD: dict[str, str] = {}
for _old, _new in MOVED.items():
    _OLD.setdefault(_new, _old)


def identity_name(path: str) -> str:
    """A class's path as a run's identity spells it: its module's old path where it moved."""
    module, _, name = path.rpartition(".")
    return f"{_OLD[module]}.{name}" if module in _OLD else path


def real_path(path: str) -> str:
    """A class's path where it lives now, given either spelling."""
    module, _, name = path.rpartition(".")
    return f"{MOVED[module]}.{name}" if module in MOVED else path


class _Alias(importlib.abc.Loader):
    def __init__(self, target: str):
        self.target = target

    def create_module(self, spec):
        module = importlib.import_module(self.target)
        self.own_spec = module.__spec__
        return module

    def exec_module(self, module) -> None:
        # Already executed at its new path; the import system has just set the old path's spec on
        # it: put its own back, so that the module stays what it is under its new name.
        module.__spec__ = self.own_spec


class MovedFinder(importlib.abc.MetaPathFinder):
    """Finds an old module path (MOVED) as the module now at its new path."""

    def find_spec(self, name, path=None, target=None):
        if name not in MOVED:
            return None
        return importlib.util.spec_from_loader(name, _Alias(MOVED[name]))


def install() -> None:
    if not any(isinstance(finder, MovedFinder) for finder in sys.meta_path):
        sys.meta_path.insert(0, MovedFinder())  # before the path finder, which would load a second copy of a moved module
