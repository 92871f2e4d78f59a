"""`python workflow/runs.py stale [--remove]`: the run directories under results/runs/ that no
configured study reads are listed, and removed on request; a planned run never is."""

import importlib.util
import json
from pathlib import Path

import pytest
from helpers import ROOT

from drlbench.plan import runs


@pytest.fixture(scope="module")
def command():
    spec = importlib.util.spec_from_file_location("runs_command", ROOT / "workflow" / "runs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def planned(command):
    return sorted(command.planned_keys([]))


@pytest.fixture
def tree(tmp_path, planned):
    """Two planned runs (one finished, one only begun), three stale ones (another seed of a planned
    configuration, another configuration, another environment), a stray file and a checkpoint."""
    stale = [planned[0].rsplit("/", 1)[0] + "/99", "Hopper-v4/SAC-0123456789/0", "Old-v0/A2C-abcdefabcd/1"]
    for key in [*planned[:2], *stale]:
        Path(tmp_path, runs.run_dir(key)).mkdir(parents=True)
    for key in [planned[0], *stale]:
        Path(tmp_path, runs.run_outputs(key)["manifest"]).write_text(json.dumps({"key": key}))
    Path(tmp_path, runs.RUNS_DIR, "notes.txt").write_text("not a run")
    Path(tmp_path, "results/checkpoints", stale[1]).mkdir(parents=True)
    Path(tmp_path, runs.TENSORBOARD_DIR, stale[1]).mkdir(parents=True)  # its event files
    Path(tmp_path, runs.TENSORBOARD_DIR, planned[1]).mkdir(parents=True)
    return tmp_path, stale


def test_a_stale_run_that_never_finished_is_found_by_its_event_files(command, tree, planned):
    directory, stale = tree
    never_finished = "Hopper-v4/TD3-0123456789/0"
    Path(directory, runs.TENSORBOARD_DIR, never_finished).mkdir(parents=True)
    assert command.stale_runs(planned, directory) == sorted([*stale, never_finished])
    assert command.remove([never_finished], planned, directory) == [Path(directory, runs.TENSORBOARD_DIR, never_finished)]


def test_stale_lists_the_runs_no_study_reads(command, tree, capsys):
    directory, stale = tree
    assert command.main(["stale", "--directory", str(directory)]) == 0
    out = capsys.readouterr().out
    assert f"3 runs with directories under {directory / 'results'}/ that no study of config.yaml reads" in out
    for key in stale:
        assert str(directory / runs.RUNS_DIR / key) in out
    assert all(Path(directory, runs.run_dir(key)).is_dir() for key in stale)  # listing removes nothing


def test_remove_deletes_the_stale_runs_only(command, tree, planned, capsys):
    directory, stale = tree
    assert command.main(["stale", "--directory", str(directory), "--remove"]) == 0
    out = capsys.readouterr().out
    for key in stale:
        assert f"removed {directory / runs.RUNS_DIR / key}\n" in out
        assert not Path(directory, runs.run_dir(key)).exists()
    assert f"removed {directory / runs.TENSORBOARD_DIR / stale[1]}\n" in out and Path(directory, runs.TENSORBOARD_DIR, planned[1]).is_dir()
    assert "Removed 3 stale run directories" in out
    assert command.run_directories(directory) == sorted(planned[:2])
    assert Path(directory, runs.run_outputs(planned[0])["manifest"]).exists()
    assert not Path(directory, runs.RUNS_DIR, "Old-v0").exists()  # the folders a removal leaves empty go too
    assert Path(directory, runs.RUNS_DIR, planned[0].rsplit("/", 1)[0]).is_dir()  # not those of a planned run
    assert Path(directory, runs.RUNS_DIR, "notes.txt").exists()  # nothing but run directories
    assert Path(directory, "results/checkpoints", stale[1]).is_dir()  # nothing outside results/runs/
    assert command.main(["stale", "--directory", str(directory)]) == 0
    assert "No stale runs" in capsys.readouterr().out


def test_a_planned_run_is_never_removed(command, tree, planned):
    directory, stale = tree
    with pytest.raises(ValueError, match="is a planned run: not removed"):
        command.remove([planned[0]], planned, directory)
    with pytest.raises(ValueError, match="is not a run directory"):
        command.remove(["Hopper-v4/SAC-0123456789"], planned, directory)
    assert Path(directory, runs.run_dir(planned[0])).is_dir()


def test_an_overlay_plans_other_runs(command, tree):
    """With the thesis overlay the embedded default's runs are stale, and the other way round."""
    directory, _ = tree
    thesis = command.planned_keys([ROOT / "config" / "thesis.yaml"])
    default = command.planned_keys([])
    assert default - thesis and thesis - default
    assert set(command.stale_runs(thesis, directory)) >= set(command.run_directories(directory)) - thesis


def test_a_link_is_unlinked_not_followed(command, tmp_path, planned):
    elsewhere = tmp_path / "elsewhere"
    (elsewhere / "keep").mkdir(parents=True)
    link = Path(tmp_path, runs.run_dir("Hopper-v4/SAC-0123456789/0"))
    link.parent.mkdir(parents=True)
    link.symlink_to(elsewhere, target_is_directory=True)
    assert command.stale_runs(planned, tmp_path) == ["Hopper-v4/SAC-0123456789/0"]
    command.remove(["Hopper-v4/SAC-0123456789/0"], planned, tmp_path)
    assert not link.exists() and (elsewhere / "keep").is_dir()


@pytest.mark.parametrize("overlay", ["config/thesis.yaml", "config/learn.yaml", ".test/config.yaml"])
def test_every_shipped_overlay_plans_the_runs_it_trains(command, overlay):
    """`runs.py stale --configfile config.yaml <overlay>` (the docs' advice) reads at least every run
    the overlay's Snakemake trains: the selected studies', checked as Snakemake checks them."""
    from drlbench.plan.config import load_config, selected_studies
    from drlbench.plan.studies import plan_of

    config = load_config(ROOT / "config.yaml", ROOT / overlay)
    trained = set(plan_of(config | {"studies": selected_studies(config)}).specs)
    planned = command.planned_keys([ROOT / "config.yaml", ROOT / overlay])
    assert trained and trained <= planned


def test_a_study_that_cannot_run_under_a_preset_is_named_and_reads_nothing(command, capsys, tmp_path):
    config, left_out = command.readable_config([ROOT / "config" / "learn.yaml"])
    assert left_out == ["normalization"]  # ppo2's 2048-step rollouts against the default's 128-step epochs
    assert "normalization" not in config["studies"]
    command.main(["stale", "--directory", str(tmp_path), "--configfile", str(ROOT / "config" / "learn.yaml")])
    assert "Not read: normalization" in capsys.readouterr().out
