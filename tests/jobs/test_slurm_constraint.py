"""Keeping a run on the CPU kind it started on (cluster.cpu_kind_features) without a cluster: the
node's kind features read from `scontrol show node` and kept in constraint.json by the status
hook, the train rule's `constraint` resource made of them (none, and no `-C`, while the setting is
off or the run has not run), a self-requeue held where the setting is on, and the held job given
the constraint and released as the workflow's own hold, never counted; a failed release counted as
any hold. tests/jobs/test_slurm_cluster_kinds.py does the same through a real cluster."""

import asyncio
import json
import subprocess
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any

from drlbench.jobs import slurm
from drlbench.jobs.allocation import Allocation

KEY = "gym-Hopper-v4/A2C-0123456789/0"
#: `scontrol show node -o` on the test cluster (slurm-wlm 22.05.8) with two features set, shortened.
NODE = "NodeName=node1 Arch=x86_64 CoresPerSocket=1 CPUAlloc=0 AvailableFeatures=kindA,ib ActiveFeatures=kindA,ib Gres=(null) State=IDLE"


def test_a_nodes_kind_features_are_those_the_site_names():
    run = lambda *command: NODE
    assert slurm.node_features("node1", run) == ["kindA", "ib"]
    assert slurm.kind_features(["kindA", "ib"], ["zen3", "kindA"]) == ["kindA"]
    assert slurm.node_features("node1", lambda *c: NODE.replace("kindA,ib", "(null)")) == []

    def fails(*command):
        raise subprocess.CalledProcessError(1, command, stderr="Node node9 not found")

    assert slurm.node_features("node9", fails) is None  # unknown, not none: asked again
    assert slurm.first_node("node[3-4]") == "node3" and slurm.first_node("node1") == "node1" and slurm.first_node("a,b") == "a"


def test_the_constraint_is_none_until_the_run_has_run_and_while_the_setting_is_off(tmp_path):
    assert slurm.constraint_of(KEY, ["kindA"], tmp_path) is None  # not run yet: no -C
    slurm.constraint_path(KEY, tmp_path).parent.mkdir(parents=True)  # training made it
    slurm.write_constraint(KEY, "7", "node1", ["kindA", "avx512"], tmp_path)
    assert slurm.constraint_of(KEY, ["kindA", "avx512"], tmp_path) == "kindA&avx512"
    assert slurm.constraint_of(KEY, ["kindA"], tmp_path) == "kindA"  # a feature no longer named is dropped
    assert slurm.constraint_of(KEY, [], tmp_path) is None  # off: the record is not even read
    slurm.write_constraint(KEY, "7", "node1", [], tmp_path)  # its node had none of the kind features
    assert slurm.constraint_of(KEY, ["kindA"], tmp_path) is None
    slurm.constraint_path(KEY, tmp_path).write_text("{not json")
    assert slurm.constraint_of(KEY, ["kindA"], tmp_path) is None


def test_a_self_requeue_is_held_only_where_the_setting_is_on():
    calls = []
    on = Allocation.of_this_job({"checkpoint_every": 10, "stop_before": 5, "cpu_kind_features": ["kindA"]}, environ={})
    off = Allocation.of_this_job({"checkpoint_every": 10, "stop_before": 5}, environ={})
    assert on.hold_on_requeue and not off.hold_on_requeue
    Allocation(job_id="7", hold_on_requeue=True).requeue(lambda *command: calls.append(command))
    Allocation(job_id="8").requeue(lambda *command: calls.append(command))
    assert calls == [("scontrol", "requeuehold", "7"), ("scontrol", "requeue", "8")]


def squeue_cluster(rows: dict[str, str], calls: list, fail: str | None = None):
    """A fake `run`: squeue answers `rows` ({job id: 'STATE|reason|nodes'}), scontrol shows NODE;
    the command starting with `fail` fails."""

    def run(*command):
        calls.append(command)
        if fail and " ".join(command).startswith(fail):
            raise subprocess.CalledProcessError(1, command, stderr="Access/permission denied")
        if command[0] == "squeue":
            fields = command[-1].count("|") + 1  # %i|%T|%r (the endings) or %i|%T|%r|%N (the kinds)
            return "".join(f"{job}|{'|'.join(row.split('|')[: fields - 1])}\n" for job, row in rows.items())
        if command[:3] == ("scontrol", "show", "node"):
            return NODE
        return ""

    return run


