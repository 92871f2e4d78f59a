"""The cluster's side without a cluster, from SLURM 22.05.8's recorded words (tests/slurm/recorded/):
SLURM's durations read; the time limit checked against a partition's MaxTime, its QOS's, the
requested or default QOS's and the association's MaxWall as SLURM applies them (an error naming
the source), over each of several partitions; the plugin's internals checked against the pin;
the jobs the executor plugin would wait on for ever recognized from squeue's and sacct's words
and ended (reported as errors, cancelled where they still sit in the queue, recorded for the
status command), holds counted per job until cluster.held_checks, pending reasons that pass left
waiting; the live jobs of an earlier invocation adopted (found by comment and directory, pending
duplicates cancelled, judged by id); the hooks failing safe; and a job's allocation end read from
squeue. tests/jobs/test_slurm_cluster.py does the same through a real cluster."""

import asyncio
import dataclasses
import json
import subprocess
from datetime import datetime
from types import SimpleNamespace
from typing import Any

import pytest
from helpers import ROOT

from drlbench.jobs import checkpoint_paths, slurm, status
from drlbench.jobs.allocation import Allocation, RequeueFailed, slurm_end_time


@pytest.mark.parametrize(
    "text, minutes",
    [("2-00:00:00", 2880), ("12:00:00", 720), ("00:02:00", 2), ("2:00", 2), ("30:30", 30.5), ("45", 45), ("UNLIMITED", None), ("N/A", None)],
)
def test_slurm_durations(text, minutes):
    assert slurm.slurm_minutes(text) == minutes


#: `scontrol show config` on the test cluster (slurm-wlm 22.05.8, Debian 12), the lines the hook reads.
CONFIG = "AccountingStorageEnforce = associations,limits,qos\nClusterName             = drlbench\nMinJobAge               = 300 sec\n"


def cluster(partitions, qos=None, calls=None):
    """A fake `run` answering scontrol and sacctmgr as a cluster with these partitions would."""

    def run(*command):
        if calls is not None:
            calls.append(command)
        if command[:3] == ("scontrol", "show", "config"):
            return CONFIG
        if command[:3] == ("scontrol", "show", "partition"):
            lines = [
                f"PartitionName={name} Default={'YES' if i == 0 else 'NO'} QoS={q} MaxTime={limit} State=UP"
                for i, (name, (limit, q)) in enumerate(partitions.items())
            ]
            if len(command) > 4:  # one partition by name
                found = [line for line in lines if line.startswith(f"PartitionName={command[3]} ")]
                if not found:
                    raise subprocess.CalledProcessError(1, command, stderr=f"Partition {command[3]} not found")
                return found[0]
            return "\n".join(lines)
        if command[:3] == ("sacctmgr", "-n", "-P"):
            return (qos or {}).get(command[5], "") + "\n"
        raise AssertionError(command)

    return run


def test_the_limit_is_checked_against_the_partition_and_its_qos():
    run = cluster({"day": ("1-00:00:00", "N/A"), "short": ("00:05:00", "N/A"), "capped": ("UNLIMITED", "halfday")}, {"halfday": "12:00:00", "tiny": "00:30:00"})
    slurm.check_time_limit(1440, "day", run=run)
    slurm.check_time_limit(1440, None, run=run)  # the default partition: day
    with pytest.raises(
        ValueError, match=r"'cluster.max_runtime' is 1440 minutes, but partition 'short' \(MaxTime\) allows at most 5 min: set cluster.max_runtime to 5"
    ):
        slurm.check_time_limit(1440, "short", run=run)
    with pytest.raises(ValueError, match=r"the partition's QOS 'halfday' \(MaxWall\) allows at most 720 min"):
        slurm.check_time_limit(1440, "capped", run=run)
    with pytest.raises(ValueError, match=r"the requested QOS 'tiny' \(MaxWall\) allows at most 30 min"):
        slurm.check_time_limit(60, "day", "tiny", run=run)
    slurm.check_time_limit(720, "capped", run=run)
    with pytest.raises(ValueError, match=r"SLURM partition 'nowhere' cannot be read \(Partition nowhere not found\)"):
        slurm.check_time_limit(60, "nowhere", run=run)


@pytest.mark.parametrize(
    "queued, accounted, expected, cancel",
    [
        (("CANCELLED", "None"), "CANCELLED by 1000", "cancelled", False),
        (None, "CANCELLED by 1000", "cancelled (CANCELLED by 1000)", False),
        (("PREEMPTED", "None"), "PREEMPTED", "preempted", True),
        (("PENDING", "PartitionTimeLimit"), None, "PartitionTimeLimit", True),
        (("PENDING", "QOSMaxWallDurationPerJobLimit"), None, "QOSMaxWallDurationPerJobLimit", True),
        (("PENDING", "AssocMaxCpuPerJobLimit"), None, "AssocMaxCpuPerJobLimit", True),
        (None, "REQUEUED", "last record REQUEUED", False),
    ],
)
def test_what_the_plugin_would_wait_on_for_ever_ends(queued, accounted, expected, cancel):
    end = slurm.ending(queued, accounted)
    assert end is not None and expected in end.reason and end.cancel is cancel


