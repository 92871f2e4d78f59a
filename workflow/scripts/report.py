import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench import io  # noqa: E402
from drlbench.logs import job_log  # noqa: E402
from drlbench.report import build_report  # noqa: E402

with job_log(snakemake.log[0]):  # noqa: F821
    inputs, params = snakemake.input, snakemake.params  # noqa: F821
    html = build_report(
        params.config,
        environments=inputs.environments,
        indexes=list(inputs.index),
        aggregates=list(inputs.aggregate),
        timings=list(inputs.timing),
        figures=params.figures,
        manifests=list(inputs.manifests),
        partial=params.partial,
        statistics=params.statistics,
        analysis=params.analysis,
    )
    io.write_text(html, snakemake.output[0])  # noqa: F821
