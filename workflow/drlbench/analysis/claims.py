"""The thesis's comparative claims (workflow/resources/thesis_claims.yaml, schema
workflow/schemas/claims.schema.yaml) evaluated on the results at hand.

Each claim becomes one or more directed tests, "A above B" on a metric over an epoch window:
Welch's two-sided t-test over the per-seed values (or, for over- and underestimation, the
one-sample t-test of the per-seed V - J). Holm's correction runs over a family per thesis section:
every test of every claim of that section that can be evaluated here. A claim is *confirmed* where each of its tests is significant (corrected p
< alpha) in the claimed direction (an intersection-union test: all must hold), *contradicted*
where any is significant the other way, and otherwise *not significant* at these seeds. Its seeds
needed are the most that any of its tests needs for power `hypothesis.power` at level alpha / m
(m tests in its family: Holm's strictest step, so the answer is conclusive whatever the ranks).

A claim is *not run here* where this configuration's study does not run its environment or
algorithms or has no runs of them, and *not reached yet* where its window lies (wholly or partly)
beyond the last epoch that every one of its arms has reached (partial results); neither takes
part in its section's family. In partial mode 'final' and 'last_k' read the last epoch reached."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from drlbench.analysis.comparisons import ARM, ENV, Summary, arm_summaries, arm_table, means_by_window, welch_columns
from drlbench.plan.config import last_k_epochs, last_k_of, variants_of
from drlbench.plan.thesis import THESIS_STUDIES
from drlbench.plan.thesis_claims import ARMS
from drlbench.stats import hypothesis

CLAIM_COLUMNS = [
    "id",
    "section",
    "figure",
    "quote",
    "study",
    "environment",
    "metric",
    "claim",
    "algorithm",
    "versus",
    "variant",
    "note",
    "epochs",
    "window",
    "test",
    "tests",
    "family",
    "n",
    "difference",
    "p",
    "p_holm",
    "verdict",
    "seeds_needed",
    "reason",
]


def claim_epochs(claim: Mapping[str, Any], epochs: int, last_epoch: int, last_k: int) -> list[int]:
    """The study epochs a claim reads: 'final' the last epoch reached (`last_epoch`), 'last_k'
    the last k up to it (never epoch 0), {from, to} the thesis's epochs of that study as an
    interval of training mapped onto this study's `epochs`.

    Of E_T thesis epochs, epoch k stands for the training interval ((k-1)/E_T, k/E_T], so the
    window {from: a, to: b} is ((a-1)/E_T, b/E_T]; the study epochs read are those of the E whose
    interval ((j-1)/E, j/E] overlaps it: floor((a-1)·E/E_T) + 1 to ceil(b·E/E_T) (at least the
    first), within 1..E, in integer arithmetic. Thesis epochs 81-100 of 100 are epochs 9-10 of
    10 and epoch 5 of 5; 1-70 of 350 are epochs 1-4 of 18."""
    window = claim["epochs"]
    if window == "final":
        return [last_epoch]
    if window == "last_k":
        return last_k_epochs(last_epoch, last_k)

    thesis = THESIS_STUDIES[claim["study"]]["epochs"]
    first = min(epochs, (window["from"] - 1) * epochs // thesis + 1)
    last = min(epochs, max(first, -(-window["to"] * epochs // thesis)))  # -(-x // y): the ceiling
    return list(range(first, last + 1))


def directed_tests(claim: Mapping[str, Any], study: Mapping[str, Any]) -> list[tuple[tuple[str, str], tuple[str, str] | None]]:
    """(higher arm, lower arm) per test the claim makes, arms as (algo, variant); lower None for
    a one-sample test (V - J above 0 for overestimates; below for underestimates: swapped)."""
    env, algo, kind = claim["environment"], claim["algorithm"], claim["claim"]

    def arm(name: str) -> tuple[str, str]:
        return name, claim.get("variant") or variants_of(study, env, name)[0]

    if kind in ARMS:
        high, low = ARMS[kind]
        return [((algo, high), (algo, low))]
    if kind in ("overestimates", "underestimates"):
        return [(arm(algo), None)]
    others = claim.get("versus") or [a for a in study["algorithms"] if a != algo]
    if kind in ("better", "best"):
        return [(arm(algo), arm(other)) for other in others]
    return [(arm(other), arm(algo)) for other in others]  # worse, worst


def with_seeds_needed(results: list[dict[str, Any]], levels: Sequence[float], power: float) -> None:
    """Set each test result's seeds_needed at its level (levels: one per result): Welch's tests
    and one-sample tests (s_b None) each in one vectorized search."""

    for one_sample in (False, True):
        chosen = [(r, level) for r, level in zip(results, levels) if (r["s_b"] is None) == one_sample]
        if chosen:
            column = {
                name: np.array([r[name] for r, _ in chosen], dtype=np.float64) for name in ("difference", "s_a", "s_b") if not one_sample or name != "s_b"
            }
            needed = hypothesis.seeds_needed(column["difference"], column["s_a"], column.get("s_b"), np.array([level for _, level in chosen]), power)
            for (r, _), n in zip(chosen, needed):
                r["seeds_needed"] = float(n)


def verdicts(claims: Sequence[Mapping[str, Any]], config: Mapping[str, Any], seeds: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Every claim's verdict on the per-seed tables at hand (seeds: study -> drlbench.analysis.aggregation.seed_means
    table). Columns: CLAIM_COLUMNS; p is the deciding test's p-value before and p_holm after Holm's
    correction within its section's family.

    Two passes: each claim's tests and window first (`claim_plan`), then each study's windows'
    per-run means, one groupby each (`window_means_of`), and every Welch test's numbers in one
    vectorized call (comparisons.welch_columns)."""

    statistics_config = config["statistics"]
    alpha, power = statistics_config["alpha"], statistics_config["power"]
    arms = {name: StudyArms(*arm_table(table)) for name, table in seeds.items() if name in config["studies"]}
    rows, plans = [], []  # plans: (claim, row, the claim's directed tests, epochs)
    for claim in claims:
        row = {column: claim.get(column) for column in CLAIM_COLUMNS if column in claim}
        row["versus"] = ", ".join(claim.get("versus", []))
        row["epochs"] = claim["epochs"] if isinstance(claim["epochs"], str) else f"{claim['epochs']['from']}-{claim['epochs']['to']} of the thesis's"
        rows.append(row)
        plan = claim_plan(claim, config, arms.get(claim["study"]))
        if isinstance(plan, dict):  # not run here, or not reached yet
            row |= plan
        else:
            pairs, epochs = plan
            row["window"] = window_label(epochs)
            plans.append((claim, row, pairs, tuple(epochs)))
    means = window_means_of(plans, seeds, arms)
    summaries = {key: {labels[1:]: summary for labels, summary in arm_summaries(table).items()} for key, table in means.items()}  # without the study
    tests, welch = [], []  # tests: (section, claim row, the results of its tests); welch: the results that are Welch tests
    for claim, row, pairs, epochs in plans:
        library, task = claim["environment"].split("/")
        if claim["claim"] in ("overestimates", "underestimates"):
            values = means[(claim["study"], epochs)]
            (algo, variant), _ = pairs[0]
            runs = values[(values["library"] == library) & (values["task"] == task) & (values["algo"] == algo) & (values["variant"] == variant)]
            bias = (runs["value_estimate"] - runs["discounted_return"]).dropna().to_numpy()  # per run, by seed
            t, df, p = hypothesis.one_sample_test(bias)
            sign = 1 if claim["claim"] == "overestimates" else -1
            sd = float(np.std(bias, ddof=1)) if len(bias) > 1 else float("nan")
            result = {"n_a": len(bias), "n_b": None, "s_a": sd, "s_b": None, "difference": sign * float(np.mean(bias)), "p": p}
            row["test"] = f"one-sample t-test of the per-seed V − J {'>' if sign > 0 else '<'} 0"
            tests.append((claim["section"], row, [result]))
            continue
        of = summaries[(claim["study"], epochs)]
        no_runs = Summary(0, float("nan"), float("nan"), None, True)  # as hypothesis.sample_summary of no values
        sides = [(of.get((library, task, *high, claim["metric"]), no_runs), of.get((library, task, *low, claim["metric"]), no_runs)) for high, low in pairs]
        results = [{"n_a": a.n, "n_b": b.n, "mean_a": a.mean, "mean_b": b.mean, "s_a": a.s, "s_b": b.s} for a, b in sides]
        row["test"] = "Welch's t-test, " + "; ".join(f"{h[0]} ({h[1]}) > {lo[0]} ({lo[1]})" for h, lo in pairs)
        tests.append((claim["section"], row, results))
        welch += results
    if welch:
        for name, column in welch_columns(pd.DataFrame(welch)).items():
            for result, value in zip(welch, column):
                result[name] = float(value)
    families = {}  # section -> (its claims' rows and results, Holm-adjusted p, m)
    for section in dict.fromkeys(section for section, _, _ in tests):
        family = [(row, results) for where, row, results in tests if where == section]
        adjusted = hypothesis.holm([r["p"] for _, results in family for r in results])
        families[section] = family, adjusted, int(np.isfinite(adjusted).sum())  # Holm's m: the tests with a p-value (NaN ones do not count)
    # Holm's first step alpha / m: conclusive at any rank; every section's tests in one search
    tested = [(r, alpha / max(1, m)) for family, _, m in families.values() for _, results in family for r in results]
    with_seeds_needed([r for r, _ in tested], [level for _, level in tested], power)
    for section, (family, adjusted, m) in families.items():
        position = 0
        for row, results in family:
            row |= decide(results, adjusted[position : position + len(results)], alpha)
            row |= {"tests": len(results), "family": f"section {section}: {m} tests"}
            position += len(results)
    table = pd.DataFrame(rows)
    for column in CLAIM_COLUMNS:
        if column not in table:
            table[column] = None
    return table[CLAIM_COLUMNS]


