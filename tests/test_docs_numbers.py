"""Numbers in prose that cannot drift: a count the docs state (studies, golden cases, classes,
algorithms, tasks, claims, the embedded default's runs) is the code's; the planner's printout,
the threads table and the README's measurements are what the code, the throughput table and
docs/performance.md hold; every link between the pages lands on a heading; performance.md's
tables are dated, newest first, and name the machines one way; a commit the docs name is in the
history. Reads only this repository (the configs, the golden table, git) and takes seconds."""

import json
import re
import shutil
import subprocess
from datetime import datetime
from pathlib import Path

import pandas as pd
import pytest
import yaml
from helpers import ROOT

from drlbench._moved import real_path
from drlbench.plan.config import load_config, seeds_of
from drlbench.plan.registry import class_policy_type
from drlbench.plan.studies import plan_of, study_steps
from drlbench.plan.thesis import THESIS_ALGORITHMS, THESIS_ENVIRONMENTS, THESIS_LIBRARIES, THESIS_STUDIES
from drlbench.report.plan_tables import plan_text, planned_costs, read_throughput

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
#: Where counts are stated in prose: the pages, and the comments of the configs.
PROSE = [*PAGES, ROOT / "config.yaml", ROOT / "config" / "learn.yaml", ROOT / "config" / "thesis.yaml", ROOT / ".test" / "config.yaml"]
PERFORMANCE = ROOT / "docs" / "performance.md"
GOLDEN = json.loads((ROOT / "tests" / "golden" / "golden.json").read_text())

WORDS = {w: n for n, w in enumerate("zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen fifteen sixteen".split())}
NUMBER = rf"(\d+|{'|'.join(WORDS)})"


def _value(token: str) -> int:
    return int(token) if token.isdigit() else WORDS[token.lower()]


def _text(path: Path) -> str:
    """A page without its fenced code blocks (a YAML comment there is not a heading, a command's
    output not prose); a config file as its comments only."""
    text = path.read_text()
    if path.suffix == ".md":
        return re.sub(r"^```.*?^```", "", text, flags=re.MULTILINE | re.DOTALL)
    return "\n".join(line.split("#", 1)[1] for line in text.splitlines() if "#" in line)


def _stated(pattern: str):
    """(file, line, match) for every match of pattern in PROSE (case-insensitive, across line breaks)."""
    for path in PROSE:
        text = _text(path)
        for match in re.finditer(pattern, text, flags=re.IGNORECASE):
            yield f"{path.relative_to(ROOT)}:{text.count(chr(10), 0, match.start()) + 1}", match


@pytest.fixture(scope="module")
def config():
    return load_config(ROOT / "config.yaml")


@pytest.fixture(scope="module")
def thesis():
    config = load_config(ROOT / "config.yaml", ROOT / "config" / "thesis.yaml")
    plan = plan_of(config)
    return config, plan, read_throughput()


def test_every_count_of_studies_is_the_configs_or_the_thesiss(config):
    """A count of studies after "the thesis's" (or before "of Chapter 4") is Chapter 4's; any other
    ("all three studies" of a configuration that holds five) is the configuration's."""
    counts = {"thesis": len(THESIS_STUDIES), "config": len(config["studies"])}
    wrong = []
    for where, match in _stated(rf"\b(all|the|thesis's|its)\s+{NUMBER}\s+studies\b(.{{0,16}})"):
        whose = "thesis" if match[1].lower() == "thesis's" or re.match(r"\s*\(?of (Chapter 4|the thesis)|\s*\(Chapter 4", match[3]) else "config"
        if _value(match[2]) != counts[whose]:
            wrong.append(f"{where}: {match[0]!r} (the {whose} has {counts[whose]})")
    assert not wrong, "\n".join(wrong)


