rule environments:
    """Table 2.1, measured: every registered environment built, its dimensions and limit read off."""
    output:
        "results/environments.parquet",
    params:
        environments=config["environments"],
    log:
        "results/logs/environments.log",
    conda:
        ENVS
    script:
        "../scripts/environments.py"


rule aggregate:
    """A study's episodes, and the 95% Student-t interval of the per-seed means of each metric."""
    input:
        episodes=lambda w: study_runs(w.study, "evaluation.parquet"),
        training=lambda w: study_runs(w.study, "training.parquet"),
    output:
        episodes="results/{study}/episodes.parquet",
        aggregate="results/{study}/aggregate.parquet",
        timing="results/{study}/timing.parquet",
    log:
        "results/logs/aggregate/{study}.log",
    conda:
        ENVS
    script:
        "../scripts/aggregate.py"
