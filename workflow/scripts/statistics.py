from drlbench.analysis.statistics_tables import statistics_tables
from drlbench.jobs.logs import job_log
from drlbench.plan.config import with_defaults
from drlbench.store import outputs

with job_log(snakemake.log[0]):
    tables = statistics_tables(
        with_defaults(snakemake.params.config),  # the params hold the config as written
        seeds=snakemake.params.seeds,
        aggregates=snakemake.params.aggregates,
        claims=snakemake.input.claims,
        published=snakemake.input.published,
    )
    for name, table in tables.items():
        outputs.write_table(table, snakemake.output[name])