def test_every_count_of_golden_cases_classes_algorithms_tasks_and_claims_is_the_codes(config):
    claims = yaml.safe_load((ROOT / "workflow" / "resources" / "thesis_claims.yaml").read_text())["claims"]
    counts = {
        rf"\b{NUMBER}\s+(tiny runs|golden (cases|runs|rows' cases))\b": len(GOLDEN["cases"]),
        rf"\b(?:all|the)\s+{NUMBER}\s+(algorithm\s+)?classes\b": len(_config_classes(config)),
        rf"\b{NUMBER}\s+algorithm rows\b|\ball\s+{NUMBER}\s+algorithms\b": len(THESIS_ALGORITHMS),
        rf"\ball\s+{NUMBER}\s+(tasks|environments)\b": len(THESIS_ENVIRONMENTS),
        rf"\b{NUMBER}\s+libraries\b": len(THESIS_LIBRARIES),
        rf"\b{NUMBER}\s+(comparative\s+)?claims\b": len(claims),
    }
    wrong = []
    for pattern, count in counts.items():
        for where, match in _stated(pattern):
            number = next(group for group in match.groups() if group and re.fullmatch(NUMBER, group, re.IGNORECASE))
            if _value(number) != count:
                wrong.append(f"{where}: {match[0]!r} (the code has {count})")
    assert not wrong, "\n".join(wrong)


def test_the_embedded_defaults_runs_as_stated_are_the_plans(config):
    plan = plan_of(config)
    steps = max(study_steps(config, name)[1] for name in config["studies"])
    seeds = {len(seeds_of(study)) for study in config["studies"].values()}
    readme = (ROOT / "README.md").read_text()
    match = re.search(r"(\d+) runs of at most (\d+) training steps, (\d+) seeds, every\s+evaluation over (\d+) steps", readme)
    assert match, "README: the embedded default's runs are no longer stated as this test reads them"
    assert (int(match[1]), int(match[2]), {int(match[3])}, int(match[4])) == (len(plan.specs), steps, seeds, config["protocol"]["eval_steps"])
    studies = (ROOT / "docs" / "studies.md").read_text()
    match = re.search(r"(\d+) runs asked for, (\d+) trained", studies)
    assert match and (int(match[1]), int(match[2])) == (len(plan.labels), len(plan.specs))


def _config_classes(config) -> set[str]:
    """Every class config.yaml names, an algorithm's and its variants', as real module paths."""
    found = set()

    def walk(node):
        if isinstance(node, dict):
            found.update(real_path(value) for key, value in node.items() if key == "class")
            for value in node.values():
                walk(value)

    walk(config["algorithms"])
    return found


def test_golden_cases_cover_every_class_on_gym_hopper_and_both_kinds_per_library(config):
    """docs/protocol.md, Golden rows: every class config.yaml names has a Gym Hopper case, and each
    library an on-policy and an off-policy one."""
    cases = GOLDEN["cases"].values()
    on_hopper = {real_path(case["spec"]["identity"]["algorithm"]["class"]) for case in cases if case["environment"] == "gym/hopper"}
    assert _config_classes(config) <= on_hopper, sorted(_config_classes(config) - on_hopper)
    kinds = {}
    for case in cases:
        kind = class_policy_type(case["spec"]["identity"]["algorithm"]["class"])
        if kind is not None:
            kinds.setdefault(case["environment"].split("/")[0], set()).add(kind in ("on_policy", "recurrent"))
    assert {library: sorted(kind) for library, kind in kinds.items()} == {library: [False, True] for library in THESIS_LIBRARIES}


def test_the_thesis_plan_in_cluster_md_is_what_the_planner_prints(thesis):
    """docs/cluster.md copies `snakemake plan --configfile config/thesis.yaml` (its headings
    as sentences): every other line of the printout must be there as printed."""
    text = (ROOT / "docs" / "cluster.md").read_text()
    missing = [line for line in plan_text(*thesis).splitlines() if line.strip() and not line.startswith("#") and line not in text]
    assert not missing, "docs/cluster.md's plan differs from the planner's; paste the new printout:\n" + "\n".join(missing)


def test_the_contenders_cost_more_core_hours_than_the_rest_of_the_thesis(thesis):
    """What docs/studies.md and config/thesis.yaml say instead of a number that went stale."""
    costs = planned_costs(*thesis)
    contenders = costs["algo"].isin(["tqc", "crossq"])
    assert costs.loc[contenders, "core_hours"].sum() > costs.loc[~contenders, "core_hours"].sum()


