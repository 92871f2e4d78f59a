from drlbench.jobs.logs import job_log
from drlbench.report.figures.normalized_scores import profile_figure, score_interval_figure
from drlbench.report.figures.png import save
from drlbench.store import outputs

with job_log(snakemake.log[0]):
    inputs, output, params, wildcards = snakemake.input, snakemake.output, snakemake.params, snakemake.wildcards
    of_study = {name: outputs.read_table(inputs[name]).query("study == @wildcards.study") for name in ("profiles", "score_intervals")}
    save(profile_figure(of_study["profiles"], params.algorithms), output.profiles)
    save(score_interval_figure(of_study["score_intervals"], params.algorithms), output.scores)
