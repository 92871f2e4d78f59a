rule report:
    """The thesis-style report: one self-contained HTML file with the figures embedded."""
    input:
        environments="results/environments.parquet",
        aggregate=[f"results/{study}/aggregate.parquet" for study in config["studies"]],
        timing=[f"results/{study}/timing.parquet" for study in config["studies"]],
        figures=[figure for study in config["studies"] for figure in study_figures(study)],
        hyperparameters=[path for study in config["studies"] for path in study_runs(study, "hyperparameters.json")],
    output:
        report(
            "results/report/report.html",
            caption="../../report/captions/report.rst",
            category="Report",
        ),
    params:
        config=config,
    log:
        "results/logs/report.log",
    conda:
        ENVS
    script:
        "../scripts/report.py"
