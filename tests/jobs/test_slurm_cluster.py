"""The pipeline through a real SLURM cluster, one node on this machine (tests/slurm/cluster.sh):

- `snakemake --executor slurm --workflow-profile profiles/slurm` on a tiny configuration
  (tests/slurm/config.yaml) to the report, with one training job's process killed half-way
  (SIGKILL) and another job cancelled with `scancel` (which snakemake-executor-plugin-slurm 2.8.0
  alone would wait on for ever: drlbench.jobs.slurm), both retried; every run then has its
  manifest;
- a run whose training needs several allocations of a partition with a one-minute MaxTime
  (tests/slurm/long.yaml): it stops itself before each allocation ends and requeues its job, and
  its rows and parameters are those of the same run trained in one go; no job asks for more than
  the partition allows, and a limit above the partition's is refused before anything is submitted;
- the states the plugin misses (cancelled, preempted, pending for a reason that cannot change),
  recognized from the real squeue's and sacct's words;
- the workflow's Snakemake killed (SIGKILL) while a run trains, unlocked and started again: it
  adopts the live job (one job in all, no retry, no two jobs of the run at once) and the rows are
  those of the run trained in one go;
- a read error injected on a checkpoint's state file (drlbench.jobs.faults) after a kill: that
  job fails, the checkpoint stays, the next retry resumes from it, and the rows are the same;
- a held job (JobHeldAdmin) ended as a failure after cluster.held_checks status checks and named
  by workflow/status.py, while a job pending on the drained node beside it waits and runs once
  the node is resumed;
- an association's MaxWall (the account's, then the user's) below cluster.max_runtime refused
  before anything is submitted.

tests/slurm/recorded/ holds what squeue and sacct print on this cluster for such cases.

Runs only with DRLBENCH_SLURM_TEST=1 (it installs SLURM with apt-get and needs root); .ci/run
sets it where the machine allows. DRLBENCH_SLURM_VENV names a virtual environment that already
has envs/requirements.txt and envs/slurm-requirements.txt; otherwise one is made (about a minute),
unless this interpreter's has the plugin already."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from helpers import ROOT, assert_same_run
from slurm_cluster import (
    MARKS,
    ONE_RUN,
    SNAKEMAKE_SECONDS,
    TRAINED_PER_ALLOCATION_S,
    accounted,
    epoch_steps_for,
    finish,
    newest_job,
    planned,
    queued,
    sbatch,
    sh,
    snakemake_slurm,
    start_snakemake,
    steps_per_second,
    stop_test_jobs,
    wait_until,
)

from drlbench.jobs import checkpoint_paths, slurm
from drlbench.jobs.status import run_states
from drlbench.plan import runs
from drlbench.plan.config import load_config, selected_studies
from drlbench.plan.studies import plan_of
from drlbench.store.outputs import read_manifest

pytestmark = MARKS


CONFIGS = ["config.yaml", ".test/config.yaml", "tests/slurm/config.yaml"]


KILL_WAIT_SECONDS = 600


@pytest.fixture(scope="module")
def repo(tmp_path_factory):
    """The repository's tracked files, copied: the run writes results/ and .snakemake/ there."""
    copy = tmp_path_factory.mktemp("repo")
    for name in sh("git", "ls-files", "-z", cwd=ROOT).split("\0"):
        if name and (ROOT / name).is_file():
            (copy / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, copy / name)
    return copy


def job_of(key, heartbeat):
    """The SLURM job id training `key`: from its checkpoint heartbeat, else from squeue (the
    plugin puts the job's wildcards in its comment)."""
    try:
        data = json.loads(heartbeat.read_text())
        for name, value in data.items():
            if "slurm" in name.lower() and value:
                return str(value)
    except (OSError, ValueError, AttributeError):
        pass
    digest = key.split("/")[1].rpartition("-")[2]
    for line in sh("squeue", "-h", "-o", "%i %k").splitlines():
        job, _, comment = line.partition(" ")
        if digest in comment:
            return job
    return None


