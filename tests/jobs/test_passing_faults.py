"""No passing fault deletes work, and one writer per run: an I/O error reading a checkpoint fails
the job and leaves it, and the retry resumes exactly; a longer schedule of the same identity
resumes its checkpoint; a schedule a checkpoint cannot serve sets it aside; a second process
waits for a live writer, touching nothing, and one that lost the run stops without writing."""

import builtins
import copy
import errno
import io
import json
import shutil
import subprocess
import threading
import time

import pytest
from helpers import RESUME_EPOCH, RESUME_TOTAL, assert_same_run, die_after_the_first_checkpoint, outputs, spec_of

from drlbench.jobs import checkpoint_paths, checkpoints, faults, lease, train
from drlbench.plan import runs
from drlbench.store.outputs import read_manifest

pytestmark = pytest.mark.slow


def with_schedule(spec, every, until):
    return {**spec, "schedule": runs.Schedule.of([(every, until)]).as_data()}


def trained(spec, directory):
    out = outputs(directory)
    train.train(spec, out, eval_envs=2, keep_snapshots="all", checkpoint_dir=directory / "checkpoints")
    return out


def killed_after_the_first_checkpoint(spec, directory, monkeypatch):
    """The run stopped right after its first checkpoint (at RESUME_EPOCH): (outputs, checkpoint)."""
    path = die_after_the_first_checkpoint(spec, outputs(directory), directory / "checkpoints", monkeypatch)
    assert checkpoint_paths.checkpoint_steps(path.name) == RESUME_EPOCH
    return outputs(directory), path


@pytest.fixture(scope="module")
def spec(default_config):
    return spec_of(copy.deepcopy(default_config), "gym/hopper", "ppo2")


@pytest.fixture(scope="module")
def plain(spec, tmp_path_factory):
    return trained(spec, tmp_path_factory.mktemp("plain"))


@pytest.mark.parametrize("name", ["meta.json", "state.pkl", "torch.pt"])
def test_an_io_error_reading_a_checkpoint_fails_the_job_and_the_retry_resumes_exactly(spec, plain, tmp_path, monkeypatch, name):
    out, path = killed_after_the_first_checkpoint(spec, tmp_path, monkeypatch)
    before = sorted((p.relative_to(path), p.stat().st_size) for p in path.rglob("*"))
    monkeypatch.setattr(builtins, "open", builtins.open)  # so that the hook is undone after the test
    monkeypatch.setattr(io, "open", io.open)
    faults.install({faults.VARIABLE: name})
    with pytest.raises(OSError) as raised:
        trained(spec, tmp_path)
    assert raised.value.errno == errno.EIO and raised.value.filename.endswith(name)
    assert sorted((p.relative_to(path), p.stat().st_size) for p in path.rglob("*")) == before  # left whole, where it was
    assert not checkpoint_paths.set_aside_dir(tmp_path / "checkpoints").exists()
    failure = json.loads(checkpoint_paths.failure_path(tmp_path / "checkpoints").read_text())
    assert failure["error"].startswith("OSError: [Errno 5]")

    trained(spec, tmp_path)  # the retry: the fault has passed
    assert read_manifest(out["manifest"])["execution"]["resumed_at"] == [RESUME_EPOCH]
    assert_same_run(spec, plain, out)


def test_a_longer_schedule_resumes_the_checkpoint_of_a_shorter_one(spec, tmp_path, monkeypatch):
    """A study made longer (more epochs of the same steps): the checkpoint serves it, and the run
    ends as the longer run trained in one go would."""
    out, path = killed_after_the_first_checkpoint(spec, tmp_path / "short", monkeypatch)
    longer = with_schedule(spec, RESUME_EPOCH, RESUME_TOTAL + 2 * RESUME_EPOCH)
    assert longer["key"] == spec["key"] and runs.spec_digest(longer) != runs.spec_digest(spec)
    train.train(longer, out, eval_envs=2, keep_snapshots="all", checkpoint_dir=tmp_path / "short" / "checkpoints")
    assert read_manifest(out["manifest"])["execution"]["resumed_at"] == [RESUME_EPOCH]
    assert_same_run(longer, trained(longer, tmp_path / "longer"), out)


