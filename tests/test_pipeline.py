"""The whole pipeline through Snakemake on the test configuration (.test/config.yaml, every
study): one train job per distinct run, a report with a chapter per study, exact reruns,
deleted outputs rebuilt, an edited hyperparameter reruns exactly its runs, a partial report
trains nothing, a bad config stops before any job, lint is clean."""

import base64
import json
import re
import shutil
import subprocess
import sys

import pandas as pd
import pytest
import yaml
from browser_checks import check_report, chromium_or_skip
from helpers import ROOT, TEST_CONFIG, distinct_runs, snakemake, user_entry, write_user_package

from drlbench.plan import runs
from drlbench.plan.config import load_config
from drlbench.plan.products import figures_of
from drlbench.plan.studies import plan_of
from drlbench.plan.thesis_claims import VERDICTS, load_claims
from drlbench.report import browser
from drlbench.stats.hypothesis import holm

pytestmark = pytest.mark.slow


def job_counts(result):
    counts = {}
    for line in (result.stdout + result.stderr).splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit():
            counts[parts[0]] = int(parts[1])
    return counts


@pytest.fixture(scope="module")
def config():
    return load_config(ROOT / "config.yaml", TEST_CONFIG)


@pytest.fixture(scope="module")
def plan(config):
    return plan_of(config)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory, config):
    workdir = tmp_path_factory.mktemp("pipeline")
    planned = job_counts(snakemake(workdir, "-n", "--quiet", "rules"))
    assert planned["train"] == len(distinct_runs(config))  # a run two studies need is one job
    snakemake(workdir, "--cores", "2")
    return workdir


def key_of(plan, study, environment, algo, variant, seed=0):
    return next(
        key
        for label, key in plan.labels.items()
        if (label.study, label.environment, label.algo, label.variant, label.seed) == (study, environment, algo, variant, seed)
    )


def test_the_readmes_pandas_lines_read_the_results(workdir, monkeypatch):
    """The README's example of reading the results, run as written in a finished results tree."""
    block = re.search(r"```python\n(.*?)```", (ROOT / "README.md").read_text(), re.S).group(1)
    monkeypatch.chdir(workdir)
    names = {}
    exec(compile(block, "README.md", "exec"), names)
    assert {"mean", "ci_low", "ci_high"} <= set(names["curves"].columns) and len(names["curves"])
    assert set(names["episodes"]["run"]) == {names["index"]["run"].iloc[0]} and len(names["episodes"])


def test_report_has_a_chapter_per_study(workdir, config):
    report = (workdir / "results/report/report.html").read_text()
    figures = [figure for study in config["studies"] for figure in figures_of(config, study)]
    tasks = [env.split("/")[1] for study in config["studies"].values() for env in dict.fromkeys(study["environments"])]
    analysis = 2 * len(tasks) + 2 * len(config["studies"])  # bias and cost per task; profiles and scores per study
    assert report.count("data:image/png;base64,") == len(figures) + analysis
    chapters = [
        report.index(f'<h2 id="{key}"')
        for key in ["summary", *(f"study-{name}" for name in config["studies"]), "claims", "comparisons", "across", "discussed", "method"]
    ]
    assert chapters == sorted(chapters)  # the findings first, method and versions last
    assert report.index('<nav id="contents">') < chapters[0]
    assert all(f"<td>{claim['id']}</td>" in report for claim in load_claims())  # every claim, evaluated or not run here
    assert f"Figure {len(figures) + analysis}." in report and "Table 1." in report
    for study in config["studies"].values():
        assert study["title"] in report
    assert "Thesis: Figure 4.20." in report and "Thesis: Figure 4.32." in report  # normalization A2C, network Hopper
    assert "5734400 = 350 x 16384" in report  # the normalization study's epoch contradiction, stated
    assert "Hopper-v4" in report and "dm_control/cheetah-run-v0" in report
    assert "Where Stable Baselines 2.10 and Stable-Baselines3 differ" in report
    assert "trpo_mpi/trpo_mpi.py:356" in report and "sb3_contrib/trpo/trpo.py:341-346" in report  # sources, both sides
    assert "Final epoch: default − sb3" in report  # the port study's table of final-epoch differences
    assert "critic.optimizer_learning_rate_at_start" in report  # the full hyperparameter table
    assert "Partial report" not in report