def training_pid(job):
    """The pid of the job's training process (the train rule's script), or None."""
    for line in sh("scontrol", "listpids", job).splitlines()[1:]:
        pid = int(line.split()[0])
        try:
            if b"train.py" in Path(f"/proc/{pid}/cmdline").read_bytes():
                return pid
        except OSError:
            continue
    return None


def kill_training(job):
    """SIGKILL the job's training process (the train rule's script), as the OOM killer would."""
    for line in sh("scontrol", "listpids", job).splitlines()[1:]:
        pid = int(line.split()[0])
        try:
            if b"train.py" in Path(f"/proc/{pid}/cmdline").read_bytes():
                os.kill(pid, signal.SIGKILL)
                return pid
        except (OSError, ProcessLookupError):
            continue
    return None


def test_slurm_run_survives_a_killed_job(cluster, python, repo):
    config = load_config(*(ROOT / name for name in CONFIGS))
    config["studies"] = selected_studies(config)
    plan = plan_of(config)
    victim = next(key for key in plan.specs if "/TRPO-" in key)
    log = repo / runs.LOGS_DIR / f"{victim}.log"
    directory = checkpoint_paths.checkpoint_dir(victim, repo)
    cancelled_key = next(key for key in plan.specs if "/A2C-" in key)
    cancelled_directory = checkpoint_paths.checkpoint_dir(cancelled_key, repo)

    env = os.environ | {"SBATCH_ACCOUNT": cluster["ACCOUNT"], "SBATCH_PARTITION": cluster["PARTITION"]}
    command = [
        "timeout",
        "-s",
        "KILL",
        str(SNAKEMAKE_SECONDS),
        python,
        "-m",
        "snakemake",
        "--executor",
        "slurm",
        "--workflow-profile",
        "profiles/slurm",
        "--jobs",
        "2",
        "--slurm-init-seconds-before-status-checks",
        "2",
        "--seconds-between-status-checks",
        "2",
        "--configfile",
        *CONFIGS,
    ]
    start = time.monotonic()
    with open(repo / "snakemake.out", "w") as out:
        process = subprocess.Popen(command, cwd=repo, env=env, stdout=out, stderr=subprocess.STDOUT)
        killed = cancelled = None
        deadline = time.monotonic() + KILL_WAIT_SECONDS
        while process.poll() is None and time.monotonic() < deadline and not (killed and cancelled):
            if not killed and checkpoint_paths.finished_checkpoints(directory):  # half-way: its first checkpoint is on disk
                killed = job_of(victim, checkpoint_paths.heartbeat_path(directory))
                if not (killed and kill_training(killed)):
                    killed = None
            if not cancelled and checkpoint_paths.finished_checkpoints(cancelled_directory):
                cancelled = job_of(cancelled_key, checkpoint_paths.heartbeat_path(cancelled_directory))
                if cancelled:
                    sh("scancel", cancelled)
            time.sleep(0.2)
        process.wait()
    output = (repo / "snakemake.out").read_text()
    print(f"SLURM run: {time.monotonic() - start:.0f} s, the training process of job {killed} killed, job {cancelled} cancelled")
    assert process.returncode == 0, output[-6000:]
    assert killed, f"never caught {victim} half-way:\n{output[-6000:]}"
    assert cancelled, f"never caught {cancelled_key} half-way:\n{output[-6000:]}"

    states = sh("sacct", "-n", "-X", "-P", "-o", "JobID,State,Account")
    assert f"{killed}|FAILED" in states, states
    assert f"{cancelled}|CANCELLED by 0" in states, states
    assert f"SLURM job {cancelled} cancelled" in output, output[-6000:]  # seen as failed, then retried
    assert all(line.endswith("|" + cluster["ACCOUNT"]) for line in states.splitlines()), states  # the profile's $SBATCH_ACCOUNT
    assert "Trying to restart job" in output or "attempt" in output.lower(), output[-6000:]
    assert (repo / "results/report/report.html").exists()
    for key in plan.specs:
        assert (repo / runs.run_outputs(key)["manifest"]).exists(), key
    # The retry resumed from the checkpoint rather than starting again (the trainer's resume code).
    assert "resuming from checkpoint at step" in log.read_text(), log.read_text()[-3000:]
    assert not (repo / checkpoint_paths.CHECKPOINTS_DIR).exists() or not any((repo / checkpoint_paths.CHECKPOINTS_DIR).rglob("epoch-*"))
    assert {state.state for state in run_states(plan, repo).values()} == {"finished"}
    assert "Read in" in sh(python, "workflow/status.py", "--configfile", *CONFIGS[1:], cwd=repo)  # the command, on the same files


