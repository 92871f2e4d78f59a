"""Golden rows: tiny runs through the real training and evaluation, kept in tests/golden/, that
tests/test_golden.py reruns and compares, so that a change of a row is never silent.

    python workflow/golden.py --list                  # the cases
    python workflow/golden.py --write                 # regenerate all (after moving PROTOCOL_VERSION)
    python workflow/golden.py --write --case NAME     # one case (a new one, or one whose row changed)
    python workflow/golden.py --check                 # rerun and compare, with the largest differences
    python workflow/golden.py --check --case sac-squashed-gym

The cases are one table, tests/golden/cases.yaml: per case an environment, an algorithm, a variant
and what it shows; per algorithm its tiny numbers. Each case is one label of a `golden` study over
the embedded default (config.yaml) with those numbers (golden_config): its run spec comes from
drlbench.plan.studies and drlbench.plan.runs as a study's would, and drlbench.jobs.train.train
runs it; the evaluation and training-episode tables are the golden rows. The cases cover every
algorithm class on at least one library, every library with an on-policy and an off-policy
class, and each switch that changes rows once: input normalization (VecNormalize, and SB2 DDPG's
own), time limits (terminal against bootstrap; every task is cut at the table's limit, so that
training episodes are truncated), SAC's entropy (gaussian and squashed) and the 'linear'
schedules (A2C's learning rate, PPO1's learning rate and clip range).

tests/golden/golden.json records the protocol version the rows were made with
(drlbench.plan.runs.PROTOCOL_VERSION), the package versions, and per case what it is, its run key
and its spec (identity and schedule): the test reruns the stored spec, so that editing
config.yaml does not touch the golden rows; only the code that turns an identity into rows does.
Per case it records too the CPU kind its rows were written on (drlbench.plan.cpu_kind; rows
written before kinds were recorded name UNRECORDED and the machine and date in words): on that
kind the check expects the rows exactly, on another (or an unrecorded one) within the tolerance.
A developer's command beside workflow/check_resume.py, not part of the drlbench package; the
tests import it as `golden` (pyproject.toml's pythonpath holds workflow/).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from drlbench.jobs import train
from drlbench.plan import cpu_kind, runs
from drlbench.plan.config import check_config, deep_merge, load_config
from drlbench.plan.software import versions
from drlbench.plan.studies import Label, identity_of
from drlbench.store import outputs

ROOT = Path(__file__).resolve().parent.parent
GOLDEN_DIR = ROOT / "tests" / "golden"
GOLDEN_JSON = GOLDEN_DIR / "golden.json"
#: The one table of the cases (and of the algorithms' tiny numbers) everything here derives from.
CASES_TABLE = GOLDEN_DIR / "cases.yaml"
#: The command, as messages name it.
COMMAND = "python workflow/golden.py"
#: The tables kept per case, by runs.OUTPUTS name.
TABLES = ("evaluation", "training_episodes")
#: Compared exactly: counts, indices, seeds and lengths (every integer column too).
EXACT = ("timesteps", "episode", "episode_seed", "length")
#: Floats agree within RTOL relatively and ATOL absolutely (numpy.isclose: |a - g| <= ATOL +
#: RTOL |g|). Chosen by measurement (docs/protocol.md, Protocol versions): this machine
#: reproduces every row bit for bit; torch's and MKL's other CPU code paths
#: (ATEN_CPU_CAPABILITY=default, with MKL_ENABLE_INSTRUCTIONS=SSE4_2) move them by at most 2e-5
#: relatively, 0.04 of this tolerance (TRPO's conjugate gradient and SAC's squashed entropy
#: amplify float32 rounding most; the Monitor rounds training returns to 6 decimals, and value
#: estimates lie near 0: hence ATOL), while flipping any one switch in SWITCHES moves them by 56
#: tolerances or more (3e-2 relatively). 5e-4 lies about as far from both.
RTOL = 5e-4
ATOL = 1e-5
#: How many tolerances a switch must move the rows by at least (tests/test_golden.py).
SWITCH_MARGIN = 10
#: The two checks of a case's rows: exact equality on the CPU kind they were written on (two
#: machines of one kind give identical rows), within RTOL and ATOL on another or an unrecorded one.
SAME_KIND, OTHER_KIND = "exact", "within tolerance"


@dataclass(frozen=True)
class Case:
    """A row of the table's `cases`."""

    name: str
    environment: str
    algo: str
    variant: str
    what: str
    protocol: Mapping[str, Any] = field(default_factory=dict)  # protocol overrides of this case
    flips: Mapping[str, str] | None = None  # {switch, of}: differs from case `of` by that switch alone


