"""What the thesis only discussed: the value-estimate bias and the cost per study, and this run
against published numbers."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from drlbench.report.blocks import chapter, figure, fold, macro, section, table, text
from drlbench.report.inputs import Inputs


def published_display(published: pd.DataFrame) -> pd.DataFrame:
    p = published
    return pd.DataFrame(
        {
            "environment": p["environment"],
            "algorithm": p["algo"] + np.where(p["variant"] != "default", " (" + p["variant"] + ")", ""),
            "steps": p["steps"].map(lambda s: f"{s / 1e6:g}M"),
            "this run: R at epoch": [
                f"{m:.1f} ± {h:.1f} (n={n}, epoch {e}, {s:,} steps)"
                for m, h, n, e, s in zip(p["our_mean"], p["our_half_width"], p["n"], p["epoch"], p["our_steps"])
            ],
            "published": [f"{v:g} ± {pm:g}" if pd.notna(pm) else f"{v:g}" for v, pm in zip(p["published_value"], p["published_plus_minus"])],
            "source": p["reference"],
            "source's protocol": p["source_protocol"],
            "warning": p["warning"],
        }
    )


def per_algorithm_cost(timing: pd.DataFrame) -> pd.DataFrame:
    """Per algorithm and variant: the mean over runs of a run's total training and evaluation
    CPU-hours and wall-clock hours, and the environments it ran on."""
    per_run = timing.groupby(["library", "task", "algo", "variant", "seed"])[["train_cpu_s", "eval_cpu_s", "train_wall_s", "eval_wall_s"]].sum()
    per_run = per_run.reset_index()
    grouped = per_run.groupby(["algo", "variant"], sort=False)
    table = (grouped[["train_cpu_s", "eval_cpu_s", "train_wall_s", "eval_wall_s"]].mean() / 3600).round(3).reset_index()
    table.columns = ["algo", "variant", "train CPU-h / run", "eval CPU-h / run", "train wall h / run", "eval wall h / run"]
    table["runs"] = grouped.size().to_numpy()
    return table


def per_task_figures(analysis, name: str, title: str, kind: str, caption: str) -> dict[str, Any] | None:
    """A study's analysis figures of one kind, one per task, folded; caption: what a figure shows."""
    files = [f for f in analysis if f["study"] == name and f.get("kind") == kind]
    return fold(
        f"{len(files)} figure{'' if len(files) == 1 else 's'}, one per task ({', '.join(f['task'] for f in files)})",
        *[figure(f["file"], f"{title}, {f['task']}: {caption}") for f in files],
    )


def chapters(inputs: Inputs) -> list[dict[str, Any]]:
    config, analysis = inputs.config, inputs.analysis
    sections = []
    for name, study in config["studies"].items():
        title = study["title"]
        bias = per_task_figures(analysis, name, title, "bias", "value-estimate bias V − J per algorithm, 95% band over seeds.")
        sections.append(section(f"Value-estimate bias: {title}", bias))
    for name, study in config["studies"].items():
        title = study["title"]
        cost = per_task_figures(
            analysis, name, title, "cost", "return R against the cumulative training time, wall-clock (top) and CPU (bottom) hours, mean over seeds."
        )
        timing = inputs.timing[name]
        per_algorithm = per_algorithm_cost(timing) if len(timing) else pd.DataFrame()
        sections.append(
            section(
                f"Cost: {title}",
                cost,
                table(per_algorithm, f"{title}: the cost of a run per algorithm, mean over its runs on every environment of the study.")
                if len(per_algorithm)
                else None,
            )
        )
    published = inputs.stats["published"]
    sections.append(
        section(
            "Published numbers",
            macro("published_method"),
            table(
                published_display(published),
                "This run's mean undiscounted return at the epoch nearest each "
                "published number's training steps, beside it, with each source's protocol and every way the "
                "protocols differ.",
            )
            if len(published)
            else text(f"The {config['statistics']['published_study']} study runs none of the published tasks."),
        )
    )
    return [chapter("discussed", "What the thesis only discussed", [], sections)]
