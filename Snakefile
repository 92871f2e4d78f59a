# Benchmarking deep RL algorithms, after "Benchmarking Deep Reinforcement Learning Algorithms":
# train (with the evaluation at every epoch boundary) -> aggregate per study -> plot -> report.
# The logic lives in workflow/drlbench.
from snakemake.utils import min_version

min_version("9.0")


configfile: "config.yaml"


report: "report/workflow.rst"


include: "workflow/rules/common.smk"


if not PARTIAL:

    include: "workflow/rules/train.smk"


include: "workflow/rules/aggregate.smk"
include: "workflow/rules/plot.smk"
include: "workflow/rules/statistics.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/pdf.smk"
include: "workflow/rules/export.smk"


rule all:
    input:
        f"{OUT}/report/report.html",
        # Every run's manifest too, so that a missing or damaged run is rebuilt (and what depends on it).
        [] if PARTIAL else every_manifest(),
    default_target: True
