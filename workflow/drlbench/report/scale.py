"""How this configuration's studies stand against the thesis's scale: each study's size, the
studies whose verdicts are reached below it, and the words the report says that in."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from drlbench.plan.config import epoch_steps_of, seeds_of
from drlbench.plan.thesis import THESIS_PROTOCOL, THESIS_STUDIES
from drlbench.plan.thesis_claims import TESTED

#: The thesis's size of a study it does not have (the port study, a preset's): its general study's.
THESIS_DEFAULT_STUDY = "general"
#: What a verdict reached below the thesis's scale is called: it says what this run shows.
AT_THIS_SCALE = "at this scale"


def thesis_study(name: str) -> Mapping[str, Any]:
    """The thesis's study of that name, else its general study (THESIS_DEFAULT_STUDY)."""
    return THESIS_STUDIES.get(name, THESIS_STUDIES[THESIS_DEFAULT_STUDY])


def study_scale(config: Mapping[str, Any], name: str) -> dict[str, Any]:
    """A study's size here and in the thesis: training steps per run, seeds, the evaluation
    budget, whether hyperparameters are scaled (`scaling.enabled`), and `thesis_scale`: all equal
    to the thesis's (a study the thesis does not have is set against its general study)."""
    study, thesis = config["studies"][name], thesis_study(name)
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


def below_thesis_scale(config: Mapping[str, Any], claims: pd.DataFrame) -> list[str]:
    """The studies, in the claims' order, that reached a tested verdict (TESTED) on some claim
    below the thesis's scale: where there are any, the report's verdicts say 'at this scale'.
    Only those studies count: a claim not tested here has no verdict to qualify, whatever its
    study's size. claims: the claims table (study, verdict); a study not configured is left out."""
    tested = claims.loc[claims["verdict"].isin(TESTED), "study"]
    return [name for name in dict.fromkeys(tested) if name in config["studies"] and not study_scale(config, name)["thesis_scale"]]


def scaled_verdict(verdict: str, thesis_scale: bool) -> str:
    """'contradicted at this scale' for a tested verdict reached below the thesis's scale."""
    return verdict if thesis_scale or verdict not in TESTED else f"{verdict} {AT_THIS_SCALE}"


def miniature_text(config: Mapping[str, Any]) -> str | None:
    """One sentence on how a configuration's studies fall short of the thesis's scale, or None
    where every study is at it: 'Each run trains 512 to 896 steps (the thesis's: 3,276,800 and
    5,734,400), over 2 seeds (25), ...'. A contenders study is left out: its chapter states its
    own seeds and scale (the thesis configuration runs it at 10 seeds)."""
    sizes = [study_scale(config, name) for name, study in config["studies"].items() if not study["contenders"]]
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
