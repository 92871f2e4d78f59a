"""A chapter per study: what ran and what is missing (and, where its runs came from more than one
kind of CPU, a sentence saying so), its figures per task (folded), its contrast, the final-epoch
summaries, which differences are significant, and the compute."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import pandas as pd

from drlbench.analysis.comparisons import arm_names
from drlbench.plan.config import METRICS, epoch_steps_of, seeds_of, spans
from drlbench.report.blocks import chapter, figure, fold, section, table, text
from drlbench.report.cpu_kind_text import mixed_sentence
from drlbench.report.format import cell, comparison_table
from drlbench.report.inputs import Inputs
from drlbench.report.labels import METRIC_LABELS
from drlbench.report.reference import THESIS_FIGURES


def summary_table(aggregate: pd.DataFrame, metric: str) -> pd.DataFrame:
    """Final-epoch mean ± half-width of the 95% CI (n seeds) per arm (rows, named by arm_names, as
    the figures and the comparisons name them) and environment (columns)."""
    data = aggregate[aggregate["metric"] == metric]
    final = data[data["epoch"] == data.groupby(["library", "task"])["epoch"].transform("max")].copy()
    final["environment"] = final["library"] + "/" + final["task"]
    names = arm_names(aggregate)
    final["row"] = [names[arm] for arm in zip(final["algo"], final["variant"])]
    final["cell"] = [cell(m, lo, hi, n, e) for m, lo, hi, n, e in zip(final["mean"], final["ci_low"], final["ci_high"], final["n"], final["epoch"])]
    table = final.pivot(index="row", columns="environment", values="cell")
    table = table.loc[list(dict.fromkeys(final["row"]))].reset_index().rename(columns={"row": "algorithm"})
    table.columns.name = None  # else to_html prints the pivot's column name as an empty column
    return table


def nonfinite_table(aggregate: pd.DataFrame) -> pd.DataFrame:
    """Per environment, algorithm, variant and metric with inf or NaN values: the epochs where
    they are, the most seeds with a non-finite mean at one epoch, and the episodes in all."""
    rows, names = [], arm_names(aggregate)
    flagged = aggregate[aggregate["nonfinite_episodes"] > 0]
    for (library, task, algo, variant, metric), group in flagged.groupby(["library", "task", "algo", "variant", "metric"], sort=False):
        rows.append(
            {
                "environment": f"{library}/{task}",
                "algorithm": names[(algo, variant)],
                "metric": METRIC_LABELS[metric],
                "epochs": spans(sorted(group["epoch"])),
                "seeds (most at one epoch)": int(group["nonfinite_seeds"].max()),
                "episodes": int(group["nonfinite_episodes"].sum()),
            }
        )
    return pd.DataFrame(rows, columns=["environment", "algorithm", "metric", "epochs", "seeds (most at one epoch)", "episodes"])


def compute_table(timing: pd.DataFrame) -> pd.DataFrame:
    columns = ["train_cpu_s", "eval_cpu_s", "train_wall_s", "eval_wall_s"]
    grouped = timing.groupby(["library", "task", "algo", "variant"], sort=False)
    table = grouped[columns].sum().reset_index()
    seeds = grouped["seed"].nunique().to_numpy()
    for column in columns:
        table[column] = (table[column] / seeds).round(1)
    table.columns = ["library", "task", "algo", "variant", "train CPU s / run", "eval CPU s / run", "train wall s / run", "eval wall s / run"]
    return table


def completeness_table(index: pd.DataFrame) -> pd.DataFrame:
    """Per environment, algorithm and variant: the seeds finished (every epoch of the study) out
    of those asked for, the missing ones, and of those the `partly` evaluated (some epochs)."""
    partly = index.assign(partly=~index["finished"] & (index["epochs_done"] > 0))
    grouped = partly.groupby(["library", "task", "algo", "variant"], sort=False)
    table = grouped.agg(finished=("finished", "sum"), asked=("seed", "size"), partly=("partly", "sum")).reset_index()
    table.insert(len(table.columns) - 1, "missing", table["asked"] - table["finished"])
    return table


def variants_text(index: pd.DataFrame, algorithms: Sequence[str]) -> str:
    """Which variant ran for which algorithm on which library, for a caption."""
    parts = []
    shown = index[index["algo"].isin(algorithms)]
    for (library, variant), group in shown.groupby(["library", "variant"], sort=False):
        parts.append(f"{variant} for {', '.join(dict.fromkeys(group['algo']))} on {library}")
    return "; ".join(parts)


def bands_text(options: Mapping[str, Any]) -> str:
    """The figures' bands (statistics.bands) in words."""
    low, high = options["run_percentiles"]
    words = {"confidence": "its 95% Student-t band", "runs": f"dotted, the {low:g}th and {high:g}th percentiles of the individual runs"}
    return " and ".join(words[band] for band in options["bands"])


