"""A run kept on the CPU kind it started on (cluster.cpu_kind_features) through a real SLURM
cluster, one node on this machine (tests/slurm/cluster.sh), the node given the feature `kindA`
(`scontrol update ... AvailableFeatures`, which lasts until the controller restarts):

- a constrained job whose only node is drained waits (its reason is recorded here), and the
  status hook does not end it;
- an ordinary user (added here: the cluster runs its jobs as root) may requeue-hold their own
  running job, set its Features while it pends, and release it: the workflow's mechanism needs no
  more rights than a job's owner has;
- the long run of tests/slurm/long.yaml in the `short` partition (one minute) requeues itself held,
  the hook gives it the run's constraint and releases it, and it runs again with Features=kindA;
  that allocation is then cancelled (`scancel`), and Snakemake's retry, a new job, asks for kindA
  too (the train rule's `constraint` resource) and runs the run to its end.

Needs DRLBENCH_SLURM_TEST=1 (as tests/jobs/test_slurm_cluster.py, whose fixtures and helpers it
shares: tests/jobs/slurm_cluster.py); about four minutes."""

import re
import stat
import subprocess
import time
from pathlib import Path

import pytest
from slurm_cluster import (
    MARKS,
    TRAINED_PER_ALLOCATION_S,
    epoch_steps_for,
    finish,
    newest_job,
    planned,
    queued,
    sbatch,
    sh,
    start_snakemake,
    stop_test_jobs,
    wait_until,
)

from drlbench.jobs import slurm
from drlbench.jobs.status import run_states

pytestmark = MARKS

#: The run of tests/slurm/long.yaml, in the `short` partition, with the kinds set (an overlay of the test's).
CONFIGS = ["config.yaml", "tests/slurm/long.yaml", "kinds.yaml"]
#: An ordinary user for the steps whose rights matter.
USER = "drlbenchkind"
#: Upper bounds only: the Snakemake run takes about four minutes (each status check up to 50 s apart here).
RUN_SECONDS = 600


def job_fields(job: str) -> dict[str, str]:
    """`scontrol show job <job> -o` as {key: value} (values without spaces: those read here); {} once it is gone."""
    out = subprocess.run(["scontrol", "show", "job", job, "-o"], capture_output=True, text=True)
    return dict(re.findall(r"(\w+)=(\S*)", out.stdout)) if out.returncode == 0 else {}


def as_user(*command: str) -> str:
    """A command's output, run as USER."""
    return sh("runuser", "-u", USER, "--", *command, cwd="/tmp")


def add_user(account: str) -> None:
    """USER, on this machine and in the cluster's accounting under `account`."""
    if subprocess.run(["id", USER], capture_output=True).returncode != 0:
        sh("useradd", "--system", "--no-create-home", USER)
    subprocess.run(["sacctmgr", "-i", "add", "user", USER, f"Account={account}"], capture_output=True)
    # Its job's script lies in slurmd's spool, under pytest's directory (mode 700): let USER pass through.
    spool = Path(slurm.controller_config()["SlurmdSpoolDir"])
    for directory in [spool, *spool.parents]:
        if str(directory) not in ("/", "/tmp"):
            directory.chmod(directory.stat().st_mode | stat.S_IXOTH)


@pytest.fixture(scope="module")
def node(cluster):
    """The cluster's node, given the feature kindA (and drained nowhere at the end)."""
    name = sh("sinfo", "-h", "-N", "-o", "%N").split()[0]
    sh("scontrol", "update", f"nodename={name}", "AvailableFeatures=kindA", "ActiveFeatures=kindA")
    assert job_fields_node(name)["AvailableFeatures"] == "kindA"
    yield name
    subprocess.run(["scontrol", "update", f"nodename={name}", "state=resume"], capture_output=True)


def job_fields_node(name: str) -> dict[str, str]:
    """`scontrol show node <name> -o` as {key: value}."""
    return dict(re.findall(r"(\w+)=(\S*)", sh("scontrol", "show", "node", name, "-o")))


