"""drlbench: the benchmark pipeline's logic (the Snakemake rules call small scripts that call this)."""
