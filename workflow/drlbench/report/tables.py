"""The report's tables and captions, from the pipeline's tables and the config (no HTML here)."""

from __future__ import annotations

import inspect
import json
import re
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from drlbench._moved import real_path
from drlbench.analysis.comparisons import arm_names
from drlbench.plan.claims import TESTED, VERDICTS
from drlbench.plan.config import deep_merge, epoch_steps_of, resolve_algorithm, seeds_of, spans
from drlbench.plan.registry import POLICY_TYPES, policy_type, policy_type_name
from drlbench.plan.software import versions as software_versions
from drlbench.plan.thesis import THESIS_ALGORITHMS, THESIS_PROTOCOL, THESIS_STUDIES, THESIS_VERSIONS
from drlbench.protocol.algorithm_classes import algorithm_class, constructor_parameters, hyperparameter, policy_of
from drlbench.report.labels import METRIC_LABELS, arm_rank
from drlbench.report.reference import CONTENDER_DEVIATIONS, CONTENDER_SOURCES, NOT_READ, stack_text
from drlbench.stats.hypothesis import MOST_SEEDS


def versions() -> pd.DataFrame:
    thesis = {
        "python": THESIS_VERSIONS["python"],
        "pybullet": THESIS_VERSIONS["pybullet"],
        "dm-control": THESIS_VERSIONS["dm-control"],
        "stable-baselines3": "(Stable Baselines 2.10.0)",
    }
    rows = [{"package": package, "version": version} for package, version in software_versions().items()]
    rows += [{"package": p, "version": "(not used)"} for p in ("stable-baselines", "tensorflow-gpu", "gym")]
    for row in rows:
        row["thesis"] = thesis.get(row["package"], THESIS_VERSIONS.get(row["package"], ""))
    return pd.DataFrame(rows)


def show(value: Any) -> str:
    return value if isinstance(value, str) else json.dumps(value)


def _leaves(tree: Mapping[str, Any], prefix: tuple[str, ...] = ()):
    for key, value in tree.items():
        if isinstance(value, Mapping) and key != "net_arch":
            yield from _leaves(value, prefix + (key,))
        else:
            yield prefix + (key,), value


def _get(tree: Mapping[str, Any], path: Sequence[str]) -> Any:
    for key in path:
        if not isinstance(tree, Mapping) or key not in tree:
            return "(class default)"
        tree = tree[key]
    return tree


def _networks(config: Mapping[str, Any], algo: str, variant: str, models: Sequence[Mapping[str, Any]]) -> str:
    """The networks an algorithm runs with: its runs' models' (policy.net_arch), else its resolved entry's, else the class's default."""
    recorded = sorted({show(m["policy.net_arch"]) for m in models if "policy.net_arch" in m})
    if recorded:
        return f"the networks its runs' models recorded, net_arch {' and '.join(recorded)}"
    found, value = _lookup(resolve_algorithm(config, algo, variant), ("hyperparameters", "policy_kwargs", "net_arch"))
    return f"its entry's networks, net_arch {show(value)}" if found else "the class's default networks"


def _unscaled_rows(config: Mapping[str, Any], models_of: Mapping[tuple[str, str], Sequence[Mapping[str, Any]]]) -> list[dict[str, str]]:
    """Each studied algorithm with no scaling overrides, its own or by scale_like: it runs at its entry's values beside scaled ones."""
    rows, overrides, studied = [], config["scaling"].get("algorithms", {}), {}
    for study in config["studies"].values():
        for algo in study["algorithms"]:
            studied.setdefault(algo, study["variants"][0])
    for algo, variant in studied.items():
        if config["algorithms"][algo].get("scale_like", algo) in overrides:
            continue
        rows.append(
            {
                "what": f"{algo} (no scaling.algorithms.{algo}, no scale_like)",
                "thesis": "as here" if algo in THESIS_ALGORITHMS else "(not in the thesis)",
                "here": f"runs unscaled, with {_networks(config, algo, variant, models_of.get((algo, variant), ()))}",
            }
        )
    return rows


