"""The golden rows (tests/golden/, made by workflow/golden.py from the table tests/golden/cases.yaml):
tiny runs through the real training and evaluation give the rows they gave when the golden rows
were made, and those were made with this code's protocol version. A change that changes rows must
move drlbench.plan.runs.PROTOCOL_VERSION (every run key changes with it) and regenerate them:
`python workflow/golden.py --write`. About a minute in all. On the CPU kind a case was written on
(golden.json records it per case) its rows must be exactly the same; on another within the
tolerance: the rows' test prints, once, this machine's kind and how many cases got each check."""

import re

import golden  # workflow/golden.py (pyproject.toml's pythonpath)
import pandas as pd
import pytest
import yaml

from drlbench._moved import identity_name
from drlbench.plan import runs
from drlbench.plan.config import load_config, resolve_algorithm
from drlbench.plan.registry import policy_type


@pytest.fixture(scope="module")
def made():
    return golden.read_golden()


def show(config: pytest.Config, line: str) -> None:
    """Write `line` on its own line of the terminal past pytest's capture (as capsys.disabled()
    does), so that CI's output shows it, -q or not; returns nothing."""
    capture = config.pluginmanager.get_plugin("capturemanager")
    reporter = config.pluginmanager.get_plugin("terminalreporter")
    if capture is None or reporter is None:  # capture or terminal plugin off: a print reaches the terminal
        print(line)
        return
    with capture.global_and_fixture_disabled():
        if reporter.verbosity < 0:  # -q writes its dots with no file name, which write_line would end the line after
            reporter.write("\n")
        reporter.write_line(line)


@pytest.fixture(scope="module")
def checks(made, pytestconfig):
    """Per case its check on this machine, with golden.kind_line shown once."""
    checks = golden.checks_of(made, made["cases"])
    show(pytestconfig, golden.kind_line(checks))
    return checks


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
def test_rows_are_the_golden_rows(made, checks, name, tmp_path):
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


def test_every_case_records_the_kind_its_rows_were_written_on(made):
    """A kind by name (cpu_kind.this_machine() when written), or UNRECORDED with the machine in words."""
    for name, entry in made["cases"].items():
        kind = entry["cpu_kind"]
        assert kind["name"], name
        if kind["name"] == golden.cpu_kind.UNRECORDED:
            assert kind["written_on"], f"{name}: an unrecorded kind names the machine and date it was written on"


def test_a_case_written_here_records_this_machines_kind():
    case = golden.BY_NAME["sac-gym"]
    entry = golden.entry_of(case, {"key": "k"}, golden.read_tables(case.name))
    assert entry["cpu_kind"] == golden.cpu_kind.this_machine()
    assert golden.check_of(entry["cpu_kind"], golden.cpu_kind.this_machine()) == golden.SAME_KIND


HERE = {"name": "amd-25-1-1-0000aaaa", "torch_capability": "AVX2", "overrides": {}}
OTHER = {"name": "intel-6-85-7-0000bbbb"}
UNRECORDED = {"name": "unrecorded", "written_on": "a 2-core Intel Xeon, 17 December 2026"}


@pytest.mark.parametrize("written, check", [(HERE, golden.SAME_KIND), (OTHER, golden.OTHER_KIND), (UNRECORDED, golden.OTHER_KIND), ({}, golden.OTHER_KIND)])
def test_rows_are_checked_exactly_on_the_kind_they_were_written_on_only(written, check):
    assert golden.check_of(written, HERE) == check
    assert golden.tolerance_of(check) == ((0.0, 0.0) if check == golden.SAME_KIND else (golden.RTOL, golden.ATOL))


def _frames(value: float) -> dict[str, pd.DataFrame]:
    """Both golden tables, one row each, the float `value` in each."""
    return {table: pd.DataFrame({"timesteps": [128], "return": [value]}) for table in golden.TABLES}


@pytest.mark.parametrize("written, fails", [(HERE, True), (OTHER, False), (UNRECORDED, False)])
def test_a_difference_within_the_tolerance_fails_on_the_same_kind_only(monkeypatch, written, fails):
    """check_case's decision on rows (no training): a tenth of the tolerance off the golden rows."""
    nudged = 100.0 * (1 + golden.RTOL / 10)
    monkeypatch.setattr(golden, "read_tables", lambda name: _frames(100.0))
    monkeypatch.setattr(golden, "run", lambda spec, directory=None: _frames(nudged))
    made = {"cases": {"tiny": {"spec": {}, "cpu_kind": written}}}
    result = golden.check_case("tiny", made, here=HERE)
    assert bool(result.problems) == fails
    if fails:
        assert "return: 1 of 1 rows differ beyond exact equality" in result.problems[0]
    assert result.of_tolerance == pytest.approx(0.1, rel=0.05)  # in units of the golden tolerance either way


def test_the_kind_line_names_the_kind_its_overrides_and_both_counts():
    checks = {"a": golden.SAME_KIND, "b": golden.OTHER_KIND, "c": golden.OTHER_KIND}
    line = golden.kind_line(checks, HERE)
    assert line.startswith("golden rows on CPU kind amd-25-1-1-0000aaaa (torch AVX2; no code path overridden): ")
    assert "exact on 1 of 3 cases (written on this kind), within tolerance on 2 (another or unrecorded kind;" in line
    overridden = HERE | {"torch_capability": "DEFAULT", "overrides": {"ATEN_CPU_CAPABILITY": "default"}}
    assert "(torch DEFAULT; code paths overridden: ATEN_CPU_CAPABILITY=default)" in golden.kind_line(checks, overridden)
