rule evaluate:
    """Every snapshot of one run, frozen and greedy, over the evaluation budget."""
    input:
        snapshots=RUN + "/snapshots",
    output:
        episodes=RUN + "/evaluation.parquet",
        timing=RUN + "/evaluation_time.parquet",
    params:
        spec=spec_of,
    threads: config["protocol"]["threads"]
    log:
        "results/logs/evaluate/" + RUN_LOG,
    conda:
        ENVS
    script:
        "../scripts/evaluate.py"
