"""One name for each thing: every old module path of drlbench._moved's table imports as the module
now at its new path, a run's identity spells a moved class's old path whichever path the config
gives, and every `drlbench.…` name the docs, comments, docstrings, schemas and configs mention
exists (none by an old path, outside the few places that explain the identity spelling)."""

import importlib
import re

import pytest
from helpers import ROOT, identity

from drlbench._moved import MOVED, identity_name, real_path
from drlbench.plan import runs
from drlbench.plan.registry import CLASS_POLICY_TYPES
from drlbench.protocol.algorithm_classes import algorithm_class

MOVED_CLASSES = sorted(path for path in CLASS_POLICY_TYPES if path.startswith("drlbench."))


@pytest.mark.parametrize("old", sorted(MOVED))
def test_an_old_module_path_imports_as_the_module_at_its_new_path(old):
    module = importlib.import_module(old)
    assert module is importlib.import_module(MOVED[old])
    assert module.__spec__.name == MOVED[old]


@pytest.mark.parametrize("path", MOVED_CLASSES)
def test_a_moved_class_has_an_identity_name_that_imports_as_the_class(path):
    old = identity_name(path)
    assert old != path and old.rpartition(".")[0] in MOVED, "a class of this package is tabled by its real path"
    assert algorithm_class(old) is algorithm_class(path)
    assert real_path(old) == real_path(path) == path


@pytest.mark.parametrize("path", ["stable_baselines3.SAC", "sb3_contrib.TQC", "my_package.agents.Agent"])
def test_a_class_that_did_not_move_is_spelled_one_way(path):
    assert identity_name(path) == real_path(path) == path


def test_either_spelling_in_the_config_makes_the_run_the_thesis_keyed(config):
    real = identity(config, "gym/hopper", "sac")
    assert config["algorithms"]["sac"]["class"] == "drlbench.protocol.sb2.SAC" and real["algorithm"]["class"] == "drlbench.sb2.SAC"
    config["algorithms"]["sac"]["class"] = "drlbench.sb2.SAC"  # an overlay written before the move
    assert runs.run_key(identity(config, "gym/hopper", "sac")) == runs.run_key(real)


NAME = re.compile(r"(?<![\w/.-])drlbench(?:\.[A-Za-z_]\w*)+")
#: Where an old path or a name that is no module may stand, and why.
ALLOWED = {
    "workflow/drlbench/_moved.py": "the table of old paths itself",
    "docs/protocol.md:drlbench.sb2.SAC": "says that a manifest's identity spells the old path",
    **{
        f"docs/layout.md:{name}": "describes _moved.py's table by its old paths"
        for name in ("drlbench.sb2", "drlbench.algorithms", "drlbench.models", "drlbench.sb2.SAC")
    },
    "workflow/drlbench/report/browser.py:drlbench.browser": "a logger's name, not a module",
    "tests/plan/test_config.py:drlbench.protocol.sb2.SAC3": "a class that does not exist, refused",
    "tests/protocol/test_before_layers.py": "loads files written before the move, by their old paths",
    "tests/test_layers.py": "checks that an old path is the module itself",
}


def mentioning_files():
    workflow = ROOT / "workflow"
    files = [*ROOT.glob("docs/*.md"), ROOT / "README.md", *workflow.glob("schemas/*.yaml"), ROOT / "config.yaml", *ROOT.glob("config/*.yaml")]
    files += [ROOT / ".test" / "config.yaml", workflow / "Snakefile", *workflow.rglob("*.smk")]
    files += [path for path in workflow.rglob("*.py") if "egg-info" not in str(path)]
    files += [path for path in (ROOT / "tests").rglob("*.py") if path.name != "test_names.py"]  # its own names are the aliases under test
    return sorted(path for path in files if path.exists())


def resolves(name):
    """Whether the longest importable prefix of `name` is a module that has the rest as attributes."""
    parts = name.split(".")
    for end in range(len(parts), 0, -1):
        module = ".".join(parts[:end])
        try:
            found = importlib.import_module(module)
        except ModuleNotFoundError as error:
            if not (module + ".").startswith(f"{error.name}."):
                raise  # a module that exists failed to import
            continue
        for attribute in parts[end:]:
            if not hasattr(found, attribute):
                return False
            found = getattr(found, attribute)
        return True
    return False


def test_every_drlbench_name_mentioned_exists_at_its_real_path():
    wrong = []
    for path in mentioning_files():
        relative = path.relative_to(ROOT).as_posix()
        for number, line in enumerate(path.read_text().splitlines(), 1):
            for name in NAME.findall(line):
                if relative in ALLOWED or f"{relative}:{name}" in ALLOWED:
                    continue
                if any(name == old or name.startswith(old + ".") for old in MOVED):
                    wrong.append(f"{relative}:{number}: {name} is an old path (now {real_path(name)})")
                elif not resolves(name):
                    wrong.append(f"{relative}:{number}: {name} does not exist")
    assert not wrong, "\n".join(wrong)


def test_the_allowed_places_still_need_it():
    """An allowlist entry whose place no longer mentions an old path or a non-module is dropped."""
    for entry in ALLOWED:
        relative, _, name = entry.partition(":")
        names = NAME.findall((ROOT / relative).read_text())
        assert any(n == name if name else any(n == old or n.startswith(old + ".") for old in MOVED) for n in names), entry