def _warmup_rows(config: Mapping[str, Any]) -> list[dict[str, str]]:
    """CrossQ's batch renormalization warm-up where a study's runs do not reach it. Its layers use
    each batch's statistics alone for their first renorm_warmup_steps training-mode passes: the
    critics make one per gradient step (the joint pass), the actor one per policy_delay."""
    thesis_config = deep_merge(config, {"scaling": {"enabled": False}})
    rows = []
    for name, study in config["studies"].items():
        thesis = THESIS_STUDIES.get(name, THESIS_STUDIES[THESIS_DEFAULT_STUDY])
        for algo in study["algorithms"]:
            entry = resolve_algorithm(config, algo, study["variants"][0])
            if policy_type_name(entry) != "crossq":
                continue
            found, warmup = _lookup(entry, _entry_path("policy.renorm_warmup_steps"))
            warmup = warmup if found else _signature_default(entry, "policy.renorm_warmup_steps")
            kwargs = entry["hyperparameters"].get("policy_kwargs", {})
            if warmup is None or kwargs.get("batch_norm", True) is False:
                continue
            here = gradient_steps(entry, study["epochs"] * epoch_steps_of(config, study))
            if here > warmup:
                continue
            at_scale = gradient_steps(resolve_algorithm(thesis_config, algo, study["variants"][0]), thesis["epochs"] * thesis["epoch_steps"])
            delay = hyperparameter(entry, "policy_delay")
            rows.append(
                {
                    "what": f"{algo}: batch renormalization warm-up (policy_kwargs.renorm_warmup_steps), studies.{name}",
                    "thesis": f"{warmup:,} training-mode passes: the critics' after {warmup:,} gradient steps, the actor's (1 per policy_delay "
                    f"{delay}) after {warmup * delay:,}; a run at the thesis's scale makes {at_scale:,}",
                    "here": f"never reached: {here:,} gradient steps per run, so its batch renormalization normalizes by each batch's "
                    "statistics alone (plain batch normalization) for the whole run",
                }
            )
    return rows


def scaling_rows(config: Mapping[str, Any], models_of: Mapping[tuple[str, str], Sequence[Mapping[str, Any]]] | None = None) -> pd.DataFrame:
    """Every value that differs from the thesis's: protocol, study sizes, scaled hyperparameters;
    with scaling enabled, each studied algorithm that runs unscaled (with its networks: its runs'
    models', models_of: (algo, variant) -> their manifests' `model`, else its entry's) and what
    its runs cannot reach (CrossQ's batch renormalization warm-up)."""
    rows = []
    if config["protocol"]["eval_steps"] != THESIS_PROTOCOL["eval_steps"]:
        rows.append({"what": "protocol.eval_steps", "thesis": THESIS_PROTOCOL["eval_steps"], "here": config["protocol"]["eval_steps"]})
    for name, study in config["studies"].items():
        thesis = THESIS_STUDIES.get(name)
        if thesis is None:
            continue
        here = {"epochs": study["epochs"], "epoch_steps": epoch_steps_of(config, study), "seeds": len(seeds_of(study))}
        rows += [{"what": f"studies.{name}.{key}", "thesis": thesis[key], "here": here[key]} for key in here if here[key] != thesis[key]]
        for key in ("environments", "algorithms"):  # what the miniature cut
            if list(study[key]) != list(thesis[key]):
                left_out = [item for item in thesis[key] if item not in study[key]]
                rows.append(
                    {
                        "what": f"studies.{name}.{key}",
                        "thesis": ", ".join(thesis[key]),
                        "here": ", ".join(study[key]) + (f" (left out: {', '.join(left_out)})" if left_out else ""),
                    }
                )
    if config["scaling"]["enabled"]:
        for field, base_of in (("algorithms", lambda n: config["algorithms"][n]), ("variants", lambda n: deep_merge({}, config["variants"][n]))):
            for name, override in config["scaling"].get(field, {}).items():
                for path, value in _leaves(override):
                    thesis = _get(base_of(name), path)
                    if thesis != value:
                        rows.append({"what": f"{name}.{'.'.join(path)}", "thesis": show(thesis), "here": show(value)})
        for name, algorithm in config["algorithms"].items():  # an entry scaled as another (scale_like), set against its own values
            like = algorithm.get("scale_like")
            for path, value in _leaves(config["scaling"].get("algorithms", {}).get(like, {}) if like else {}):
                if _get(algorithm, path) != value:
                    rows.append({"what": f"{name}.{'.'.join(path)} (scale_like: {like})", "thesis": show(_get(algorithm, path)), "here": show(value)})
        rows += _unscaled_rows(config, models_of or {})
    rows += _warmup_rows(config)
    return pd.DataFrame(rows, columns=["what", "thesis", "here"]).astype(str)


