# Snakemake reads this default profile by itself (workflow/profiles/default).
# A job that died half-way is run again rather than taken as complete, and a failed job's log
# is printed.
rerun-incomplete: true
show-failed-logs: true