def test_a_constrained_job_on_drained_nodes_waits_and_a_user_may_constrain_their_held_job(cluster, node):
    after = newest_job()
    account = ["-A", cluster["ACCOUNT"], "-p", cluster["PARTITION"]]
    try:
        sh("scontrol", "update", f"nodename={node}", "state=drain", "reason=kinds-test")
        waiting = sbatch(*account, "-J", "kinds-drained", "--constraint=kindA", "--wrap", "sleep 1")
        wait_until(lambda: (found := queued(waiting)) and found[1] not in ("None", "") and found)
        time.sleep(6)  # a scheduling pass (sched_interval=5) past its submission: the reason it waits with
        state, reason = queued(waiting)
        print(f"a constrained job whose node is drained: {state} ({reason})")
        assert state == "PENDING" and reason not in slurm.PENDING_FOREVER | slurm.BOUNDED_REASONS, reason
        hooks = slurm.Hooks(held_checks=1, kind_features=("kindA",))
        for _ in range(3):  # past held_checks: never counted, never ended
            assert slurm.ended_jobs("kinds-drained", [waiting], hooks=hooks) == {} and hooks.held == {}
        subprocess.run(["scancel", waiting])
        sh("scontrol", "update", f"nodename={node}", "state=resume")

        # What the workflow does to a job, done by the job's owner.
        add_user(cluster["ACCOUNT"])
        job = as_user("sbatch", "--parsable", "--requeue", "--output", "/dev/null", *account, "--wrap", "sleep 120").strip().split(";")[0]
        try:
            wait_until(lambda: job_fields(job).get("JobState") == "RUNNING", 60)
        except AssertionError as error:
            raise AssertionError(f"{USER}'s job {job} did not start: {job_fields(job)}; {sh('sinfo', '-N', '-o', '%N %T %f')}") from error
        as_user("scontrol", "requeuehold", job)
        state, reason = wait_until(lambda: (found := queued(job)) and found[0] == "PENDING" and found[1] == slurm.REQUEUE_HELD and found, 60)
        assert slurm.hold_of(state, reason) == slurm.REQUEUE_HELD
        as_user("scontrol", "update", f"jobid={job}", "Features=kindA")
        as_user("scontrol", "release", job)
        fields = wait_until(lambda: (found := job_fields(job)).get("JobState") == "RUNNING" and found, 90)
        assert fields["Features"] == "kindA" and fields["Restarts"] == "1" and fields["UserId"].startswith(USER), fields
    finally:
        subprocess.run(["scontrol", "update", f"nodename={node}", "state=resume"], capture_output=True)
        stop_test_jobs(None, after)


def test_a_requeued_and_a_retried_job_ask_for_the_runs_cpu_kind(cluster, python, fresh_repo, rate, node):
    # Training of about one and a half allocations: one self-requeue, then the cancelled allocation's retry finishes it.
    steps = epoch_steps_for(rate, 0.75 * TRAINED_PER_ALLOCATION_S)
    (fresh_repo / "kinds.yaml").write_text(f"cluster: {{cpu_kind_features: [kindA, kindB]}}\nstudies: {{general: {{epochs: 2, epoch_steps: {steps}}}}}\n")
    config, plan, key, spec = planned(fresh_repo, CONFIGS)
    after = newest_job()
    seen: dict[tuple[str, str], dict[str, str]] = {}  # {(job id, its restarts): its fields when seen running}
    waits: set[tuple[str, tuple[str, str]]] = set()  # (job id, (state, reason)) while not running
    process = None
    short = {**cluster, "PARTITION": cluster["SHORT"]}
    start = time.monotonic()
    try:
        process, _, _ = start_snakemake(python, short, fresh_repo, CONFIGS, fresh_repo / "snakemake.out", "--until", "train")
        cancelled = None
        while process.poll() is None and time.monotonic() - start < RUN_SECONDS:
            for job in sh("squeue", "-h", "-o", "%i|%k").split():
                job_id, _, comment = job.partition("|")
                fields = job_fields(job_id)
                if comment == slurm.comment_of(key) and fields.get("JobState") == "RUNNING":
                    seen[job_id, fields["Restarts"]] = fields
                elif comment == slurm.comment_of(key):
                    waits.add((job_id, queued(job_id) or ("gone", "")))
            requeued = [seen_as for seen_as in seen if seen_as[1] != "0"]
            if cancelled is None and requeued and seen[requeued[0]]["Features"] == "kindA":
                time.sleep(3)  # into its allocation, so that the retry is a new job of the same run
                cancelled = requeued[0][0]
                sh("scancel", cancelled)
            time.sleep(1)
        output = finish(process, fresh_repo / "snakemake.out", seconds=max(1, RUN_SECONDS - (time.monotonic() - start)))
    finally:
        stop_test_jobs(process, after)
    seconds = time.monotonic() - start
    print(f"the run over its allocations and a retry in {seconds:.0f} s; jobs seen running: { {seen_as: f['Features'] for seen_as, f in seen.items()} }")
    print(f"waiting: {sorted(waits)}")  # the hold, released at the hook's next check, is seen where a check of this loop fell in it
    assert process.returncode == 0, output[-6000:]
    first = min(seen, key=lambda seen_as: (int(seen_as[0]), int(seen_as[1])))
    assert first[1] == "0" and seen[first]["Features"] in ("(null)", ""), seen  # the first allocation: any node
    assert cancelled is not None, (seen, output[-3000:])  # the requeued job ran again with the run's kind
    retries = [seen_as for seen_as in seen if int(seen_as[0]) > int(cancelled)]
    assert retries and all(seen[job]["Features"] == "kindA" for job in retries), seen  # the retry, a new job, asked for it too
    assert f"run {key} started on node {node}: its later allocations and retries ask for kindA" in output, output[-3000:]
    assert "Trying to restart" in output  # the cancelled allocation was retried
    assert {state.state for state in run_states(plan, fresh_repo).values()} == {"finished"}