#: The thesis's size of a study it does not have (the port study, a preset's): its general study's.
THESIS_DEFAULT_STUDY = "general"


def study_scale(config: Mapping[str, Any], name: str) -> dict[str, Any]:
    """A study's size here and in the thesis: training steps per run, seeds, the evaluation
    budget, whether hyperparameters are scaled (`scaling.enabled`), and `thesis_scale`: all equal
    to the thesis's (a study the thesis does not have is set against its general study)."""
    study, thesis = config["studies"][name], THESIS_STUDIES.get(name, THESIS_STUDIES[THESIS_DEFAULT_STUDY])
    size = {
        "steps": study["epochs"] * epoch_steps_of(config, study),
        "thesis_steps": thesis["epochs"] * thesis["epoch_steps"],
        "seeds": len(seeds_of(study)),
        "thesis_seeds": thesis["seeds"],
        "eval_steps": config["protocol"]["eval_steps"],
        "scaled_hyperparameters": bool(config["scaling"]["enabled"]),
    }
    size["thesis_scale"] = (
        size["steps"] == size["thesis_steps"]
        and size["seeds"] >= size["thesis_seeds"]
        and size["eval_steps"] == THESIS_PROTOCOL["eval_steps"]
        and not size["scaled_hyperparameters"]
    )
    return size


def miniature_text(config: Mapping[str, Any]) -> str | None:
    """One sentence on how a configuration's studies fall short of the thesis's scale, or None
    where every study is at it: 'Each run trains 512 to 896 steps (the thesis's: 3,276,800 and
    5,734,400), over 2 seeds (25), ...'. A contenders study is left out: its chapter states its
    own seeds and scale (the thesis configuration runs it at 10 seeds)."""
    sizes = [study_scale(config, name) for name, study in config["studies"].items() if not study.get("contenders")]
    if all(size["thesis_scale"] for size in sizes):
        return None

    def span(values) -> str:
        values = sorted(set(values))
        return f"{values[0]:,}" if len(values) == 1 else f"{values[0]:,} to {values[-1]:,}"

    def listed(values) -> str:
        values = sorted(set(values))
        return " and ".join(f"{v:,}" for v in values)

    parts = [
        f"Each run trains {span(s['steps'] for s in sizes)} steps (the thesis's: {listed(s['thesis_steps'] for s in sizes)})",
        f"over {span(s['seeds'] for s in sizes)} seeds (the thesis's: {listed(s['thesis_seeds'] for s in sizes)})",
    ]
    if config["protocol"]["eval_steps"] != THESIS_PROTOCOL["eval_steps"]:
        parts.append(f"each evaluation over {config['protocol']['eval_steps']:,} steps (the thesis's: {THESIS_PROTOCOL['eval_steps']:,})")
    if config["scaling"]["enabled"]:
        parts.append("with hyperparameters scaled down")
    return ", ".join(parts) + "."


#: What a verdict reached below the thesis's scale is called: it says what this run shows.
AT_THIS_SCALE = "at this scale"


def scaled_verdict(verdict: str, thesis_scale: bool) -> str:
    """'contradicted at this scale' for a tested verdict reached below the thesis's scale."""
    return verdict if thesis_scale or verdict not in TESTED else f"{verdict} {AT_THIS_SCALE}"


def gradient_steps(algorithm: Mapping[str, Any], total_steps: int) -> int:
    """An off-policy run's gradient steps in `total_steps`: one update of gradient_steps every train_freq steps after learning_starts."""
    learning = max(0, total_steps - hyperparameter(algorithm, "learning_starts"))
    return learning // hyperparameter(algorithm, "train_freq") * hyperparameter(algorithm, "gradient_steps")


