rule statistics:
    """Beyond the thesis's intervals, from the studies' per-seed tables: Welch comparisons with
    Holm's correction and seeds needed, the thesis's claims tested, normalized scores with their
    stratified-bootstrap aggregates, performance profiles, probability of improvement, rankings,
    and the published numbers beside this run's."""
    localrule: True
    input:
        seeds=[f"{OUT}/{study}/seeds.parquet" for study in config["studies"]],
        aggregate=[f"{OUT}/{study}/aggregate.parquet" for study in config["studies"]],
        claims=CLAIMS,
        published=PUBLISHED,
    output:
        **{name: f"{OUT}/statistics/{name}.parquet" for name in STATISTICS_TABLES},
    params:
        config=config,
    log:
        f"{OUT}/logs/statistics.log",
    conda:
        ENVS
    script:
        "../scripts/statistics.py"


rule analysis_task_figures:
    """Per study and task: the value-estimate bias V - J over epochs, and the return against the
    training time spent (wall-clock and CPU hours)."""
    localrule: True
    input:
        seeds=f"{OUT}/{{study}}/seeds.parquet",
        timing=f"{OUT}/{{study}}/timing.parquet",
        index=f"{OUT}/{{study}}/index.parquet",
    output:
        bias=report(
            f"{OUT}/{{study}}/analysis/{{task}}/bias.png",
            caption="../../report/captions/bias.rst",
            category="{study}",
            subcategory="{task}",
            labels={"task": "{task}", "figure": "value-estimate bias"},
        ),
        cost=report(
            f"{OUT}/{{study}}/analysis/{{task}}/cost.png",
            caption="../../report/captions/cost.rst",
            category="{study}",
            subcategory="{task}",
            labels={"task": "{task}", "figure": "return against training time"},
        ),
    params:
        algorithms=list(config["algorithms"]),
        epoch_steps=study_epoch_steps,
    log:
        f"{OUT}/logs/analysis/{{study}}/{{task}}.log",
    conda:
        ENVS
    script:
        "../scripts/analysis_figures.py"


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
    log:
        f"{OUT}/logs/analysis/{{study}}.log",
    conda:
        ENVS
    script:
        "../scripts/analysis_figures.py"