def test_statistics_tables(workdir, config):
    comparisons = pd.read_parquet(workdir / "results/statistics/comparisons.parquet")
    assert set(comparisons["study"]) == set(config["studies"])
    assert comparisons.loc[comparisons["study"] == "port", "p"].isna().all()  # one seed: rows kept, no test
    for _, family in comparisons.groupby("family"):
        assert family["p_holm"].to_numpy() == pytest.approx(holm(family["p"].to_numpy()), nan_ok=True)
    claims = pd.read_parquet(workdir / "results/statistics/claims.parquet")
    assert len(claims) == len(load_claims()) and set(claims["verdict"]) <= set(VERDICTS)
    assert (claims["verdict"] != "not run here").sum() >= 10  # the test config runs gym/hopper's a2c, trpo, ddpg, sac
    scores = pd.read_parquet(workdir / "results/statistics/scores.parquet")
    assert set(scores["study"]) == set(config["studies"]) and scores["score"].notna().all()


def test_report_in_a_browser(workdir, config, tmp_path):
    """Headless Chromium renders the report: not blank, its script ran, every image decoded."""
    chromium_or_skip()
    report = workdir / "results/report/report.html"
    problems = check_report(report, tmp_path, expected_images=report.read_text().count("data:image/png;base64,"))
    assert problems == []


#: Records where the report's scale notice lies in the window, once the page has laid out.
MEASURE_NOTICE = """<script>window.addEventListener("load", () => {
  const box = document.getElementById("scale").getBoundingClientRect();
  Object.assign(document.body.dataset, {noticeTop: box.top, noticeBottom: box.bottom, width: window.innerWidth});
});</script>"""


def test_the_first_screen_says_it_is_a_miniature(workdir, tmp_path):
    """At 1280 x 800, the first screen of a scaled run's report holds the whole statement of
    what a miniature is (the test configuration's report; the embedded default's says the same
    in the same place). The layout is measured in a window 1280 wide; headless Chromium's
    --dump-dom window is shorter than --window-size says, which moves nothing on the page."""
    chromium_or_skip()
    html = (workdir / "results/report/report.html").read_text()
    page = tmp_path / "report.html"
    page.write_text(html.replace("</body>", MEASURE_NOTICE + "</body>"))
    body = re.search(r"<body([^>]*)>", browser.dom(page, width=1280, height=800)).group(1)
    measured = dict(re.findall(r'data-(notice-top|notice-bottom|width)="([^"]+)"', body))
    assert float(measured["width"]) == 1280
    assert 0 <= float(measured["notice-top"]) < float(measured["notice-bottom"]) <= 800, measured
    notice = re.search(r'<div id="scale".*?</div>', html, re.S).group(0)
    assert "This is a miniature" in notice and "at this scale" in notice and "config/thesis.yaml" in notice


def test_tables(workdir, plan):
    seeds = pd.read_parquet(workdir / "results/general/seeds.parquet")
    assert list(seeds.columns[:7]) == ["study", "library", "task", "algo", "variant", "epoch", "seed"]
    assert sorted(seeds["epoch"].unique()) == [0, 1, 2]
    assert (seeds["length"] * seeds["episodes"]).max() <= 1000  # the counted episodes fit the budget
    assert seeds.loc[seeds["algo"] == "ddpg", "entropy"].isna().all() and seeds.loc[seeds["algo"] == "ddpg", "entropy_nonfinite"].eq(0).all()
    assert seeds.loc[seeds["algo"] == "sac", "entropy"].notna().all()
    index = pd.read_parquet(workdir / "results/network/index.parquet")
    assert index["finished"].all() and set(index["run"]) == set(plan.keys_of("network"))
    assert set(pd.read_parquet(workdir / "results/normalization/aggregate.parquet")["epoch"]) == set(range(7))
    log = (workdir / f"results/logs/train/{plan.keys_of('general')[0]}.log").read_text()
    assert all(f"run {plan.keys_of('general')[0]}:" in line for line in log.splitlines() if " INFO " in line)
    assert "evaluation 2/2" in log and "steps/s" in log and "ETA" in log


