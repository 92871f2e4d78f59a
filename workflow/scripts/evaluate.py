import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench import io  # noqa: E402
from drlbench.evaluation import evaluate_run  # noqa: E402
from drlbench.logs import job_log  # noqa: E402

with job_log(snakemake.log[0]):  # noqa: F821
    episodes, timing = evaluate_run(snakemake.params.spec, snakemake.input.snapshots, snakemake.threads)  # noqa: F821
    io.write_table(episodes, snakemake.output.episodes)  # noqa: F821
    io.write_table(timing, snakemake.output.timing)  # noqa: F821