#: Training the long run is to take about this many allocations of tests/slurm/long.yaml's one minute.
ALLOCATIONS = 4


def test_a_run_longer_than_the_partition_allows_is_trained_over_allocations_exactly(cluster, python, repo, tmp_path):
    overlay = repo / "tests" / "slurm" / "long.yaml"
    configs = ["config.yaml", "tests/slurm/long.yaml"]

    def plan_now():
        config = load_config(*(repo / name for name in configs))
        config["studies"] = selected_studies(config)
        return config, plan_of(config)

    config, plan = plan_now()
    (key,) = plan.specs
    rate = steps_per_second(plan.specs[key], tmp_path)
    epochs = config["studies"]["general"]["epochs"]
    epoch_steps = max(1, round(rate * ALLOCATIONS * TRAINED_PER_ALLOCATION_S / epochs / 32)) * 32  # a2c's rollouts: 32 steps
    text = overlay.read_text()
    overlay.write_text(text.replace("epoch_steps: 32768", f"epoch_steps: {epoch_steps}"))
    config, plan = plan_now()
    (key,) = plan.specs
    spec = plan.specs[key]
    print(f"{rate:.0f} training steps/s here: {epochs} epochs of {epoch_steps} steps")

    # A limit over the partition's: refused before anything is submitted, naming both.
    jobs_before = sh("sacct", "-n", "-X", "-P", "-o", "JobID")
    (repo / "over.yaml").write_text("cluster: {max_runtime: 5}\n")
    command, env = snakemake_slurm(python, cluster["SHORT"], cluster["ACCOUNT"], [*configs, "over.yaml"])
    refused = subprocess.run(["timeout", "-s", "KILL", "300", *command], cwd=repo, env=env, capture_output=True, text=True)
    assert refused.returncode != 0
    assert "'cluster.max_runtime' is 5 minutes, but partition 'short' (MaxTime) allows at most 1 min" in refused.stdout + refused.stderr, refused.stderr[-3000:]
    assert sh("sacct", "-n", "-X", "-P", "-o", "JobID") == jobs_before

    # The same run in one go, beside the cluster's (its own directory, this machine's second core).
    spec_file = tmp_path / "spec.json"
    spec_file.write_text(json.dumps(spec))
    one_go = {name: tmp_path / "one_go" / file for name, file in runs.OUTPUTS.items()}
    reference = subprocess.Popen(
        [sys.executable, "-c", ONE_GO, str(spec_file), json.dumps({k: str(v) for k, v in one_go.items()}), str(tmp_path / "one_go" / "checkpoints")],
        stderr=subprocess.PIPE,
        text=True,
    )
    command, env = snakemake_slurm(python, cluster["SHORT"], cluster["ACCOUNT"], configs, "--until", "train")
    start = time.monotonic()
    done = subprocess.run(["timeout", "-s", "KILL", str(SNAKEMAKE_SECONDS), *command], cwd=repo, env=env, capture_output=True, text=True)
    seconds = time.monotonic() - start
    assert reference.wait(timeout=SNAKEMAKE_SECONDS) == 0, reference.stderr.read()[-3000:]
    output = done.stdout + done.stderr
    assert done.returncode == 0, output[-6000:]

    out = {name: repo / runs.run_outputs(key)[name] for name in runs.OUTPUTS}
    manifest = read_manifest(out["manifest"])
    resumed = manifest["execution"]["resumed_at"]
    print(f"SLURM run over {len(resumed) + 1} allocations in {seconds:.0f} s, resumed at steps {resumed}")
    assert len(resumed) >= 2, (resumed, output[-3000:])  # three allocations at least
    assert any(steps % epoch_steps for steps in resumed)  # stopped inside an epoch
    assert_same_run(spec, one_go, out)
    assert "Trying to restart" not in output  # continuing spent no retry
    # Every allocation was the same SLURM job, requeued: none was a retry's new submission.
    allocations = manifest["execution"]["allocations"]
    assert [a["from_step"] for a in allocations] == [0, *resumed]
    assert len({a["slurm_job_id"] for a in allocations}) == 1 and allocations[0]["slurm_job_id"] is not None

    accounted = [line.split("|") for line in sh("sacct", "-n", "-X", "-P", "-o", "JobID,Partition,TimelimitRaw,State").splitlines()]
    ours = [row for row in accounted if row[1] == cluster["SHORT"]]
    assert ours and all(int(row[2]) <= 1 for row in ours), accounted  # no job asked for more than the partition's minute
    assert {state.state for state in run_states(plan, repo).values()} == {"finished"}


