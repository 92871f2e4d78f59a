"""The contenders against their papers and their authors' code (reference.CONTENDER_DEVIATIONS):
each value as run here, read off what ran, beside theirs. The contenders chapter and the method
chapter show these tables; docs/studies.md prints them (deviation_markdown)."""

from __future__ import annotations

import inspect
from collections.abc import Mapping, Sequence
from typing import Any

import pandas as pd

from drlbench.plan.config import deep_merge, resolve_algorithm
from drlbench.plan.software import versions as software_versions
from drlbench.protocol.algorithm_classes import algorithm_class, constructor_parameters, policy_of
from drlbench.report.blocks import table, text
from drlbench.report.format import show
from drlbench.report.reference import CONTENDER_DEVIATIONS, CONTENDER_SOURCES, NOT_READ, stack_text


def lookup(tree: Any, path: Sequence[str]) -> tuple[bool, Any]:
    for key in path:
        if not isinstance(tree, Mapping) or key not in tree:
            return False, None
        tree = tree[key]
    return True, tree


def _part(value: Any, part: str | None) -> Any:
    """A part of a value: a key of a mapping; a net_arch list is both networks' (pi and qf)."""
    if part is None or (part in ("pi", "qf") and isinstance(value, list)):
        return value
    return value.get(part) if isinstance(value, Mapping) else None


def entry_path(model: str | None) -> tuple[str, ...] | None:
    """Where a manifest's model key (resolved_hyperparameters) is set in a config entry: policy.NAME
    in policy_kwargs, NAME among the hyperparameters; None for the optimizers' keys."""
    if model is None or model.count(".") > 1:
        return None
    prefix, _, name = model.rpartition(".")
    if prefix == "policy":
        return ("hyperparameters", "policy_kwargs", name)
    return None if prefix else ("hyperparameters", model)


def signature_default(entry: Mapping[str, Any], model: str | None) -> Any:
    """The class's (or, for policy.NAME, its policy's) constructor default of a manifest's model
    key, None where its signature has none to read (a default set in the constructor's body)."""
    if model is None or model.count(".") > 1:
        return None
    prefix, _, name = model.rpartition(".")
    cls = algorithm_class(entry["class"])
    if prefix == "policy":
        policy = policy_of(entry)  # an alias, or a policy class by its path
        cls = cls.policy_aliases.get(policy) if isinstance(policy, str) else policy
    elif prefix:
        return None
    parameter = constructor_parameters(cls).get(name) if cls is not None else None
    return None if parameter is None or parameter.default in (inspect.Parameter.empty, None) else parameter.default


def deviation_table(config: Mapping[str, Any], algo: str, models: Sequence[Mapping[str, Any]] = (), variant: str = "default") -> pd.DataFrame | None:
    """A contender's values as run here against its paper's and its authors' code's
    (reference.CONTENDER_DEVIATIONS, by class), None for a class without one.
    'here' is read off the runs' models (models: their manifests' `model`), else off the resolved
    config entry (noting where this configuration's scaling changed it), else off the class's
    signature; never typed in."""
    entry = resolve_algorithm(config, algo, variant)
    deviations = CONTENDER_DEVIATIONS.get(entry["class"])
    if deviations is None:
        return None
    unscaled = resolve_algorithm(deep_merge(config, {"scaling": {"enabled": False}}), algo, variant)
    rows, stack = [], software_versions()
    for deviation in deviations:
        path = deviation.entry or entry_path(deviation.model)
        found, value = lookup(entry, path) if path else (False, None)
        recorded = [_part(m[deviation.model], deviation.part) for m in models if deviation.model in m]
        if recorded:
            here, read = " and ".join(sorted({show(v) for v in recorded})), "the runs' models"
        elif found:
            here, read = show(_part(value, deviation.part)), "the config"
        elif (default := signature_default(entry, deviation.model)) is not None:
            here, read = show(_part(default, deviation.part)), "the class's signature"
        else:
            here, read = "the class's default (the report reads it off a finished run's model)", "no finished run yet"
        was_found, was = lookup(unscaled, path) if path else (False, None)
        if was_found and (not found or was != value):
            here += f" (scaled here; the entry: {show(_part(was, deviation.part))})"
        rows.append(
            {
                "value": deviation.what,
                "here": here,
                "here, read off": read,
                "paper": deviation.paper,
                "paper, where": stack_text(deviation.paper_source, stack),
                "authors' code": deviation.code,
                "authors' code, where": deviation.code_source,
            }
        )
    return pd.DataFrame(rows)


def deviation_caption(config: Mapping[str, Any], algo: str, variant: str = "default") -> str:
    """What a deviation table sets against what, with its sources."""
    cls = resolve_algorithm(config, algo, variant)["class"]
    sources = CONTENDER_SOURCES[cls]
    return (
        f"{algo} ({cls}) as it ran here against its paper, {sources.paper}, and its authors' code, "
        f"github.com/{sources.code} at commit {sources.commit[:7]} (files and lines as cited). "
        f"Where a paper's value is '{NOT_READ}', its text was not read when the table was written: nothing is guessed."
    )


def deviation_markdown(config: Mapping[str, Any]) -> str:
    """Each studied contender's deviation table in Markdown, at the configuration's values (no
    run's models): what docs/studies.md prints for config/thesis.yaml (a test keeps them equal)."""
    parts = []
    for algo in dict.fromkeys(algo for study in config["studies"].values() for algo in study["contenders"]):
        frame = deviation_table(config, algo)
        if frame is None:
            continue
        cls = resolve_algorithm(config, algo, "default")["class"]
        sources = CONTENDER_SOURCES[cls]
        lines = [
            f"{algo} (`{cls}`): paper {sources.paper}; code github.com/{sources.code} at {sources.commit[:7]}.",
            "",
            "| value | here | paper | authors' code |",
            "|---|---|---|---|",
        ]
        for row in frame.to_dict("records"):
            paper = row["paper"] + (f" ({row['paper, where']})" if row["paper, where"] else "")
            code, where = row["authors' code"], row["authors' code, where"]
            cells = (row["value"], row["here"], paper, f"{code} ({where})")
            lines.append("| " + " | ".join(cell.replace("|", "\\|") for cell in cells) + " |")
        parts.append("\n".join(lines))
    return "\n\n".join(parts) + "\n"


def deviation_blocks(
    config: Mapping[str, Any], contenders: Sequence[str], variant: str, models_of: Mapping[tuple[str, str], Sequence[Mapping[str, Any]]]
) -> list[dict[str, Any]]:
    """Per contender, its values as run against its paper's and its authors' code's (a class
    without such a table says so); models_of: (algo, variant) -> its finished runs' models."""
    blocks = []
    for algo in contenders:
        deviations = deviation_table(config, algo, models_of.get((algo, variant), ()), variant)
        if deviations is None:
            blocks.append(text(f"{algo} ({config['algorithms'][algo]['class']}): no table of its values against a paper's is recorded for this class."))
        else:
            blocks.append(table(deviations, deviation_caption(config, algo, variant)))
    return blocks
