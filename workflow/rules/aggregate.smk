rule environments:
    """Table 2.1, measured: every registered environment built, its dimensions and limit read off."""
    localrule: True
    output:
        "results/environments.parquet",
    params:
        environments=WRITTEN["environments"],  # as written: the script fills the defaults
    log:
        "results/logs/environments.log",
    conda:
        ENVS
    script:
        "../scripts/environments.py"


rule aggregate:
    """A study's index (labels to runs), the per-seed means of its runs' episodes at its epoch
    boundaries, the 95% Student-t interval of the per-seed means of each metric, and the kinds of
    CPU its runs ran on (their manifests'); it fails on runs of two protocol versions (their
    manifests say which)."""
    localrule: True
    input:
        # A run's manifest, written last, stands for its files (evaluation.parquet and
        # training.parquet are read beside it) and records its protocol version, so that runs of
        # two versions are never put in one table, and the kinds of CPU it ran on.
        manifests=lambda w: study_files(w.study, "manifest"),
    output:
        index=f"{OUT}/{{study}}/index.parquet",
        seeds=f"{OUT}/{{study}}/seeds.parquet",
        aggregate=f"{OUT}/{{study}}/aggregate.parquet",
        timing=f"{OUT}/{{study}}/timing.parquet",
        cpu_kinds=f"{OUT}/{{study}}/cpu_kinds.parquet",
    params:
        index=lambda w: PLAN.index(w.study),
        steps=lambda w: study_steps(config, w.study),
        # Partial: a run lacking some of the study's epochs is counted; else it fails the step.
        partial=PARTIAL,
    priority: aggregate_priority
    log:
        f"{OUT}/logs/aggregate/{{study}}.log",
    # Wall time and peak memory of the job's process tree (workflow/benchmarks/reporting_speed.py reads them).
    benchmark:
        f"{OUT}/benchmarks/aggregate/{{study}}.tsv"
    conda:
        ENVS
    script:
        "../scripts/aggregate.py"
