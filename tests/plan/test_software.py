"""A user's algorithm installed from source (editable, or from a local directory) is identified by
a digest of its package's code: an edit makes new runs, and the old ones are listed as stale; a
release from an index keeps name and version; a job refuses to train on other code."""

import hashlib
import json
import subprocess
import sys
import textwrap

import pytest
from helpers import ROOT, environment_with, install_from_source

from drlbench.plan import runs, software
from drlbench.protocol import algorithm_classes
from drlbench.protocol.algorithm_classes import AlgorithmClassError

AGENT = "from stable_baselines3 import SAC\n\n\nclass MyAgent(SAC):\n    pass\n"
#: The docs' own-algorithm entry (docs/studies.md, "Bring your own algorithm"), in the default's general study.
OVERLAY = """
algorithms:
  mine:
    class: mypackage.agents.MyAgent
    policy_type: sac
    n_envs: 1
    normalize: false
    time_limits: bootstrap
    hyperparameters: {learning_starts: 100, train_freq: 1}
studies:
  general:
    algorithms: [a2c, trpo, ppo1, ppo2, ddpg, td3, sac, mine]
"""
KEYS = """
import sys
from drlbench.plan.config import load_config
from drlbench.plan.studies import plan_of
config = load_config(*sys.argv[1:])
print("\\n".join(key for key in plan_of(config).specs if "MyAgent" in key))
"""


def planned(tmp_path, env):
    overlay = tmp_path / "mine.yaml"
    overlay.write_text(OVERLAY)
    done = subprocess.run([sys.executable, "-c", KEYS, str(ROOT / "config.yaml"), str(overlay)], env=env, capture_output=True, text=True, check=True)
    return done.stdout.split()


def stale(tmp_path, env):
    command = [sys.executable, str(ROOT / "workflow" / "runs.py"), "stale", "--directory", str(tmp_path), "--configfile", str(tmp_path / "mine.yaml")]
    return subprocess.run(command, env=env, capture_output=True, text=True, check=True).stdout


def test_an_edit_of_a_users_class_makes_new_runs_and_leaves_the_old_ones_stale(tmp_path):
    source, site = install_from_source(tmp_path, AGENT)
    env = environment_with(source, site)
    before = planned(tmp_path, env)
    assert len(before) == 6  # 3 environments x 2 seeds
    for key in before:  # the runs of the code as it was, finished
        (tmp_path / runs.run_dir(key)).mkdir(parents=True)
    assert "No stale runs" in stale(tmp_path, env)

    (source / "mypackage" / "agents.py").write_text(AGENT + "    # a changed comment changes the code's digest too\n")
    after = planned(tmp_path, env)
    assert len(after) == 6 and not set(after) & set(before)
    listed = stale(tmp_path, env)
    assert f"{len(before)} runs with directories" in listed
    assert all(str(runs.run_dir(key)) in listed for key in before)


def test_a_release_from_an_index_keeps_name_and_version(tmp_path):
    source, site = install_from_source(tmp_path, AGENT, editable=False)
    env = environment_with(source, site)
    before = planned(tmp_path, env)
    (source / "mypackage" / "agents.py").write_text(AGENT + "    # edited\n")
    assert planned(tmp_path, env) == before


@pytest.fixture
def on_path(tmp_path, monkeypatch):
    source, site = install_from_source(tmp_path, AGENT)
    monkeypatch.syspath_prepend(str(source))
    monkeypatch.syspath_prepend(str(site))
    software._distributions.cache_clear()
    software.source_digest.cache_clear()
    yield source
    software._distributions.cache_clear()
    software.source_digest.cache_clear()
    for name in [name for name in sys.modules if name.partition(".")[0] == "mypackage"]:
        del sys.modules[name]


def test_the_digest_is_the_sha256_of_each_files_relative_path_and_bytes(on_path):
    expected = hashlib.sha256()
    for name in ("__init__.py", "agents.py"):  # in path order
        expected.update(json.dumps(f"mypackage/{name}").encode() + b"\0" + (on_path / "mypackage" / name).read_bytes() + b"\0")
    assert software.package_of("mypackage.agents.MyAgent") == {"name": "mypackage", "version": "0.1", "source": expected.hexdigest()}
    (on_path / "mypackage" / "__pycache__").mkdir()
    (on_path / "mypackage" / "__pycache__" / "agents.cpython-311.pyc").write_bytes(b"compiled")
    (on_path / "mypackage" / "notes.txt").write_text("not code")
    software.source_digest.cache_clear()
    assert software.source_digest("mypackage", "mypackage") == expected.hexdigest()
    (on_path / "mypackage" / "extra.py").write_text("")  # a new module is new code
    software.source_digest.cache_clear()
    assert software.source_digest("mypackage", "mypackage") != expected.hexdigest()


def test_a_job_refuses_to_train_on_code_other_than_its_runs(on_path):
    recorded = software.package_of("mypackage.agents.MyAgent")
    algorithm = {"class": "mypackage.agents.MyAgent", "package": recorded}
    algorithm_classes.check_installed_package(algorithm)  # the same code: trains
    (on_path / "mypackage" / "agents.py").write_text(textwrap.dedent(AGENT) + "# edited on the node\n")
    software.source_digest.cache_clear()
    with pytest.raises(AlgorithmClassError, match=r"mypackage's source .* but its source on this machine is .* plan again"):
        algorithm_classes.check_installed_package(algorithm)


def test_a_copy_installed_from_a_directory_is_digested_as_installed_and_matches_the_editable_one(tmp_path, on_path):
    """`pip install DIR` copies the package into site-packages and lists it in RECORD: the copies are
    what runs, so they are what is digested, whatever the directory holds since; the same code
    has the same digest either way."""
    editable = software.source_digest("mypackage", "mypackage")
    site = tmp_path / "copied"
    (site / "mypackage").mkdir(parents=True)
    for name in ("__init__.py", "agents.py"):
        (site / "mypackage" / name).write_bytes((on_path / "mypackage" / name).read_bytes())
    info = site / "copied_package-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: copied-package\nVersion: 0.1\n")
    (info / "RECORD").write_text("mypackage/__init__.py,,\nmypackage/agents.py,,\ncopied_package-0.1.dist-info/METADATA,,\n")
    (info / "direct_url.json").write_text(json.dumps({"url": (tmp_path / "gone").as_uri(), "dir_info": {}}))
    sys.path.insert(0, str(site))
    try:
        assert software.source_digest("copied-package", "mypackage") == editable
        (on_path / "mypackage" / "agents.py").write_text(AGENT + "# edited after the copy was installed\n")
        software.source_digest.cache_clear()
        assert software.source_digest("copied-package", "mypackage") == editable != software.source_digest("mypackage", "mypackage")
    finally:
        sys.path.remove(str(site))