def test_a_prefix_shared_run_is_read_not_retrained(workdir, plan):
    """The general study's trpo on gym/hopper (2 epochs of 128 steps) is the first half of the
    normalization study's (6 epochs of 64): one run, read at every other point."""
    key = key_of(plan, "general", "gym/hopper", "trpo", "normalized")
    assert key == key_of(plan, "normalization", "gym/hopper", "trpo", "normalized")
    general, normalization = (pd.read_parquet(workdir / f"results/{study}/seeds.parquet") for study in ("general", "normalization"))

    def of(seeds):
        label = (seeds["library"] == "gym") & (seeds["task"] == "hopper") & (seeds["algo"] == "trpo") & (seeds["variant"] == "normalized")
        return seeds[label].drop(columns=["study", "epoch"]).reset_index(drop=True)

    theirs = of(normalization)
    pd.testing.assert_frame_equal(of(general), theirs[theirs["timesteps"].isin([0, 128, 256])].reset_index(drop=True))
    assert set(normalization.loc[normalization["timesteps"].isin(theirs["timesteps"]), "epoch"]) == set(range(7))


def test_final_models_load(workdir, plan):
    from stable_baselines3 import SAC

    from drlbench.protocol.sb2 import SAC as SB2SAC

    key = key_of(plan, "general", "dmc/cheetah", "sac", "default")
    model = SB2SAC.load(workdir / runs.run_outputs(key)["final"] / "model.zip")  # the class its manifest names
    assert model.num_timesteps == 2 * 128
    native = key_of(plan, "port", "dmc/cheetah", "sac", "sb3")
    assert SAC.load(workdir / runs.run_outputs(native)["final"] / "model.zip").num_timesteps == 2 * 128  # SB3 alone
    assert (workdir / runs.run_outputs(key_of(plan, "general", "gym/hopper", "ddpg", "default"))["final"] / "vecnormalize.pkl").exists()


def test_rerun_seed_reproduces_rows_and_nothing_else(workdir, plan):
    key = key_of(plan, "general", "gym/hopper", "ddpg", "default", seed=1)
    outputs = runs.run_outputs(key)
    before = pd.read_parquet(workdir / outputs["evaluation"])
    training_before = pd.read_parquet(workdir / outputs["training_episodes"])
    others = [p for p in (workdir / "results/runs").rglob("*.parquet") if f"/{key}/" not in str(p)]
    mtimes = {p: p.stat().st_mtime_ns for p in others}
    shutil.rmtree(workdir / runs.run_dir(key))
    counts = job_counts(snakemake(workdir, "-n", "--quiet", "rules"))
    assert counts["train"] == 1 and counts["aggregate"] == 3  # the general, network and contenders studies read it
    snakemake(workdir, "--cores", "2")
    pd.testing.assert_frame_equal(before, pd.read_parquet(workdir / outputs["evaluation"]))
    pd.testing.assert_frame_equal(training_before, pd.read_parquet(workdir / outputs["training_episodes"]))
    assert {p: p.stat().st_mtime_ns for p in others} == mtimes


def _truncated(path):
    """Cut a file to half its bytes (the first file of a directory)."""
    path = next(iter(sorted(path.iterdir()))) if path.is_dir() else path
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    return path


def tree_state(root):
    """Every file under `root` with its size and modification time: what a dry run must not change."""
    return {path: (path.stat().st_size, path.stat().st_mtime_ns) for path in root.rglob("*") if path.is_file()}


