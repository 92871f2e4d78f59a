"""The thesis's comparative claims as data (workflow/resources/thesis_claims.yaml, schema
workflow/schemas/claims.schema.yaml): loaded, validated, and checked against the configuration
before any job. drlbench.analysis.claims tests them on the results."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from drlbench.plan.config import WORKFLOW, YAML_LOADER, ConfigError

CLAIMS_PATH = WORKFLOW / "resources" / "thesis_claims.yaml"


SCHEMA_PATH = WORKFLOW / "schemas" / "claims.schema.yaml"


#: The arms a normalization or network claim compares: (claimed higher, claimed lower).
ARMS = {
    "normalization_better": ("normalized", "unnormalized"),
    "normalization_worse": ("unnormalized", "normalized"),
    "big_better": ("big", "small"),
    "small_better": ("small", "big"),
}


#: The verdicts a test reached; the others say why there is none.
TESTED = ("confirmed", "contradicted", "not significant")
#: A claim's verdicts (drlbench.analysis.claims): the three of its tests, then "not reached yet"
#: (partial results: its window lies beyond the epochs its arms' runs have reached) and "not run
#: here" (this configuration's study does not run its environment or algorithms, or has no runs of them).
VERDICTS = (*TESTED, "not reached yet", "not run here")


def load_claims(path: str | Path = CLAIMS_PATH) -> list[dict[str, Any]]:
    """The claims file, validated against its schema; a bad entry raises ConfigError naming it."""
    data = yaml.load(Path(path).read_text(), Loader=YAML_LOADER)
    schema = yaml.load(SCHEMA_PATH.read_text(), Loader=YAML_LOADER)
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(data), key=lambda e: list(e.absolute_path))
    if errors:

        def where(error: jsonschema.ValidationError) -> str:
            path = list(error.absolute_path)
            if len(path) >= 2 and path[0] == "claims" and isinstance(data["claims"][path[1]], Mapping):
                named = data["claims"][path[1]].get("id", "no id")
                return f"claims[{path[1]}] ({named})" + "".join(f".{part}" for part in path[2:])
            return ".".join(map(str, path)) or "(top level)"

        lines = [f"{where(e)}: {e.message[:300]}" for e in errors]
        raise ConfigError(f"invalid claims file {path}:\n  " + "\n  ".join(lines))
    claims = data["claims"]
    seen: set[str] = set()
    duplicate = [c["id"] for c in claims if c["id"] in seen or seen.add(c["id"])]
    if duplicate:
        raise ConfigError(f"invalid claims file {path}: ids used twice: {', '.join(duplicate)}")
    return claims


def check_claims(claims: Sequence[Mapping[str, Any]], config: Mapping[str, Any], strict: bool = False) -> None:
    """Raise ConfigError naming each claim whose environment, algorithms or variants the
    configuration does not register. A claim on what a smaller configuration's study leaves out
    is 'not run here'; strict (for the thesis configuration) requires its study to run them."""
    errors = []
    for i, claim in enumerate(claims):
        where = f"claims[{i}] ({claim['id']})"
        algos = [claim["algorithm"], *claim.get("versus", [])]
        variants = set(ARMS.get(claim["claim"], ())) | ({claim["variant"]} if "variant" in claim else set())
        study = config["studies"].get(claim["study"])
        for kind, names, registry, studied in (
            ("environment", [claim["environment"]], config["environments"], "environments"),
            ("algorithm", algos, config["algorithms"], "algorithms"),
            ("variant", sorted(variants), config["variants"], "variants"),
        ):
            for name in names:
                if name not in registry:
                    errors.append(f"{where}: {kind} {name} is not registered")
                elif strict and (study is None or name not in study[studied]):
                    errors.append(f"{where}: study {claim['study']} does not run {kind} {name}")
    if errors:
        raise ConfigError("claims that do not fit the configuration:\n  " + "\n  ".join(errors))
