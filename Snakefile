# Benchmarking deep RL algorithms, after "Benchmarking Deep Reinforcement Learning Algorithms":
# train (with the per-epoch evaluation) -> aggregate -> plot -> report. The logic lives in workflow/drlbench.
from snakemake.utils import min_version

min_version("9.0")


configfile: "config.yaml"


report: "report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/train.smk"
include: "workflow/rules/aggregate.smk"
include: "workflow/rules/plot.smk"
include: "workflow/rules/report.smk"


rule all:
    input:
        "results/report/report.html",
        # Every run's tables too, so that a deleted seed is rebuilt (and what depends on it).
        [study_runs(study, "evaluation.parquet") for study in config["studies"]],
    default_target: True
