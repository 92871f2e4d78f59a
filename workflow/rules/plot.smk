rule plot:
    """One figure of a study: a panel per library for each of its metrics, a line per algorithm
    and variant with its 95% band and the percentile band of its runs (statistics.bands)."""
    localrule: True
    input:
        aggregate=f"{OUT}/{{study}}/aggregate.parquet",
        index=f"{OUT}/{{study}}/index.parquet",
        seeds=f"{OUT}/{{study}}/seeds.parquet",
    output:
        report(
            f"{OUT}/{{study}}/figures/{{task}}/{{figure}}.png",
            caption="../../report/captions/figure.rst",
            category="{study}",
            subcategory="{task}",
            labels={"task": "{task}", "figure": "{figure}"},
        ),
    params:
        figure=figure_of,
        algorithms=list(config["algorithms"]),
        fixed_horizon={name: entry["fixed_horizon"] for name, entry in config["environments"].items()},
        epoch_steps=study_epoch_steps,
        bands=config["statistics"]["bands"],
        run_percentiles=config["statistics"]["run_percentiles"],
    log:
        f"{OUT}/logs/plot/{{study}}/{{task}}/{{figure}}.log",
    conda:
        ENVS
    script:
        "../scripts/plot.py"