ONE_GO = """
import json, sys
from pathlib import Path
from drlbench.jobs.train import train
spec, out = json.loads(Path(sys.argv[1]).read_text()), json.loads(sys.argv[2])
train(spec, {k: Path(v) for k, v in out.items()}, eval_envs=2, keep_snapshots="all", checkpoint_dir=Path(sys.argv[3]))
"""


def test_the_states_the_plugin_misses_are_recognized_on_a_real_cluster(cluster):
    """squeue's and sacct's own words for a cancelled job, a preempted one and one whose request
    exceeds its partition's MaxTime, through drlbench.jobs.slurm.ended_jobs (the executor hook's
    query)."""
    name = "drlbench-states"
    account = ["-A", cluster["ACCOUNT"], "-J", name]
    try:
        never = sbatch(*account, "-p", cluster["SHORT"], "--time=5", "--wrap", "sleep 300")
        low = sbatch(*account, "-p", cluster["PARTITION"], "-c", "2", "--wrap", "sleep 300")
        wait_until(lambda: "RUNNING" in sh("squeue", "-h", "-j", low, "-o", "%T"))
        sbatch("-A", cluster["ACCOUNT"], "-J", "drlbench-urgent", "-p", cluster["URGENT"], "-c", "2", "--wrap", "sleep 1")
        cancelled = sbatch(*account, "-p", cluster["PARTITION"], "--wrap", "sleep 300")
        sh("scancel", cancelled)
        endings = wait_until(lambda: (found := slurm.ended_jobs(name, [never, low, cancelled])) and len(found) == 3 and found)
        assert "PartitionTimeLimit" in endings[never].reason and endings[never].cancel
        assert "preempted" in endings[low].reason
        assert "cancelled" in endings[cancelled].reason and not endings[cancelled].cancel
    finally:
        subprocess.run(["scancel", "-n", name])


# ---- A restarted workflow, an injected read error, a held job, a drained node, an association's limit ----
# (tests/slurm/recorded/ holds what squeue and sacct print for these cases on this cluster.)


#: The status checks a held job is given before it is ended as a failure (cluster.held_checks).
#: (snakemake-executor-plugin-slurm 2.8.0 spaces them 2 s, 12 s, 22 s, ... apart while no job of its ends.)
HELD_CHECKS = 2


#: Upper bounds on a Snakemake run refused before it submits anything, and on one whose held job is ended.
REFUSAL_SECONDS = 300


HELD_SECONDS = 180


