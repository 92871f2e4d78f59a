import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench import io, plots  # noqa: E402
from drlbench.logs import job_log  # noqa: E402

with job_log(snakemake.log[0]):  # noqa: F821
    inputs, outputs, params = snakemake.input, snakemake.output, snakemake.params  # noqa: F821
    aggregate, index, seeds, timing = (io.read_table(inputs[name]) for name in ("aggregate", "index", "seeds", "timing"))
    for figure in params.figures:
        plots.save(plots.study_figure(aggregate, index, figure=figure, algorithms=params.algorithms, fixed_horizon=params.fixed_horizon,
                                      epoch_steps=params.epoch_steps, seeds=seeds, bands=tuple(params.bands),
                                      run_percentiles=tuple(params.run_percentiles)),
                   Path(outputs.figures) / figure["task"] / f"{figure['name']}.png")
    for task in params.tasks:
        plots.save(plots.bias_figure(seeds, index, task, params.algorithms, epoch_steps=params.epoch_steps), Path(outputs.bias) / f"{task}.png")
        plots.save(plots.cost_figure(seeds, timing, index, task, params.algorithms), Path(outputs.cost) / f"{task}.png")
