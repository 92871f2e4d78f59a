import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench.logs import job_log  # noqa: E402
from drlbench.planning import plan_text, read_throughput  # noqa: E402
from drlbench.studies import plan_of  # noqa: E402

with job_log(snakemake.log[0]) as log:  # noqa: F821
    text = plan_text(snakemake.config, plan_of(snakemake.config), read_throughput())  # noqa: F821
    log.info("\n%s", text)
    print(text, flush=True)
