from drlbench.jobs.logs import job_log
from drlbench.plan.config import with_defaults
from drlbench.protocol.envs import environment_table
from drlbench.store import outputs

with job_log(snakemake.log[0]):
    # The params hold the environments as written: their defaults filled here.
    environments = with_defaults({"environments": snakemake.params.environments})["environments"]
    outputs.write_table(environment_table(environments), snakemake.output[0])
