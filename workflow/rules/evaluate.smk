rule evaluate:
    """Every snapshot of one run, frozen and greedy, over the evaluation budget."""
    input:
        snapshots="results/runs/{study}/{library}/{task}/{algo}/{variant}/{seed}/snapshots",
    output:
        episodes="results/runs/{study}/{library}/{task}/{algo}/{variant}/{seed}/evaluation.parquet",
        timing="results/runs/{study}/{library}/{task}/{algo}/{variant}/{seed}/evaluation_time.parquet",
    params:
        spec=spec_of,
    threads: config["protocol"]["threads"]
    log:
        "results/logs/evaluate/{study}/{library}/{task}/{algo}/{variant}/{seed}.log",
    conda:
        ENVS
    script:
        "../scripts/evaluate.py"