@pytest.mark.parametrize(
    "output, damage",
    [
        ("snapshots", "deleted"),
        ("final", "deleted"),
        ("training_episodes", "deleted"),
        ("evaluation", "deleted"),
        ("evaluation", "truncated"),
        ("final", "truncated"),
    ],
)
def test_a_deleted_or_damaged_output_is_rebuilt(workdir, plan, output, damage):
    # Snakemake declares a run's manifest alone; the run's other files are checked against the
    # sizes it records, and a run that no longer matches is set aside (its manifest renamed) and trained.
    key = key_of(plan, "general", "gym/hopper", "sac", "default")
    paths = {name: workdir / path for name, path in runs.run_outputs(key).items()}
    saved = workdir.parent / f"saved-{output}-{damage}"
    shutil.copytree(workdir / runs.run_dir(key), saved)
    try:
        if damage == "deleted":
            shutil.rmtree(paths[output]) if paths[output].is_dir() else paths[output].unlink()
        else:
            _truncated(paths[output])
        files_before = tree_state(workdir / "results")
        result = snakemake(workdir, "-n", "--quiet", "rules")
        assert job_counts(result)["train"] == 1  # listed by the dry run ...
        said = result.stdout + result.stderr
        assert f"{runs.run_dir(key)}: {runs.OUTPUTS[output]}" in said and "would be set aside" in said
        assert tree_state(workdir / "results") == files_before  # ... which changes no file
        if (output, damage) == ("evaluation", "truncated"):  # a real run sets it aside, then trains it alone
            result = snakemake(workdir, "--cores", "1", targets=[str(paths["manifest"].relative_to(workdir))])
            said = result.stdout + result.stderr
            assert f"is now {runs.DAMAGED_MANIFEST}" in said and job_counts(result)["train"] == 1
            assert runs.damage(key, workdir) is None and not paths["manifest"].with_name(runs.DAMAGED_MANIFEST).exists()
    finally:
        shutil.rmtree(workdir / runs.run_dir(key))
        shutil.copytree(saved, workdir / runs.run_dir(key))
        shutil.rmtree(saved)
    assert "train" not in job_counts(snakemake(workdir, "-n", "--quiet", "rules"))  # restored: nothing to do


def test_every_run_leaves_event_files_that_tensorboard_reads_back_to_its_rows(workdir, plan):
    """TensorBoard's own reader on each run's event files: the evaluation rows' mean return at
    each point's step (float32, as add_scalar stores it), and each run's own allocation log."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    from drlbench.jobs import live

    for key, spec in plan.specs.items():
        accumulator = EventAccumulator(str(live.tensorboard_dir(key, workdir)), size_guidance={"scalars": 0})
        accumulator.Reload()
        rows = pd.read_parquet(workdir / runs.run_outputs(key)["evaluation"])
        means = rows.groupby("timesteps")["return"].mean()
        found = [(event.step, event.value) for event in accumulator.Scalars("eval/return")]
        assert [step for step, _ in found] == runs.Schedule.from_data(spec["schedule"]).points(), key
        assert all(abs(value - means.loc[step]) <= 1e-6 * max(1.0, abs(means.loc[step])) for step, value in found), key
        assert list(live.allocation_logs_dir(key, workdir).glob("*.log")), key


def test_a_run_finished_while_snakemake_was_gone_stays_finished(workdir, plan):
    """Snakemake marks a job's output incomplete when it starts the job, and a Snakemake killed
    meanwhile never clears the mark; rerun-incomplete would delete the manifest of a run its job
    finished since and train it again. The workflow's main process clears the mark of a finished
    run's intact manifest before it builds the DAG."""
    key = key_of(plan, "general", "gym/hopper", "sac", "default")
    manifest = runs.run_outputs(key)["manifest"]
    written = (workdir / manifest).stat().st_mtime_ns
    marker = workdir / ".snakemake" / "incomplete" / base64.urlsafe_b64encode(manifest.encode()).decode()
    marker.parent.mkdir(parents=True, exist_ok=True)
    marker.write_text(json.dumps({"external_jobid": None}))  # as Snakemake's FilePersistence marks a started job
    result = snakemake(workdir, "--cores", "1", targets=[manifest])
    assert "train" not in job_counts(result), result.stdout[-3000:] + result.stderr[-3000:]
    assert (workdir / manifest).stat().st_mtime_ns == written and not marker.exists()


def test_editing_one_hyperparameter_reruns_exactly_its_runs(workdir, config, tmp_path):
    overlay = tmp_path / "edit.yaml"
    overlay.write_text(yaml.safe_dump({"algorithms": {"ddpg": {"hyperparameters": {"tau": 0.002}}}}))
    edited = load_config(ROOT / "config.yaml", TEST_CONFIG, overlay)
    changed = set(plan_of(edited).specs) - set(plan_of(config).specs)
    assert changed and all("/DDPG-" in key for key in changed)
    ddpg = {key for label, key in plan_of(edited).labels.items() if label.algo == "ddpg"}
    assert changed == ddpg
    assert job_counts(snakemake(workdir, "-n", "--quiet", "rules", overlay=overlay))["train"] == len(ddpg)


