import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821 (the package lives in workflow/)

from drlbench import io  # noqa: E402
from drlbench.browser import find_chromium, print_pdf  # noqa: E402
from drlbench.logs import job_log  # noqa: E402

with job_log(snakemake.log[0]) as log:  # noqa: F821
    html, pdf = Path(snakemake.input[0]), snakemake.output[0]  # noqa: F821
    log.info("printing %s with %s", html, find_chromium())
    with io.atomic_path(pdf) as tmp:
        pages = print_pdf(html, tmp)
    log.info("%s: %d pages", pdf, pages)
