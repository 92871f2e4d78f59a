import copy
import functools
import os
import re
from pathlib import Path

from snakemake.common import get_function_params, overwrite_function_params
from snakemake.logging import logger

from drlbench.jobs.slurm import constraint_of
from drlbench.plan import runs
from drlbench.plan.thesis_claims import CLAIMS_PATH, check_claims, load_claims
from drlbench.plan.config import check_config, selected_studies
from drlbench.plan.products import STATISTICS_TABLES, figures_of
from drlbench.plan.resources import JobResources
from drlbench.plan.studies import plan_of, study_steps

# The config as the files and --config wrote it, before its defaults are filled: what the rules'
# params hold of it (config_read_by), so that a default the schema fills, or a new one, reruns no
# finished job; their scripts fill the defaults again (drlbench.plan.config.with_defaults).
WRITTEN = copy.deepcopy(config)
# Fails before any job starts, naming every bad key and its allowed values; fills the schema's
# defaults, so that whatever reads `config` reads a key directly.
check_config(config)
# `--config select_studies=[normalization]` runs one study alone; from here on, the others are gone.
config["studies"] = selected_studies(config)
WRITTEN["studies"] = {name: WRITTEN["studies"][name] for name in config["studies"]}
# The thesis's claims, which the statistics step tests, checked against the registry before any job.
CLAIMS = str(CLAIMS_PATH)
check_claims(load_claims(CLAIMS), config)
PUBLISHED = str(Path(workflow.basedir) / "workflow" / "resources" / "published.yaml")

ENVS = "../../envs/benchmark.yaml"
# Every label of every study mapped onto the run that computes it; every run with its schedule.
PLAN = plan_of(config)
# `--config partial=True`: aggregates, figures and report of the finished runs only, under
# results/partial/; the train rule is not even defined, so nothing can be trained.
PARTIAL = config["partial"]
OUT = "results/partial" if PARTIAL else "results"
# Per-run cluster requests; the tables they need are read on first use, not to plan.
JOB_RESOURCES = JobResources(config, PLAN)


wildcard_constraints:
    run=runs.KEY_PATTERN,
    study="|".join(re.escape(study) for study in config["studies"]),


def per_job(function):
    """A function Snakemake calls for every train job, its signature read once: Snakemake would
    inspect it on each call (thousands of jobs times five functions: seconds of every dry run).
    The same hook Snakemake's own snakemake.ioutils use."""
    overwrite_function_params(function, get_function_params(function))
    return function


def before_training():
    """What is checked once the DAG is known and before the first job starts (onstart: never in a
    dry run, never inside a job), not as a job: as an input of every train job it would retrain
    each finished run recorded without it.

    - The algorithm entries whose runs are about to train, in full (each class imported, its
      policy type's base, every hyperparameter against its constructor): the config check could
      only find the classes' packages.
    - Under `--executor slurm`: cluster.max_runtime against each train job's partition and QOS,
      and the executor's status check taught the endings it would wait on for ever
      (drlbench.jobs.slurm)."""
    jobs = [job for job in workflow.dag.needrun_jobs() if job.rule.name == "train"]
    keys = {job.wildcards.run for job in jobs}
    if workflow.executor_plugin is not None and workflow.executor_plugin.name == "slurm":
        from drlbench.jobs import slurm

        slurm.on_start(workflow, config, jobs)
    if keys:
        from drlbench.protocol.algorithm_classes import check_algorithms

        entries = {(label.algo, label.variant): PLAN.specs[key]["identity"]["algorithm"] for label, key in PLAN.labels.items() if key in keys}
        check_algorithms(entries)


@per_job
def spec_of(wildcards):
    if wildcards.run not in PLAN.specs:
        raise ValueError(f"results/runs/{wildcards.run} is not a run of this configuration")
    return PLAN.specs[wildcards.run]


# A run declares its manifest alone (training writes it last, atomically, with every other file's
# size): thousands of runs' other files would cost the plan more than the runs' jobs do. A finished
# run whose files no longer match its manifest (one deleted, truncated or rewritten) is trained
# again. Only the workflow's main process looks, once, as it builds the DAG of an execution (never
# the Snakemake a cluster job starts on its node, whose file system may show a file late): a dry
# run lists such a run among the jobs to run and changes no file; a real run sets its manifest
# aside first. In partial mode a damaged run only counts as missing.
def look_for_damage(build_dag):
    @functools.wraps(build_dag)
    def build_dag_after_looking():
        if workflow.executor_plugin is None:  # not an execution (a report, a listing): nothing to set aside
            return build_dag()
        unreadable = lambda key, error: logger.warning(f"{runs.run_dir(key)}: its files cannot be read now ({error}); taken as they stand")
        keys = list(PLAN.specs)
        damaged = runs.damaged_runs(keys, unreadable=unreadable)
        for key, problem in damaged.items():
            if not workflow.dryrun:
                runs.set_aside(key)
            logger.warning(f"{runs.run_dir(key)}: {problem}; it is trained again (its manifest "
                           + ("would be set aside)" if workflow.dryrun else f"is now {runs.DAMAGED_MANIFEST})"))
        workflow.dag.forcefiles.update(runs.run_outputs(key)["manifest"] for key in damaged)
        if not workflow.dryrun:
            # A run its job finished while this workflow's Snakemake was gone (killed, the login node
            # rebooted) is finished, though Snakemake, which never saw it end, marked it incomplete.
            finished = [runs.run_outputs(key)["manifest"] for key in keys if key not in damaged]
            for manifest in workflow.persistence._filter_incomplete_keys(finished):
                if os.path.exists(manifest):
                    workflow.persistence._unmark_incomplete(manifest)
        return build_dag()

    return build_dag_after_looking


