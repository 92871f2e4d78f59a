"""The thesis-style report: one self-contained HTML file (figures embedded as data URIs). It opens
with what was found (a summary per study and the claims' verdicts), then a chapter per study, the
thesis's claims tested, the comparisons, the aggregates across tasks and what the thesis only
discussed; method, versions and hyperparameters close it. Chapters are data (chapter -> sections
-> blocks), numbered here; reference data lives in `reference`, tables in `tables`, the page in
`template.html.j2`."""

from __future__ import annotations

import base64
import datetime
import re
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import jinja2
import pandas as pd
from PIL import Image

from drlbench.plan.claims import TESTED, VERDICTS
from drlbench.plan.config import METRICS, epoch_steps_of, last_k_of, seeds_of
from drlbench.plan.software import versions as software_versions
from drlbench.plan.thesis import THESIS_PROTOCOL, THESIS_STUDIES
from drlbench.report import tables
from drlbench.report.labels import METRIC_LABELS
from drlbench.report.reference import DIFFERENCES, KNOWN_DIFFERENCES, MAPPING, THESIS_FIGURES, stack_text
from drlbench.stats.hypothesis import MOST_SEEDS
from drlbench.store import outputs
from drlbench.store.outputs import read_manifest

TEMPLATE = "template.html.j2"
#: A table of more rows than this shows its first SHOWN_ROWS; the rest are folded (still in the
#: page, sorted with the others, printed): the thesis-size comparison tables have a thousand rows.
LONG_TABLE = 20
SHOWN_ROWS = 10


def html_table(frame: pd.DataFrame, shown: int | None = None) -> str:
    """The table's HTML without pandas' indentation (a quarter of its bytes); with `shown`, its rows
    after the first `shown` in a second <tbody class="more" hidden>, which the template's script
    unfolds."""
    html = re.sub(r">[ \n]+<", "><", frame.to_html(index=False, escape=True, na_rep="–", border=0, classes="sortable"))
    for verdict in VERDICTS:  # a verdict reads at a glance, at this scale or not
        for label in (verdict, tables.scaled_verdict(verdict, thesis_scale=False)):
            html = html.replace(f"<td>{label}</td>", f'<td class="verdict {verdict.replace(" ", "-")}">{label}</td>')
    if shown is not None and len(frame) > shown:
        head, body = html.split("<tbody>", 1)
        rows, tail = body.split("</tbody>", 1)
        cut = [m.start() for m in re.finditer(r"<tr[ >]", rows)][shown]
        html = f'{head}<tbody>{rows[:cut]}</tbody><tbody class="more" hidden>{rows[cut:]}</tbody>{tail}'
    return html


def embedded_png(path: str) -> tuple[str, tuple[int, int]]:
    """A figure as a data URI of its PNG (figures.save wrote it as a palette PNG), and its size in
    pixels."""
    with Image.open(path) as image:
        size = image.size
    with open(path, "rb") as handle:
        data = handle.read()
    return "data:image/png;base64," + base64.b64encode(data).decode(), size


# Blocks of a section: the template renders each kind.
def figure(path: str, caption: str) -> dict[str, Any]:
    src, (width, height) = embedded_png(path)
    return {"kind": "figure", "src": src, "width": width, "height": height, "caption": caption}


def table(frame: pd.DataFrame, caption: str, collapsed: bool = False) -> dict[str, Any]:
    """A table; `collapsed`: all of it folded (what few readers need), else a long one's rows
    beyond SHOWN_ROWS."""
    shown = None if collapsed or len(frame) <= LONG_TABLE else SHOWN_ROWS
    return {"kind": "table", "html": html_table(frame, shown), "caption": caption, "collapsed": collapsed, "rows": len(frame), "shown": shown}


def fold(summary: str, *blocks: dict[str, Any]) -> dict[str, Any] | None:
    """Blocks folded under one line (a task's figures), so that the report's first screens stay
    its findings; printed, they are open."""
    return {"kind": "fold", "summary": summary, "blocks": list(blocks)} if blocks else None