def jobs_of(key, after):
    """[(job id, start, end, state)] of the jobs after job `after` whose comment names the run
    `key`, oldest first. sacct fills a job's Comment only once it ends
    (tests/slurm/recorded/sacct-comment-while-running.txt): squeue's until then."""
    wildcards = key.replace("/", "_")  # the plugin's comment: rule_train_wildcards_Hopper-v4_A2C-<digest>_<seed>
    live = dict(line.split("|", 1) for line in sh("squeue", "-h", "--states=all", "-o", "%i|%k").splitlines())
    found = []
    for job, comment, start, end, state in accounted(after + 1, "JobIdRaw,Comment,Start,End,State"):
        if (comment or live.get(job, "")).endswith(wildcards):
            found.append((job, start, end, state))
    return sorted(found, key=lambda row: int(row[0]))


def assert_no_overlap(jobs):
    """No two of the jobs ran at the same time (sacct's Start and End, whole seconds; a job that
    never started has Start None or Unknown, one still running End Unknown)."""
    from datetime import datetime

    def moment(text):
        try:
            return datetime.fromisoformat(text)
        except ValueError:
            return None

    spans = sorted((moment(start), moment(end) or datetime.max) for _, start, end, _ in jobs if moment(start))
    for (_, end), (start, _) in zip(spans, spans[1:]):
        assert end <= start, f"two jobs of the run overlap: {jobs}"


ONE_GO_WITH = """
import json, sys
from pathlib import Path
from drlbench.jobs.train import train
spec, out, protocol = json.loads(Path(sys.argv[1]).read_text()), json.loads(sys.argv[2]), json.loads(sys.argv[3])
train(spec, {k: Path(v) for k, v in out.items()}, eval_envs=protocol["eval_envs"], keep_snapshots=protocol["snapshots"], checkpoint_dir=Path(sys.argv[4]))
"""


def one_go(config, spec, directory):
    """The same run trained in one go beside the cluster (this machine's other core): (Popen, its outputs)."""
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "spec.json").write_text(json.dumps(spec))
    out = {name: directory / file for name, file in runs.OUTPUTS.items()}
    protocol = {"eval_envs": config["protocol"]["eval_envs"], "snapshots": config["protocol"]["snapshots"]}
    arguments = [str(directory / "spec.json"), json.dumps({k: str(v) for k, v in out.items()}), json.dumps(protocol), str(directory / "checkpoints")]
    return subprocess.Popen([sys.executable, "-c", ONE_GO_WITH, *arguments], stderr=subprocess.PIPE, text=True), out


def job_texts(repo, *outputs):
    """Snakemake's outputs, the runs' logs and the SLURM jobs' logs, together."""
    texts = list(outputs)
    for pattern in (f"{runs.LOGS_DIR}/**/*.log", ".snakemake/slurm_logs/**/*.log"):
        texts += [path.read_text(errors="replace") for path in sorted(Path(repo).glob(pattern))]
    return "\n".join(texts)