def updates(algorithm: Mapping[str, Any], total_steps: int) -> str:
    """How much learning a run of `total_steps` gets: on-policy updates, or off-policy gradient steps."""
    if policy_type(algorithm).on_policy:
        return f"{total_steps // (hyperparameter(algorithm, 'n_steps') * algorithm['n_envs'])} updates"
    return f"{gradient_steps(algorithm, total_steps):,} gradient steps"


def updates_table(config: Mapping[str, Any]) -> pd.DataFrame:
    """Per study and algorithm: the learning one run gets here and at the thesis's scale."""
    thesis_config = deep_merge(config, {"scaling": {"enabled": False}})
    rows = []
    for name, study in config["studies"].items():
        here_steps = study["epochs"] * epoch_steps_of(config, study)
        thesis = THESIS_STUDIES.get(name)
        for algo in study["algorithms"]:
            variant = study["variants"][0]
            row = {"study": name, "algorithm": algo, "here": updates(resolve_algorithm(config, algo, variant), here_steps)}
            if thesis:
                row["thesis"] = updates(resolve_algorithm(thesis_config, algo, variant), thesis["epochs"] * thesis["epoch_steps"])
            rows.append(row)
    return pd.DataFrame(rows)


def hyperparameter_table(manifests: Mapping[str, Mapping[str, Any]], indexes: pd.DataFrame) -> pd.DataFrame:
    """Rows: every hyperparameter; columns: algo (variant); cells: the values the models ran
    with. A value that depends on the environment (e.g. SAC's target entropy, -dim(A)) is shown
    per environment. manifests: run key -> manifest; indexes: the studies' indexes. Columns are
    named as every table names an arm (arm_names)."""
    cells: dict[str, dict[str, dict[str, str]]] = {}  # column -> name -> environment -> value
    arms = arm_names(indexes)
    pairs = indexes[indexes["run"].isin(set(manifests))][["library", "task", "algo", "variant", "run"]].drop_duplicates()
    for row in pairs.itertuples(index=False):
        manifest = manifests[row.run]
        identity = manifest["identity"]
        values = dict(manifest["model"]) | {
            "class": real_path(identity["algorithm"]["class"]),  # the identity spells a moved class's old path
            "n_envs (training)": identity["algorithm"]["n_envs"],
            "observation normalization": identity["algorithm"]["normalize"],
            "time limits": identity["algorithm"]["time_limits"],
            "torch threads": identity["threads"],
        }
        column = cells.setdefault(arms[(row.algo, row.variant)], {})
        for name, value in values.items():
            column.setdefault(name, {})[f"{row.library}/{row.task}"] = show(value)

    def cell(by_environment: Mapping[str, str] | None) -> str:
        if not by_environment:
            return "–"
        distinct = set(by_environment.values())
        if len(distinct) == 1:
            return distinct.pop()
        return "; ".join(f"{env}: {value}" for env, value in by_environment.items())

    names = sorted({name for column in cells.values() for name in column})
    return pd.DataFrame({"hyperparameter": names} | {col: [cell(vals.get(n)) for n in names] for col, vals in cells.items()})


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


def cell(mean: float, low: float, high: float, n: int, epoch: int | None = None) -> str:
    """'mean ± half-width of the 95% CI (n=..., epoch ...)'."""
    return f"{mean:.2f} ± {(high - low) / 2:.2f} (n={n}" + (f", epoch {epoch})" if epoch is not None else ")")