@pytest.mark.parametrize(
    "queued, accounted",
    [
        (("PENDING", "Priority"), None),
        (("PENDING", "Resources"), None),
        (("PENDING", "BeginTime"), "REQUEUED"),  # a job that requeued itself, waiting for its next allocation
        (("PENDING", "QOSMaxJobsPerUserLimit"), None),  # a count: it clears as other jobs end
        (("RUNNING", "None"), "RUNNING"),
        (("COMPLETED", "None"), "COMPLETED"),
        (None, "FAILED"),
        (None, "TIMEOUT"),
        (None, None),
    ],
)
def test_everything_else_is_the_plugins_to_judge(queued, accounted):
    assert slurm.ending(queued, accounted) is None


class FakeExecutor:
    """The executor interface's side of the plugin: check_active_jobs yields the running jobs."""

    def __init__(self):
        self.run_uuid, self.errors, self.passed = "uuid", [], []
        self.logger = SimpleNamespace(warning=print)

    async def check_active_jobs(self, active_jobs):
        self.passed.extend(job.external_jobid for job in active_jobs)
        for job in active_jobs:
            yield job

    def report_job_error(self, job, msg=None, aux_logs=None):
        self.errors.append((job.external_jobid, msg))


def test_the_hook_reports_endings_cancels_what_sits_in_the_queue_and_records_them(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    calls = []

    def run(*command):
        calls.append(command)
        if command[0] == "squeue":
            return "11|RUNNING|None\n12|CANCELLED|None\n13|PENDING|PartitionTimeLimit\n15|PENDING|BeginTime\n"
        if command[0] == "sacct":
            assert command[5] == "14"  # only what the controller no longer knows
            return "14|CANCELLED by 0\n"
        return ""

    class Executor(FakeExecutor):
        pass

    slurm.install(Executor, run)
    slurm.install(Executor, run)  # once only
    executor = Executor()
    jobs = [
        SimpleNamespace(external_jobid=str(i), aux={}, job=SimpleNamespace(name="train", wildcards={"run": f"gym-Hopper-v5/A2C-0123456789/{i}"}))
        for i in (11, 12, 13, 14, 15)
    ]

    async def collect():
        return [job.external_jobid async for job in executor.check_active_jobs(jobs)]

    assert asyncio.run(collect()) == ["11", "15"]
    assert executor.passed == ["11", "15"]
    assert [job for job, _ in executor.errors] == ["12", "13", "14"]
    assert ("scancel", "13") in calls and ("scancel", "12") not in calls
    state = status.run_state("gym-Hopper-v5/A2C-0123456789/13", 1000, tmp_path)
    assert state.state == "failed" and "PartitionTimeLimit" in state.note
    record = json.loads(checkpoint_paths.scheduler_path(checkpoint_paths.checkpoint_dir("gym-Hopper-v5/A2C-0123456789/12", tmp_path)).read_text())
    assert record["slurm_job_id"] == "12" and "cancelled" in record["error"]


def test_without_an_answer_from_squeue_the_plugin_judges_every_job():
    def run(*command):
        raise subprocess.CalledProcessError(1, command, stderr="slurm_load_jobs error: Unable to contact slurm controller")

    assert slurm.ended_jobs("uuid", ["1", "2"], run) == {}


def test_a_jobs_end_comes_from_squeue_or_slurms_variable():
    assert slurm_end_time("7", {"SLURM_JOB_END_TIME": "1766400000"}) == 1766400000.0
    seen = []

    def squeue(*command):
        seen.append(command)
        return "2026-12-22T12:34:56\n"

    end = slurm_end_time("7", {}, squeue)
    assert seen == [("squeue", "-h", "-j", "7", "-o", "%e")]
    assert end == pytest.approx(datetime(2026, 12, 22, 12, 34, 56).timestamp())
    assert slurm_end_time("7", {}, lambda *command: "N/A\n") is None
    allocation = Allocation(end=1000.0, stop_before=60.0, clock=lambda: 900.0)
    assert allocation.seconds_left() == 100.0
    assert not allocation.ends_within(30.0) and allocation.ends_within(50.0)
    assert Allocation().seconds_left() == float("inf") and not Allocation().ends_within(1e9)


def test_a_refused_requeue_says_what_to_allow():
    def refuse(*command):
        raise subprocess.CalledProcessError(1, command, stderr="Requested operation is presently disabled")

    with pytest.raises(RequeueFailed, match=r"scontrol requeue 7 failed \(Requested operation is presently disabled\).*sbatch --requeue"):
        Allocation(job_id="7").requeue(refuse)
    with pytest.raises(RequeueFailed, match="not a SLURM job"):
        Allocation().requeue(refuse)


def test_a_stop_before_the_whole_allocation_is_refused_naming_the_key(config):
    from drlbench.plan.config import ConfigError, check_config

    config["cluster"].update(max_runtime=5, stop_before=5)
    with pytest.raises(ConfigError, match=r"'cluster.stop_before': 5 minutes is not less than cluster.max_runtime \(5 minutes\)"):
        check_config(config)
    config["cluster"].update(max_runtime=0)
    with pytest.raises(ConfigError, match=r"'cluster.max_runtime'"):
        check_config(config)


# The words of SLURM 22.05.8 (Debian 12's slurm-wlm) on the test cluster (tests/slurm/cluster.sh),
# `squeue -h --states=all -o '%i|%T|%r'`, each case as tests/slurm/recorded/README.md lists it.
HELD_ADMIN = "2|PENDING|JobHeldAdmin"  # scontrol hold 2, as root
HELD_USER = "3|PENDING|JobHeldUser"  # scontrol hold 3, by its own user
LAUNCH_FAILED = "4|PENDING|launch failed requeued held"  # a prolog that exits 1
DRAINED = "5|PENDING|Nodes required for job are DOWN, DRAINED or reserved for jobs in higher priority partitions"
DRAINED_NODELIST = "6|PENDING|ReqNodeNotAvail, UnavailableNodes:vm"  # -w vm, vm drained
BAD_CONSTRAINTS = "7|PENDING|BadConstraints"  # --constraint=foo, foo taken off the node, node resumed
ASSOC_MAXWALL = "12|PENDING|AssocMaxWallDurationPerJobLimit"  # --time=5 under an association's MaxWall=1
QOS_MAXWALL = "15|PENDING|QOSMaxWallDurationPerJobLimit"  # --time=5 under QOS normal's MaxWall=2


def queued(line):
    job, state, reason = line.split("|")
    return job, (state, reason)


@pytest.mark.parametrize(
    "line, hold",
    [
        (HELD_ADMIN, "JobHeldAdmin"),
        (HELD_USER, "JobHeldUser"),
        (LAUNCH_FAILED, "launch failed requeued held"),
        ("8|PENDING|JobHoldMaxRequeue", "JobHoldMaxRequeue"),
        ("9|REQUEUE_HOLD|JobHoldMaxRequeue", "JobHoldMaxRequeue"),
        ("10|SPECIAL_EXIT|job requeued in special exit state", "job requeued in special exit state"),
        ("11|PENDING|job requeued in held state", "job requeued in held state"),  # scontrol requeuehold
        ("13|RESV_DEL_HOLD|Reservation maint was deleted", "RESV_DEL_HOLD"),
        (DRAINED, None),
        (DRAINED_NODELIST, None),
        (BAD_CONSTRAINTS, "BadConstraints"),  # changes only with the nodes' features: a bounded wait
        ("14|PENDING|PartitionNodeLimit", None),
        ("16|RUNNING|None", None),
    ],
)
def test_what_holds_a_job(line, hold):
    _, (state, reason) = queued(line)
    assert slurm.hold_of(state, reason) == hold


@pytest.mark.parametrize("line", [DRAINED, DRAINED_NODELIST, BAD_CONSTRAINTS, "14|PENDING|PartitionNodeLimit", HELD_ADMIN, LAUNCH_FAILED])
def test_drained_nodes_bad_constraints_and_a_partitions_node_limit_wait(line):
    """SLURM re-evaluates each of these (docs/cluster.md's table): they no longer end a job, and a hold ends only once counted."""
    _, state = queued(line)
    assert slurm.ending(state, "PENDING") is None


@pytest.mark.parametrize("line", [ASSOC_MAXWALL, QOS_MAXWALL])
def test_a_per_job_wall_limit_ends_the_job(line):
    _, state = queued(line)
    end = slurm.ending(state, "PENDING")
    assert end is not None and end.cancel and state[1] in end.reason


def squeue_answering(*lines, calls=None):
    """A fake `run` whose squeue lists `lines` (and sacct knows nothing more)."""

    def run(*command):
        if calls is not None:
            calls.append(command)
        if command[0] == "squeue":
            return "".join(f"{line}\n" for line in lines)
        if command[0] == "sacct":
            return ""
        raise AssertionError(command)

    return run


def test_a_hold_is_counted_per_job_and_ends_after_held_checks():
    hooks = slurm.Hooks(held_checks=3)
    jobs = ["2", "3", "4", "5"]
    for _ in range(2):
        assert slurm.ended_jobs("uuid", jobs, squeue_answering(HELD_ADMIN, HELD_USER, LAUNCH_FAILED, DRAINED), hooks) == {}
    assert hooks.held == {"2": 2, "3": 2, "4": 2}
    # job 3 released (it waits for resources now), then held again: its count starts over
    assert slurm.ended_jobs("uuid", jobs, squeue_answering(HELD_ADMIN, "3|PENDING|Resources", LAUNCH_FAILED, DRAINED), hooks).keys() == {"2", "4"}
    endings = slurm.ended_jobs("uuid", jobs, squeue_answering(HELD_ADMIN, HELD_USER, LAUNCH_FAILED, DRAINED), hooks)
    assert hooks.held == {"2": 4, "3": 1, "4": 4}
    admin, launch = endings["2"], endings["4"]
    assert admin.cancel and "JobHeldAdmin" in admin.reason and "4 status checks" in admin.reason and "ask the administrator" in admin.reason
    assert "scontrol release 2" in admin.reason
    assert launch.cancel and "launch failed requeued held" in launch.reason and "scontrol release 4" in launch.reason
    # a job that left the queue leaves the counts
    slurm.ended_jobs("uuid", ["3"], squeue_answering(HELD_USER), hooks)
    assert hooks.held == {"3": 2}


def test_the_hold_names_say_how_to_release_the_job_next_time():
    assert "MAX_BATCH_REQUEUE" in slurm.hold_ending("8", "JobHoldMaxRequeue", 45).reason
    assert "a user cannot" in slurm.hold_ending("2", "JobHeldAdmin", 45).reason
    user = slurm.hold_ending("3", "JobHeldUser", 45)
    assert user.cancel and "scontrol release 3" in user.reason and "cluster.held_checks" in user.reason


def test_the_workflows_own_holds_are_never_counted():
    hooks = slurm.Hooks(held_checks=1, own_holds={"11"})
    run = squeue_answering("11|PENDING|job requeued in held state", HELD_USER)
    assert slurm.ended_jobs("uuid", ["11", "3"], run, hooks).keys() == {"3"}
    assert slurm.held_counts({"11": 5}, {"11": ("PENDING", "job requeued in held state")}, own={"11"}) == {}


def test_without_an_answer_from_squeue_the_counts_stand():
    hooks = slurm.Hooks(held_checks=3, held={"2": 2})

    def down(*command):
        raise subprocess.CalledProcessError(1, command, stderr="slurm_load_jobs error: Unable to contact slurm controller (connect failure)")

    assert slurm.ended_jobs("uuid", ["2"], down, hooks) == {}
    assert hooks.held == {"2": 2}


# sacctmgr's words on the test cluster: `sacctmgr -n -P show assoc where user=root ...
# format=Account,User,Partition,MaxWall,DefaultQOS,QOS` after `sacctmgr -i modify account drlbench
# set MaxWall=3` (the parent account only: the user's row shows the inherited limit), and
# `sacctmgr -n -P show user root format=DefaultAccount`.
ROOT_ASSOC = "drlbench|root||00:03:00||normal"
DEFAULT_ACCOUNT = "drlbench"
#: The error sacctmgr gives with slurmdbd down (exit status 1).
DBD_DOWN = "sacctmgr: error: slurm_persist_conn_open_without_init: failed to open persistent connection to host:localhost:6819: Connection refused"


def site(partitions, qos=None, assocs=(ROOT_ASSOC,), config=CONFIG, calls=None, accounting=True):
    """A fake `run` answering scontrol and sacctmgr as a site with these partitions ({name: (MaxTime,
    QoS)}), QOSes ({name: 'MaxWall|Flags'}) and associations (sacctmgr's rows) would."""
    partitions_only = cluster(partitions)

    def run(*command):
        if calls is not None:
            calls.append(command)
        if command[:3] == ("scontrol", "show", "config"):
            return config
        if command[0] == "scontrol":
            return partitions_only(*command)
        if command[0] != "sacctmgr":
            raise AssertionError(command)
        if not accounting:
            raise subprocess.CalledProcessError(1, command, stderr=DBD_DOWN)
        if command[3:5] == ("show", "qos"):
            return (qos or {}).get(command[5], "") + "\n"
        if command[3:5] == ("show", "user"):
            return DEFAULT_ACCOUNT + "\n"
        if command[3:5] == ("show", "assoc"):
            account = next(word.split("=", 1)[1] for word in command if word.startswith("account="))
            return "".join(f"{row}\n" for row in assocs if row.split("|")[0] == account)
        raise AssertionError(command)

    return run


DEBUG = {"debug": ("UNLIMITED", "N/A"), "short": ("00:01:00", "N/A")}


def test_the_associations_maxwall_counts_its_parents_and_names_the_association():
    calls = []
    run = site(DEBUG, {"normal": "|"}, calls=calls)
    with pytest.raises(ValueError, match=r"but the association \(user root, account drlbench\) MaxWall allows at most 3 min: set cluster.max_runtime to 3"):
        slurm.check_time_limit(5, "debug", run=run, user="root")
    assert ("sacctmgr", "-n", "-P", "show", "user", "root", "format=DefaultAccount") in calls  # no slurm_account: the user's default
    assoc = next(command for command in calls if command[3:5] == ("show", "assoc"))
    assert "cluster=drlbench" in assoc and not any("WOPL" in word for word in assoc)  # parents' limits included
    slurm.check_time_limit(3, "debug", run=run, user="root")


def test_the_account_is_the_jobs_and_limits_are_checked_only_where_enforced():
    run = site(DEBUG, {"normal": "|"}, assocs=(ROOT_ASSOC, "other|root||02:00:00||normal"))
    slurm.check_time_limit(120, "debug", run=run, account="other", user="root")
    with pytest.raises(ValueError, match=r"account other\) MaxWall allows at most 120 min"):
        slurm.check_time_limit(121, "debug", run=run, account="other", user="root")
    # AccountingStorageEnforce without limits: SLURM ran such a job (assoc-account-maxwall-not-enforced.txt)
    slurm.check_time_limit(1440, "debug", run=site(DEBUG, {"normal": "|"}, config="AccountingStorageEnforce = none\n"), user="root")
    # no accounting to ask (slurmdbd down): the partition's MaxTime alone, as before
    slurm.check_time_limit(1440, "debug", run=site(DEBUG, accounting=False), user="root")
    with pytest.raises(ValueError, match=r"partition 'short' \(MaxTime\) allows at most 1 min"):
        slurm.check_time_limit(5, "short", run=site(DEBUG, accounting=False), user="root")


def test_the_jobs_qos_wins_over_the_association_as_in_slurm():
    qos = {"normal": "00:02:00|", "long": "2-00:00:00|", "free": "|"}  # normal's MaxWall=2: qos-maxwall.txt
    run = site(DEBUG, qos)
    # no QOS asked for: the association's only QOS, normal, whose MaxWall replaces the association's 3 minutes
    with pytest.raises(ValueError, match=r"the association's only QOS 'normal' \(MaxWall\) allows at most 2 min"):
        slurm.check_time_limit(3, "debug", run=run, user="root")
    slurm.check_time_limit(2880, "debug", "long", run=run, user="root")
    with pytest.raises(ValueError, match=r"the requested QOS 'long' \(MaxWall\) allows at most 2880 min"):
        slurm.check_time_limit(2881, "debug", "long", run=run, user="root")
    with pytest.raises(ValueError, match=r"the association \(user root, account drlbench\) MaxWall allows at most 3 min"):
        slurm.check_time_limit(4, "debug", "free", run=run, user="root")  # a QOS without MaxWall: the association's stands
    defaulted = site(DEBUG, qos, assocs=("drlbench|root||00:03:00|long|long,normal",))
    with pytest.raises(ValueError, match=r"the association's default QOS 'long' \(MaxWall\) allows at most 2880 min"):
        slurm.check_time_limit(3000, "debug", run=defaulted, user="root")


def test_a_qos_flag_can_put_the_jobs_qos_over_the_partitions():
    partitions = {"capped": ("UNLIMITED", "part"), "short": ("00:01:00", "N/A")}
    qos = {"part": "01:00:00|", "over": "1-00:00:00|OverPartQOS", "plain": "1-00:00:00|", "ptl": "|DenyOnLimit,PartitionTimeLimit", "normal": "|"}
    run = site(partitions, qos)
    slurm.check_time_limit(1440, "capped", "over", run=run, user="root")
    with pytest.raises(ValueError, match=r"the partition's QOS 'part' \(MaxWall\) allows at most 60 min"):
        slurm.check_time_limit(1440, "capped", "plain", run=run, user="root")
    slurm.check_time_limit(3, "short", "ptl", run=run, user="root")  # PartitionTimeLimit: the partition's MaxTime does not apply


def test_of_several_partitions_one_that_allows_the_runtime_is_enough():
    partitions = {"debug": ("UNLIMITED", "N/A"), "short": ("00:01:00", "N/A"), "tiny": ("UNLIMITED", "N/A")}
    assocs = (ROOT_ASSOC, "drlbench|root|tiny|00:02:00||normal")  # an association of partition tiny's own
    run = site(partitions, {"normal": "|"}, assocs)
    slurm.check_time_limit(3, "short,debug", run=run, user="root")
    with pytest.raises(ValueError) as refused:
        slurm.check_time_limit(5, "short,tiny", run=run, user="root")
    assert str(refused.value) == (
        "config key 'cluster.max_runtime' is 5 minutes, but no partition of 'short,tiny' allows it: partition 'short' (MaxTime) allows at most 1 min; "
        "the association (user root, account drlbench, partition tiny) MaxWall allows at most 2 min: set cluster.max_runtime to 2 or less "
        "(in an overlay: cluster: {max_runtime: 2}), or choose another partition"
    )


@pytest.mark.parametrize(
    "resources, setting, qos",
    [
        ({}, None, None),
        ({"qos": "res"}, None, "res"),
        ({"qos": "res"}, "setting", "setting"),
        ({"qos": "res", "slurm_extra": "--mem-per-cpu=1G -q extra"}, "setting", "extra"),
        ({"slurm_extra": "--qos=a --qos b"}, None, "b"),
        ({"slurm_extra": "-qhigh --comment 'a b'"}, None, "high"),
        ({"slurm_extra": "--quiet"}, None, None),
    ],
)
def test_the_requested_qos_is_what_sbatch_reads_last(resources, setting, qos):
    assert slurm.requested_qos(resources, setting) == qos


def test_the_account_is_the_first_the_plugin_submits_with():
    assert slurm.requested_account({"slurm_account": "a, b"}) == "a"
    assert slurm.requested_account({"slurm_account": ""}) is None and slurm.requested_account({}) is None
    with pytest.raises(ValueError, match="slurm_extra"):
        slurm.requested_qos({"slurm_extra": "--comment 'open"})


@dataclasses.dataclass
class SubmittedJobInfo:
    """The executor interface's record of a submitted job (snakemake_interface_executor_plugins'), as the plugin's module names it."""

    job: Any
    external_jobid: str | None = None
    aux: dict | None = None


class Plugin:
    """The plugin's Executor as the hooks see it: check_active_jobs yields what it is given,
    run_job stands for sbatch, the report_* methods are recorded."""

    def __init__(self, logdir=None):
        self.slurm_logdir = logdir
        self.__post_init__()

    def __post_init__(self):
        self.run_uuid = "new-uuid"
        self.passed, self.sbatched, self.submitted, self.successes, self.errors, self.warnings, self.infos = [], [], [], [], [], [], []
        self.logger = SimpleNamespace(warning=self.warnings.append, info=self.infos.append)

    async def check_active_jobs(self, active_jobs):
        self.passed.extend(job.external_jobid for job in active_jobs)
        for job in active_jobs:
            yield job

    def run_job(self, job):
        self.sbatched.append(job)

    def report_job_submission(self, job_info):
        self.submitted.append(job_info)

    def report_job_success(self, job_info):
        self.successes.append(job_info.external_jobid)

    def report_job_error(self, job_info, msg=None, aux_logs=None):
        self.errors.append((job_info.external_jobid, msg))


def plugin_class():
    """A fresh Executor class to install the hooks on."""

    class Executor(Plugin):
        pass

    return Executor


def train_job(key):
    return SimpleNamespace(name="train", wildcards={"run": key}, is_group=lambda: False, resources={})


def active(job_id, key=None, adopted=False):
    job = train_job(key or f"gym-Hopper-v4/A2C-0123456789/{job_id}")
    return SubmittedJobInfo(job, external_jobid=job_id, aux={"drlbench_adopted": True} if adopted else {})


def check(executor, jobs):
    async def collect():
        return [job.external_jobid async for job in executor.check_active_jobs(jobs)]

    return asyncio.run(collect())


def test_the_installed_plugin_has_what_the_hooks_rely_on():
    plugin = pytest.importorskip("snakemake_executor_plugin_slurm")
    assert slurm.plugin_problems(plugin.Executor, plugin.SubmittedJobInfo) == []
    slurm.check_plugin(plugin.Executor)
    pins = (ROOT / "envs" / "slurm-requirements.txt").read_text()
    assert f"{slurm.PLUGIN}=={slurm.PINNED_PLUGIN}" in pins.split()


def test_a_plugin_without_them_is_refused_naming_what_is_missing_and_its_version():
    class Changed:
        async def check_active_jobs(self, active_jobs):
            yield None

        def __post_init__(self):
            self.uuid = "renamed"

    @dataclasses.dataclass
    class Info:
        job: Any
        external_jobid: str | None = None

    with pytest.raises(RuntimeError) as refused:
        slurm.check_plugin(Changed, Info, version="3.0.0")
    message = str(refused.value)
    assert message.startswith("snakemake-executor-plugin-slurm 3.0.0 lacks what drlbench.jobs.slurm relies on: Executor.run_job")
    for missing in ("Executor.report_job_error", "Executor.report_job_submission", "Executor.run_uuid", "SubmittedJobInfo.aux"):
        assert missing in message
    assert "SubmittedJobInfo.external_jobid" not in message and "snakemake-executor-plugin-slurm==2.8.0" in message


# `squeue -h --me --states=all -o '%i|%T|%r|%j|%k|%Z'` after a Snakemake was killed: the plugin
# names each job after its invocation's run_uuid (%j) and comments it with its rule and wildcards
# (%k, the run key with / replaced by _); %Z is the directory it was submitted from.
KEY = "gym-Hopper-v4/A2C-0123456789/{}"
QUEUE = """\
101|RUNNING|None|old-uuid|rule_train_wildcards_gym-Hopper-v4_A2C-0123456789_0|{workdir}
102|PENDING|Priority|old-uuid|rule_train_wildcards_gym-Hopper-v4_A2C-0123456789_0|{workdir}
103|RUNNING|None|older-uuid|rule_train_wildcards_gym-Hopper-v4_A2C-0123456789_0|{workdir}
104|PENDING|BeginTime|old-uuid|rule_train_wildcards_gym-Hopper-v4_A2C-0123456789_1|{workdir}
105|RUNNING|None|old-uuid|rule_train_wildcards_gym-Hopper-v4_A2C-0123456789_2|/elsewhere/another-clone
106|COMPLETED|None|old-uuid|rule_train_wildcards_gym-Hopper-v4_A2C-0123456789_3|{workdir}
107|RUNNING|None|old-uuid|rule_report|{workdir}
108|RUNNING|None|old-uuid|rule_train_wildcards_a_b_c|{workdir}
109|PENDING|Resources|blocker|(null)|/tmp/p1cluster/w
"""
KEYS = [KEY.format(i) for i in range(4)] + ["a/b_c", "a_b/c"]


def listing(workdir, calls):
    def run(*command):
        calls.append(command)
        if command[0] == "squeue":
            assert command == ("squeue", "-h", "--me", "--states=all", "-o", "%i|%T|%r|%j|%k|%Z")
            return QUEUE.format(workdir=workdir)
        if command[0] == "scancel":
            return ""
        raise AssertionError(command)

    return run


def test_the_live_jobs_of_an_earlier_invocation_are_found_by_their_comment_and_directory(tmp_path):
    queue = slurm.queued_jobs(listing(tmp_path, []))
    live = slurm.live_runs(queue, KEYS, str(tmp_path))
    # not another clone's (105), not ended (106), not another rule's (107), not a comment two runs share (108)
    assert {key: [job.job_id for job in jobs] for key, jobs in live.items()} == {KEY.format(0): ["101", "102", "103"], KEY.format(1): ["104"]}
    assert slurm.live_runs(queue, KEYS, str(tmp_path), own_name="old-uuid") == {KEY.format(0): [queue[2]]}
    assert slurm.comment_of(KEY.format(0)) == "rule_train_wildcards_gym-Hopper-v4_A2C-0123456789_0"
    adopted, duplicates = slurm.adoption(live[KEY.format(0)])
    assert adopted.job_id == "101" and [job.job_id for job in duplicates] == ["102"]  # 103 runs: left to the run's lease
    assert slurm.adoption(live[KEY.format(1)]) == (live[KEY.format(1)][0], [])


def test_pending_duplicates_are_cancelled_and_a_train_job_adopts_its_runs_live_job_once(tmp_path):
    calls = []
    hooks = slurm.Hooks()
    slurm.prepare_adoption(hooks, KEYS, str(tmp_path), listing(tmp_path, calls))
    assert [command for command in calls if command[0] == "scancel"] == [("scancel", "102")]
    assert {key: job.job_id for key, job in hooks.adoptable.items()} == {KEY.format(0): "101", KEY.format(1): "104"}

    Executor = plugin_class()
    slurm.install(Executor, listing(tmp_path, calls), hooks)
    log = tmp_path / "logs" / "rule_train" / "gym-Hopper-v4_A2C-0123456789_1" / "104.log"
    log.parent.mkdir(parents=True)
    log.touch()
    executor = Executor(logdir=tmp_path / "logs")
    first, retry, other = train_job(KEY.format(0)), train_job(KEY.format(0)), SimpleNamespace(name="report", is_group=lambda: False)
    for job in (first, train_job(KEY.format(1)), retry, other):
        executor.run_job(job)
    assert [(info.job, info.external_jobid) for info in executor.submitted] == [(first, "101"), (executor.submitted[1].job, "104")]
    assert executor.submitted[0].aux == {"drlbench_adopted": True}  # its log is not there
    assert executor.submitted[1].aux == {"slurm_logfile": log, "drlbench_adopted": True}
    assert executor.sbatched == [retry, other]  # a retry submits anew
    assert executor.infos[0].startswith("adopted SLURM job 101 of an earlier invocation")
    assert hooks.adoptable == {}


def test_a_job_of_this_invocations_own_name_is_not_adopted():
    Executor = plugin_class()
    job = slurm.QueuedJob("101", "RUNNING", "None", "new-uuid", slurm.comment_of(KEY.format(0)), "/w")
    slurm.install(Executor, hooks=slurm.Hooks(adoptable={KEY.format(0): job}))
    executor = Executor()
    executor.run_job(train_job(KEY.format(0)))
    assert executor.submitted == [] and len(executor.sbatched) == 1


def test_adopted_jobs_are_judged_by_their_id_never_by_the_plugin():
    calls = []

    def run(*command):
        calls.append(command)
        if command[:4] == ("squeue", "-h", "--states=all", "--name"):
            return "201|RUNNING|None\n"
        if command[:4] == ("squeue", "-h", "--states=all", "-j"):
            known = {"101": "101|RUNNING|None\n", "112": "112|PENDING|JobHeldAdmin\n"}
            return "".join(known.get(job, "") for job in command[4].split(","))
        if command[0] == "sacct":
            assert command[5] == "104,110,111"
            return "104|COMPLETED\n110|TIMEOUT\n111|CANCELLED by 0\n"
        if command[0] == "scancel":
            return ""
        raise AssertionError(command)

    Executor = plugin_class()
    hooks = slurm.install(Executor, run, slurm.Hooks(held_checks=2))
    executor = Executor()
    jobs = [active(job, adopted=True) for job in ("101", "104", "110", "111", "112")] + [active("201")]
    assert check(executor, jobs) == ["101", "112", "201"]
    assert ("squeue", "-h", "--states=all", "-j", "101,104,110,111,112", "-o", "%i|%T|%r") in calls
    assert executor.passed == ["201"]
    assert executor.successes == ["104"]
    assert [job for job, _ in executor.errors] == ["110", "111"] and "TIMEOUT" in executor.errors[0][1]
    assert check(executor, jobs[4:]) == ["201"]  # held two checks in a row: cancelled
    assert ("scancel", "112") in calls and executor.errors[-1][0] == "112" and hooks.held == {"112": 2}
    assert check(executor, jobs[5:]) == ["201"] and hooks.held == {}  # gone from the active jobs: forgotten


def test_squeue_of_ids_it_no_longer_knows_says_so():
    def run(*command):
        raise subprocess.CalledProcessError(1, command, stderr="slurm_load_jobs error: Invalid job id specified\n")

    assert slurm.queue_states(run, job_ids=["999999"]) == {}
    assert slurm.adopted_ending(None, None).success  # gone without a record: Snakemake checks its outputs, as the plugin does
    assert slurm.adopted_ending(("RUNNING", "None"), None) is None


def test_the_hooks_fail_safe_leave_every_job_to_the_plugin(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)

    def run(*command):
        if command[0] == "squeue":
            return "13|PENDING|PartitionTimeLimit\n11|RUNNING|None\n"
        return ""

    def full_disk(*args):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(slurm, "record_ending", full_disk)
    Executor = plugin_class()
    slurm.install(Executor, run)
    executor = Executor()
    assert check(executor, [active("11"), active("13")]) == ["11", "13"]
    assert executor.passed == ["11", "13"] and executor.errors == []
    assert "could not end SLURM job 13" in executor.warnings[0] and "No space left" in executor.warnings[0]

    def broken(*command):
        raise TypeError("a bug in the hook")

    Executor = plugin_class()
    slurm.install(Executor, broken)
    executor = Executor()
    assert check(executor, [active("11"), active("101", adopted=True)]) == ["101", "11"]
    assert executor.passed == ["11"] and "status check failed" in executor.warnings[0]
    del executor.run_uuid  # a missing attribute
    assert check(executor, [active("11")]) == ["11"] and "AttributeError" in executor.warnings[-1]


def test_on_start_checks_the_limit_finds_live_jobs_and_installs_the_hooks(tmp_path, monkeypatch):
    monkeypatch.setattr(slurm, "user_name", lambda: "root")
    calls = []
    limits = site(DEBUG, {"normal": "|"}, calls=calls)
    queue = listing(tmp_path, calls)

    def run(*command):
        return queue(*command) if command[0] in ("squeue", "scancel") else limits(*command)

    def workflow(executor):
        return SimpleNamespace(executor_plugin=SimpleNamespace(executor=executor), executor_settings=SimpleNamespace(qos=None), workdir_init=str(tmp_path))

    jobs = [train_job(KEY.format(i)) for i in range(2)]
    for job in jobs:
        job.resources = {"slurm_partition": "debug", "slurm_account": "drlbench"}
    config = {"cluster": {"max_runtime": 3, "held_checks": 7}}
    Executor = plugin_class()
    hooks = slurm.on_start(workflow(Executor), config, jobs, run)
    assert hooks.held_checks == 7 and set(hooks.adoptable) == {KEY.format(0), KEY.format(1)}
    assert Executor.check_active_jobs.drlbench and ("scancel", "102") in calls
    Executor = plugin_class()
    with pytest.raises(ValueError, match=r"the association \(user root, account drlbench\) MaxWall allows at most 3 min"):
        slurm.on_start(workflow(Executor), {"cluster": {"max_runtime": 5, "held_checks": 7}}, jobs, run)
    assert not getattr(Executor.check_active_jobs, "drlbench", False)


def test_where_looking_for_a_job_to_adopt_fails_the_job_is_submitted():
    Executor = plugin_class()
    slurm.install(Executor, hooks=slurm.Hooks(adoptable={KEY.format(0): "not a QueuedJob"}))
    executor = Executor()
    job = train_job(KEY.format(0))
    executor.run_job(job)
    assert executor.sbatched == [job] and executor.submitted == [] and "could not look for a job to adopt" in executor.warnings[0]