def test_a_restarted_workflow_adopts_the_live_job_of_its_killed_predecessor(cluster, python, fresh_repo, tmp_path, rate):
    """The workflow's Snakemake killed (SIGKILL) while a run trains, unlocked, started again with
    the same arguments: the live job is adopted, not submitted again: one job in all, no retry,
    no two jobs of the run at once, and the run's rows those of the same run trained in one go."""
    began = time.monotonic()
    epoch_steps = epoch_steps_for(rate, 4)  # ten epochs of about 4 s: the restart (about 20 s) comes well before the end
    (fresh_repo / "adopt.yaml").write_text(f"studies: {{general: {{epochs: 10, epoch_steps: {epoch_steps}}}}}\n")
    configs = [*ONE_RUN, "adopt.yaml"]
    config, plan, key, spec = planned(fresh_repo, configs)
    directory = checkpoint_paths.checkpoint_dir(key, fresh_repo)
    before = newest_job()
    reference, reference_out = one_go(config, spec, tmp_path / "one_go")

    first = again = None
    try:
        first, command, env = start_snakemake(python, cluster, fresh_repo, configs, fresh_repo / "first.out", "--until", "train")
        wait_until(lambda: first.poll() is not None or checkpoint_paths.finished_checkpoints(directory), KILL_WAIT_SECONDS)
        assert first.poll() is None, (fresh_repo / "first.out").read_text()[-6000:]
        (job, _, _, _), *others = jobs_of(key, before)
        assert not others and queued(job) and queued(job)[0] == "RUNNING", (job, others, queued(job))
        os.kill(first.pid, signal.SIGKILL)  # the workflow's process alone: its job goes on
        first.wait(timeout=60)
        killed_at = time.monotonic()

        unlocked = subprocess.run(["timeout", "-s", "KILL", "300", *command, "--unlock"], cwd=fresh_repo, env=env, capture_output=True, text=True)
        assert unlocked.returncode == 0, (unlocked.stdout + unlocked.stderr)[-3000:]
        still = queued(job)
        again, _, _ = start_snakemake(python, cluster, fresh_repo, configs, fresh_repo / "again.out", "--until", "train")
        output = finish(again, fresh_repo / "again.out")
    finally:
        stop_test_jobs(first, before)
        stop_test_jobs(again, before)
    assert still and still[0] == "RUNNING", f"job {job} had ended ({still}) before the restart: the run is too short to show adoption"
    assert again.returncode == 0, output[-6000:]

    jobs = jobs_of(key, before)
    print(f"adoption: {time.monotonic() - began:.0f} s in all, {time.monotonic() - killed_at:.0f} s from the kill; jobs {jobs}")
    assert [row[0] for row in jobs] == [job], jobs  # adopted: never submitted again
    assert jobs[0][3] == "COMPLETED", jobs
    assert_no_overlap(jobs)
    assert "Trying to restart" not in output, output[-6000:]  # no retry spent
    assert reference.wait(timeout=SNAKEMAKE_SECONDS) == 0, reference.stderr.read()[-3000:]
    out = {name: fresh_repo / runs.run_outputs(key)[name] for name in runs.OUTPUTS}
    manifest = read_manifest(out["manifest"])
    assert {a["slurm_job_id"] for a in manifest["execution"]["allocations"]} == {job}, manifest["execution"]
    assert_same_run(spec, reference_out, out)
    assert {state.state for state in run_states(plan, fresh_repo).values()} == {"finished"}


