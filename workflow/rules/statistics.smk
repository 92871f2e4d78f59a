rule statistics:
    """Beyond the thesis's intervals, from the studies' per-seed tables: Welch comparisons with
    Holm's correction and seeds needed, the thesis's claims tested, normalized scores with their
    stratified-bootstrap aggregates, performance profiles, probability of improvement, rankings,
    and the published numbers beside this run's."""
    localrule: True
    input:
        seeds=list(study_tables("seeds").values()),
        aggregate=list(study_tables("aggregate").values()),
        claims=CLAIMS,
        published=PUBLISHED,
    output:
        **{name: f"{OUT}/statistics/{name}.parquet" for name in STATISTICS_TABLES},
    params:
        config=config_read_by("statistics", "studies", "environments"),
        seeds=study_tables("seeds"),
        aggregates=study_tables("aggregate"),
    priority: statistics_priority
    log:
        f"{OUT}/logs/statistics.log",
    benchmark:
        f"{OUT}/benchmarks/statistics.tsv"
    conda:
        ENVS
    script:
        "../scripts/statistics.py"


rule analysis_study_figures:
    """Per study: performance profiles and the aggregates of normalized scores across tasks with
    their stratified bootstrap intervals."""
    localrule: True
    input:
        profiles=f"{OUT}/statistics/profiles.parquet",
        score_intervals=f"{OUT}/statistics/score_intervals.parquet",
    output:
        profiles=report(
            f"{OUT}/{{study}}/analysis/profiles.png",
            caption="../../report/captions/profiles.rst",
            category="{study}",
            subcategory="across tasks",
            labels={"figure": "performance profiles"},
        ),
        scores=report(
            f"{OUT}/{{study}}/analysis/scores.png",
            caption="../../report/captions/scores.rst",
            category="{study}",
            subcategory="across tasks",
            labels={"figure": "aggregate scores"},
        ),
    params:
        algorithms=list(config["algorithms"]),
    priority: statistics_priority
    log:
        f"{OUT}/logs/analysis/{{study}}.log",
    benchmark:
        f"{OUT}/benchmarks/analysis/{{study}}.tsv"
    conda:
        ENVS
    script:
        "../scripts/analysis_figures.py"
