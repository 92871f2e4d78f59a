import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench import io, plots  # noqa: E402
from drlbench.logs import job_log  # noqa: E402

with job_log(snakemake.log[0]):  # noqa: F821
    inputs, outputs, params, wildcards = snakemake.input, snakemake.output, snakemake.params, snakemake.wildcards  # noqa: F821
    if "bias" in outputs.keys():
        seeds, index = io.read_table(inputs.seeds), io.read_table(inputs.index)
        figures = {
            "bias": plots.bias_figure(seeds, index, wildcards.task, params.algorithms, epoch_steps=params.epoch_steps),
            "cost": plots.cost_figure(seeds, io.read_table(inputs.timing), index, wildcards.task, params.algorithms),
        }
    else:
        of_study = {name: io.read_table(inputs[name]).query("study == @wildcards.study") for name in ("profiles", "score_intervals")}
        figures = {
            "profiles": plots.profile_figure(of_study["profiles"], params.algorithms),
            "scores": plots.score_interval_figure(of_study["score_intervals"], params.algorithms),
        }
    for name, figure in figures.items():
        figure.savefig(outputs[name], dpi=110, bbox_inches="tight")
