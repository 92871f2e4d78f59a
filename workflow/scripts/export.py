from pathlib import Path

from drlbench.analysis.export import write_package
from drlbench.jobs.logs import job_log

with job_log(snakemake.log[0]) as log:
    path = write_package(Path(snakemake.output[0]).parent, snakemake.params.config, snakemake.params.indexes, snakemake.params.seeds, snakemake.input.scores)
    log.info("wrote %s", path)
