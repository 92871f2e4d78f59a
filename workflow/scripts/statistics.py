from drlbench.analysis.statistics_tables import statistics_tables
from drlbench.jobs.logs import job_log
from drlbench.store import outputs

with job_log(snakemake.log[0]):
    tables = statistics_tables(
        snakemake.params.config,
        seeds=snakemake.params.seeds,
        aggregates=snakemake.params.aggregates,
        claims=snakemake.input.claims,
        published=snakemake.input.published,
    )
    for name, table in tables.items():
        outputs.write_table(table, snakemake.output[name])
