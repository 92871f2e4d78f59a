"""The golden rows (tests/golden/, made by workflow/golden.py from the table tests/golden/cases.yaml):
tiny runs through the real training and evaluation give the rows they gave when the golden rows
were made, and those were made with this code's protocol version. A change that changes rows must
move drlbench.plan.runs.PROTOCOL_VERSION (every run key changes with it) and regenerate them:
`python workflow/golden.py --write`. About a minute in all."""

import re

import golden  # workflow/golden.py (pyproject.toml's pythonpath)
import pytest
import yaml

from drlbench._moved import identity_name
from drlbench.plan import runs
from drlbench.plan.config import load_config, resolve_algorithm
from drlbench.plan.registry import policy_type


@pytest.fixture(scope="module")
def made():
    return golden.read_golden()


def test_the_golden_rows_are_of_this_protocol_version(made):
    """PROTOCOL_VERSION moved without new golden rows (or the rows were made by other code)."""
    if problem := golden.version_problem(made):
        pytest.fail(problem, pytrace=False)


def test_every_case_has_golden_rows(made):
    assert sorted(made["cases"]) == sorted(case.name for case in golden.CASES), "the cases changed: python workflow/golden.py --write --case NAME"
    for case in golden.CASES:
        for table in golden.TABLES:
            assert golden.table_path(case.name, table).exists(), f"{case.name}: no {table}; python workflow/golden.py --write --case {case.name}"


def test_golden_json_records_each_case_as_the_table_states_it(made):
    """A row of tests/golden/cases.yaml edited without regenerating its case would leave golden.json
    describing another run than the table."""
    for case in golden.CASES:
        stored = {field: made["cases"][case.name][field] for field in golden.recorded(case)}
        assert stored == golden.recorded(case), f"{case.name}: golden.json differs from the table; python workflow/golden.py --write --case {case.name}"


def test_everything_per_case_derives_from_the_table():
    """The golden study runs every case's environment and algorithm, each environment a case names
    is cut at the table's limit, and every algorithm of a case has its tiny numbers."""
    config = golden.golden_config(golden.CASES[0])
    study = config["studies"]["golden"]
    assert set(study["environments"]) == {case.environment for case in golden.CASES}
    assert set(study["algorithms"]) == {case.algo for case in golden.CASES} == set(golden.TABLE["algorithms"])
    for env in study["environments"]:
        assert config["environments"][env]["wrappers"][-1] == {"time_limit": {"max_episode_steps": golden.LIMIT}}
    assert {case.name for case in golden.CASES if case.flips} == {b for _, b in golden.SWITCHES.values()}


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda table: table["cases"]["a2c-gym"].update(algorithm="a2c"), "case a2c-gym: unknown ['algorithm']"),
        (lambda table: table["cases"]["a2c-gym"].pop("what"), "case a2c-gym: missing ['what']"),
        (lambda table: table["algorithms"].pop("tqc"), "case tqc-gym: algorithm 'tqc' has no row under `algorithms`"),
        (lambda table: table["cases"]["sac-dmc"].update(flips={"switch": "x", "of": "sac-pybullet"}), "flips 'x' of 'sac-pybullet', which is no case"),
    ],
)
def test_a_table_row_that_cannot_make_a_case_is_refused(tmp_path, edit, message):
    table = yaml.safe_load(golden.CASES_TABLE.read_text())
    edit(table)
    path = tmp_path / "cases.yaml"
    path.write_text(yaml.safe_dump(table))
    with pytest.raises(ValueError, match=re.escape(message)):
        golden.read_table(path)


def test_every_golden_table_belongs_to_a_case():
    kept = {golden.table_path(case.name, table) for case in golden.CASES for table in golden.TABLES}
    stray = sorted(path.name for path in golden.GOLDEN_DIR.glob("*.parquet") if path not in kept)
    assert not stray, f"no case makes {stray}: remove them"


def test_the_cases_cover_every_class_library_and_switch(made):
    """Every class the registry's entries and their variants name, on some library; every
    library with an on-policy and an off-policy class; each switch as a pair of cases."""
    config = load_config(golden.ROOT / "config.yaml")
    classes = {  # as a run's identity spells them
        identity_name(resolve_algorithm(config, algo, variant)["class"])
        for algo, entry in config["algorithms"].items()
        for variant in ["default", *entry["variants"]]
    }
    used = {case["spec"]["identity"]["algorithm"]["class"]: case["environment"] for case in made["cases"].values()}
    assert classes <= set(used), f"no golden case runs {sorted(classes - set(used))}"
    for library in ("gym", "pybullet", "dmc"):
        kinds = {
            policy_type(case["spec"]["identity"]["algorithm"]).on_policy for case in made["cases"].values() if case["environment"].startswith(library + "/")
        }
        assert kinds == {True, False}, f"{library}: golden cases of both an on-policy and an off-policy class"
    for switch, pair in golden.SWITCHES.items():
        assert set(pair) <= set(made["cases"]), switch


@pytest.mark.parametrize("switch", list(golden.SWITCHES))
def test_each_switch_moves_the_rows_far_beyond_the_tolerance(switch):
    """What makes the tolerance meaningful: flipping one switch (the smallest effect a change of
    the protocol can have here) moves the golden rows by many tolerances, while another CPU
    code path moves them by a small fraction of one (docs/protocol.md, Protocol versions)."""
    a, b, difference = golden.switch_differences()[switch]
    exact = [problem for problem in difference.problems if "beyond" not in problem]
    assert exact or difference.of_tolerance >= golden.SWITCH_MARGIN, (
        f"{a} and {b} differ by {difference.of_tolerance:.2g} tolerances only: the golden rows would not see this switch's code change"
    )


@pytest.mark.parametrize("name", [case.name for case in golden.CASES])
def test_rows_are_the_golden_rows(made, name, tmp_path):
    if problem := golden.version_problem(made):
        pytest.fail(problem, pytrace=False)
    result = golden.check_case(name, made, tmp_path)
    if result.problems:
        pytest.fail(golden.failure_message(result.problems), pytrace=False)


def test_a_version_moved_without_new_golden_rows_fails(made, monkeypatch):
    monkeypatch.setattr(runs, "PROTOCOL_VERSION", made["protocol_version"] + 1)
    problem = golden.version_problem(made)
    assert f"made with protocol version {made['protocol_version']}" in problem
    assert f"PROTOCOL_VERSION is {made['protocol_version'] + 1}" in problem


def test_the_comparison_is_exact_on_discrete_columns_and_tolerant_on_floats(made):
    rows = golden.read_tables("sac-gym")["evaluation"]
    assert not golden.compare(rows, rows).problems
    nudged = rows.assign(**{"return": rows["return"] * (1 + golden.RTOL / 10)})
    assert not golden.compare(rows, nudged).problems
    moved = rows.assign(**{"return": rows["return"] * (1 + golden.RTOL * 10)})
    assert "return: " in golden.compare(rows, moved).problems[0]
    longer = rows.assign(length=rows["length"] + (rows.index == 3))
    assert golden.compare(rows, longer).problems == [f"length: 1 of {len(rows)} rows differ; row 3: {rows['length'][3] + 1} (golden {rows['length'][3]})"]
    fewer = rows.iloc[:-1]
    assert golden.compare(rows, fewer).problems[0] == f"{len(rows) - 1} rows, golden {len(rows)}"
    entropy = rows.assign(entropy=rows["entropy"].mask(rows.index == 0))
    assert "entropy: 1 of" in golden.compare(rows, entropy).problems[0]