@dataclass
class SubmittedJobInfo:
    job: Any
    external_jobid: str | None = None
    aux: dict | None = None


class Executor:
    """The plugin's Executor as the hooks see it: check_active_jobs yields what it is given."""

    def __init__(self):
        self.run_uuid, self.errors, self.warnings = "uuid", [], []
        self.logger = SimpleNamespace(warning=self.warnings.append, info=print)

    async def check_active_jobs(self, active_jobs):
        for job in active_jobs:
            yield job

    def report_job_error(self, job_info, msg=None, aux_logs=None):
        self.errors.append((job_info.external_jobid, msg))


def train_job(job_id: str, key: str = KEY) -> SubmittedJobInfo:
    return SubmittedJobInfo(SimpleNamespace(name="train", wildcards={"run": key}, is_group=lambda: False), external_jobid=job_id, aux={})


def check(executor: Executor, jobs: list) -> list[str]:
    async def collect():
        return [job.external_jobid async for job in executor.check_active_jobs(jobs)]

    return asyncio.run(collect())


def test_the_hook_records_the_first_node_then_constrains_and_releases_the_requeue_hold(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    calls, rows = [], {"7": "RUNNING|None|node1"}
    hooks = slurm.Hooks(held_checks=1, kind_features=("kindA",))

    class Plugin(Executor):
        pass

    slurm.install(Plugin, squeue_cluster(rows, calls), hooks)
    executor = Plugin()
    assert check(executor, [train_job("7")]) == ["7"] and not slurm.constraint_path(KEY).exists()  # training not begun
    slurm.constraint_path(KEY).parent.mkdir(parents=True)
    assert check(executor, [train_job("7")]) == ["7"]
    assert json.loads(slurm.constraint_path(KEY).read_text()) == {"features": ["kindA"], "node": "node1", "slurm_job_id": "7"}
    rows["7"] = f"PENDING|{slurm.REQUEUE_HELD}|"  # requeued itself held
    assert check(executor, [train_job("7")]) == ["7"] and executor.errors == []  # held_checks=1: counted, it would end
    assert ("scontrol", "update", "jobid=7", "Features=kindA") in calls and ("scontrol", "release", "7") in calls
    assert hooks.held == {} and "7" in hooks.own_holds
    rows["7"] = "PENDING|BeginTime|"
    assert check(executor, [train_job("7")]) == ["7"] and hooks.own_holds == set()
    assert sum(command[:3] == ("scontrol", "show", "node") for command in calls) == 1  # the first node only


def test_a_hold_the_hook_cannot_release_is_counted_and_ends_the_job(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    calls, rows = [], {"7": f"PENDING|{slurm.REQUEUE_HELD}|"}
    slurm.constraint_path(KEY, tmp_path).parent.mkdir(parents=True)
    slurm.write_constraint(KEY, "7", "node1", ["kindA"], tmp_path)
    hooks = slurm.Hooks(held_checks=2, kind_features=("kindA",))

    class Plugin(Executor):
        pass

    slurm.install(Plugin, squeue_cluster(rows, calls, fail="scontrol release"), hooks)
    executor = Plugin()
    assert check(executor, [train_job("7")]) == ["7"] and hooks.held == {"7": 1} and hooks.own_holds == set()
    assert check(executor, [train_job("7")]) == [] and executor.errors[0][0] == "7" and ("scancel", "7") in calls


def test_without_the_setting_the_hook_asks_nothing_more(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    calls = []

    class Plugin(Executor):
        pass

    slurm.install(Plugin, squeue_cluster({"7": "RUNNING|None|node1"}, calls), slurm.Hooks())
    assert check(Plugin(), [train_job("7")]) == ["7"]
    assert [command[0] for command in calls] == ["squeue"] and not slurm.constraint_path(KEY).exists()


def test_a_node_scontrol_cannot_show_is_asked_again_not_recorded_as_none(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    hooks, calls = slurm.Hooks(kind_features=("kindA",)), []
    slurm.constraint_path(KEY).parent.mkdir(parents=True)
    slurm.follow_kinds(hooks, {"7": KEY}, squeue_cluster({"7": "RUNNING|None|node1"}, calls, fail="scontrol show node"))
    assert not slurm.constraint_path(KEY).exists()
    slurm.follow_kinds(hooks, {"7": KEY}, squeue_cluster({"7": "RUNNING|None|node1"}, calls))
    assert slurm.read_constraint(KEY)["features"] == ["kindA"]
