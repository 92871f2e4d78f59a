"""The thesis-style report: one self-contained HTML file (figures embedded as data URIs), a
chapter per study. Reference data lives in `reference`, tables and captions in `tables`, the page
in `template.html.j2`."""

from __future__ import annotations

import base64
import datetime
from pathlib import Path
from typing import Any, Mapping, Sequence

import jinja2
import pandas as pd

from drlbench import io
from drlbench.config import METRICS, epoch_steps_of, seeds_of
from drlbench.plots import METRIC_LABELS
from drlbench.report import tables
from drlbench.report.reference import DIFFERENCES, KNOWN_DIFFERENCES, MAPPING, THESIS_FIGURES
from drlbench.runs import read_manifest

TEMPLATE = "template.html.j2"


def html_table(frame: pd.DataFrame) -> str:
    return frame.to_html(index=False, escape=True, na_rep="–", border=0)


def embedded_png(path: str) -> str:
    return "data:image/png;base64," + base64.b64encode(Path(path).read_bytes()).decode()


def study_chapter(name: str, config: Mapping[str, Any], index: pd.DataFrame, aggregate: pd.DataFrame,
                  timing: pd.DataFrame, figures: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    study = config["studies"][name]
    epoch_steps = epoch_steps_of(config, study)
    chapter_figures = [
        {
            "src": embedded_png(figure["file"]),
            "caption": tables.figure_caption(figure, index, study, epoch_steps, THESIS_FIGURES.get((name, figure["task"], figure["name"]))),
            "task": figure["task"],
        }
        for figure in figures if figure["study"] == name
    ]
    summaries = [
        {"title": METRIC_LABELS[metric], "table": html_table(tables.summary_table(aggregate, metric))}
        for metric in METRICS if (aggregate["metric"] == metric).any()
    ]
    completeness = tables.completeness_table(index)
    nonfinite = tables.nonfinite_table(aggregate)
    contrast = None
    if study.get("contrast"):
        first, second = study["contrast"]
        table = tables.contrast_table(aggregate, first, second)
        contrast = {"first": first, "second": second, "table": html_table(table) if len(table) else None}
    return {
        "name": name,
        "title": study.get("title", name),
        "note": study.get("note"),
        "what": (f"Environments {', '.join(study['environments'])}; algorithms {', '.join(study['algorithms'])}; "
                 f"variants {', '.join(study['variants'])}" + (" (others per environment and algorithm, below)" if study.get("variants_for") else "")
                 + f"; seeds {', '.join(map(str, seeds_of(study)))}; {study['epochs']} epochs of {epoch_steps} steps "
                 f"({study['epochs'] * epoch_steps} training steps per run)."),
        "runs": {"asked": len(index), "finished": int(index["finished"].sum()), "distinct": index["run"].nunique()},
        "figures": chapter_figures,
        "summaries": summaries,
        "completeness": html_table(completeness[completeness["missing"] > 0]) if (completeness["missing"] > 0).any() else None,
        "nonfinite": html_table(nonfinite) if len(nonfinite) else None,
        "cost": html_table(tables.cost_table(timing)) if len(timing) else None,
        "contrast": contrast,
    }


def build_report(
    config: Mapping[str, Any],
    environments: str,
    indexes: Sequence[str],
    aggregates: Sequence[str],
    timings: Sequence[str],
    figures: Sequence[Mapping[str, Any]],
    manifests: Sequence[str],
    partial: bool,
) -> str:
    """Every argument is a path or data the pipeline produced; figures: planning.Figure data with
    their `file`."""
    studies = list(config["studies"])
    index = {name: io.read_table(path) for name, path in zip(studies, indexes)}
    aggregate = {name: io.read_table(path) for name, path in zip(studies, aggregates)}
    timing = {name: io.read_table(path) for name, path in zip(studies, timings)}
    loaded = [read_manifest(path) for path in manifests]
    all_index = pd.concat(index.values(), ignore_index=True)
    environment_table = io.read_table(environments)
    differing = environment_table[
        (environment_table["obs_dim"] != environment_table["thesis_obs_dim"]) | (environment_table["act_dim"] != environment_table["thesis_act_dim"])
    ]
    scaled = tables.scaling_rows(config)
    env = jinja2.Environment(loader=jinja2.PackageLoader("drlbench.report", "."), autoescape=True, undefined=jinja2.StrictUndefined)
    return env.get_template(TEMPLATE).render(
        built=f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC",
        partial=partial,
        runs={"asked": len(all_index), "distinct": all_index["run"].nunique(),
              "finished": int(all_index.groupby("run")["finished"].all().sum())},  # finished for every study
        protocol=config["protocol"],
        versions=html_table(tables.versions()),
        environments=html_table(environment_table[["environment", "id", "kwargs", "obs_dim", "act_dim", "episode_limit", "fixed_horizon",
                                                   "thesis_id", "thesis_obs_dim", "thesis_act_dim"]]),
        environment_notes=[row._asdict() for row in differing.itertuples()],
        scaled=html_table(scaled) if len(scaled) else None,
        updates=html_table(tables.updates_table(config)) if len(scaled) else None,
        mapping=MAPPING,
        differences=DIFFERENCES,
        known_differences=KNOWN_DIFFERENCES,
        hyperparameters=html_table(tables.hyperparameter_table({m["key"]: m for m in loaded}, all_index)) if loaded else None,
        chapters=[study_chapter(name, config, index[name], aggregate[name], timing[name], figures) for name in studies],
    )
