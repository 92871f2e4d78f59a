"""Optional Weights & Biases tracking: where DRLBENCH_WANDB_PROJECT names a project, each training
process syncs its run's TensorBoard scalars (drlbench.jobs.live) to a W&B run of that project,
named by the run's key, grouped by the studies that read the run, with the run's identity as its
config. An execution setting like the event files themselves: in no identity, key, spec or
manifest; unset, nothing here runs and wandb is never imported. An optional extra of the package:
`pip install -e '.[wandb]'`.

Every process that trains a run (a first one, a resumed one) opens the same W&B run: its id is
derived from the run's key, and it resumes where it exists. W&B's steps only increase, and it
syncs an event file as it is written: where a process is killed past its latest checkpoint, what
W&B had synced of it stays, and the process that resumes from the checkpoint logs those training
steps again. Plotted against `global_step` (the TensorBoard step), SB3's scalars between the
checkpoint and the kill show twice, the killed process's points and then the resumed one's; the
evaluation points once each, as each is checkpointed as soon as it is written. TensorBoard's
purge_step hides the killed process's, W&B cannot (tests/jobs/test_tracking.py).

W&B's own settings (WANDB_MODE=offline, WANDB_DIR, WANDB_API_KEY, ...) pass through untouched;
without WANDB_DIR its run directories go to `results/wandb/`.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from drlbench.jobs import live

#: The setting: the W&B project to sync to. Unset or empty, tracking is off.
PROJECT_VARIABLE = "DRLBENCH_WANDB_PROJECT"
#: W&B's own variable for where its run directories go (`<it>/wandb/`), left to it where set.
WANDB_DIR_VARIABLE = "WANDB_DIR"
#: Where they go otherwise: W&B writes `results/wandb/`.
WANDB_ROOT = "results"
INSTALL = "pip install -e '.[wandb]'"


def project(environ: Mapping[str, str] = os.environ) -> str | None:
    """The W&B project runs sync to; None where tracking is off."""
    return environ.get(PROJECT_VARIABLE) or None


def run_id(key: str) -> str:
    """The W&B run id of the run `key`: the first 16 hex digits of the key's SHA-256, the same in
    every process that trains the run (a key holds '/', which W&B ids may not)."""
    return hashlib.sha256(key.encode()).hexdigest()[:16]


def study_group(config: Mapping[str, Any], key: str) -> str | None:
    """The names of the studies that read the run `key` under `config` (a checked config, as a
    rule's script has it), in config order, joined by '+'; None where none does. It plans every
    study, so a job does it only where tracking is on."""
    from drlbench.plan.studies import plan_of

    names = dict.fromkeys(label.study for label, run in plan_of(config).labels.items() if run == key)
    return "+".join(names) or None


def _wandb() -> Any:
    """The wandb module; ImportError naming the install where it is missing."""
    try:
        import wandb
    except ImportError as error:
        raise ImportError(
            f"{PROJECT_VARIABLE} is set, and W&B tracking needs wandb, which is not installed: install the extra with `{INSTALL}`, or unset {PROJECT_VARIABLE}"
        ) from error
    return wandb


@contextlib.contextmanager
def tracked(spec: Mapping[str, Any], tensorboard_dir: Path, group: str | None = None, environ: Mapping[str, str] = os.environ) -> Iterator[Any]:
    """Sync the event files written in `tensorboard_dir` inside this context to the run's W&B run,
    where `environ` names a project (PROJECT_VARIABLE); yields the W&B run, or None where tracking
    is off. Enter it before the run's SummaryWriter is created: W&B patches the writer's class to
    learn of its files. `group`: the W&B group (study_group). The W&B run ends
    with the context, with exit code 1 where an exception ends it."""
    name = project(environ)
    if name is None:
        yield None
        return
    wandb = _wandb()
    # The run's own event directory as the root: its tags synced as written (eval/return), not
    # under a directory's name. A second run in one process (the tests) patches anew.
    wandb.tensorboard.unpatch()
    wandb.tensorboard.patch(save=False, root_logdir=str(tensorboard_dir))  # save=False: the event files stay in results/ alone
    where = {} if environ.get(WANDB_DIR_VARIABLE) else {"dir": WANDB_ROOT}
    try:
        run = wandb.init(
            project=name,
            name=spec["key"],
            group=group,
            id=run_id(spec["key"]),
            resume="allow",
            config=live.hyperparameters(spec),
            sync_tensorboard=True,
            **where,
        )
    except BaseException:
        wandb.tensorboard.unpatch()
        raise
    try:
        yield run
    except BaseException:
        run.finish(exit_code=1)
        raise
    else:
        run.finish()
    finally:
        wandb.tensorboard.unpatch()