#: Fields a case's row may hold (besides its name, the key).
CASE_FIELDS = ("environment", "algo", "variant", "what", "protocol", "flips")


def read_table(path: Path = CASES_TABLE) -> dict[str, Any]:
    """The table, its cases as Case, checked: every case names a known field, an algorithm with
    tiny numbers, and (when it flips a switch) another case."""
    table = yaml.safe_load(path.read_text())
    cases = []
    for name, row in table["cases"].items():
        unknown = sorted(set(row) - set(CASE_FIELDS))
        missing = sorted({"environment", "algo", "variant", "what"} - set(row))
        if unknown or missing:
            raise ValueError(f"{path}: case {name}: " + "; ".join([f"unknown {unknown}"] * bool(unknown) + [f"missing {missing}"] * bool(missing)))
        if row["algo"] not in table["algorithms"]:
            raise ValueError(f"{path}: case {name}: algorithm {row['algo']!r} has no row under `algorithms` (its tiny numbers)")
        if "flips" in row and row["flips"]["of"] not in table["cases"]:
            raise ValueError(f"{path}: case {name} flips {row['flips']['switch']!r} of {row['flips']['of']!r}, which is no case")
        cases.append(Case(name, **row))
    return table | {"cases": tuple(cases)}


TABLE = read_table()
CASES: tuple[Case, ...] = TABLE["cases"]
BY_NAME = {case.name: case for case in CASES}
#: Training steps, evaluation interval and evaluation budget of every case; episodes end after at most LIMIT steps.
TOTAL, EVERY, EVAL_STEPS, LIMIT = (TABLE["steps"][key] for key in ("total", "every", "eval_steps", "limit"))
#: Each switch that changes rows, as two cases that differ by it alone: their rows differ by far
#: more than the tolerance (tests/test_golden.py), so that the comparison sees such a change.
SWITCHES = {case.flips["switch"]: (case.flips["of"], case.name) for case in CASES if case.flips}


def overlay(registry: Mapping[str, Any]) -> dict[str, Any]:
    """Over config.yaml (`registry`): the table's protocol and variants, its algorithms' tiny numbers
    as scaling overrides (merged over config.yaml's), every case's environment cut at LIMIT steps
    after its registry wrappers, and the `golden` study of every case's environment and algorithm."""
    environments = list(dict.fromkeys(case.environment for case in CASES))
    return {
        "protocol": TABLE["protocol"] | {"eval_steps": EVAL_STEPS},
        "environments": {env: {"wrappers": [*registry["environments"][env]["wrappers"], {"time_limit": {"max_episode_steps": LIMIT}}]} for env in environments},
        "variants": TABLE["variants"],
        "scaling": {"enabled": True, "algorithms": TABLE["algorithms"]},
        "studies": {
            "golden": {
                "title": f"Golden rows ({COMMAND})",
                "environments": environments,
                "algorithms": list(dict.fromkeys(case.algo for case in CASES)),
                "variants": ["default"],
                "epoch_steps": EVERY,
                "epochs": TOTAL // EVERY,
                "seeds": [0],
            }
        },
    }


def golden_config(case: Case) -> dict[str, Any]:
    """config.yaml with the table's overlay and the case's protocol overrides: a valid config."""
    registry = load_config(ROOT / "config.yaml")
    config = deep_merge(registry, overlay(registry))
    config["protocol"] = deep_merge(config["protocol"], case.protocol)
    check_config(config)
    return config


def spec_of(case: Case) -> dict[str, Any]:
    """The case's run spec, as a study's plan makes it (plan.studies.identity_of, plan.runs)."""
    library, task = case.environment.split("/")
    identity = identity_of(golden_config(case), Label("golden", library, task, case.algo, case.variant, 0))
    return runs.run_spec(runs.run_key(identity), identity, runs.Schedule.of([(EVERY, TOTAL)]))