def test_editing_an_execution_setting_reruns_nothing(workdir, tmp_path):
    # protocol.eval_envs changes no row: neither the runs nor the statistics and report (whose
    # params hold only the config they read) run again.
    overlay = tmp_path / "eval_envs.yaml"
    overlay.write_text(yaml.safe_dump({"protocol": {"eval_envs": 3}}))
    assert job_counts(snakemake(workdir, "-n", "--quiet", "rules", overlay=overlay)) == {}


def test_partial_report_trains_nothing_and_counts_what_is_missing(workdir, plan, tmp_path):
    partial = tmp_path / "partial"
    shutil.copytree(workdir / "results", partial / "results")
    missing = key_of(plan, "general", "dmc/cheetah", "sac", "default", seed=1)
    shutil.rmtree(partial / runs.run_dir(missing))
    result = snakemake(partial, "--cores", "1", "--config", "partial=True", targets=["report"])
    assert "train" not in job_counts(result)
    assert not (partial / runs.run_dir(missing)).exists()
    report = " ".join((partial / "results/partial/report/report.html").read_text().split())
    assert "Partial report" in report
    assert f"{len(plan.specs) - 1} of the {len(plan.specs)} distinct runs" in report
    assert "Runs still missing" in report
    assert "Finished: 7 of 8 runs." in report  # the captions of the general study's cheetah figures: 4 algorithms x 2 seeds
    index = pd.read_parquet(partial / "results/partial/general/index.parquet")
    assert (~index["finished"]).sum() == 1
    aggregate = pd.read_parquet(partial / "results/partial/general/aggregate.parquet")
    assert set(aggregate.loc[(aggregate["task"] == "cheetah") & (aggregate["algo"] == "sac"), "n"]) == {1}


def test_plan_prints_the_counts(workdir, plan):
    """Also: the default profile (profiles/default) is found, so no --cores is needed."""
    result = snakemake(workdir, targets=["plan"])
    assert "Using workflow specific profile" in result.stderr
    assert f"Distinct runs (training jobs): {len(plan.specs)} for {len(plan.labels)} runs asked for." in result.stdout


def test_snakemake_report(workdir):
    snakemake(workdir, "--report", "snakemake-report.html")
    assert (workdir / "snakemake-report.html").stat().st_size > 10000


def test_bad_config_fails_before_any_job(tmp_path):
    (tmp_path / "bad.yaml").write_text(yaml.safe_dump({"studies": {"general": {"algorithms": ["a2c", "dqn"]}}}))
    result = snakemake(tmp_path, "--cores", "1", overlay=tmp_path / "bad.yaml", check=False)
    assert result.returncode != 0
    output = result.stdout + result.stderr
    assert "studies.general.algorithms[1]" in output and "'dqn'" in output and "'sac'" in output
    assert not (tmp_path / "results").exists()


def test_lint_is_clean(tmp_path):
    result = snakemake(tmp_path, "--lint", check=False)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Congratulations" in result.stdout + result.stderr


def user_overlay(tmp_path, **entry):
    """A tiny study of a user's own class (tests/protocol/test_algorithm_classes.py's package), alone."""
    site = write_user_package(tmp_path / "site")
    algorithm = user_entry() | entry
    overlay = {
        "protocol": {"epoch_steps": 128},
        "algorithms": {"mine": algorithm},
        "studies": {
            "mine": {
                "title": "A user's own class",
                "environments": ["gym/hopper"],
                "algorithms": ["mine", "sac"],
                "variants": ["default"],
                "seeds": 2,
                "epochs": 1,
            }
        },
        "select_studies": ["mine"],
    }
    (tmp_path / "mine.yaml").write_text(yaml.safe_dump(overlay))
    return site, tmp_path / "mine.yaml"


def run_with_site(workdir, site, overlay, *args):
    import os

    command = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--directory", str(workdir)]
    command += ["--configfile", str(ROOT / "config.yaml"), str(overlay), *args]
    env = os.environ | {"PYTHONPATH": os.pathsep.join(filter(None, [str(site), os.environ.get("PYTHONPATH", "")]))}
    return subprocess.run(command, capture_output=True, text=True, cwd=workdir, env=env)