def best_table(aggregate: pd.DataFrame, comparisons: pd.DataFrame, metric: str = "return") -> pd.DataFrame:
    """Per environment: the arm with the highest mean `metric` at the environment's final epoch,
    its mean ± 95% CI, and the arms whose Holm-corrected Welch test against it (final epoch) is not
    significant, i.e. that these seeds cannot tell from the best."""
    if aggregate.empty:
        return pd.DataFrame(columns=["environment", "epoch", "best", f"{metric}: mean ± 95% CI", "not distinguishable from the best"])
    names = arm_names(aggregate)
    data = aggregate[aggregate["metric"] == metric]
    final = data[data["epoch"] == data.groupby(["library", "task"])["epoch"].transform("max")]
    rows = []
    for (library, task), group in final.groupby(["library", "task"], sort=False):
        best = group.loc[group["mean"].idxmax()] if group["mean"].notna().any() else group.iloc[0]
        name = names[(best["algo"], best["variant"])]
        tested = comparisons[
            (comparisons["library"] == library)
            & (comparisons["task"] == task)
            & (comparisons["metric"] == metric)
            & (comparisons["window"] == "final")
            & ((comparisons["a"] == name) | (comparisons["b"] == name))
        ]
        ties = [b if a == name else a for a, b in zip(tested.loc[~tested["significant"], "a"], tested.loc[~tested["significant"], "b"])]
        rows.append(
            {
                "environment": f"{library}/{task}",
                "epoch": int(best["epoch"]),
                "best": name,
                f"{metric}: mean ± 95% CI": cell(best["mean"], best["ci_low"], best["ci_high"], int(best["n"])),
                "not distinguishable from the best": ", ".join(ties) if ties else ("none" if len(tested) else "not tested"),
            }
        )
    return pd.DataFrame(rows)


def verdict_counts(claims: pd.DataFrame, config: Mapping[str, Any]) -> pd.DataFrame:
    """Claims per verdict, per thesis section and in all; a tested verdict's column says 'at
    this scale' where any claim's study runs below the thesis's scale."""
    counts = claims.groupby(["section", "verdict"]).size().unstack(fill_value=0)
    counts = counts.reindex(columns=list(VERDICTS), fill_value=0)
    thesis_scale = all(study_scale(config, name)["thesis_scale"] for name in set(claims["study"]) if name in config["studies"])
    counts = counts.rename(columns={v: scaled_verdict(v, thesis_scale) for v in VERDICTS})
    counts.loc["all"] = counts.sum()
    counts["claims"] = counts.sum(axis=1)
    counts.columns.name = None
    return counts.reset_index().rename(columns={"section": "thesis section"})


def number(value: float, digits: int = 3) -> str:
    if value is None or (isinstance(value, float) and np.isnan(value)):
        return "–"
    return f"{value:.{digits}g}"


def seeds(value: float) -> str:
    """Seeds needed: inf is more than statistics.seeds_needed searches."""
    return f"> {MOST_SEEDS}" if value == np.inf else number(value, 6)


def plain(quote: str) -> str:
    """A quote of the thesis's text without its markup: *emphasis* and $math$ as plain words."""
    quote = re.sub(r"\$\s*([^$]+?)\s*\$", r"\1", quote)
    return " ".join(re.sub(r"\*([^*]+)\*", r"\1", quote).split())


def claims_table(claims: pd.DataFrame, config: Mapping[str, Any]) -> pd.DataFrame:
    """Every claim with its reading, test and verdict, for the report; a verdict reached below
    the thesis's scale says so ('contradicted at this scale')."""
    thesis_scale = {name: study_scale(config, name)["thesis_scale"] for name in config["studies"]}

    def comparison(row) -> str:
        versus = f" than {row['versus']}" if row["versus"] else ""
        variant = f" ({row['variant']})" if isinstance(row["variant"], str) else ""
        return f"{row['algorithm']}{variant} {row['claim'].replace('_', ' ')}{versus}"

    return pd.DataFrame(
        {
            "claim": claims["id"],
            "where": [f"§{s}" + (f", Fig. {f}" if isinstance(f, str) else "") for s, f in zip(claims["section"], claims["figure"])],
            "the thesis": claims["quote"].map(plain),
            "environment": claims["environment"] + " (" + claims["study"] + ")",
            "metric": claims["metric"].map(lambda m: METRIC_LABELS[m].split(" (")[0]),
            "comparison": [comparison(row) for _, row in claims.iterrows()],
            "epochs": claims["window"].fillna("–"),
            "verdict": [scaled_verdict(v, thesis_scale.get(study, True)) for v, study in zip(claims["verdict"], claims["study"])],
            "n": claims["n"].map(lambda n: "–" if pd.isna(n) else str(int(n))),
            "difference": claims["difference"].map(lambda v: number(v, 3)),
            "p": claims["p"].map(number),
            "p (Holm)": claims["p_holm"].map(number),
            "seeds needed": claims["seeds_needed"].map(seeds),
            "test, Holm family": [
                f"{t.split(',')[0]}; {f}" if isinstance(t, str) else (r or "") for t, f, r in zip(claims["test"], claims["family"], claims["reason"])
            ],
        }
    )


