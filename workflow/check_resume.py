"""Check that a configured algorithm resumes exactly: `python workflow/check_resume.py ALGO
[--variant V] [--environment gym/hopper] [--configfile OVERLAY ...] [--keep DIR]`.

Trains a tiny run of ALGO (its resolved entry as the configuration gives it, three epochs of
about 512 steps, learning from the first epoch on) twice side by side: once in one go, once
killed with SIGKILL right after its first checkpoint and resumed; then compares the evaluation
rows, the training episodes, every snapshot and the final model's parameters and optimizer
states (drlbench.jobs.resume_check), and prints each difference. Exit status 0: identical; 1: a
difference, so that runs of the class resumed after a failure or an allocation's end would not
be the runs they claim to be. Run it once for a class of your own (docs/studies.md)."""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from drlbench.jobs import resume_check  # noqa: E402
from drlbench.plan.config import check_config, load_config, rollout_steps  # noqa: E402
from drlbench.plan.registry import policy_type  # noqa: E402
from drlbench.plan.studies import Label, identity_of  # noqa: E402
from drlbench.protocol.algorithm_classes import check_algorithms, hyperparameter  # noqa: E402
from drlbench.protocol.models import build_model, make_training_env  # noqa: E402

#: Differences printed at most (a diverged run differs in every parameter).
SHOWN = 20


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("algorithm", help="a configured algorithm's name")
    parser.add_argument("--variant", default="default")
    parser.add_argument("--environment", help="library/task (default: the first of the first study that runs it)")
    parser.add_argument("--configfile", nargs="*", default=[], help="overlays merged over config.yaml, as snakemake --configfile does")
    parser.add_argument("--keep", type=Path, help="train in this directory and keep it (default: a temporary one)")
    args = parser.parse_args(argv)
    config = load_config(ROOT / "config.yaml", *args.configfile)
    check_config(config)
    for name, registry in (("algorithm", config["algorithms"]), ("variant", config["variants"])):
        value = getattr(args, name)
        if value not in registry:
            parser.error(f"unknown {name} {value!r}; configured: {', '.join(registry)}")
    studies = [name for name, study in config["studies"].items() if args.algorithm in study["algorithms"]] or list(config["studies"])
    environment = args.environment or config["studies"][studies[0]]["environments"][0]
    if environment not in config["environments"]:
        parser.error(f"unknown environment {environment!r}; configured: {', '.join(config['environments'])}")
    library, task = environment.split("/")
    identity = identity_of(config, Label(studies[0], library, task, args.algorithm, args.variant, 0))
    algorithm = identity["algorithm"]
    check_algorithms({(args.algorithm, args.variant): algorithm})
    rollout = rollout_steps(algorithm) or hyperparameter(algorithm, "n_steps" if policy_type(algorithm).on_policy else "train_freq") * algorithm["n_envs"]
    spec = resume_check.tiny_spec(identity, rollout)
    ((epoch, total),) = spec["schedule"]["evaluate"]
    print(
        f"Training {args.algorithm} ({args.variant}) on {environment} for {total} steps in epochs of {epoch}, twice side by side: once in one go, once killed after its first checkpoint and resumed."
    )
    with tempfile.TemporaryDirectory() as scratch:
        directory = args.keep or Path(scratch)
        found = resume_check.differences(spec, *resume_check.train_both(spec, directory))
    if found:
        print(f"{args.algorithm} does not resume exactly: {len(found)} differences between the resumed run and the uninterrupted one:")
        print("\n".join(f"  {line}" for line in found[:SHOWN]) + (f"\n  ... and {len(found) - SHOWN} more" if len(found) > SHOWN else ""))
        unheld = resume_check.unheld_state(build_model(spec["identity"], make_training_env(spec["identity"])))
        if unheld:
            print(f"State of its own that no checkpoint holds (outside its policy and SB3's _get_torch_save_params): {', '.join(unheld)}.")
        return 1
    print(f"{args.algorithm} resumes exactly: evaluation rows, training episodes, snapshots, final parameters and optimizer states identical.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
