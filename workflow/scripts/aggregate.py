import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench import io  # noqa: E402
from drlbench.logs import job_log  # noqa: E402
from drlbench.aggregation import aggregate_study  # noqa: E402

with job_log(snakemake.log[0]):  # noqa: F821
    inputs, outputs, params = snakemake.input, snakemake.output, snakemake.params  # noqa: F821
    epoch_steps, total = params.steps
    tables = aggregate_study(params.index, list(inputs.evaluation), epoch_steps, total // epoch_steps, params.partial)
    for name, table in tables.items():
        io.write_table(table, outputs[name])