def _table(text: str, after: str) -> list[list[str]]:
    """The cells of the first Markdown table after the line starting with `after`, header out."""
    lines = text[text.index(after) :].splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("|"))
    rows = []
    for line in lines[start + 2 :]:
        if not line.startswith("|"):
            break
        rows.append([cell.strip() for cell in line.strip("|").split("|")])
    return rows


#: docs/cluster.md's threads table: its row names as the throughput table's (algo, net) pairs.
THREAD_ROWS = {
    "A2C, TRPO, PPO1, PPO2 (32, 32)": [("a2c", "32x32"), ("trpo", "32x32"), ("ppo1", "32x32"), ("ppo2", "32x32")],
    "DDPG, TD3, SAC (32, 32)": [("ddpg", "32x32"), ("td3", "32x32"), ("sac", "32x32")],
    "DDPG (400, 300)": [("ddpg", "400x300")],
    "TD3 (400, 300)": [("td3", "400x300")],
    "SAC (400, 300)": [("sac", "400x300")],
    "TQC (256, 256)": [("tqc", "256x256")],
    "CrossQ (256, 256), critics (1024, 1024)": [("crossq", "256x256")],
}


def _span(values) -> str:
    low, high = f"{min(values):.2f}", f"{max(values):.2f}"
    return low if low == high else f"{low}-{high}"


def test_where_threads_pay_is_the_throughput_tables_two_threads_over_one():
    table = pd.read_csv(ROOT / "workflow" / "resources" / "throughput.csv").drop_duplicates(["environment", "algo", "net", "threads"])
    rates = table.set_index(["environment", "algo", "net", "threads"])
    text = (ROOT / "docs" / "cluster.md").read_text()
    environments = ["gym/hopper", "pybullet/hopper", "dmc/hopper"]
    rows = {row[0]: row[1:] for row in _table(text, "## Where threads pay")}
    assert set(rows) == set(THREAD_ROWS)
    for name, pairs in THREAD_ROWS.items():
        expected = [
            _span([rates.loc[(env, algo, net, 2), "train_steps_per_s"] / rates.loc[(env, algo, net, 1), "train_steps_per_s"] for algo, net in pairs])
            for env in environments
        ]
        assert rows[name] == expected, name
    evaluation = [
        row["eval_steps_per_s"] / rates.loc[(env, algo, net, 1), "eval_steps_per_s"] for (env, algo, net, threads), row in rates.iterrows() if threads == 2
    ]
    assert re.search(rf"{min(evaluation):.2f} to {max(evaluation):.2f} at two\s+threads", text), "the evaluation's span at two threads"
    # "the nine tasks measured at one thread only": the environments with no two-thread row.
    stated = re.search(rf"the {NUMBER} tasks measured at\s+one thread only", text)
    assert stated and _value(stated[1]) == (table.groupby("environment")["threads"].max() == 1).sum()


def test_the_readmes_measurements_are_performance_mds():
    """The README gives the default's and the learn preset's numbers once, with machine and date:
    each must be one of performance.md's, which holds them all."""
    readme = (ROOT / "README.md").read_text()
    learn = readme[readme.index("## See it learn") : readme.index("## What comes out")]
    stated = re.findall(r"\b\d+ min \d+ s\b|\b\d+ s\b", readme) + re.findall(r"(?<![\d.])\d+\.\d+(?![\d.])", learn)
    performance = PERFORMANCE.read_text()
    assert stated and not [number for number in stated if not re.search(rf"(?<![\d.]){re.escape(number)}(?![\d.])", performance)]


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading: its text lower-cased, without punctuation but hyphens and
    underscores, spaces as hyphens."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading).strip().lower()
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def _anchors(path: Path) -> tuple[str, set[str]]:
    """The page title's anchor and every heading's (a repeated one numbered as GitHub does)."""
    seen, title = {}, None
    for line in _text(path).splitlines():
        if match := re.match(r"(#{1,6}) (.+)", line):
            slug = _slug(match[2])
            count = seen.get(slug, 0)
            seen[slug] = count + 1
            if title is None and len(match[1]) == 1:
                title = slug
            if count:
                seen[f"{slug}-{count}"] = 1
    return title, set(seen)