def run(spec: Mapping[str, Any], directory: str | Path | None = None) -> dict[str, pd.DataFrame]:
    """Train the spec with drlbench.jobs.train.train (one evaluation environment, the final
    snapshot: execution settings that change no row) in a temporary directory; its TABLES
    without the `run` column."""
    with tempfile.TemporaryDirectory(dir=directory) as tmp:
        out = {name: Path(tmp) / "run" / file for name, file in runs.OUTPUTS.items()}
        train.train(spec, out, eval_envs=1, keep_snapshots="final", checkpoint_dir=Path(tmp) / "checkpoint")
        return {name: outputs.read_table(out[name]).drop(columns="run") for name in TABLES}


def table_path(name: str, table: str) -> Path:
    return GOLDEN_DIR / f"{name}.{table}.parquet"


def read_golden() -> dict[str, Any]:
    return json.loads(GOLDEN_JSON.read_text())


def read_tables(name: str) -> dict[str, pd.DataFrame]:
    return {table: pd.read_parquet(table_path(name, table)) for table in TABLES}


def recorded(case: Case) -> dict[str, Any]:
    """What golden.json records of a case's row in the table (besides its key, rows and spec)."""
    return {"what": case.what, "environment": case.environment, "algo": case.algo, "variant": case.variant, "protocol": dict(case.protocol)}


def version_problem(golden: Mapping[str, Any]) -> str | None:
    """Why the golden rows cannot be compared with this code's: they were made by another
    protocol version (PROTOCOL_VERSION moved without new golden rows, or they were made by newer code)."""
    made = golden["protocol_version"]
    if made == runs.PROTOCOL_VERSION:
        return None
    return (
        f"the golden rows in {GOLDEN_JSON.relative_to(ROOT)} were made with protocol version {made}, and "
        f"drlbench.plan.runs.PROTOCOL_VERSION is {runs.PROTOCOL_VERSION}: regenerate them with the new version "
        f"({COMMAND} --write) and commit them with the change"
    )


