rule report:
    """The thesis-style report: one self-contained HTML file with the figures embedded, a chapter
    per study. With `--config partial=True`, of the finished runs, every missing one counted."""
    localrule: True
    input:
        environments="results/environments.parquet",
        index=[f"{OUT}/{study}/index.parquet" for study in config["studies"]],
        aggregate=[f"{OUT}/{study}/aggregate.parquet" for study in config["studies"]],
        timing=[f"{OUT}/{study}/timing.parquet" for study in config["studies"]],
        figures=[f"{OUT}/{figure.path}" for study in config["studies"] for figure in study_figures(study)],
        # The hyperparameter table needs one run per configuration (seeds differ only in the seed).
        manifests=lambda w: first_seed_manifests(),
    output:
        report(
            f"{OUT}/report/report.html",
            caption="../../report/captions/report.rst",
            category="Report",
        ),
    params:
        config=config,
        figures=[figure.__dict__ | {"file": f"{OUT}/{figure.path}"} for study in config["studies"] for figure in study_figures(study)],
        partial=PARTIAL,
    log:
        f"{OUT}/logs/report.log",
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
