from drlbench.jobs.logs import job_log
from drlbench.plan.studies import plan_of
from drlbench.report.plan_tables import plan_text, read_throughput

with job_log(snakemake.log[0]) as log:
    text = plan_text(snakemake.config, plan_of(snakemake.config), read_throughput())
    log.info("\n%s", text)
    print(text, flush=True)