def test_a_read_error_on_a_checkpoint_fails_its_job_and_the_retry_resumes_from_it(cluster, python, fresh_repo, tmp_path, rate):
    """The training process killed after its first checkpoint; the retry's first read of the
    checkpoint's state file fails with EIO (drlbench.jobs.faults, armed only then through its
    marker file): that job fails and leaves the checkpoint, the next retry resumes from it, and
    the rows are those of the same run trained in one go."""
    from drlbench.jobs import checkpoints, faults

    began = time.monotonic()
    state_file = getattr(checkpoints, "_STATE", "state.pkl")
    epoch_steps = epoch_steps_for(rate, 2)
    (fresh_repo / "eio.yaml").write_text(f"studies: {{general: {{epochs: 4, epoch_steps: {epoch_steps}}}}}\n")
    configs = [*ONE_RUN, "eio.yaml"]
    config, plan, key, spec = planned(fresh_repo, configs)
    directory = checkpoint_paths.checkpoint_dir(key, fresh_repo)
    marker = tmp_path / "eio-injected"
    marker.touch()  # disarmed: the first training process (which writes state files) fails nothing
    before = newest_job()
    reference, reference_out = one_go(config, spec, tmp_path / "one_go")

    process = killed = kept = None
    try:
        process, _, _ = start_snakemake(
            python, cluster, fresh_repo, configs, fresh_repo / "snakemake.out", "--until", "train", env={faults.VARIABLE: f"{state_file}@{marker}"}
        )
        deadline = time.monotonic() + KILL_WAIT_SECONDS
        while process.poll() is None and time.monotonic() < deadline and kept is None:
            if not killed and checkpoint_paths.finished_checkpoints(directory):
                running = [row[0] for row in jobs_of(key, before) if row[3] == "RUNNING"]
                marker.unlink(missing_ok=True)  # armed for the next training process: the retry's
                if running and kill_training(running[-1]):
                    killed = running[-1]
                else:
                    marker.touch()
            if killed and marker.exists():  # the retry's read failed: what it leaves
                kept = [steps for steps, _ in checkpoint_paths.finished_checkpoints(directory)]
            time.sleep(0.1)
        output = finish(process, fresh_repo / "snakemake.out")
    finally:
        stop_test_jobs(process, before)
    texts = job_texts(fresh_repo, output)
    jobs = jobs_of(key, before)
    print(f"read error: {time.monotonic() - began:.0f} s, the training of job {killed} killed, checkpoints {kept} when the read failed; jobs {jobs}")
    assert killed, f"never caught {key} after its first checkpoint:\n{output[-6000:]}"
    assert kept, f"the injected read error never happened, or left no checkpoint:\n{output[-6000:]}"
    assert process.returncode == 0, output[-6000:]
    assert f"injected by {faults.VARIABLE}" in texts, texts[-6000:]
    assert [row[3] for row in jobs] == ["FAILED", "FAILED", "COMPLETED"] and jobs[0][0] == killed, jobs  # the kill, the read error, the retry
    assert_no_overlap(jobs)
    execution = read_manifest(fresh_repo / runs.run_outputs(key)["manifest"])["execution"]
    assert execution["resumed_at"] == [max(kept)], (execution, kept)  # from the checkpoint the failed read left
    assert [(a["slurm_job_id"], a["from_step"]) for a in execution["allocations"]] == [(killed, 0), (jobs[2][0], max(kept))], execution
    assert reference.wait(timeout=SNAKEMAKE_SECONDS) == 0, reference.stderr.read()[-3000:]
    assert_same_run(spec, reference_out, {name: fresh_repo / runs.run_outputs(key)[name] for name in runs.OUTPUTS})