class StudyArms:
    """A study's arms (comparisons.arm_table) looked up by environment: `reached`,
    {(library, task): {(algo, variant): the last epoch any of its runs has reached}}, and
    `positions`, {(library, task, algo, variant): its rows in the arm table}."""

    def __init__(self, table: pd.DataFrame, arm_of_row: np.ndarray):
        self.arm_of_row = arm_of_row
        self.reached: dict[tuple[str, str], dict[tuple[str, str], int]] = {}
        self.positions: dict[tuple[str, ...], list[int]] = {}
        for (library, task, algo, variant), last in table.groupby([*ENV, *ARM])["last"].max().items():
            self.reached.setdefault((library, task), {})[(algo, variant)] = last
        for position, arm in enumerate(table[[*ENV, *ARM]].itertuples(index=False, name=None)):
            self.positions.setdefault(arm, []).append(position)


def window_label(epochs: Sequence[int]) -> str:
    """The claims table's window: 'epoch e' or 'epochs a-b'."""
    return f"epoch {epochs[0]}" if len(epochs) == 1 else f"epochs {epochs[0]}-{epochs[-1]}"


def claim_plan(
    claim: Mapping[str, Any], config: Mapping[str, Any], arms: StudyArms | None
) -> dict[str, str] | tuple[list[tuple[tuple[str, str], tuple[str, str] | None]], list[int]]:
    """A claim's directed tests and the epochs they read, or, where it cannot be tested here, its
    verdict and reason (not run here; not reached yet, with its window). arms: None where the
    study has no per-seed table here."""
    study = config["studies"].get(claim["study"])
    absent = (
        []
        if study is None
        else [
            name
            for name in [claim["environment"], claim["algorithm"], *claim.get("versus", [])]
            if name not in study["environments"] and name not in study["algorithms"]
        ]
    )
    if study is None or arms is None or absent:
        return {"verdict": "not run here", "reason": f"this configuration's {claim['study']} study does not run " + (", ".join(absent) if absent else "at all")}
    reached = arms.reached.get(tuple(claim["environment"].split("/")), {})
    pairs = directed_tests(claim, study)
    tested = {arm for pair in pairs for arm in pair if arm is not None}
    missing = sorted(f"{a} ({v})" for a, v in tested if (a, v) not in reached)
    if missing:
        return {"verdict": "not run here", "reason": f"no finished runs of {', '.join(missing)} here"}
    last_epoch = int(min(reached[arm] for arm in tested))
    epochs = claim_epochs(claim, study["epochs"], last_epoch, last_k_of(config, study))
    if epochs[-1] > last_epoch:  # partial results: the window lies (partly) beyond what every arm has reached
        short = sorted(f"{a} ({v}) epoch {int(reached[(a, v)])}" for a, v in tested if reached[(a, v)] < epochs[-1])
        return {
            "window": window_label(epochs),
            "verdict": "not reached yet",
            "reason": f"the window needs epoch {epochs[-1]} of {study['epochs']}; reached so far: {', '.join(short)}",
        }
    return pairs, epochs


