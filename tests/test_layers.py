"""The package's layers hold (pyproject.toml's import-linter contracts): each layer imports only
those below it, the plan nothing heavy, the statistics nothing but arrays."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_the_import_contracts_are_kept():
    result = subprocess.run([str(Path(sys.executable).with_name("lint-imports"))], cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "0 broken" in result.stdout


def test_the_plan_imports_without_torch_numpy_or_pandas():
    code = (
        "import sys, drlbench.plan.studies, drlbench.plan.products, drlbench.plan.resources, drlbench.plan.thesis_claims; "
        "print(sorted(m for m in ('torch', 'numpy', 'pandas') if m in sys.modules))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == "[]"


@pytest.mark.parametrize(
    "module", ["drlbench.analysis.aggregation", "drlbench.report.figures.pool", "drlbench.report.figures.normalized_scores", "drlbench.report.document"]
)
def test_the_reporting_jobs_import_no_scipy_stats_seaborn_or_torch(module):
    """The aggregate, figure and report jobs' modules leave out what takes seconds to import and
    they do not use (scipy.stats about 1.5 s, seaborn's 2 s with it, torch 3 s): each job pays its
    imports, a dozen jobs a report."""
    code = f"import sys, {module}; print(sorted(m for m in ('scipy.stats', 'seaborn', 'torch', 'stable_baselines3') if m in sys.modules))"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == "[]"


def test_an_old_module_path_is_the_module_itself_not_a_copy():
    import drlbench.models
    import drlbench.protocol.models
    import drlbench.protocol.sb2.trpo
    import drlbench.sb2.trpo  # the path finder alone would load the file again as a second module

    assert drlbench.sb2.trpo is drlbench.protocol.sb2.trpo and drlbench.models is drlbench.protocol.models
    assert drlbench.protocol.sb2.trpo.__spec__.name == "drlbench.protocol.sb2.trpo"


def test_every_name_the_scripts_and_benchmarks_import_from_drlbench_exists():
    """A moved function breaks a benchmark only when it runs (hours later, or never in CI): each
    `from drlbench... import name`, at any depth of a script or benchmark, names something there."""
    import ast
    import importlib

    missing = []
    for path in sorted(path for folder in ("benchmarks", "resources", "scripts") for path in (ROOT / "workflow" / folder).glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("drlbench"):
                module = importlib.import_module(node.module)
                missing += [f"{path.name}: {node.module}.{alias.name}" for alias in node.names if not _importable(module, alias.name)]
    assert not missing, missing


def _importable(module, name):
    import importlib

    try:
        return hasattr(module, name) or bool(importlib.import_module(f"{module.__name__}.{name}"))
    except ModuleNotFoundError:
        return False


def test_layout_md_states_the_contracts_layers_and_every_folder_of_the_package():
    """docs/layout.md's layer line is the contract's layers, and its folder lines are the
    package's folders, each once: a new layer or folder fails here until the page says what it holds."""
    import re
    import tomllib

    page = (ROOT / "docs" / "layout.md").read_text()
    contract = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]["contracts"][0]
    stated = [layer.replace("drlbench.", "") for layer in contract["layers"]]
    assert f"\n{' -> '.join(stated)}\n" in page, stated
    listed = re.findall(r"^(workflow/drlbench/\S+/) ", page, re.M)
    folders = sorted(f"{path.parent.relative_to(ROOT).as_posix()}/" for path in (ROOT / "workflow" / "drlbench").rglob("__init__.py"))
    assert sorted(listed) == [folder for folder in folders if folder != "workflow/drlbench/"], (listed, folders)
    tests = sorted(f"{path.relative_to(ROOT).as_posix()}/" for path in (ROOT / "tests").rglob("*") if path.is_dir() and "__pycache__" not in path.parts)
    stated = re.findall(r"^(tests/\S+/) ", page, re.M)
    assert sorted(stated) == [folder for folder in tests if not (folder.startswith("tests/data/") and folder != "tests/data/")], (stated, tests)
    for folder in stated:
        if "mirrors" in page.split(folder, 1)[1].split("\n", 1)[0]:
            assert (ROOT / "workflow" / "drlbench" / folder.removeprefix("tests/")).is_dir(), folder


def test_no_two_modules_of_the_package_share_a_name():
    """A name says what a module is, once: `plan/claims.py` beside `analysis/claims.py` sent a reader
    to the wrong one."""
    from collections import Counter

    names = Counter(path.name for path in (ROOT / "workflow" / "drlbench").rglob("*.py") if path.name != "__init__.py")
    assert [name for name, count in names.items() if count > 1] == []
