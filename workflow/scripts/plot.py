import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench import io  # noqa: E402
from drlbench.logs import job_log  # noqa: E402
from drlbench.plots import study_figure  # noqa: E402

with job_log(snakemake.log[0]):  # noqa: F821
    figure = study_figure(
        io.read_table(snakemake.input.aggregate),  # noqa: F821
        io.read_table(snakemake.input.index),  # noqa: F821
        figure=snakemake.params.figure,  # noqa: F821
        algorithms=snakemake.params.algorithms,  # noqa: F821
        fixed_horizon=snakemake.params.fixed_horizon,  # noqa: F821
        epoch_steps=snakemake.params.epoch_steps,  # noqa: F821
        seeds=io.read_table(snakemake.input.seeds),  # noqa: F821
        bands=tuple(snakemake.params.bands),  # noqa: F821
        run_percentiles=tuple(snakemake.params.run_percentiles),  # noqa: F821
    )
    figure.savefig(snakemake.output[0], dpi=110, bbox_inches="tight")  # noqa: F821