if not PARTIAL and workflow.is_main_process:
    workflow._build_dag = look_for_damage(workflow._build_dag)


@functools.cache
def finished(key):
    """A run is finished once its manifest exists and its files match it."""
    if not os.path.exists(runs.run_outputs(key)["manifest"]):
        return False
    try:
        return not PARTIAL or runs.damage(key) is None
    except OSError:  # cannot be read now: left out of this partial report
        return False


def study_keys(study):
    keys = PLAN.keys_of(study)
    return [key for key in keys if finished(key)] if PARTIAL else keys


def study_files(study, name):
    return [runs.run_outputs(key)[name] for key in study_keys(study)]


def first_seed_manifests():
    first = {}
    for study in config["studies"]:
        for key in study_keys(study):
            first.setdefault(runs.configuration_of(key), runs.run_outputs(key)["manifest"])
    return list(first.values())


def every_manifest():
    """Every run's manifest: a run missing one, or with a file that does not match it, is trained."""
    return [runs.run_outputs(key)["manifest"] for key in PLAN.specs]


def study_figures(study):
    return figures_of(config, study)


def figure_of(wildcards):
    for figure in study_figures(wildcards.study):
        if (figure.task, figure.name) == (wildcards.task, wildcards.figure):
            return figure.__dict__
    raise ValueError(f"no figure {wildcards.task}/{wildcards.figure} in study {wildcards.study}")


@per_job
def train_threads(wildcards):
    return JOB_RESOURCES.threads(wildcards.run)


@per_job
def train_runtime(wildcards, attempt):
    """Minutes; a retry (after a time limit or a preemption) asks for `attempt` times as long."""
    return JOB_RESOURCES.runtime(wildcards.run, attempt)


@per_job
def train_constraint(wildcards, attempt):
    """The node features a train job asks for (`--constraint`): those of the CPU kind its run first
    ran on (cluster.cpu_kind_features; drlbench.jobs.slurm, follow_kinds). None, no constraint,
    where the setting is off or the run has not run yet: Snakemake then drops the resource, so the
    plugin sends no `-C` (an empty string would send `-C ''`). Every attempt reads it again."""
    return constraint_of(wildcards.run, config["cluster"]["cpu_kind_features"])


@per_job
def train_mem_mb(wildcards):
    return JOB_RESOURCES.mem_mb(wildcards.run)


@per_job
def train_priority(wildcards):
    """The planner's estimate of the run, in seconds: the longest runs start first, so that no long
    one is left to run alone at the end (Snakemake prefers the higher priority among ready jobs)."""
    return JOB_RESOURCES.seconds(wildcards.run)


@functools.cache  # every aggregate's and the statistics' priority sums it; partial mode stats each run's manifest
def study_size(study):
    """A study's runs x evaluation points: how long its aggregate and figures take, relatively."""
    epoch_steps, total = study_steps(config, study)
    return len(study_keys(study)) * (total // epoch_steps + 1)


def study_priority(wildcards):
    """A study's figures by its size: the largest, which take longest, start first."""
    return study_size(wildcards.study)


def statistics_priority(wildcards=None):
    """The statistics and their figures above every study's figures: they, then the report, are
    the critical path once the aggregates are done."""
    return 2 * (1 + sum(study_size(study) for study in config["studies"]))


def aggregate_priority(wildcards):
    """Every aggregate before anything else downstream of training (the statistics need them all),
    the largest first."""
    return statistics_priority() + 1 + study_size(wildcards.study)


def study_epoch_steps(wildcards):
    return study_steps(config, wildcards.study)[0]


def study_tasks(study):
    return list(dict.fromkeys(Path(env).name for env in config["studies"][study]["environments"]))


def analysis_figures(study):
    """The analysis figures of a study: per task bias and cost, then profiles and scores across tasks."""
    per_task = [{"study": study, "task": task, "kind": kind, "file": f"{OUT}/{study}/analysis/{kind}/{task}.png"}
                for task in study_tasks(study) for kind in ("bias", "cost")]
    return per_task + [{"study": study, "task": None, "kind": kind, "file": f"{OUT}/{study}/analysis/{kind}.png"}
                       for kind in ("profiles", "scores")]


ANALYSIS_FIGURES = [figure for study in config["studies"] for figure in analysis_figures(study)]


def study_tables(name):
    """{study: its table `name`}, for a rule's params; its input lists the same paths, so that a
    table is never paired with its study by position."""
    return {study: f"{OUT}/{study}/{name}.parquet" for study in config["studies"]}


def config_read_by(*sections):
    """The sections of the config a rule reads, and of the protocol only the numbers its tables
    depend on (the epoch and the evaluation budget), as its params: editing anything else
    (protocol.eval_envs, say) reruns nothing finished. As written (WRITTEN), without the filled
    defaults: the rule's script fills them (drlbench.plan.config.with_defaults)."""
    part = {section: WRITTEN[section] for section in sections}
    part["protocol"] = {key: WRITTEN["protocol"][key] for key in ("epoch_steps", "eval_steps")}
    return part
