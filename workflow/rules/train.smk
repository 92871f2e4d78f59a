rule train:
    """One run under the protocol of Section 3.1: trained to its schedule's total steps; at every
    evaluation point (0 included) the frozen greedy policy evaluated over the evaluation budget
    in the same job, and a snapshot kept where protocol.snapshots says. The job sees only the run's
    identity and schedule, never the labels of the studies that read it."""
    output:
        **train_outputs(),
    params:
        spec=spec_of,
    threads: config["protocol"]["threads"]
    log:
        f"{runs.LOGS_DIR}/{{run}}.log",
    conda:
        ENVS
    script:
        "../scripts/train.py"
