from drlbench.jobs.logs import job_log
from drlbench.plan.config import with_defaults
from drlbench.report.document import build_report
from drlbench.report.inputs import Inputs
from drlbench.store import outputs

with job_log(snakemake.log[0]):
    inputs, params = snakemake.input, snakemake.params
    read = Inputs.read(
        with_defaults(params.config),  # the params hold the config as written
        environments=inputs.environments,
        indexes=params.indexes,
        aggregates=params.aggregates,
        timings=params.timings,
        figures=params.figures,
        manifests=list(inputs.manifests),
        statistics=params.statistics,
        analysis=params.analysis,
        cpu_kinds=params.cpu_kinds,
    )
    html = build_report(read, partial=params.partial)
    outputs.write_text(html, snakemake.output[0])
