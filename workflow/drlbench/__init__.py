"""drlbench: the benchmark pipeline's logic (the Snakemake rules call small scripts that call this).

Layers, each importing only those below it (pyproject.toml's import-linter contracts):
report -> analysis -> jobs -> protocol -> stats -> plan."""

from drlbench import _moved

_moved.install()
