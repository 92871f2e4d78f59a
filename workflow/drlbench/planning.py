"""What a study produces, derived from the config alone (so the DAG is known before any job)."""

from __future__ import annotations

from typing import Any, Mapping

from drlbench.config import METRICS


def tasks_of(config: Mapping[str, Any], study: str) -> list[str]:
    """The study's tasks, in config order (a task is shared by its libraries' environments)."""
    tasks: list[str] = []
    for env in config["studies"][study]["environments"]:
        task = env.split("/")[1]
        if task not in tasks:
            tasks.append(task)
    return tasks


def has_entropy(class_name: str) -> bool:
    """DDPG and TD3 have deterministic policies: no entropy."""
    return class_name.rpartition(".")[2] not in ("DDPG", "TD3")


def metrics_of(config: Mapping[str, Any], study: str, task: str) -> list[str]:
    """The metrics figured for a task: episode length is left out where every library's horizon
    is fixed, entropy where no algorithm of the study has one."""
    spec = config["studies"][study]
    envs = [env for env in spec["environments"] if env.split("/")[1] == task]
    metrics = list(METRICS)
    if all(config["environments"][env]["fixed_horizon"] for env in envs):
        metrics.remove("length")
    if not any(has_entropy(config["algorithms"][algo]["class"]) for algo in spec["algorithms"]):
        metrics.remove("entropy")
    return metrics


def figures_of(config: Mapping[str, Any], study: str) -> list[tuple[str, str]]:
    return [(task, metric) for task in tasks_of(config, study) for metric in metrics_of(config, study, task)]
