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

from drlbench.analysis.comparisons import compare, window_values
from drlbench.plan.claims import ARMS
from drlbench.plan.config import last_k_of, variants_of
from drlbench.plan.thesis import THESIS_STUDIES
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
        return list(range(max(1, last_epoch - last_k + 1), last_epoch + 1))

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


def with_seeds_needed(results: list[dict[str, Any]], level: float, power: float) -> None:
    """Set each test result's seeds_needed at `level`: Welch's tests and one-sample tests (s_b
    None) each in one vectorized search."""

    for one_sample in (False, True):
        chosen = [r for r in results if (r["s_b"] is None) == one_sample]
        if chosen:
            column = {name: np.array([r[name] for r in chosen], dtype=np.float64) for name in ("difference", "s_a", "s_b") if not one_sample or name != "s_b"}
            needed = hypothesis.seeds_needed(column["difference"], column["s_a"], column.get("s_b"), level, power)
            for r, n in zip(chosen, needed):
                r["seeds_needed"] = float(n)


def evaluate(claims: Sequence[Mapping[str, Any]], config: Mapping[str, Any], seeds: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Every claim's verdict on the per-seed tables at hand (seeds: study -> metrics.seed_means
    table). Columns: CLAIM_COLUMNS; p is the deciding test's p-value before and p_holm after Holm's
    correction within its section's family."""

    statistics_config = config["statistics"]
    alpha, power = statistics_config["alpha"], statistics_config["power"]
    rows, tests = [], []  # tests: (section, claim row, the results of its tests)
    for claim in claims:
        row = {column: claim.get(column) for column in CLAIM_COLUMNS if column in claim}
        row["versus"] = ", ".join(claim.get("versus", []))
        row["epochs"] = claim["epochs"] if isinstance(claim["epochs"], str) else f"{claim['epochs']['from']}-{claim['epochs']['to']} of the thesis's"
        rows.append(row)
        study = config["studies"].get(claim["study"])
        table = seeds.get(claim["study"])
        library, task = claim["environment"].split("/")
        absent = (
            []
            if study is None
            else [
                name
                for name in [claim["environment"], claim["algorithm"], *claim.get("versus", [])]
                if name not in study["environments"] and name not in study["algorithms"]
            ]
        )
        if study is None or table is None or absent:
            row |= {
                "verdict": "not run here",
                "reason": f"this configuration's {claim['study']} study does not run " + (", ".join(absent) if absent else "at all"),
            }
            continue
        here = table[(table["library"] == library) & (table["task"] == task)]
        pairs = directed_tests(claim, study)
        arms = {arm for pair in pairs for arm in pair if arm is not None}
        reached = here.groupby(["algo", "variant"])["epoch"].max()
        missing = sorted(f"{a} ({v})" for a, v in arms if (a, v) not in reached.index)
        if missing:
            row |= {"verdict": "not run here", "reason": f"no finished runs of {', '.join(missing)} here"}
            continue
        last_epoch = int(min(reached[arm] for arm in arms))
        epochs = claim_epochs(claim, study["epochs"], last_epoch, last_k_of(config, study))
        row["window"] = f"epoch {epochs[0]}" if len(epochs) == 1 else f"epochs {epochs[0]}-{epochs[-1]}"
        if epochs[-1] > last_epoch:  # partial results: the window lies (partly) beyond what every arm has reached
            short = sorted(f"{a} ({v}) epoch {int(reached[(a, v)])}" for a, v in arms if reached[(a, v)] < epochs[-1])
            row |= {
                "verdict": "not reached yet",
                "reason": f"the window needs epoch {epochs[-1]} of {study['epochs']}; reached so far: {', '.join(short)}",
            }
            continue
        if claim["claim"] in ("overestimates", "underestimates"):
            v = window_values(here, "value_estimate", epochs).set_index(["algo", "variant", "seed"])["value"]
            j = window_values(here, "discounted_return", epochs).set_index(["algo", "variant", "seed"])["value"]
            bias = (v - j).loc[pairs[0][0]].dropna().to_numpy()
            t, df, p = hypothesis.one_sample_test(bias)
            sign = 1 if claim["claim"] == "overestimates" else -1
            sd = float(np.std(bias, ddof=1)) if len(bias) > 1 else float("nan")
            result = {"n_a": len(bias), "n_b": None, "s_a": sd, "s_b": None, "difference": sign * float(np.mean(bias)), "p": p}
            row["test"] = f"one-sample t-test of the per-seed V − J {'>' if sign > 0 else '<'} 0"
            tests.append((claim["section"], row, [result]))
            continue
        values = window_values(here, claim["metric"], epochs)
        by_arm = {arm: group["value"].to_numpy() for arm, group in values.groupby(["algo", "variant"])}
        results = [compare(by_arm.get(high, np.array([])), by_arm.get(low, np.array([]))) for high, low in pairs]
        row["test"] = "Welch's t-test, " + "; ".join(f"{h[0]} ({h[1]}) > {lo[0]} ({lo[1]})" for h, lo in pairs)
        tests.append((claim["section"], row, results))
    for section in dict.fromkeys(section for section, _, _ in tests):
        family = [(row, results) for where, row, results in tests if where == section]
        adjusted = hypothesis.holm([r["p"] for _, results in family for r in results])
        m = int(np.isfinite(adjusted).sum())  # Holm's m: the tests with a p-value (NaN ones do not count)
        level = alpha / max(1, m)  # Holm's first step: conclusive at any rank
        position = 0
        with_seeds_needed([r for _, results in family for r in results], level, power)
        for row, results in family:
            row |= decide(results, adjusted[position : position + len(results)], alpha)
            row |= {"tests": len(results), "family": f"section {section}: {m} tests"}
            position += len(results)
    table = pd.DataFrame(rows)
    for column in CLAIM_COLUMNS:
        if column not in table:
            table[column] = None
    return table[CLAIM_COLUMNS]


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
