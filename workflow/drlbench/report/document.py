"""The thesis-style report: one self-contained HTML file (figures embedded as data URIs). It opens
with what was found (a summary per study and the claims' verdicts), then a chapter per study, the
thesis's claims tested, the comparisons, the aggregates across tasks, the contenders and what the
thesis only discussed; method, versions and hyperparameters close it. Each chapter is a module of
`chapters` (blocks: the data they are made of), the page is `template.html.j2`."""

from __future__ import annotations

import datetime
from typing import Any

import jinja2

from drlbench.report.blocks import blocks_of, numbered
from drlbench.report.chapters import across, all_comparisons, claims_tested, contenders, discussed, method, study, summary
from drlbench.report.inputs import Inputs
from drlbench.report.scale import miniature_text

TEMPLATE = "template.html.j2"
#: The chapters in reading order.
CHAPTERS = (summary, study, claims_tested, all_comparisons, across, contenders, discussed, method)


def render(chapters: list[dict[str, Any]], **context: Any) -> str:
    """The page of `chapters` (numbered); context: the template's names for its first screen
    (built, partial, miniature, runs)."""
    env = jinja2.Environment(loader=jinja2.PackageLoader("drlbench.report", "."), autoescape=True, undefined=jinja2.StrictUndefined)
    images = sum(1 for c in chapters for b in blocks_of(c) if b["kind"] == "figure")
    return env.get_template(TEMPLATE).render(chapters=chapters, images=images, **context)


def build_report(inputs: Inputs, partial: bool) -> str:
    """The page of what the pipeline produced (Inputs.read); partial: the report of the runs that
    have finished, which its first screen says."""
    index = inputs.all_index
    return render(
        numbered([c for module in CHAPTERS for c in module.chapters(inputs)]),
        built=f"{datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC",
        partial=partial,
        miniature=miniature_text(inputs.config),
        runs={
            "asked": len(index),
            "distinct": index["run"].nunique(),
            "finished": int(index.groupby("run")["finished"].all().sum()),
        },  # finished for every study
    )
