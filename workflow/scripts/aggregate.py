from drlbench.analysis.aggregation import aggregate_study
from drlbench.jobs import outputs
from drlbench.jobs.logs import job_log

with job_log(snakemake.log[0]):
    inputs, output, params = snakemake.input, snakemake.output, snakemake.params
    epoch_steps, total = params.steps
    tables = aggregate_study(params.index, list(inputs.evaluation), epoch_steps, total // epoch_steps, params.partial, list(inputs.manifests))
    for name, table in tables.items():
        outputs.write_table(table, output[name])