def comparison_table(comparisons: pd.DataFrame) -> pd.DataFrame:
    """The comparisons of one study for the report: one row per test."""
    c = comparisons
    return pd.DataFrame(
        {
            "environment": c["library"] + "/" + c["task"],
            "metric": c["metric"].map(lambda m: METRIC_LABELS[m].split(" (")[0]),
            "window": c["window"] + " (epochs " + c["epochs"] + ")",
            "a": c["a"],
            "b": c["b"],
            "mean a": c["mean_a"].map(lambda v: number(v, 4)),
            "mean b": c["mean_b"].map(lambda v: number(v, 4)),
            "a − b [95% CI]": [f"{number(d, 3)} [{number(lo, 3)}, {number(hi, 3)}]" for d, lo, hi in zip(c["difference"], c["ci_low"], c["ci_high"])],
            "n": c["n_a"].astype(str) + " / " + c["n_b"].astype(str),
            "t": c["t"].map(number),
            "df": c["df"].map(number),
            "p": c["p"].map(number),
            "p (Holm)": c["p_holm"].map(number),
            "family size": c["family_size"],
            "significant": np.where(c["significant"], "yes", "no"),
            "effect size d": c["effect_size"].map(number),
            "seeds needed": c["seeds_needed"].map(seeds),
        }
    )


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


def score_table(score_intervals: pd.DataFrame) -> pd.DataFrame:
    """Rows: scope and arm; columns: each aggregate as 'value [low, high]'."""
    frame = score_intervals.assign(
        text=[f"{number(v)} [{number(lo)}, {number(hi)}]" for v, lo, hi in zip(score_intervals["value"], score_intervals["low"], score_intervals["high"])]
    )
    table = frame.pivot_table(index=["scope", "arm", "tasks", "runs"], columns="statistic", values="text", aggfunc="first", sort=False)
    table.columns.name = None
    return table.reset_index()


def improvement_table(improvement: pd.DataFrame) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "scope": improvement["scope"],
            "X": improvement["x"],
            "Y": improvement["y"],
            "P(X > Y) [95% CI]": [
                f"{number(p)} [{number(lo)}, {number(hi)}]" for p, lo, hi in zip(improvement["probability"], improvement["low"], improvement["high"])
            ],
            "tasks": improvement["tasks"],
        }
    )


def reference_score_table(config: Mapping[str, Any]) -> pd.DataFrame:
    studied = {env for study in config["studies"].values() for env in study["environments"]}
    return pd.DataFrame(
        [
            {"environment": env, "score 1 (R1)": entry["score"], "source": entry["source"]}
            for env, entry in config["statistics"]["reference_scores"].items()
            if env in studied
        ]
    )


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


def _used(values: Sequence[Any]) -> str:
    """Distinct recorded values, in order: '1000' or '1000 and 2000'."""
    distinct = sorted(set(values), key=str)
    return " and ".join(map(str, distinct)) if distinct else "(no finished run)"