def test_a_held_job_ends_as_a_failure_while_a_job_on_a_drained_node_waits_and_then_runs(cluster, python, fresh_repo):
    """Two runs' jobs pending on the only node, drained (`Nodes required for job are DOWN, DRAINED
    ...`); one of them held (`scontrol hold`: JobHeldAdmin). After cluster.held_checks status
    checks the held one ends as a failure (no retry here: --retries 0), cancelled, and
    workflow/status.py names its job; the other, seen by the same checks, is not ended: once the
    node is resumed it runs, as its run's one job, and its run finishes."""
    began = time.monotonic()
    (fresh_repo / "held.yaml").write_text(f"cluster: {{held_checks: {HELD_CHECKS}}}\nstudies: {{general: {{seeds: 2}}}}\n")
    configs = [*ONE_RUN, "held.yaml"]
    config = load_config(*(fresh_repo / name for name in configs))
    config["studies"] = selected_studies(config)
    plan = plan_of(config)
    held_key, drained_key = sorted(plan.specs)
    node = sh("hostname", "-s").strip()
    before = newest_job()
    process = None
    sh("scontrol", "update", f"nodename={node}", "state=drain", "reason=drlbench-test")
    try:
        process, _, _ = start_snakemake(python, cluster, fresh_repo, configs, fresh_repo / "snakemake.out", "--until", "train", "--retries", "0")

        def both_pending():  # the first for the drained node; the other, behind it, for Priority at first
            jobs = {key: [row[0] for row in jobs_of(key, before)] for key in (held_key, drained_key)}
            if process.poll() is not None:
                return True
            if all(len(found) == 1 for found in jobs.values()):
                reasons = [queued(job) or ("", "") for (job,) in jobs.values()]
                if all(state == "PENDING" for state, _ in reasons) and any("DRAINED" in reason for _, reason in reasons):
                    return jobs[held_key][0], jobs[drained_key][0]
            return None

        found = wait_until(both_pending, KILL_WAIT_SECONDS)
        assert process.poll() is None, (fresh_repo / "snakemake.out").read_text()[-6000:]
        held, drained = found
        sh("scontrol", "hold", held)
        assert queued(held) == ("PENDING", "JobHeldAdmin"), queued(held)
        reason = wait_until(lambda: (r := (queued(drained) or ("", ""))[1]) and "DRAINED" in r and r)
        held_at = time.monotonic()
        wait_until(lambda: process.poll() is not None or (queued(held) or ("gone",))[0] != "PENDING", HELD_SECONDS)
        ended_after = time.monotonic() - held_at
        waiting, alive = queued(drained), process.poll() is None  # seen by as many status checks as the held one
        sh("scontrol", "update", f"nodename={node}", "state=resume")
        resumed_at = time.monotonic()
        output = finish(process, fresh_repo / "snakemake.out")
    finally:
        subprocess.run(["scontrol", "update", f"nodename={node}", "state=resume"], capture_output=True)
        stop_test_jobs(process, before)
    status = sh(python, "workflow/status.py", "--configfile", *configs[1:], cwd=fresh_repo)
    jobs = {key: jobs_of(key, before) for key in (held_key, drained_key)}
    print(
        f"held job and drained node: {time.monotonic() - began:.0f} s in all; job {held} held, ended {ended_after:.0f} s later; "
        f"job {drained} pending for {reason!r}, done {time.monotonic() - resumed_at:.0f} s after the resume; jobs {jobs}"
    )
    assert alive and waiting and waiting[0] == "PENDING", (waiting, output[-6000:])  # not ended for the drained node
    assert process.returncode != 0, output[-6000:]  # the held run failed
    assert f"SLURM job {held}" in output and "held" in output.lower(), output[-6000:]
    assert [(row[0], row[3]) for row in jobs[held_key]] == [(held, "CANCELLED by 0")], jobs  # cancelled, not retried
    assert [(row[0], row[3]) for row in jobs[drained_key]] == [(drained, "COMPLETED")], jobs  # waited, then ran once
    assert "Trying to restart" not in output, output[-6000:]
    states = run_states(plan, fresh_repo)
    assert (states[held_key].state, states[drained_key].state) == ("failed", "finished"), states
    assert "## Failed" in status and f"SLURM job {held}" in status.split("## Failed", 1)[1], status


def test_an_association_limit_below_max_runtime_is_refused_before_anything_is_submitted(cluster, python, fresh_repo):
    """A MaxWall of the account's association (inherited by the user's), then of the user's own,
    below cluster.max_runtime: refused before the first submission (sacct shows no new job), the
    message naming the association."""
    began = time.monotonic()
    (fresh_repo / "over.yaml").write_text("cluster: {max_runtime: 5}\n")
    configs = [*ONE_RUN, "over.yaml"]
    before = newest_job()
    for entity in (["account", cluster["ACCOUNT"]], ["user", "root"]):
        sh("sacctmgr", "-i", "modify", *entity, "set", "MaxWall=1")
        try:
            command, env = snakemake_slurm(python, cluster["PARTITION"], cluster["ACCOUNT"], configs, "--until", "train")
            refused = subprocess.run(["timeout", "-s", "KILL", str(REFUSAL_SECONDS), *command], cwd=fresh_repo, env=env, capture_output=True, text=True)
        finally:
            sh("sacctmgr", "-i", "modify", *entity, "set", "MaxWall=-1")
            stop_test_jobs(None, before)
        output = refused.stdout + refused.stderr
        assert refused.returncode != 0, output[-6000:]
        assert "cluster.max_runtime" in output and "association" in output.lower(), (entity, output[-6000:])
        assert newest_job() == before, accounted(before + 1, "JobIdRaw,Comment,State")
    print(f"association limit: {time.monotonic() - began:.0f} s for both refusals")