def figure_caption(
    figure: Mapping[str, Any], index: pd.DataFrame, study: Mapping[str, Any], epoch_steps: int, thesis: str | None, bands: str = "its 95% Student-t band"
) -> str:
    """What ran (algorithms, variants, seeds, epochs) and how many runs have finished."""
    shown = index[(index["task"] == figure["task"]) & index["algo"].isin(figure["algorithms"])]
    metrics = " and ".join(METRIC_LABELS[m] for m in figure["metrics"])
    finished, asked = int(shown["finished"].sum()), len(shown)
    caption = (
        f"{metrics} on {figure['task']} ({', '.join(dict.fromkeys(shown['library']))}): mean over seeds with {bands} "
        f"after each of {study['epochs']} epochs of {epoch_steps} steps. Algorithms: "
        f"{', '.join(figure['algorithms'])}; variants: {variants_text(shown, figure['algorithms'])}; "
        f"seeds {', '.join(map(str, seeds_of(study)))}. Finished: {finished} of {asked} runs."
    )
    return caption + (f" Thesis: Figure {thesis}." if thesis else "")


def significance_matrix(comparisons: pd.DataFrame, library: str, metric: str, window: str = "final") -> pd.DataFrame:
    """Rows and columns: the arms compared on `library`'s tasks; a cell holds one symbol per task
    (in the header's order): ▲ the row's arm significantly above the column's (Holm-corrected
    Welch), ▼ below, · no significant difference, blank not compared."""
    c = comparisons[
        (comparisons["library"] == library) & (comparisons["metric"] == metric) & (comparisons["window"] == window) & (comparisons["kind"] == "algorithms")
    ]
    tasks = list(dict.fromkeys(c["task"]))
    arms = list(dict.fromkeys([*c["a"], *c["b"]]))
    symbol: dict[tuple[str, str, str], str] = {}
    for row in c.itertuples(index=False):
        up = "▲" if row.difference > 0 else "▼"
        symbol[(row.task, row.a, row.b)] = up if row.significant else "·"
        symbol[(row.task, row.b, row.a)] = ({"▲": "▼", "▼": "▲"}[up]) if row.significant else "·"
    table = pd.DataFrame(
        {"": arms} | {other: [" ".join(symbol.get((task, arm, other), "\u2007") for task in tasks) if arm != other else "" for arm in arms] for other in arms}
    )
    table.attrs["tasks"] = tasks
    return table


def chapters(inputs: Inputs) -> list[dict[str, Any]]:
    return [_study_chapter(inputs, name) for name in inputs.config["studies"]]


