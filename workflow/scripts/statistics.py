import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench import io  # noqa: E402
from drlbench.logs import job_log  # noqa: E402
from drlbench.analysis import statistics_tables  # noqa: E402

with job_log(snakemake.log[0]):  # noqa: F821
    tables = statistics_tables(
        snakemake.params.config,  # noqa: F821
        seeds=list(snakemake.input.seeds),  # noqa: F821
        aggregates=list(snakemake.input.aggregate),  # noqa: F821
        claims=snakemake.input.claims,  # noqa: F821
        published=snakemake.input.published,  # noqa: F821
    )
    for name, table in tables.items():
        io.write_table(table, snakemake.output[name])  # noqa: F821
