"""The cluster's side without a cluster: SLURM's durations read, the time limit checked against a
partition's and a QOS's (an error naming both), the jobs the executor plugin would wait on for
ever recognized from squeue's and sacct's words and ended (reported as errors, cancelled where
they still sit in the queue, recorded for the status command), and a job's allocation end read
from squeue. tests/jobs/test_slurm_cluster.py does the same through a real cluster."""

import asyncio
import json
import subprocess
from datetime import datetime
from types import SimpleNamespace

import pytest

from drlbench.jobs import checkpoint_paths, slurm, status
from drlbench.jobs.allocation import Allocation, RequeueFailed, slurm_end_time


@pytest.mark.parametrize(
    "text, minutes",
    [("2-00:00:00", 2880), ("12:00:00", 720), ("00:02:00", 2), ("2:00", 2), ("30:30", 30.5), ("45", 45), ("UNLIMITED", None), ("N/A", None)],
)
def test_slurm_durations(text, minutes):
    assert slurm.slurm_minutes(text) == minutes


def cluster(partitions, qos=None, calls=None):
    """A fake `run` answering scontrol and sacctmgr as a cluster with these partitions would."""

    def run(*command):
        if calls is not None:
            calls.append(command)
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