def window_means_of(
    plans: Sequence[tuple[Any, ...]], seeds: Mapping[str, pd.DataFrame], arms: Mapping[str, StudyArms]
) -> dict[tuple[str, tuple[int, ...]], pd.DataFrame]:
    """(study, epochs) -> comparisons.window_means of the study's arms that the claims' tests on
    those epochs read (plans: `verdicts`'s), each window of a study one groupby."""
    readers: dict[str, dict[tuple[int, ...], set[int]]] = {}
    for claim, _, pairs, epochs in plans:
        library, task = claim["environment"].split("/")
        tested = {arm for pair in pairs for arm in pair if arm is not None}
        read = readers.setdefault(claim["study"], {}).setdefault(epochs, set())
        for algo, variant in tested:
            read.update(arms[claim["study"]].positions[(library, task, algo, variant)])
    return {
        (study, epochs): means
        for study, of_study in readers.items()
        for epochs, means in means_by_window(seeds[study], arms[study].arm_of_row, of_study).items()
    }


def decide(results: Sequence[Mapping[str, Any]], p_holm: np.ndarray, alpha: float) -> dict[str, Any]:
    """A claim's verdict from its tests (each with `difference` = claimed higher - claimed
    lower, p and its Holm-corrected p_holm): contradicted if any test is significant with a
    negative difference (the deciding one: the smallest such p), confirmed if every test is
    significant with a positive one (deciding: the largest p), else not significant (deciding:
    the largest p of the tests not yet significant). n is the fewest seeds on any side."""

    difference = np.array([r["difference"] for r in results], dtype=np.float64)
    p = np.array([r["p"] for r in results], dtype=np.float64)
    significant = p_holm < alpha
    against = significant & (difference < 0)
    if against.any():
        verdict, pick = "contradicted", np.flatnonzero(against)[np.argmin(p_holm[against])]
    elif significant.all():
        verdict, pick = "confirmed", int(np.argmax(p_holm))
    else:
        open_tests = np.flatnonzero(~significant)
        verdict, pick = "not significant", open_tests[np.argmax(np.nan_to_num(p_holm[open_tests], nan=np.inf))]
    needed = [r["seeds_needed"] for r in results]
    seeds = [n for r in results for n in (r["n_a"], r["n_b"]) if n is not None]
    reason = None
    if not np.isfinite(p).all():
        reason = "fewer than 2 seeds, or a non-finite value, on some side: no test"
    return {
        "verdict": verdict,
        "difference": float(difference[pick]),
        "p": float(p[pick]),
        "p_holm": float(p_holm[pick]),
        "seeds_needed": float(np.nanmax(needed)) if not np.isnan(needed).all() else float("nan"),
        "n": int(min(seeds)) if seeds else 0,
        "reason": reason,
    }