def test_a_users_class_runs_through_a_tiny_study(tmp_path, monkeypatch):
    from drlbench.plan import software

    site, overlay = user_overlay(tmp_path)
    result = run_with_site(tmp_path, site, overlay, "--cores", "2")
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    monkeypatch.syspath_prepend(str(site))  # for this process's plan, as PYTHONPATH was for Snakemake's
    software._distributions.cache_clear()
    plan = plan_of(load_config(ROOT / "config.yaml", overlay))
    software._distributions.cache_clear()
    mine = [key for label, key in plan.labels.items() if label.study == "mine" and label.algo == "mine"]
    assert len(mine) == 2 and all("/MyAgent-" in key for key in mine)
    manifest = json.loads((tmp_path / runs.run_outputs(mine[0])["manifest"]).read_text())
    assert manifest["identity"]["algorithm"]["package"] == {"name": "myagents", "version": "0.1.0"}
    seeds = pd.read_parquet(tmp_path / "results" / "mine" / "seeds.parquet")
    assert set(seeds["algo"]) == {"mine", "sac"} and seeds.loc[seeds["algo"] == "mine", "entropy"].notna().all()
    html = (tmp_path / "results" / "report" / "report.html").read_text()
    assert "A user&#39;s own class" in html or "A user's own class" in html


def test_a_bad_algorithm_entry_fails_before_any_job(tmp_path):
    site, overlay = user_overlay(tmp_path, hyperparameters={"learning_starts": 50, "train_freq": 1, "extra_exploraton": 0.1})
    result = run_with_site(tmp_path, site, overlay, "--cores", "1")
    output = result.stdout + result.stderr
    assert result.returncode != 0
    assert "config key 'algorithms.mine.hyperparameters.extra_exploraton'" in output and "extra_exploration" in output
    assert not (tmp_path / "results" / "runs").exists()


def test_export_is_a_valid_data_package_that_reads_back_to_the_same_numbers(workdir, plan):
    from frictionless import validate
    from rliable import metrics

    from drlbench.analysis.export import read_package, score_matrices

    snakemake(workdir, "--cores", "1", "export")
    descriptor = workdir / "results" / "export" / "datapackage.json"
    report = validate(str(descriptor))
    assert report.valid, report.flatten(["rowNumber", "fieldName", "type", "note"])[:10]
    package = read_package(descriptor)
    assert package.descriptor["version"] and package.descriptor["drlbench"]["protocol_version"] == runs.PROTOCOL_VERSION
    # The runs' own rows, every one, in (run, timesteps, episode) order
    own = pd.concat([pd.read_parquet(workdir / runs.run_outputs(key)["evaluation"]) for key in sorted(plan.specs)], ignore_index=True)
    own = own.sort_values(["run", "timesteps", "episode"], kind="stable").reset_index(drop=True)
    pd.testing.assert_frame_equal(package.tables["episodes"], own)  # the same dtypes too: null entropy is not NaN
    identities = {row.run: json.loads(row.identity) for row in package.tables["runs"].itertuples()}
    assert identities == {key: spec["identity"] for key, spec in plan.specs.items()}
    for study in ("general", "contenders"):
        seeds = pd.read_parquet(workdir / "results" / study / "seeds.parquet")
        exported = package.tables["seeds"][package.tables["seeds"]["study"] == study].reset_index(drop=True)
        pd.testing.assert_frame_equal(exported, seeds)
        # rliable's IQM on the exported scores is the report's (their bootstrap intervals differ by method)
        matrices, tasks = score_matrices(package, study)
        intervals = pd.read_parquet(workdir / "results" / "statistics" / "score_intervals.parquet")
        scope = "all libraries" if len({task.split("/")[0] for task in tasks}) > 1 else tasks[0].split("/")[0]
        iqm = intervals[(intervals["study"] == study) & (intervals["statistic"] == "IQM") & (intervals["scope"] == scope)]
        assert set(matrices) == set(iqm["arm"])
        for arm, matrix in matrices.items():
            assert matrix.shape == (2, len(tasks))
            assert metrics.aggregate_iqm(matrix) == pytest.approx(iqm.loc[iqm["arm"] == arm, "value"].iloc[0], rel=1e-12, abs=0)
