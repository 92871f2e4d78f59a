rule train:
    """One run under the protocol of Section 3.1: the algorithm trained for the study's epochs; at
    every epoch boundary (epoch 0 included) a snapshot, evaluated frozen and greedy over the
    evaluation budget in the same job."""
    output:
        snapshots=directory("results/runs/{study}/{library}/{task}/{algo}/{variant}/{seed}/snapshots"),
        final=directory("results/runs/{study}/{library}/{task}/{algo}/{variant}/{seed}/final"),
        evaluation="results/runs/{study}/{library}/{task}/{algo}/{variant}/{seed}/evaluation.parquet",
        training="results/runs/{study}/{library}/{task}/{algo}/{variant}/{seed}/training.parquet",
        training_episodes="results/runs/{study}/{library}/{task}/{algo}/{variant}/{seed}/training_episodes.parquet",
        hyperparameters="results/runs/{study}/{library}/{task}/{algo}/{variant}/{seed}/hyperparameters.json",
    params:
        spec=spec_of,
    threads: config["protocol"]["threads"]
    log:
        "results/logs/train/{study}/{library}/{task}/{algo}/{variant}/{seed}.log",
    conda:
        ENVS
    script:
        "../scripts/train.py"
