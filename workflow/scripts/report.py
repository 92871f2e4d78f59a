import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench import io  # noqa: E402
from drlbench.logs import job_log  # noqa: E402
from drlbench.report import build_report  # noqa: E402

with job_log(snakemake.log[0]):  # noqa: F821
    inputs = snakemake.input  # noqa: F821
    html = build_report(
        snakemake.params.config,  # noqa: F821
        environments=inputs.environments,
        aggregates=list(inputs.aggregate),
        timings=list(inputs.timing),
        figures=list(inputs.figures),
        hyperparameters=list(inputs.hyperparameters),
    )
    io.write_text(html, snakemake.output[0])  # noqa: F821
