from drlbench.jobs.logs import job_log
from drlbench.report.figures import pool
from drlbench.store import outputs

with job_log(snakemake.log[0]) as log:
    inputs, output, params = snakemake.input, snakemake.output, snakemake.params
    tables = {name: outputs.read_table(inputs[name]) for name in ("aggregate", "index", "seeds", "timing")}
    drawings = pool.study_drawings(
        tables,
        {name: output[name] for name in ("figures", "bias", "cost")},
        figures=params.figures,
        tasks=params.tasks,
        algorithms=params.algorithms,
        fixed_horizon=params.fixed_horizon,
        epoch_steps=params.epoch_steps,
        bands=params.bands,
        run_percentiles=params.run_percentiles,
    )
    # Forked after the tables are read, so that every process shares them.
    log.info("%d figures in %d processes", len(drawings), min(snakemake.threads, len(drawings)))
    pool.draw(drawings, processes=snakemake.threads)
