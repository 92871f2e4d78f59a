from pathlib import Path

from drlbench.jobs.logs import job_log
from drlbench.report.browser import find_chromium, print_pdf
from drlbench.store import outputs

with job_log(snakemake.log[0]) as log:
    html, pdf = Path(snakemake.input[0]), snakemake.output[0]
    log.info("printing %s with %s", html, find_chromium())
    with outputs.atomic_path(pdf) as tmp:
        pages = print_pdf(html, tmp)
    log.info("%s: %d pages", pdf, pages)
