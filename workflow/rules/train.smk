rule train:
    """One run: the algorithm trained for the study's epochs, a snapshot at every epoch boundary."""
    output:
        snapshots=directory(RUN + "/snapshots"),
        final=directory(RUN + "/final"),
        hyperparameters=RUN + "/hyperparameters.json",
        epochs=RUN + "/training.parquet",
        episodes=RUN + "/training_episodes.parquet",
    params:
        spec=spec_of,
    threads: config["protocol"]["threads"]
    log:
        "results/logs/train/" + RUN_LOG,
    conda:
        ENVS
    script:
        "../scripts/train.py"
