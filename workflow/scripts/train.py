import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench.logs import job_log  # noqa: E402
from drlbench.training import train  # noqa: E402

with job_log(snakemake.log[0]):  # noqa: F821
    outputs = {name: Path(path) for name, path in snakemake.output.items()}  # noqa: F821
    train(snakemake.params.spec, outputs, threads=snakemake.threads)  # noqa: F821