def entry_of(case: Case, spec: Mapping[str, Any], tables: Mapping[str, pd.DataFrame], here: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """golden.json's entry of a case written here: what the table states of it, its key, row
    counts and spec, and `here`, the CPU kind it was written on (this machine's by default)."""
    rows = {table: len(frame) for table, frame in tables.items()}
    return recorded(case) | {"key": spec["key"], "rows": rows, "spec": spec, "cpu_kind": dict(here or cpu_kind.this_machine())}


def write(names: Sequence[str] | None = None, log=print) -> dict[str, Any]:
    """Regenerate the golden rows of `names` (default all) and golden.json. Regenerating some
    only is refused when golden.json is of another protocol version: then all are regenerated."""
    GOLDEN_DIR.mkdir(parents=True, exist_ok=True)
    golden = {"protocol_version": runs.PROTOCOL_VERSION, "cases": {}}
    if names is not None:
        golden = read_golden()
        if golden["protocol_version"] != runs.PROTOCOL_VERSION:
            raise SystemExit(f"{version_problem(golden)}; with a new version every case is regenerated: leave out --case")
    cases = [BY_NAME[name] for name in names] if names is not None else list(CASES)
    for case in cases:
        started = time.perf_counter()
        spec = spec_of(case)
        tables = run(spec)
        for table, frame in tables.items():
            outputs.write_table(frame, table_path(case.name, table))
        golden["cases"][case.name] = entry_of(case, spec, tables)
        log(
            f"{case.name}: {len(tables['evaluation'])} evaluation rows, {len(tables['training_episodes'])} training episodes, {time.perf_counter() - started:.1f} s"
        )
    golden["cases"] = {case.name: golden["cases"][case.name] for case in CASES if case.name in golden["cases"]}
    golden["made_with"] = versions()
    outputs.write_text(golden_text(golden), GOLDEN_JSON)
    return golden


def golden_text(golden: Mapping[str, Any]) -> str:
    """golden.json's text: the cases and versions of `golden`, with the tolerance and steps of this table."""
    golden = dict(golden) | {
        "tolerance": {"rtol": RTOL, "atol": ATOL, "exact": list(EXACT) + ["every integer column"]},
        "steps": {"total": TOTAL, "every": EVERY, "eval_steps": EVAL_STEPS},
    }
    return json.dumps(golden, indent=1, sort_keys=True) + "\n"


@dataclass
class Comparison:
    """Rows against golden rows: what differs (empty when they agree), and the largest float
    difference, relative (|a - g| / max(|g|, ATOL / RTOL)) and in units of the tolerance
    (|a - g| / (ATOL + RTOL |g|): above 1 fails; on the kind the rows were written on, above 0)."""

    problems: list[str] = field(default_factory=list)
    relative: float = 0.0
    of_tolerance: float = 0.0

    def add(self, other: Comparison, prefix: str = "") -> None:
        self.problems += [prefix + problem for problem in other.problems]
        self.relative, self.of_tolerance = max(self.relative, other.relative), max(self.of_tolerance, other.of_tolerance)


def _floats(column: pd.Series) -> np.ndarray:
    return column.to_numpy(np.float64, na_value=np.nan)


def compare(expected: pd.DataFrame, actual: pd.DataFrame, rtol: float = RTOL, atol: float = ATOL, limit: int = 4) -> Comparison:
    """Columns, dtypes and row counts must agree; the EXACT columns and every integer (or other
    non-float) column exactly; nulls where they are; floats within rtol and atol (exactly
    when both are 0). The largest differences are measured in RTOL and ATOL whatever the check."""
    result = Comparison()
    if list(expected.columns) != list(actual.columns):
        result.problems.append(f"columns {list(actual.columns)}, golden {list(expected.columns)}")
        return result
    if len(expected) != len(actual):
        result.problems.append(f"{len(actual)} rows, golden {len(expected)}")
    rows = min(len(expected), len(actual))
    for column in expected.columns:
        golden, new = expected[column].iloc[:rows], actual[column].iloc[:rows]
        if str(golden.dtype) != str(new.dtype):
            result.problems.append(f"{column}: dtype {new.dtype}, golden {golden.dtype}")
            continue
        exact = column in EXACT or not pd.api.types.is_float_dtype(golden)
        if exact:
            bad = ~((golden.to_numpy() == new.to_numpy()) | (golden.isna().to_numpy() & new.isna().to_numpy()))
        else:
            g, a = _floats(golden), _floats(new)
            both = np.isfinite(g) & np.isfinite(a)
            difference = np.abs(a[both] - g[both])
            if both.any():
                result.relative = max(result.relative, float(np.max(difference / np.maximum(np.abs(g[both]), ATOL / RTOL))))
                result.of_tolerance = max(result.of_tolerance, float(np.max(difference / (ATOL + RTOL * np.abs(g[both])))))
            bad = ~(np.isclose(a, g, rtol=rtol, atol=atol) | (np.isnan(g) & np.isnan(a)) | (g == a))
        if bad.any():
            where = np.flatnonzero(bad)
            shown = ", ".join(
                f"row {i}: {value} (golden {was})" for i, value, was in zip(where, new.iloc[where[:limit]].tolist(), golden.iloc[where[:limit]].tolist())
            )
            bound = f"rtol {rtol:g}, atol {atol:g}" if rtol or atol else "exact equality (written on this CPU kind)"
            beyond = "" if exact else f" beyond {bound}"
            result.problems.append(f"{column}: {len(where)} of {rows} rows differ{beyond}; {shown}")
    return result


def compare_tables(expected: Mapping[str, pd.DataFrame], actual: Mapping[str, pd.DataFrame], name: str, check: str = OTHER_KIND) -> Comparison:
    """The TABLES of `actual` against `expected`'s by `check` (SAME_KIND or OTHER_KIND)."""
    rtol, atol = tolerance_of(check)
    result = Comparison()
    for table in TABLES:
        result.add(compare(expected[table], actual[table], rtol, atol), f"{name} {table}: ")
    return result


def check_of(written: Mapping[str, Any], here: Mapping[str, Any]) -> str:
    """SAME_KIND when `here` (a cpu_kind record) is the kind a case's rows were `written` on (its
    golden.json `cpu_kind`), else OTHER_KIND: an unrecorded kind may have been any."""
    name = written.get("name", cpu_kind.UNRECORDED)
    return SAME_KIND if name != cpu_kind.UNRECORDED and name == here["name"] else OTHER_KIND


def tolerance_of(check: str) -> tuple[float, float]:
    """The (rtol, atol) of a check: none on the same kind, the golden tolerance on another."""
    return (0.0, 0.0) if check == SAME_KIND else (RTOL, ATOL)


def checks_of(golden: Mapping[str, Any], names: Iterable[str], here: Mapping[str, Any] | None = None) -> dict[str, str]:
    """Per case of `names`, the check its rows get on `here` (this machine by default)."""
    here = here or cpu_kind.this_machine()
    return {name: check_of(golden["cases"][name].get("cpu_kind", {}), here) for name in names}  # none: an older golden.json


def kind_line(checks: Mapping[str, str], here: Mapping[str, Any] | None = None) -> str:
    """The line the check prints once: this machine's kind, whether an environment variable
    overrides a code path of it, and how many cases get each check."""
    here = here or cpu_kind.this_machine()
    overrides = ", ".join(f"{name}={value}" for name, value in here["overrides"].items())
    paths = f"code paths overridden: {overrides}" if overrides else "no code path overridden"
    exact = sum(check == SAME_KIND for check in checks.values())
    return (
        f"golden rows on CPU kind {here['name']} (torch {here['torch_capability']}; {paths}): "
        f"exact on {exact} of {len(checks)} cases (written on this kind), within tolerance on {len(checks) - exact} "
        f"(another or unrecorded kind; rtol {RTOL:g}, atol {ATOL:g})"
    )


def check_case(name: str, golden: Mapping[str, Any], directory: str | Path | None = None, here: Mapping[str, Any] | None = None) -> Comparison:
    """Rerun a case's stored spec and compare its rows with its golden rows, exactly when it was
    written on `here`'s kind (this machine's by default), else within the tolerance."""
    check = checks_of(golden, [name], here)[name]
    return compare_tables(read_tables(name), run(golden["cases"][name]["spec"], directory), name, check)


def switch_differences() -> dict[str, tuple[str, str, Comparison]]:
    """Per switch in SWITCHES: its two cases and how their golden rows differ (what the
    comparison would report had the switch's code changed by as much)."""
    return {switch: (a, b, compare_tables(read_tables(a), read_tables(b), f"{a} against {b}")) for switch, (a, b) in SWITCHES.items()}


def failure_message(problems: Iterable[str]) -> str:
    return (
        f"rows differ from the golden rows (tests/golden/, protocol version {runs.PROTOCOL_VERSION}):\n  "
        + "\n  ".join(problems)
        + "\nA change that changes rows must move drlbench.plan.runs.PROTOCOL_VERSION (every run key then changes, so that no "
        "finished run of the old code is read beside the new ones) and regenerate the golden rows with it: "
        f"{COMMAND} --write. If no row should have changed, the change is a bug."
    )


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    action = parser.add_mutually_exclusive_group(required=True)
    action.add_argument("--write", action="store_true", help="regenerate the golden rows (all, or --case) and golden.json")
    action.add_argument("--check", action="store_true", help="rerun the cases and compare (exactly on the CPU kind a case was written on)")
    action.add_argument("--list", action="store_true", help="list the cases")
    parser.add_argument("--case", action="append", choices=list(BY_NAME), help="only this case (repeatable)")
    args = parser.parse_args(argv)
    if args.list:
        for case in CASES:
            print(f"{case.name:20} {case.environment:16} {case.algo:13} {case.variant:10} {case.what}")
        return 0
    started = time.perf_counter()
    if args.write:
        write(args.case)
        where = f"CPU kind {cpu_kind.this_machine()['name']}"
        print(f"wrote {GOLDEN_JSON.relative_to(ROOT)} (protocol version {runs.PROTOCOL_VERSION}, {where}) in {time.perf_counter() - started:.0f} s")
        return 0
    golden = read_golden()
    if problem := version_problem(golden):
        print(problem)
        return 1
    checks = checks_of(golden, args.case or list(golden["cases"]))
    print(kind_line(checks))
    total = Comparison()
    for name, check in checks.items():
        result = check_case(name, golden)
        print(
            f"{name}: {'DIFFERS' if result.problems else 'same'} ({check}); "
            f"largest float difference {result.relative:.2g} relative, {result.of_tolerance:.2g} of the tolerance"
        )
        total.add(result)
    print(
        f"largest float difference {total.relative:.2g} relative, {total.of_tolerance:.2g} of the tolerance "
        f"(rtol {RTOL:g}, atol {ATOL:g}), in {time.perf_counter() - started:.0f} s"
    )
    if total.problems:
        print(failure_message(total.problems))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