def protocol_used(manifests: Sequence[Mapping[str, Any]]) -> dict[str, str]:
    """The protocol's numbers as the runs recorded them in their manifests (identity.evaluation,
    execution), not as the config says today: the method text states what the runs did.

    Keys: eval_steps, eval_envs, and sac_entropy, a sentence per estimate the SAC runs used
    (none where no SAC run finished)."""
    evaluation = [m["identity"]["evaluation"] for m in manifests]
    sac = [e for e in evaluation if "sac_entropy" in e]
    sentences = []
    if any(e["sac_entropy"] == "gaussian" for e in sac):
        sentences.append(
            "for SAC, the entropy of its Gaussian before the tanh, in closed form (protocol.sac_entropy: gaussian; "
            "the entropy Stable Baselines 2's SAC policy exposes)"
        )
    squashed = [e for e in sac if e["sac_entropy"] == "squashed"]
    if squashed:
        sentences.append(
            "for SAC, the entropy of its tanh-squashed Gaussian, a Monte-Carlo estimate of -E[log pi] with "
            f"{_used([e['entropy_samples'] for e in squashed])} fixed samples per state from seed "
            f"{_used([e['entropy_seed'] for e in squashed])}, in the [-1, 1] action scale (protocol.sac_entropy: squashed)"
        )
    return {
        "eval_steps": _used([e["eval_steps"] for e in evaluation]),
        "eval_envs": _used([m["execution"]["eval_envs"] for m in manifests]),
        "sac_entropy": "; ".join(sentences) if sentences else "no SAC run has finished",
    }


def contender_ranks(rankings: pd.DataFrame, contenders: Sequence[str]) -> pd.DataFrame:
    """Per contender (rows): its rank on each environment among the study's algorithms by the mean
    final return (1 = highest, ties share the mean rank), written 'r of N', and its mean ranks."""
    rankings = rankings.dropna(axis=1, how="all")  # the rankings table has every study's environments
    arms = len(rankings)
    rows = rankings[rankings["arm"].isin(contenders)].drop(columns="study").rename(columns={"arm": "contender"})
    for column in rows.columns[1:]:
        rows[column] = [f"{number(r)} of {arms}" if not column.startswith("mean rank") else number(r) for r in rows[column]]
    return rows.reset_index(drop=True)


def contender_tests(comparisons: pd.DataFrame, metric: str, order: Sequence[str], window: str = "final") -> pd.DataFrame:
    """Per contender and environment (rows), against each other algorithm (columns, in `order`,
    the study's): ▲ above it, ▼ below, · no significant difference, with the Holm-corrected p-value
    of Welch's test (family: one contender, environment, metric and window)."""
    c = comparisons[(comparisons["kind"] == "contender") & (comparisons["metric"] == metric) & (comparisons["window"] == window)]
    cells: dict[tuple[str, str], dict[str, str]] = {}
    for row in c.itertuples(index=False):
        symbol = ("▲" if row.difference > 0 else "▼") if row.significant else "·"
        cells.setdefault((row.a, f"{row.library}/{row.task}"), {})[row.b] = f"{symbol} {number(row.p_holm)}"
    rank = arm_rank(order)
    others = sorted(set(c["b"]), key=rank)
    rows = sorted(cells.items(), key=lambda item: rank(item[0][0]))  # stable: environments as compared
    return pd.DataFrame([{"contender": a, "environment": env} | {b: found.get(b, "") for b in others} for (a, env), found in rows])


def contender_improvement(improvement: pd.DataFrame, contenders: Sequence[str], order: Sequence[str]) -> pd.DataFrame:
    """P(contender > other) per scope against every non-contender (rows by scope, then contender
    and other in `order`, the study's), from the improvement table's pairs in either order: with
    ties counted half, P(Y > X) = 1 - P(X > Y), and so is every bootstrap resample's, which turns
    the interval [low, high] into [1 - high, 1 - low]."""
    rows = []
    for row in improvement.itertuples(index=False):
        if (row.x in contenders) == (row.y in contenders):
            continue
        flip = row.y in contenders
        p, low, high = (1 - row.probability, 1 - row.high, 1 - row.low) if flip else (row.probability, row.low, row.high)
        rows.append(
            {
                "scope": row.scope,
                "contender": row.y if flip else row.x,
                "against": row.x if flip else row.y,
                "P(contender > against) [95% CI]": f"{number(p)} [{number(low)}, {number(high)}]",
                "tasks": row.tasks,
            }
        )
    rank, scopes = arm_rank(order), list(dict.fromkeys(row["scope"] for row in rows))
    rows.sort(key=lambda row: (scopes.index(row["scope"]), rank(row["contender"]), rank(row["against"])))
    return pd.DataFrame(rows, columns=["scope", "contender", "against", "P(contender > against) [95% CI]", "tasks"])


