from pathlib import Path

from drlbench.jobs import outputs
from drlbench.jobs.logs import job_log
from drlbench.report import figures

with job_log(snakemake.log[0]):
    inputs, output, params = snakemake.input, snakemake.output, snakemake.params
    aggregate, index, seeds, timing = (outputs.read_table(inputs[name]) for name in ("aggregate", "index", "seeds", "timing"))
    for figure in params.figures:
        figures.save(
            figures.study_figure(
                aggregate,
                index,
                figure=figure,
                algorithms=params.algorithms,
                fixed_horizon=params.fixed_horizon,
                epoch_steps=params.epoch_steps,
                seeds=seeds,
                bands=tuple(params.bands),
                run_percentiles=tuple(params.run_percentiles),
            ),
            Path(output.figures) / figure["task"] / f"{figure['name']}.png",
        )
    for task in params.tasks:
        figures.save(figures.bias_figure(seeds, index, task, params.algorithms, epoch_steps=params.epoch_steps), Path(output.bias) / f"{task}.png")
        figures.save(figures.cost_figure(seeds, timing, index, task, params.algorithms), Path(output.cost) / f"{task}.png")