def test_a_checkpoint_another_schedule_cannot_use_is_set_aside_and_kept(spec, tmp_path, monkeypatch):
    """Evaluation points that differ before the checkpoint's step (halved epochs): the run starts
    over, and what was set aside stays until a checkpoint at least as far is durable."""
    out, path = killed_after_the_first_checkpoint(spec, tmp_path, monkeypatch)
    finer = with_schedule(spec, RESUME_EPOCH // 2, RESUME_TOTAL)
    directory = tmp_path / "checkpoints"
    aside = checkpoint_paths.set_aside_dir(directory)
    seen = []
    save = checkpoints.save

    def save_and_look(where, timesteps, *args, **kwargs):
        seen.append((timesteps, sorted(p.name for p in aside.iterdir())))
        return save(where, timesteps, *args, **kwargs)

    monkeypatch.setattr(checkpoints, "save", save_and_look)
    train.train(finer, out, eval_envs=2, keep_snapshots="all", checkpoint_dir=directory)
    assert read_manifest(out["manifest"])["execution"]["resumed_at"] == []
    kept = [f"{RESUME_EPOCH:010d}-{path.name}", f"{RESUME_EPOCH:010d}-snapshots"]
    assert seen[0] == (RESUME_EPOCH // 2, kept)  # before the first checkpoint of the new schedule
    assert seen[1] == (RESUME_EPOCH, kept)  # and until one as far as it is durable
    assert seen[2][1] == []
    assert not directory.exists()  # the run is finished


def sleeper():
    return subprocess.Popen(["sleep", "600"])


def test_a_second_process_waits_for_the_live_writer_and_touches_nothing(spec, plain, tmp_path, monkeypatch):
    directory = tmp_path / "checkpoints"
    holder = sleeper()
    try:
        me = lease.Writer.this_process(environ={})
        alive = lease.Writer(me.host, holder.pid, lease._start_time(holder.pid), None, None, "holder")
        path = checkpoint_paths.writers_dir(directory) / "00000001.json"
        path.parent.mkdir(parents=True)
        path.write_text(json.dumps(alive.__dict__))
        monkeypatch.setattr(lease, "POLL_SECONDS", 0.1)
        out = outputs(tmp_path)
        waiting = threading.Thread(target=train.train, args=(spec, out), kwargs={"eval_envs": 2, "keep_snapshots": "all", "checkpoint_dir": directory})
        waiting.start()
        time.sleep(3)
        assert waiting.is_alive()
        found = sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*"))
        assert found == ["checkpoints", "checkpoints/writers", "checkpoints/writers/00000001.json"]
    finally:
        holder.kill()
        holder.wait()
    waiting.join(timeout=600)
    assert not waiting.is_alive() and read_manifest(out["manifest"])["execution"]["resumed_at"] == []
    assert_same_run(spec, plain, out)


def test_a_process_that_waited_for_a_writer_that_finished_does_nothing(spec, plain, tmp_path, monkeypatch):
    out = outputs(tmp_path)
    shutil.copytree(plain["manifest"].parent, out["manifest"].parent, dirs_exist_ok=True)
    written = {p: p.stat().st_mtime_ns for p in out["manifest"].parent.rglob("*")}
    monkeypatch.setattr(checkpoints, "latest", lambda *args, **kwargs: pytest.fail("trained a finished run"))
    train.train(spec, out, eval_envs=2, keep_snapshots="all", checkpoint_dir=tmp_path / "checkpoints")
    assert {p: p.stat().st_mtime_ns for p in out["manifest"].parent.rglob("*")} == written


def test_a_writer_that_lost_the_run_stops_without_writing(spec, tmp_path, monkeypatch):
    directory = tmp_path / "checkpoints"
    save = checkpoints.save
    other = lease.Writer("node-elsewhere", 4242, None, "77", None, "taker")

    def save_then_be_taken_over(where, timesteps, *args, **kwargs):
        saved = save(where, timesteps, *args, **kwargs)
        generation = max(int(p.stem) for p in checkpoint_paths.writers_dir(directory).glob("*.json")) + 1
        (checkpoint_paths.writers_dir(directory) / f"{generation:08d}.json").write_text(json.dumps(other.__dict__))
        return saved

    monkeypatch.setattr(checkpoints, "save", save_then_be_taken_over)
    with pytest.raises(lease.LeaseLost, match="SLURM job 77, pid 4242 on node-elsewhere took it over"):
        trained(spec, tmp_path)
    assert checkpoint_paths.finished_checkpoints(directory)[0][0] == RESUME_EPOCH  # its one checkpoint, not removed
    assert not checkpoint_paths.failure_path(directory).exists()
    assert not any(path.exists() for name, path in outputs(tmp_path).items() if name != "snapshots")
    assert json.loads((checkpoint_paths.writers_dir(directory) / "00000002.json").read_text())["token"] == "taker"


def test_a_resume_on_another_kind_of_cpu_is_recorded_warned_and_shown(spec, plain, tmp_path, monkeypatch, caplog):
    """The kind function made to say another kind at the resume: the manifest's allocations name
    both, the run's log warns, and the status command shows it while the run trains."""
    from drlbench.jobs import live
    from drlbench.jobs.status import kind_change
    from drlbench.plan import cpu_kind

    out, _ = killed_after_the_first_checkpoint(spec, tmp_path, monkeypatch)
    here = cpu_kind.this_machine()
    other = dict(here, name="intel-6-106-6-0badc0de", vendor="GenuineIntel")
    monkeypatch.setattr(cpu_kind, "this_machine", lambda: other)
    seen = []
    point = live.LiveRecord.point

    def look(self, *args, **kwargs):
        point(self, *args, **kwargs)
        seen.append(live.read_curve(self.curve_path.parent)["cpu_kinds"])

    monkeypatch.setattr(live.LiveRecord, "point", look)
    with caplog.at_level("WARNING"):
        trained(spec, tmp_path)
    allocations = read_manifest(out["manifest"])["execution"]["allocations"]
    assert [a["cpu_kind"]["name"] for a in allocations] == [here["name"], other["name"]] and allocations[1]["from_step"] == RESUME_EPOCH
    assert f"resumed on CPU kind {other['name']}; its checkpoint was written on {here['name']}" in caplog.text
    assert seen[0] == [here["name"], other["name"]]
    assert kind_change(seen[0]) == f"; trained on CPU kinds {here['name']}, then {other['name']}"
    assert_same_run(spec, plain, out)  # the same rows here: the kind is only what this machine was told
