rule train:
    """One run: the algorithm trained for the study's epochs, a snapshot at every epoch boundary."""
    output:
        snapshots=directory("results/runs/{study}/{library}/{task}/{algo}/{variant}/{seed}/snapshots"),
        final=directory("results/runs/{study}/{library}/{task}/{algo}/{variant}/{seed}/final"),
        hyperparameters="results/runs/{study}/{library}/{task}/{algo}/{variant}/{seed}/hyperparameters.json",
        epochs="results/runs/{study}/{library}/{task}/{algo}/{variant}/{seed}/training.parquet",
        episodes="results/runs/{study}/{library}/{task}/{algo}/{variant}/{seed}/training_episodes.parquet",
    params:
        spec=spec_of,
    threads: config["protocol"]["threads"]
    log:
        "results/logs/train/{study}/{library}/{task}/{algo}/{variant}/{seed}.log",
    conda:
        ENVS
    script:
        "../scripts/train.py"