def contender_pairs(comparisons: pd.DataFrame, contenders: Sequence[str], window: str = "final") -> pd.DataFrame:
    """The contenders against each other (the study's algorithm pairs, kind 'algorithms', both
    arms contenders), per environment, for R and J: means, difference with Welch's 95% interval,
    the Holm-corrected p (family: the study's algorithm pairs of one environment, metric and
    window) and ▲ a above b, ▼ below, · no significant difference."""
    c = comparisons[
        (comparisons["kind"] == "algorithms")
        & comparisons["a"].isin(contenders)
        & comparisons["b"].isin(contenders)
        & comparisons["metric"].isin(["return", "discounted_return"])
        & (comparisons["window"] == window)
    ]
    table = comparison_table(c)
    table["a against b"] = [("▲" if d > 0 else "▼") if sig else "·" for d, sig in zip(c["difference"], c["significant"])]
    columns = ["environment", "metric", "a", "b", "mean a", "mean b", "a − b [95% CI]", "n", "p (Holm)", "a against b"]
    return table[columns].reset_index(drop=True)


def _lookup(tree: Any, path: Sequence[str]) -> tuple[bool, Any]:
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


def _entry_path(model: str | None) -> tuple[str, ...] | None:
    """Where a manifest's model key (resolved_hyperparameters) is set in a config entry: policy.NAME
    in policy_kwargs, NAME among the hyperparameters; None for the optimizers' keys."""
    if model is None or model.count(".") > 1:
        return None
    prefix, _, name = model.rpartition(".")
    if prefix == "policy":
        return ("hyperparameters", "policy_kwargs", name)
    return None if prefix else ("hyperparameters", model)


def _signature_default(entry: Mapping[str, Any], model: str | None) -> Any:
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
    (drlbench.report.reference.CONTENDER_DEVIATIONS, by class), None for a class without one.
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
        path = deviation.entry or _entry_path(deviation.model)
        found, value = _lookup(entry, path) if path else (False, None)
        recorded = [_part(m[deviation.model], deviation.part) for m in models if deviation.model in m]
        if recorded:
            here, read = " and ".join(sorted({show(v) for v in recorded})), "the runs' models"
        elif found:
            here, read = show(_part(value, deviation.part)), "the config"
        elif (default := _signature_default(entry, deviation.model)) is not None:
            here, read = show(_part(default, deviation.part)), "the class's signature"
        else:
            here, read = "the class's default (the report reads it off a finished run's model)", "no finished run yet"
        was_found, was = _lookup(unscaled, path) if path else (False, None)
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
    for algo in dict.fromkeys(algo for study in config["studies"].values() for algo in study.get("contenders", [])):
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


def iqm_table(score_intervals: pd.DataFrame) -> pd.DataFrame:
    """The IQM of the normalized final scores per arm (rows, highest first in the last scope)
    and scope (columns), as 'value [low, high]' (95% stratified bootstrap)."""
    iqm = score_intervals[score_intervals["statistic"] == "IQM"]
    last = iqm[iqm["scope"] == iqm["scope"].iloc[-1]].sort_values("value", ascending=False, kind="stable") if len(iqm) else iqm
    text = iqm.assign(cell=[f"{number(v)} [{number(lo)}, {number(hi)}]" for v, lo, hi in zip(iqm["value"], iqm["low"], iqm["high"])])
    table = text.pivot_table(index="arm", columns="scope", values="cell", aggfunc="first", sort=False).reindex(list(last["arm"]))
    table.columns.name = None
    return table.reset_index().rename(columns={"arm": "algorithm"})


def policy_type_rows(config: Mapping[str, Any]) -> list[tuple[str, str, Any]]:
    """(policy type, the studied algorithms of that type, its POLICY_TYPES entry), for the
    method text: each fact stated once, in the registry."""
    studied = dict.fromkeys(algo for study in config["studies"].values() for algo in study["algorithms"])
    by_type: dict[str, list[str]] = {}
    for algo in studied:
        by_type.setdefault(policy_type_name(config["algorithms"][algo]), []).append(algo)
    return [(name, ", ".join(by_type[name]), entry) for name, entry in POLICY_TYPES.items() if name in by_type]
