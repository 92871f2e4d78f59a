rule report:
    """The thesis-style report: one self-contained HTML file with the figures embedded (as palette
    PNGs): the findings first, a chapter per study, the claims tested, the comparisons, the
    aggregates across tasks, then method and setup. A long table's rows beyond its first ten and
    each task's figures are folded, so that at thesis size it opens at its findings (printed,
    they are open). With `--config partial=True`, of the finished runs, every missing one
    counted."""
    localrule: True
    input:
        environments="results/environments.parquet",
        index=list(study_tables("index").values()),
        aggregate=list(study_tables("aggregate").values()),
        timing=list(study_tables("timing").values()),
        cpu_kinds=list(study_tables("cpu_kinds").values()),
        # The figures rule writes a study's figures as directories: the files are listed in params.
        figures=[f"{OUT}/{study}/{kind}" for study in config["studies"] for kind in ("figures", "analysis/bias", "analysis/cost")],
        # The hyperparameter table needs one run per configuration (seeds differ only in the seed).
        manifests=lambda w: first_seed_manifests(),
        statistics=[f"{OUT}/statistics/{name}.parquet" for name in STATISTICS_TABLES],
        analysis=[figure["file"] for figure in ANALYSIS_FIGURES if figure["task"] is None],
    output:
        report(
            f"{OUT}/report/report.html",
            caption="../../report/captions/report.rst",
            category="Report",
        ),
    params:
        config=config_read_by("statistics", "studies", "environments", "algorithms", "variants", "scaling"),
        indexes=study_tables("index"),
        aggregates=study_tables("aggregate"),
        timings=study_tables("timing"),
        cpu_kinds=study_tables("cpu_kinds"),
        figures=[figure.__dict__ | {"file": f"{OUT}/{figure.path}"} for study in config["studies"] for figure in study_figures(study)],
        partial=PARTIAL,
        statistics={name: f"{OUT}/statistics/{name}.parquet" for name in STATISTICS_TABLES},
        analysis=ANALYSIS_FIGURES,
    log:
        f"{OUT}/logs/report.log",
    benchmark:
        f"{OUT}/benchmarks/report.tsv"
    conda:
        ENVS
    script:
        "../scripts/report.py"


rule plan:
    """Print what the configuration needs: runs per study and distinct runs, training and
    evaluation steps, core-hours per algorithm from the measured throughput, and disk. Trains
    nothing and writes only its log."""
    localrule: True
    log:
        "results/logs/plan.log",
    conda:
        ENVS
    script:
        "../scripts/plan.py"
