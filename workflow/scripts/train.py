import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench.logs import job_log  # noqa: E402
from drlbench.training import train  # noqa: E402

with job_log(snakemake.log[0]):  # noqa: F821
    out = snakemake.output  # noqa: F821
    train(
        snakemake.params.spec,  # noqa: F821
        snapshots=Path(out.snapshots),
        final=Path(out.final),
        hyperparameters=Path(out.hyperparameters),
        epochs_table=Path(out.epochs),
        episodes_table=Path(out.episodes),
        threads=snakemake.threads,  # noqa: F821
    )
