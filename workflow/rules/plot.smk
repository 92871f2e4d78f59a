rule plot:
    """One metric of one task: a panel per library, a line per algorithm with its 95% band."""
    input:
        aggregate="results/{study}/aggregate.parquet",
    output:
        report(
            "results/{study}/figures/{task}/{metric}.png",
            caption="../../report/captions/figure.rst",
            category="{study}",
            subcategory="{task}",
            labels={"task": "{task}", "metric": "{metric}"},
        ),
    params:
        algorithms=list(config["algorithms"]),
        fixed_horizon=lambda w: {name: entry["fixed_horizon"] for name, entry in config["environments"].items()},
    log:
        "results/logs/plot/{study}/{task}/{metric}.log",
    conda:
        ENVS
    script:
        "../scripts/plot.py"
