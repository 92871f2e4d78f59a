from drlbench.jobs.logs import job_log
from drlbench.report import figures
from drlbench.store import outputs

with job_log(snakemake.log[0]):
    inputs, output, params, wildcards = snakemake.input, snakemake.output, snakemake.params, snakemake.wildcards
    of_study = {name: outputs.read_table(inputs[name]).query("study == @wildcards.study") for name in ("profiles", "score_intervals")}
    figures.save(figures.profile_figure(of_study["profiles"], params.algorithms), output.profiles)
    figures.save(figures.score_interval_figure(of_study["score_intervals"], params.algorithms), output.scores)
