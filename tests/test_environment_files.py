"""envs/requirements.txt and the conda file envs/benchmark.yaml pin the same versions."""

import re

import yaml
from helpers import ROOT


def pins(lines):
    found = {}
    for line in lines:
        line = line.split("#")[0].strip()
        match = re.fullmatch(r"([A-Za-z0-9_.\-]+)(\[[a-z,]+\])?==([^\s]+)", line)
        if match:
            found[match.group(1).lower().replace("_", "-")] = (match.group(2), match.group(3))
        else:
            assert not line, f"unpinned or unparsable requirement: {line!r}"
    return found


def test_pip_and_conda_pins_agree():
    pip = pins((ROOT / "envs" / "requirements.txt").read_text().splitlines())
    conda = yaml.safe_load((ROOT / "envs" / "benchmark.yaml").read_text())
    pip_section = next(d["pip"] for d in conda["dependencies"] if isinstance(d, dict))
    assert pip_section[-1] == "-e .."  # the package itself, from the repository (envs/..)
    assert pins(pip_section[:-1]) == pip
    assert "torch" in pip and pip["torch"][1] == "2.13.0"
    assert "python=3.11" in conda["dependencies"]
    # `snakemake --report` needs pygments, which Snakemake does not install: the user's
    # environment (requirements.txt alone, without the test requirements) must pin it.
    assert "pygments" in pip