def _study_chapter(inputs: Inputs, name: str) -> dict[str, Any]:
    config = inputs.config
    study, index, aggregate, timing = config["studies"][name], inputs.index[name], inputs.aggregate[name], inputs.timing[name]
    comparisons = inputs.of_study(name, "comparisons")
    epoch_steps = epoch_steps_of(config, study)
    intro = [
        text(
            f"Environments {', '.join(study['environments'])}; algorithms {', '.join(study['algorithms'])}; variants "
            f"{', '.join(study['variants'])}"
            + (" (others per environment and algorithm: see the figure captions)" if study["variants_for"] else "")
            + f"; seeds {', '.join(map(str, seeds_of(study)))}; {study['epochs']} epochs of {epoch_steps} steps "
            f"({study['epochs'] * epoch_steps} training steps per run). {int(index['finished'].sum())} of {len(index)} runs asked "
            f"for have finished; they are {index['run'].nunique()} distinct runs, shared with the other studies where their "
            "configurations agree."
        )
    ]
    if study["note"]:
        intro.append(text(study["note"], note=True))
    if mixed := mixed_sentence(inputs.cpu_kinds.get(name)):
        intro.append(text(mixed, note=True))
    completeness = completeness_table(index)
    nonfinite = nonfinite_table(aggregate)
    sections = [
        section(
            "Runs still missing, and non-finite values",
            table(
                completeness[completeness["missing"] > 0],
                "Runs still missing (seeds finished of those asked for). partly: of the "
                "missing, the runs that have finished but lack some of this study's epochs; their rows are used at the epochs they "
                "have, so a curve's seed count can fall with the epoch.",
            )
            if (completeness["missing"] > 0).any()
            else None,
            table(nonfinite, "Non-finite values (kept: the mean at these epochs is inf or NaN, with no interval).") if len(nonfinite) else None,
        )
    ]
    figures = inputs.figures
    for task in dict.fromkeys(f["task"] for f in figures if f["study"] == name):
        shown = [f for f in figures if f["study"] == name and f["task"] == task]
        sections.append(
            section(
                task.capitalize(),
                fold(
                    f"{task.capitalize()}: {len(shown)} figures ({', '.join(f['name'].replace('_', ' ') for f in shown)})",
                    *[
                        figure(
                            f["file"],
                            figure_caption(f, index, study, epoch_steps, THESIS_FIGURES.get((name, f["task"], f["name"])), bands_text(config["statistics"])),
                        )
                        for f in shown
                    ],
                ),
            )
        )
    arms = comparisons[(comparisons["kind"] == "arms") & (comparisons["window"] == "final")]
    if study["contrast"] and len(arms):
        first, second = study["contrast"]
        sections.append(
            section(
                f"{first} against {second}",
                table(
                    comparison_table(arms),
                    (
                        f"Final epoch: {first} − {second} per environment, algorithm and metric, at the last epoch both arms have reached: the "
                        "means over seeds, their difference with Welch's 95% interval, Welch's t-test and its p-value Holm-corrected within "
                        "the family of one environment, metric and window (every algorithm's arms), Cohen's d and the seeds per arm the "
                        "observed difference needs (power 0.8, α 0.05)."
                    ),
                ),
            )
        )
    summaries = [
        table(summary_table(aggregate, metric), f"Final epoch: {METRIC_LABELS[metric]}, mean ± 95% CI half-width over seeds.")
        for metric in METRICS
        if (aggregate["metric"] == metric).any()
    ]
    sections.append(section("Final-epoch summaries", *summaries))
    matrices = []
    for library in dict.fromkeys(comparisons["library"]):
        for metric in ("discounted_return", "return"):
            matrix = significance_matrix(comparisons, library, metric)
            if len(matrix):
                matrices.append(
                    table(
                        matrix,
                        f"{library}, {METRIC_LABELS[metric]}, final epoch: ▲ the row's algorithm significantly "
                        "above the column's (Welch, Holm-corrected within the task), ▼ below, · no significant "
                        f"difference; one symbol per task, in the order {', '.join(matrix.attrs['tasks'])}.",
                    )
                )
    sections.append(section("Which differences are significant", *matrices))
    if len(timing):
        sections.append(section("Compute", table(compute_table(timing), "Compute per run, mean over seeds (seconds).")))
    return chapter(f"study-{name}", study["title"], intro, sections)
