rule train:
    """One run under the protocol of Section 3.1: trained to its schedule's total steps; at every
    evaluation point (0 included) the frozen greedy policy evaluated over the evaluation budget
    in the same job, and a snapshot kept where protocol.snapshots says. The job sees only the run's
    identity and schedule, never the labels of the studies that read it."""
    output:
        # Its other files (runs.OUTPUTS) are written beside it; the manifest records their sizes.
        manifest=runs.run_outputs("{run}")["manifest"],
    params:
        spec=spec_of,
    # What a cluster job asks for (drlbench.plan.resources): its torch threads, the planner's time
    # estimate with a safety factor, doubled on the second attempt, and the replay buffer twice.
    threads: train_threads
    priority: train_priority
    resources:
        runtime=train_runtime,
        mem_mb=train_mem_mb,
        # The CPU kind the run started on, on SLURM where cluster.cpu_kind_features is set (docs/cluster.md).
        constraint=train_constraint,
    log:
        f"{runs.LOGS_DIR}/{{run}}.log",
    conda:
        ENVS
    script:
        "../scripts/train.py"


onstart:
    before_training()
