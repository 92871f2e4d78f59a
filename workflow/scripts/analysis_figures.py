import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench import io, plots  # noqa: E402
from drlbench.logs import job_log  # noqa: E402

with job_log(snakemake.log[0]):  # noqa: F821
    inputs, outputs, params, wildcards = snakemake.input, snakemake.output, snakemake.params, snakemake.wildcards  # noqa: F821
    of_study = {name: io.read_table(inputs[name]).query("study == @wildcards.study") for name in ("profiles", "score_intervals")}
    plots.save(plots.profile_figure(of_study["profiles"], params.algorithms), outputs.profiles)
    plots.save(plots.score_interval_figure(of_study["score_intervals"], params.algorithms), outputs.scores)
