import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(workflow.basedir) / "workflow"))

from drlbench.config import Run, check_config, run_spec, runs_of  # noqa: E402
from drlbench.planning import figures_of  # noqa: E402

# Fails before any job starts, naming every bad key and its allowed values.
check_config(config)

ENVS = "../../envs/benchmark.yaml"


def _one_of(values):
    return "|".join(re.escape(str(value)) for value in sorted(set(values), key=str))


_runs = runs_of(config)

wildcard_constraints:
    study=_one_of(config["studies"]),
    library=_one_of(run.library for run in _runs),
    task=_one_of(run.task for run in _runs),
    algo=_one_of(run.algo for run in _runs),
    variant=_one_of(run.variant for run in _runs),
    seed=_one_of(run.seed for run in _runs),


def run_of(wildcards):
    return Run(
        wildcards.study, wildcards.library, wildcards.task, wildcards.algo, wildcards.variant, int(wildcards.seed)
    )


def spec_of(wildcards):
    return run_spec(config, run_of(wildcards))


def study_runs(study, name):
    """The files `name` of every run of a study."""
    return [f"results/runs/{run.path}/{name}" for run in runs_of(config, study)]


def study_figures(study):
    return [f"results/{study}/figures/{task}/{metric}.png" for task, metric in figures_of(config, study)]
