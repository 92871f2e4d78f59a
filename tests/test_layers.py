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