def test_every_link_between_the_pages_lands_on_a_file_and_a_heading():
    """A link to `page.md#anchor` resolves to a heading of that page, and not to its title
    (`studies.md#runs-and-studies` once landed on the title of the same name)."""
    broken = []
    for path in PAGES:
        for target in re.findall(r"\]\(([^)\s]+)\)", _text(path)):
            if re.match(r"[a-z]+:", target):
                continue
            file, _, anchor = target.partition("#")
            page = (path.parent / file).resolve() if file else path
            if not page.exists():
                broken.append(f"{path.name}: {target} (no such file)")
            elif anchor:
                title, anchors = _anchors(page)
                if anchor not in anchors or anchor == title:
                    broken.append(f"{path.name}: {target} ({'the page title' if anchor == title else 'no such heading'})")
    assert not broken, "\n".join(broken)


def _dated_sections(text: str, section: str) -> list[tuple[datetime, str, str]]:
    """(date, machine, body) of each `### <day> <Month> <year>, <machine>` under `## section`."""
    part = text[text.index(f"\n## {section}") :]
    part = part[: part.find("\n## ", 1)] if "\n## " in part[1:] else part
    found = re.findall(r"^### (\d{1,2} \w+ \d{4}), ([^\n]+)\n(.*?)(?=^### |\Z)", part, flags=re.MULTILINE | re.DOTALL)
    return [(datetime.strptime(day, "%d %B %Y"), machine, body) for day, machine, body in found]


def test_performance_md_has_one_table_per_machine_and_day_newest_first():
    text = PERFORMANCE.read_text()
    machines = {row[0] for row in _table(text, "## The machines")}
    for section in ("Measurements, newest first", "History, newest first"):
        dated = _dated_sections(text, section)
        assert dated, section
        assert [date for date, _, _ in dated] == sorted((date for date, _, _ in dated), reverse=True), section
        assert {machine for _, machine, _ in dated} <= machines, section
    for date, machine, body in _dated_sections(text, "Measurements, newest first"):
        assert len(re.findall(r"^\|---", body, flags=re.MULTILINE)) == 1, f"{date:%d %B %Y}, {machine}: one table"


def test_the_machines_are_named_one_way_on_every_page():
    """As performance.md's machines table names them, 2-core AMD EPYC and 2-core Intel Xeon: not
    a bare "the Xeon" nor "@ 2.00GHz"; a CPU string in code is left alone."""
    wrong = []
    for path in PAGES:
        prose = re.sub(r"`[^`]*`", "", _text(path))
        for match in re.finditer(r"[\w'@., -]{0,16}\b(Xeon|EPYC)\b[\w@. ]{0,12}", prose):
            if not re.search(r"2-core (Intel Xeon|AMD EPYC)(?! @)", match[0]):
                wrong.append(f"{path.name}: {match[0].strip()!r}")
    assert not wrong, "\n".join(wrong)


def test_every_commit_the_docs_name_is_in_the_history():
    """A measurement names the commit it ran at; one rewritten away (df5428a) names nothing. The
    commits of other repositories (`github.com/... at <hash>`) are theirs."""
    if shutil.which("git") is None or subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--git-dir"], capture_output=True).returncode:
        pytest.skip("not a git checkout")
    named = set()
    for path in PROSE:
        for match in re.finditer(r"(github\.com/\S+ at )?\b([0-9a-f]{7,40})\b", path.read_text()):
            if not match[1] and re.search(r"[a-f]", match[2]) and re.search(r"\d", match[2]):
                named.add(match[2])
    assert named  # performance.md names the commits of its measurements
    missing = [h for h in sorted(named) if subprocess.run(["git", "-C", str(ROOT), "cat-file", "-e", f"{h}^{{commit}}"], capture_output=True).returncode]
    assert not missing, f"not in this repository's history: {missing}"