def text(words: str, note: bool = False) -> dict[str, Any]:
    return {"kind": "note" if note else "text", "text": words}


def macro(name: str) -> dict[str, Any]:
    """Fixed text of the template (its macro `name`)."""
    return {"kind": "macro", "name": name}


def section(title: str, *blocks: dict[str, Any] | None) -> dict[str, Any]:
    return {"title": title, "blocks": [block for block in blocks if block]}


def chapter(key: str, title: str, intro: Sequence[dict[str, Any]], sections: Sequence[dict[str, Any]]) -> dict[str, Any]:
    return {"id": key, "title": title, "intro": list(intro), "sections": [s for s in sections if s["blocks"]]}


def blocks_of(chapter: Mapping[str, Any]) -> Iterator[dict[str, Any]]:
    """Every block of a chapter in reading order, those inside a fold included."""

    def walk(blocks):
        for block in blocks:
            yield block
            yield from walk(block.get("blocks", ()))

    yield from walk(chapter["intro"] + [b for sec in chapter["sections"] for b in sec["blocks"]])


def numbered(chapters: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Chapter numbers 1.., section numbers c.s, and Figure / Table numbers in reading order."""
    counts = {"figure": 0, "table": 0}
    for c, chap in enumerate(chapters, start=1):
        chap["number"] = str(c)
        for s, sec in enumerate(chap["sections"], start=1):
            sec["number"], sec["id"] = f"{c}.{s}", f"{chap['id']}-{s}"
        for block in blocks_of(chap):
            if block["kind"] in counts:
                counts[block["kind"]] += 1
                block["label"] = f"{block['kind'].capitalize()} {counts[block['kind']]}"
    return chapters


def by_study(frame: pd.DataFrame, name: str) -> pd.DataFrame:
    return frame[frame["study"] == name]


def summary_chapter(config, aggregate, stats) -> dict[str, Any]:
    claims = stats["claims"]
    evaluated = claims[claims["verdict"].isin(TESTED)]
    counts = claims["verdict"].value_counts()
    sections = []
    for name, study in config["studies"].items():
        best = tables.best_table(aggregate[name], by_study(stats["comparisons"], name))
        rankings = by_study(stats["rankings"], name).drop(columns="study").dropna(axis=1, how="all").round(2)
        sections.append(
            section(
                study.get("title", name),
                table(
                    best,
                    f"{study.get('title', name)}: per environment, the arm with the highest mean undiscounted return R at the "
                    "final epoch, its 95% Student-t interval over seeds, and the arms that Welch's test (Holm-corrected within "
                    "the environment's pairs) cannot tell from it at these seeds.",
                )
                if len(best)
                else None,
                table(
                    rankings,
                    "Rank per environment by the mean final R (1 = highest), the mean rank per library side by side and "
                    "over all environments: the thesis's central finding is that rankings change between libraries.",
                )
                if len(rankings) and rankings.shape[1] > 3
                else None,
            )
        )
    below = [name for name in dict.fromkeys(evaluated["study"]) if name in config["studies"] and not tables.study_scale(config, name)["thesis_scale"]]
    tested = ", ".join(f"{counts.get(v, 0)} {v}" for v in TESTED)
    untested = ", ".join(f"{counts.get(v, 0)} {v}" for v in VERDICTS if v not in TESTED)
    intro = [
        text(
            f"{len(claims)} comparative claims of the thesis's Chapter 4 were tested on these results: "
            + (f"{tables.AT_THIS_SCALE} (the note at the top), " if below else "")
            + f"{tested}; {untested} ({len(evaluated)} could be tested here; the others need environments or algorithms this "
            "configuration does not run, or epochs its runs have not reached yet). "
            + ("A verdict at this scale says what these runs show, not whether the thesis is right. " if below else "")
            + "Chapter 'The thesis's claims, tested' gives each one with its test."
        )
    ]
    decided = claims[claims["verdict"].isin(["confirmed", "contradicted"])]
    sections.insert(
        0,
        section(
            "The thesis's claims",
            table(
                tables.verdict_counts(claims, config),
                "Claims per verdict and thesis section. Confirmed: significant in the claimed direction "
                "after Holm's correction; contradicted: significant the other way; not significant: "
                "neither, at these seeds" + (f"; '{tables.AT_THIS_SCALE}': at this run's steps and seeds, not the thesis's." if below else "."),
            ),
            table(
                tables.claims_table(decided, config)[["claim", "where", "the thesis", "environment", "comparison", "epochs", "verdict", "n", "p (Holm)"]],
                "The claims these results decide, confirmed or contradicted.",
            )
            if len(decided)
            else None,
        ),
    )
    return chapter("summary", "Summary: what was found", intro, sections)


def study_chapter(name, config, index, aggregate, timing, comparisons, figures) -> dict[str, Any]:
    study = config["studies"][name]
    epoch_steps = epoch_steps_of(config, study)
    intro = [
        text(
            f"Environments {', '.join(study['environments'])}; algorithms {', '.join(study['algorithms'])}; variants "
            f"{', '.join(study['variants'])}"
            + (" (others per environment and algorithm: see the figure captions)" if study.get("variants_for") else "")
            + f"; seeds {', '.join(map(str, seeds_of(study)))}; {study['epochs']} epochs of {epoch_steps} steps "
            f"({study['epochs'] * epoch_steps} training steps per run). {int(index['finished'].sum())} of {len(index)} runs asked "
            f"for have finished; they are {index['run'].nunique()} distinct runs, shared with the other studies where their "
            "configurations agree."
        )
    ]
    if study.get("note"):
        intro.append(text(study["note"], note=True))
    completeness = tables.completeness_table(index)
    nonfinite = tables.nonfinite_table(aggregate)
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
                            tables.figure_caption(
                                f, index, study, epoch_steps, THESIS_FIGURES.get((name, f["task"], f["name"])), tables.bands_text(config["statistics"])
                            ),
                        )
                        for f in shown
                    ],
                ),
            )
        )
    arms = comparisons[(comparisons["kind"] == "arms") & (comparisons["window"] == "final")]
    if study.get("contrast") and len(arms):
        first, second = study["contrast"]
        sections.append(
            section(
                f"{first} against {second}",
                table(
                    tables.comparison_table(arms),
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
        table(tables.summary_table(aggregate, metric), f"Final epoch: {METRIC_LABELS[metric]}, mean ± 95% CI half-width over seeds.")
        for metric in METRICS
        if (aggregate["metric"] == metric).any()
    ]
    sections.append(section("Final-epoch summaries", *summaries))
    matrices = []
    for library in dict.fromkeys(comparisons["library"]):
        for metric in ("discounted_return", "return"):
            matrix = tables.significance_matrix(comparisons, library, metric)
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
        sections.append(section("Compute", table(tables.compute_table(timing), "Compute per run, mean over seeds (seconds).")))
    return chapter(f"study-{name}", study.get("title", name), intro, sections)


def claims_chapter(claims: pd.DataFrame, config) -> dict[str, Any]:
    alpha, power = config["statistics"]["alpha"], config["statistics"]["power"]
    intro = [macro("claims_method"), text(f"Level α = {alpha}; seeds needed for power {power}.")]
    evaluated = claims[claims["verdict"] != "not run here"]
    rest = claims[claims["verdict"] == "not run here"]
    return chapter(
        "claims",
        "The thesis's claims, tested",
        intro,
        [
            section(
                "Evaluated here",
                table(
                    tables.claims_table(evaluated, config),
                    "Every claim this configuration can evaluate: the thesis's "
                    "words, how they were read, the test, the deciding p-value before and after Holm's "
                    "correction, the verdict, and the seeds per arm a conclusive answer would need.",
                )
                if len(evaluated)
                else text("No claim can be evaluated on this configuration's finished runs."),
            ),
            section(
                "Not run here",
                table(
                    tables.claims_table(rest, config)[["claim", "where", "the thesis", "environment", "comparison", "test, Holm family"]],
                    "Claims on what this configuration does not run.",
                    collapsed=True,
                )
                if len(rest)
                else None,
            ),
        ],
    )


def comparisons_chapter(config, comparisons: pd.DataFrame) -> dict[str, Any]:
    sections = []
    for name, study in config["studies"].items():
        k = last_k_of(config, study)
        rows = by_study(comparisons, name)
        rows = rows[rows["metric"].isin(["discounted_return", "return"])]
        if len(rows):
            share = f"{int(rows['significant'].sum())} of {len(rows)} tests significant after Holm's correction"
            sections.append(
                section(
                    study.get("title", name),
                    table(
                        tables.comparison_table(rows),
                        (
                            f"{study.get('title', name)}, J and R: every pair of algorithms (kind 'algorithms') and every algorithm's arms "
                            f"(kind 'arms'), at the final epoch and over the last {k} epochs; {share}. Every metric is in "
                            "results/statistics/comparisons.parquet."
                        ),
                    ),
                )
            )
    return chapter("comparisons", "Comparisons that hold up", [macro("comparisons_method")], sections)


def across_chapter(config, stats, analysis: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    sections = []
    for name, study in config["studies"].items():
        files = {f["kind"]: f["file"] for f in analysis if f["study"] == name and f.get("task") is None}
        scores = by_study(stats["score_intervals"], name)
        if not len(scores) or study.get("contenders"):  # a contenders study's aggregates are its own chapter's
            continue
        title = study.get("title", name)
        sections.append(
            section(
                title,
                figure(
                    files["scores"],
                    f"{title}: IQM, median, mean and optimality gap of the normalized final scores per algorithm, with 95% "
                    "stratified bootstrap intervals, per library and over all of them.",
                ),
                table(tables.score_table(scores), f"{title}: the aggregates of the figure above as numbers."),
                figure(
                    files["profiles"],
                    f"{title}: performance profiles, the fraction of runs scoring above τ (mean over tasks), with 95% stratified bootstrap bands.",
                ),
                table(
                    tables.improvement_table(by_study(stats["improvement"], name)),
                    f"{title}: probability of improvement P(X > Y) that a run of X scores above a run of Y on the same task, "
                    "averaged over tasks, with its 95% stratified bootstrap interval.",
                    collapsed=True,
                ),
            )
        )
    intro = [macro("across_method"), table(tables.reference_score_table(config), "The reference scores R1 (normalized score 1) per environment.")]
    return chapter("across", "Aggregates across tasks", intro, sections)


def deviation_blocks(config, contenders: Sequence[str], variant: str, models_of) -> list[dict[str, Any]]:
    """Per contender, its values as run against its paper's and its authors' code's (a class
    without such a table says so)."""
    blocks = []
    for algo in contenders:
        deviations = tables.deviation_table(config, algo, models_of.get((algo, variant), ()), variant)
        if deviations is None:
            blocks.append(text(f"{algo} ({config['algorithms'][algo]['class']}): no table of its values against a paper's is recorded for this class."))
        else:
            blocks.append(table(deviations, tables.deviation_caption(config, algo, variant)))
    return blocks


def contenders_chapter(config, stats, analysis: Sequence[Mapping[str, Any]], models_of=None) -> dict[str, Any] | None:
    """Where each study's contenders stand against its other algorithms: ranks per task, the
    Welch tests per contender, task and metric, the contenders against each other, the IQM,
    performance profiles and the probability of improvement across tasks; with the seeds and scale
    it ran at, and each contender's values against its paper's and its authors' code's.
    models_of: (algo, variant) -> the models its finished runs recorded (their manifests' `model`)."""
    sections = []
    for name, study in config["studies"].items():
        contenders = study.get("contenders")
        if not contenders:
            continue
        title = study.get("title", name)
        steps = study["epochs"] * epoch_steps_of(config, study)
        caveat = (
            f"{title}: {len(seeds_of(study))} seeds per algorithm and task, {study['epochs']} epochs of {epoch_steps_of(config, study)} "
            f"steps ({steps:,} training steps per run; the thesis's general study: {THESIS_STUDIES['general']['epochs'] * THESIS_PROTOCOL['epoch_steps']:,}). "
            "Each algorithm runs at one setting for every task (the contenders at sb3-contrib's defaults, which differ from their papers' "
            "and their authors' code's as the tables at the end of this section show; the seven at Table 3.1's), "
            "so this places defaults, not tuned algorithms; the contenders bootstrap at time limits (Stable-Baselines3's behaviour), "
            "the seven treat them as terminal (Stable Baselines 2's)."
        )
        if config["scaling"]["enabled"]:
            caveat += " This is a miniature: its runs are far too short to say which algorithm is better; it shows what the chapter holds at scale."
        files = {f["kind"]: f["file"] for f in analysis if f["study"] == name and f.get("task") is None}
        compared = by_study(stats["comparisons"], name)
        scores = by_study(stats["score_intervals"], name)
        ranks = by_study(stats["rankings"], name)
        blocks = [text(caveat, note=True)]
        if len(ranks):
            blocks.append(
                table(tables.contender_ranks(ranks, contenders), f"{title}: each contender's rank among the study's algorithms by the mean final return R.")
            )
        for metric in ("return", "discounted_return"):
            tests = tables.contender_tests(compared, metric, study["algorithms"])
            if len(tests):
                blocks.append(
                    table(
                        tests,
                        f"{title}, {METRIC_LABELS[metric]}, final epoch: each contender against each other algorithm, ▲ significantly above, ▼ below, "
                        "· no significant difference, with the p-value of Welch's two-sided t-test Holm-corrected within the family of one "
                        "contender, environment, metric and window. Every test (and the last epochs' window) is in the comparisons chapter.",
                    )
                )
        pairs = tables.contender_pairs(compared, contenders)
        if len(pairs):
            blocks.append(
                table(
                    pairs,
                    f"{title}, final epoch: the contenders against each other, Welch's two-sided t-test over the seeds, difference a − b with "
                    "its 95% interval, p Holm-corrected within the family of the study's algorithm pairs of one environment, metric and "
                    "window; ▲ a significantly above b, ▼ below, · no significant difference.",
                )
            )
        if len(scores):
            blocks.append(
                table(tables.iqm_table(scores), f"{title}: IQM of the normalized final scores, 95% stratified bootstrap interval, per library and over all.")
            )
            blocks.append(
                figure(
                    files["scores"],
                    f"{title}: IQM, median, mean and optimality gap of the normalized final scores per algorithm, with 95% stratified bootstrap "
                    "intervals, per library and over all of them.",
                )
            )
            blocks.append(table(tables.score_table(scores), f"{title}: every aggregate of the figure above as numbers.", collapsed=True))
        if "profiles" in files:
            blocks.append(
                figure(
                    files["profiles"], f"{title}: performance profiles, the fraction of runs scoring above τ (mean over tasks), 95% stratified bootstrap bands."
                )
            )
        improvement = tables.contender_improvement(by_study(stats["improvement"], name), contenders, study["algorithms"])
        if len(improvement):
            blocks.append(
                table(
                    improvement,
                    f"{title}: probability of improvement P(contender > other), that a run of the contender scores above a run of the other on the "
                    "same task, averaged over tasks, with its 95% stratified bootstrap interval (ties count half, so it is 1 − P(other > contender)).",
                )
            )
        blocks += deviation_blocks(config, contenders, study["variants"][0], models_of or {})
        sections.append(section(title, *blocks))
    if not sections:
        return None
    return chapter("contenders", "Where the contenders stand", [macro("across_method")], sections)


def per_task_figures(analysis, name: str, title: str, kind: str, caption: str) -> dict[str, Any] | None:
    """A study's analysis figures of one kind, one per task, folded; caption: what a figure shows."""
    files = [f for f in analysis if f["study"] == name and f.get("kind") == kind]
    return fold(
        f"{len(files)} figure{'' if len(files) == 1 else 's'}, one per task ({', '.join(f['task'] for f in files)})",
        *[figure(f["file"], f"{title}, {f['task']}: {caption}") for f in files],
    )


def discussed_chapter(config, timing, stats, analysis) -> dict[str, Any]:
    sections = []
    for name, study in config["studies"].items():
        title = study.get("title", name)
        bias = per_task_figures(analysis, name, title, "bias", "value-estimate bias V − J per algorithm, 95% band over seeds.")
        sections.append(section(f"Value-estimate bias: {title}", bias))
    for name, study in config["studies"].items():
        title = study.get("title", name)
        cost = per_task_figures(
            analysis, name, title, "cost", "return R against the cumulative training time, wall-clock (top) and CPU (bottom) hours, mean over seeds."
        )
        per_algorithm = tables.per_algorithm_cost(timing[name]) if len(timing[name]) else pd.DataFrame()
        sections.append(
            section(
                f"Cost: {title}",
                cost,
                table(per_algorithm, f"{title}: the cost of a run per algorithm, mean over its runs on every environment of the study.")
                if len(per_algorithm)
                else None,
            )
        )
    published = stats["published"]
    sections.append(
        section(
            "Published numbers",
            macro("published_method"),
            table(
                tables.published_display(published),
                "This run's mean undiscounted return at the epoch nearest each "
                "published number's training steps, beside it, with each source's protocol and every way the "
                "protocols differ.",
            )
            if len(published)
            else text(f"The {config['statistics']['published_study']} study runs none of the published tasks."),
        )
    )
    return chapter("discussed", "What the thesis only discussed", [], sections)


def method_chapter(config, environment_table, differing, scaled, hyperparameters, models_of=None) -> dict[str, Any]:
    contenders = {algo: study["variants"][0] for study in config["studies"].values() for algo in study.get("contenders", [])}
    return chapter(
        "method",
        "Method and setup",
        [],
        [
            section("Software", table(tables.versions(), "Library versions here and in the thesis (Section 3.1).")),
            section(
                "Environments",
                macro("environments_intro"),
                table(
                    environment_table[
                        ["environment", "id", "kwargs", "obs_dim", "act_dim", "episode_limit", "fixed_horizon", "thesis_id", "thesis_obs_dim", "thesis_act_dim"]
                    ],
                    "Table 2.1, measured: every dimension and limit read off the built environment.",
                ),
                *[
                    text(
                        f"{row.environment}: {row.obs_dim}/{row.act_dim} dimensions here, {row.thesis_obs_dim}/{row.thesis_act_dim} in "
                        f"Table 2.1 ({row.thesis_id}). {row.note or 'No explanation is recorded in the config for this difference.'}",
                        note=True,
                    )
                    for row in differing.itertuples()
                ],
            ),
            section("Protocol (Section 3.1)", macro("protocol")),
            section(
                "What is scaled down, and what a miniature can show",
                macro("scaled_intro"),
                table(scaled, "Every value that differs from the thesis's.") if len(scaled) else None,
                table(tables.updates_table(config), "Learning per run, here and at the thesis's scale.") if len(scaled) else None,
            )
            if len(scaled)
            else section("Scale", text("This run is at the thesis's scale: nothing is scaled down.")),
            section("Table 3.1 in this code base: the mapping", macro("mapping")),
            section("Where Stable Baselines 2.10 and Stable-Baselines3 differ, and what runs here", macro("differences")),
            section(
                "The contenders against their papers and their authors' code",
                *[block for algo, variant in contenders.items() for block in deviation_blocks(config, [algo], variant, models_of or {})],
            ),
            section(
                "Hyperparameters: every value the models ran with",
                macro("hyperparameters_intro"),
                table(hyperparameters, "Every hyperparameter of every algorithm and variant, read off the constructed models.")
                if hyperparameters is not None
                else text("No run has finished yet."),
            ),
        ],
    )


def render(chapters: list[dict[str, Any]], **context: Any) -> str:
    """The page of `chapters` (numbered); context: the template's other names (built, partial,
    miniature, runs; and what the macros of the chapters' blocks name)."""
    env = jinja2.Environment(loader=jinja2.PackageLoader("drlbench.report", "."), autoescape=True, undefined=jinja2.StrictUndefined)
    images = sum(1 for c in chapters for b in blocks_of(c) if b["kind"] == "figure")
    return env.get_template(TEMPLATE).render(chapters=chapters, images=images, **context)


def build_report(
    config: Mapping[str, Any],
    environments: str,
    indexes: Mapping[str, str],
    aggregates: Mapping[str, str],
    timings: Mapping[str, str],
    figures: Sequence[Mapping[str, Any]],
    manifests: Sequence[str],
    partial: bool,
    statistics: Mapping[str, str],
    analysis: Sequence[Mapping[str, Any]],
) -> str:
    """Every argument is a path or data the pipeline produced (indexes, aggregates, timings:
    {study: path}); figures: products.Figure data with
    their `file`; statistics: table name -> path (the statistics rule's outputs); analysis: the
    analysis figures as {study, task (None across tasks), kind, file}."""
    studies = list(config["studies"])
    index = {name: outputs.read_table(indexes[name]) for name in studies}
    aggregate = {name: outputs.read_table(aggregates[name]) for name in studies}
    timing = {name: outputs.read_table(timings[name]) for name in studies}
    stats = {name: outputs.read_table(path) for name, path in statistics.items()}
    loaded = [read_manifest(path) for path in manifests]
    all_index = pd.concat(index.values(), ignore_index=True)
    environment_table = outputs.read_table(environments)
    differing = environment_table[
        (environment_table["obs_dim"] != environment_table["thesis_obs_dim"]) | (environment_table["act_dim"] != environment_table["thesis_act_dim"])
    ]
    hyperparameters = tables.hyperparameter_table({m["key"]: m for m in loaded}, all_index) if loaded else None
    by_key = {m["key"]: m["model"] for m in loaded}
    models_of: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for algo, variant, run in all_index[["algo", "variant", "run"]].drop_duplicates().itertuples(index=False):
        if run in by_key:
            models_of.setdefault((algo, variant), []).append(by_key[run])
    chapters = numbered(
        [
            chapter
            for chapter in (
                summary_chapter(config, aggregate, stats),
                *[study_chapter(name, config, index[name], aggregate[name], timing[name], by_study(stats["comparisons"], name), figures) for name in studies],
                claims_chapter(stats["claims"], config),
                comparisons_chapter(config, stats["comparisons"]),
                across_chapter(config, stats, analysis),
                contenders_chapter(config, stats, analysis, models_of),
                discussed_chapter(config, timing, stats, analysis),
                method_chapter(config, environment_table, differing, tables.scaling_rows(config, models_of), hyperparameters, models_of),
            )
            if chapter is not None
        ]
    )
    miniature = tables.miniature_text(config)
    stack = software_versions()  # what is installed, as the versions table reads it
    return render(
        chapters,
        built=f"{datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC",
        partial=partial,
        miniature=miniature,
        runs={
            "asked": len(all_index),
            "distinct": all_index["run"].nunique(),
            "finished": int(all_index.groupby("run")["finished"].all().sum()),
        },  # finished for every study
        protocol=tables.protocol_used(loaded),
        policy_types=tables.policy_type_rows(config),
        thesis_protocol=THESIS_PROTOCOL,
        statistics=config["statistics"],
        later_epochs=", ".join(f"{last_k_of(config, study)} of {study['epochs']} epochs ({name})" for name, study in config["studies"].items()),
        most_seeds=MOST_SEEDS,
        mapping=[(what, stack_text(text, stack)) for what, text in MAPPING],
        differences=DIFFERENCES,
        known_differences=[(what, stack_text(text, stack)) for what, text in KNOWN_DIFFERENCES],
        stack=stack,
    )
