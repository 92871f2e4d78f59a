rule export:
    """The results as a versioned Frictionless data package (drlbench.analysis.export): the runs'
    own per-episode rows, the studies' per-seed tables and labels, every run's identity, software
    versions and kinds of CPU, and the normalized scores, in Parquet with their Table Schemas, the
    protocol and the kinds' run counts in the descriptor. `snakemake export`; read back with
    drlbench.analysis.export.read_package."""
    localrule: True
    input:
        index=list(study_tables("index").values()),
        seeds=list(study_tables("seeds").values()),
        scores=f"{OUT}/statistics/scores.parquet",
        # Every run's own files: the finished ones, which the indexes list, are exported.
        manifests=[] if PARTIAL else every_manifest(),
    output:
        f"{OUT}/export/datapackage.json",
    params:
        config=config_read_by("statistics", "studies"),
        indexes=study_tables("index"),
        seeds=study_tables("seeds"),
    log:
        f"{OUT}/logs/export.log",
    benchmark:
        f"{OUT}/benchmarks/export.tsv"
    conda:
        ENVS
    script:
        "../scripts/export.py"
