"""One writer per run: the lease taken from nobody, refused while a live process holds it,
taken over only from a writer proven gone (its process gone from this host, its SLURM job ended,
an earlier allocation of the same job), never from one that cannot be asked; fencing sees a
takeover; what is set aside stays until a newer checkpoint is durable."""

import json
import subprocess
import sys

import pytest

from drlbench.jobs import checkpoint_paths, checkpoints, lease


def writer(**fields):
    me = lease.Writer.this_process(environ={})
    return lease.Writer(**{**me.__dict__, "token": "other", **fields})


def hold(directory, generation, holder):
    path = checkpoint_paths.writers_dir(directory) / f"{generation:08d}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(holder.__dict__))
    return path


def squeue(answer):
    """A fake `run` answering squeue -j with `answer` (text, or an exception to raise)."""
    calls = []

    def run(*command):
        calls.append(command)
        assert command[:3] == ("squeue", "-h", "-j")
        if isinstance(answer, BaseException):
            raise answer
        return answer

    run.calls = calls
    return run


def gone_process():
    process = subprocess.Popen([sys.executable, "-c", "pass"])
    start = lease._start_time(process.pid)
    process.wait()
    return process.pid, start


def test_a_free_run_is_taken_and_given_back(tmp_path):
    held = lease.acquire(tmp_path, wait=False)
    assert held.generation == 1 and held.holds()
    held.check()
    held.release()
    assert not held.holds() and not checkpoint_paths.writers_dir(tmp_path).exists()
    assert lease.acquire(tmp_path, wait=False).generation == 1


def test_a_live_process_on_this_host_keeps_the_run(tmp_path):
    first = lease.acquire(tmp_path, wait=False)
    with pytest.raises(lease.RunHeld, match=rf"held by pid {first.writer.pid} on {first.writer.host}"):
        lease.acquire(tmp_path, wait=False, me=writer(pid=1, token="second"))
    assert first.holds()


def test_a_writer_whose_process_is_gone_is_taken_over_and_its_lease_removed(tmp_path):
    pid, start = gone_process()
    old = hold(tmp_path, 3, writer(pid=pid, start=start))
    held = lease.acquire(tmp_path, wait=False)
    assert held.generation == 4 and held.holds() and not old.exists()


def test_a_reused_pid_is_not_its_writer(tmp_path):
    """The same pid with another start time is a later process: the writer is gone."""
    me = lease.Writer.this_process(environ={})
    hold(tmp_path, 1, writer(pid=me.pid, start=me.start - 1))
    assert lease.acquire(tmp_path, wait=False).generation == 2


def test_a_writer_on_another_host_without_slurm_cannot_be_asked(tmp_path):
    path = hold(tmp_path, 1, writer(host="node-elsewhere", pid=4242))
    with pytest.raises(lease.RunHeld, match=r"pid 4242 on node-elsewhere .*cannot be asked.*remove that file"):
        lease.acquire(tmp_path)  # at once, even when told to wait
    assert path.exists() and len(list(path.parent.iterdir())) == 1


@pytest.mark.parametrize(
    "answer, gone",
    [
        ("RUNNING\n", False),
        ("PENDING\n", False),  # requeued: it comes back
        ("COMPLETING\n", False),  # its processes may still run
        ("COMPLETED\n", True),
        ("CANCELLED\n", True),
        ("", True),
        (subprocess.CalledProcessError(1, "squeue", stderr="slurm_load_jobs error: Invalid job id specified"), True),
        (subprocess.CalledProcessError(1, "squeue", stderr="slurm_load_jobs error: Unable to contact slurm controller"), None),
        (FileNotFoundError("squeue"), None),
    ],
)
def test_a_writer_in_another_slurm_job_is_gone_once_its_job_has_ended(answer, gone):
    me = lease.Writer.this_process(environ={"SLURM_JOB_ID": "200"})
    holder = writer(host="node-elsewhere", slurm_job_id="100")
    run = squeue(answer)
    assert lease.holder_gone(holder, me, run) is gone
    assert run.calls == [("squeue", "-h", "-j", "100", "-o", "%T")]


def test_an_earlier_allocation_of_the_same_job_is_gone(tmp_path):
    me = lease.Writer.this_process(environ={"SLURM_JOB_ID": "100", "SLURM_RESTART_COUNT": "2"})
    run = squeue(AssertionError("squeue is not asked about its own job"))
    assert lease.holder_gone(writer(host="node-elsewhere", slurm_job_id="100", restart="1"), me, run)
    hold(tmp_path, 1, writer(host="node-elsewhere", slurm_job_id="100", restart=None))
    assert lease.acquire(tmp_path, wait=False, me=me, run=run).generation == 2


def test_a_holder_squeue_cannot_tell_about_is_waited_for(tmp_path):
    hold(tmp_path, 1, writer(host="node-elsewhere", slurm_job_id="100"))
    said = []
    with pytest.raises(lease.RunHeld, match="SLURM job 100"):
        lease.acquire(tmp_path, wait=False, log=said.append, run=squeue(FileNotFoundError("squeue")))
    answers = iter([FileNotFoundError("squeue"), "RUNNING", "COMPLETED"])

    def run(*command):
        answer = next(answers)
        if isinstance(answer, BaseException):
            raise answer
        return answer

    held = lease.acquire(tmp_path, log=said.append, poll=0, run=run)
    assert held.generation == 2
    assert len(said) == 2 and "squeue cannot tell" in said[0] and "alive" in said[1] and "touching nothing" in said[1]


def test_fencing_sees_a_takeover(tmp_path):
    held = lease.acquire(tmp_path, wait=False)
    hold(tmp_path, 2, writer(host="node-elsewhere", slurm_job_id="7"))
    assert not held.holds()
    with pytest.raises(lease.LeaseLost, match="SLURM job 7, pid .* on node-elsewhere took it over; it stops without writing"):
        held.check()
    held.release()  # gives back nothing it no longer holds
    assert (checkpoint_paths.writers_dir(tmp_path) / "00000002.json").exists()


def test_of_two_processes_taking_one_generation_one_wins(tmp_path):
    directory = checkpoint_paths.writers_dir(tmp_path)
    assert lease._create(directory, 1, writer(token="a"))
    assert not lease._create(directory, 1, writer(token="b"))
    assert json.loads((directory / "00000001.json").read_text())["token"] == "a"
    assert [p.name for p in directory.iterdir()] == ["00000001.json"]  # no temporary file left


def test_what_is_set_aside_stays_until_a_newer_checkpoint_is_durable(tmp_path):
    for name in ("epoch-0000000512", "step-0000000700", "epoch-0000001024"):
        (tmp_path / name).mkdir()
    checkpoints.set_aside(tmp_path / "epoch-0000001024", 1024)
    checkpoints.set_aside(tmp_path / "step-0000000700", 700)
    aside = checkpoint_paths.set_aside_dir(tmp_path)
    assert sorted(p.name for p in aside.iterdir()) == ["0000000700-step-0000000700", "0000001024-epoch-0000001024"]
    (tmp_path / "epoch-0000001536").mkdir()  # a newer one than the one just saved: never removed
    checkpoints.superseded(tmp_path, 768)
    assert sorted(p.name for p in aside.iterdir()) == ["0000001024-epoch-0000001024"]
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != "set-aside") == ["epoch-0000001536"]
    checkpoints.superseded(tmp_path, 1024)
    assert not list(aside.iterdir())
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != "set-aside") == ["epoch-0000001536"]
