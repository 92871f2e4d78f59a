"""drlbench: the benchmark pipeline's logic (the Snakemake rules call small scripts that call this).

Layers, each importing only those below it (pyproject.toml's import-linter contracts):
report -> analysis | jobs (independent) -> protocol -> stats -> plan -> store."""

from drlbench import _moved

_moved.install()
