from drlbench.analysis.aggregation import aggregate_study
from drlbench.jobs.logs import job_log
from drlbench.plan import runs
from drlbench.store import outputs

with job_log(snakemake.log[0]):
    inputs, output, params = snakemake.input, snakemake.output, snakemake.params
    epoch_steps, total = params.steps
    manifests = list(inputs.manifests)
    evaluation = [runs.run_outputs(runs.key_of_output(path))["evaluation"] for path in manifests]
    tables = aggregate_study(params.index, evaluation, epoch_steps, total // epoch_steps, params.partial, manifests)
    for name, table in tables.items():
        outputs.write_table(table, output[name])
