import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench import io  # noqa: E402
from drlbench.logs import job_log  # noqa: E402
from drlbench.metrics import aggregate  # noqa: E402

with job_log(snakemake.log[0]):  # noqa: F821
    inputs, outputs = snakemake.input, snakemake.output  # noqa: F821
    episodes = io.read_tables(inputs.episodes)
    io.write_table(episodes, outputs.episodes)
    io.write_table(aggregate(episodes), outputs.aggregate)
    io.write_table(io.read_tables(inputs.training), outputs.timing)
