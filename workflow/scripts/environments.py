import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench import io  # noqa: E402
from drlbench.logs import job_log  # noqa: E402
from drlbench.envs import environment_table  # noqa: E402

with job_log(snakemake.log[0]):  # noqa: F821
    io.write_table(environment_table(snakemake.params.environments), snakemake.output[0])  # noqa: F821
