rule figures:
    """A study's figures, in one job (imports and reads would cost each figure more than drawing it),
    drawn across its threads (processes forked once the tables are read):
    per task, each figure of the study (a panel per library for each of its metrics, a line per
    algorithm and variant with its 95% band and the percentile band of its runs, statistics.bands),
    the value-estimate bias V - J over epochs, and the return against the training time spent
    (wall-clock and CPU hours)."""
    localrule: True
    input:
        aggregate=f"{OUT}/{{study}}/aggregate.parquet",
        index=f"{OUT}/{{study}}/index.parquet",
        seeds=f"{OUT}/{{study}}/seeds.parquet",
        timing=f"{OUT}/{{study}}/timing.parquet",
    output:
        figures=report(
            directory(f"{OUT}/{{study}}/figures"),
            patterns=["{task}/{figure}.png"],
            caption="../../report/captions/figure.rst",
            category="{study}",
            subcategory="{task}",
            labels={"task": "{task}", "figure": "{figure}"},
        ),
        bias=report(
            directory(f"{OUT}/{{study}}/analysis/bias"),
            patterns=["{task}.png"],
            caption="../../report/captions/bias.rst",
            category="{study}",
            subcategory="{task}",
            labels={"task": "{task}", "figure": "value-estimate bias"},
        ),
        cost=report(
            directory(f"{OUT}/{{study}}/analysis/cost"),
            patterns=["{task}.png"],
            caption="../../report/captions/cost.rst",
            category="{study}",
            subcategory="{task}",
            labels={"task": "{task}", "figure": "return against training time"},
        ),
    params:
        figures=lambda w: [figure.__dict__ for figure in study_figures(w.study)],
        tasks=lambda w: study_tasks(w.study),
        algorithms=list(config["algorithms"]),
        fixed_horizon={name: entry["fixed_horizon"] for name, entry in config["environments"].items()},
        epoch_steps=study_epoch_steps,
        bands=config["statistics"]["bands"],
        run_percentiles=config["statistics"]["run_percentiles"],
    # A process per thread, each drawing one figure at a time; the files do not depend on how many.
    # One by default: the studies' figure jobs and the other reporting jobs then share the cores
    # as they free up (with 2, a figure job waited for both while the statistics held one).
    # More with --set-threads figures=N (each process adds about 150 MB, PSS).
    threads: 1
    priority: study_priority
    log:
        f"{OUT}/logs/figures/{{study}}.log",
    benchmark:
        f"{OUT}/benchmarks/figures/{{study}}.tsv"
    conda:
        ENVS
    script:
        "../scripts/figures.py"
