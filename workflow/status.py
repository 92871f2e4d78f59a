"""Where a run stands: `python workflow/status.py [--configfile config/thesis.yaml]`.

A plain Python entry point, not a Snakemake rule, so that it never takes Snakemake's lock: it reads
files only (drlbench.jobs.status) and is safe beside a live Snakemake or SLURM run."""

import argparse
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from drlbench.jobs.status import curve_table, run_states, status_text  # noqa: E402
from drlbench.plan.config import check_config, load_config, selected_studies  # noqa: E402
from drlbench.plan.studies import plan_of  # noqa: E402
from drlbench.report.plan_tables import planned_costs, read_throughput  # noqa: E402


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--configfile", nargs="*", default=[], help="merged over config.yaml, as snakemake --configfile does")
    parser.add_argument("--select-studies", nargs="*", help="as --config select_studies=[...]")
    parser.add_argument("--directory", default=".", help="the directory holding results/ (snakemake --directory)")
    parser.add_argument("--limit", type=int, default=20, help="runs listed per state (default 20)")
    parser.add_argument("--curve", metavar="KEY", help="print this run's curve so far (one row per evaluation point) instead")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    config = load_config(ROOT / "config.yaml", *args.configfile)
    if args.select_studies:
        config["select_studies"] = args.select_studies
    check_config(config)
    config["studies"] = selected_studies(config)
    plan = plan_of(config)
    if args.curve:
        if args.curve not in plan.specs:
            parser.error(f"--curve {args.curve}: not a run of this configuration (its keys: results/<study>/index.parquet, or this command's lists)")
        print(curve_table(args.curve, plan.specs[args.curve]["schedule"]["total_steps"], args.directory))
        return
    costs = planned_costs(config, plan, read_throughput())
    states = run_states(plan, args.directory)
    text = status_text(config, plan, states, dict(zip(costs["run"], costs["core_hours"])), args.limit, args.directory)
    print(f"# Status of {Path(args.directory).resolve() / 'results'} ({', '.join(['config.yaml', *args.configfile])})\n")
    print(text)
    print(f"Read in {time.perf_counter() - started:.1f} s.")


if __name__ == "__main__":
    main()
