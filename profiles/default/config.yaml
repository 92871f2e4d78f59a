# Snakemake reads this default profile by itself: it looks for profiles/default beside the
# Snakefile. Two cores unless --cores says otherwise, so that `snakemake report` runs as typed
# (the profile cannot say `all`: Snakemake 9.27 then still asks for --cores). A job that died
# half-way is run again rather than taken as complete, and a failed job's log is printed.
cores: 2
rerun-incomplete: true
show-failed-logs: true
# Editing code or a caption, or a new software environment, reruns nothing finished; a changed
# run spec (params) or input does (docs/cluster.md).
rerun-triggers: [mtime, params, input]
