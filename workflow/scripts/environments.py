from drlbench.jobs.logs import job_log
from drlbench.protocol.envs import environment_table
from drlbench.store import outputs

with job_log(snakemake.log[0]):
    outputs.write_table(environment_table(snakemake.params.environments), snakemake.output[0])
