rule pdf:
    """The report printed to PDF by headless Chromium, as Chromium prints the page (apt-get install
    chromium, or set CHROMIUM=<binary>), everything the page folds printed open (its print
    stylesheet). Optional: not part of `all`; ask for it by name, `snakemake pdf` (or
    `--config partial=True pdf` for the partial report). At thesis size: about 400 pages, and
    minutes."""
    localrule: True
    input:
        f"{OUT}/report/report.html",
    output:
        f"{OUT}/report/report.pdf",
    log:
        f"{OUT}/logs/pdf.log",
    conda:
        ENVS
    script:
        "../scripts/pdf.py"
