"""Method and setup: the software, the environments as measured, the protocol, the kinds of CPU
behind each study's runs, what is scaled down, the mapping of Table 3.1 and the differences
between the libraries, the contenders' values against their papers', and every hyperparameter
the models ran with."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import pandas as pd

from drlbench._moved import real_path
from drlbench.analysis.comparisons import arm_names
from drlbench.plan.config import deep_merge, epoch_steps_of, resolve_algorithm, seeds_of
from drlbench.plan.registry import POLICY_TYPES, policy_type, policy_type_name
from drlbench.plan.software import versions as software_versions
from drlbench.plan.thesis import THESIS_ALGORITHMS, THESIS_PROTOCOL, THESIS_STUDIES, THESIS_VERSIONS
from drlbench.protocol.algorithm_classes import hyperparameter
from drlbench.report import cpu_kind_text
from drlbench.report.blocks import chapter, macro, section, table, text
from drlbench.report.deviations import deviation_blocks, entry_path, lookup, signature_default
from drlbench.report.format import show
from drlbench.report.inputs import Inputs
from drlbench.report.reference import DIFFERENCES, KNOWN_DIFFERENCES, MAPPING, stack_text
from drlbench.report.scale import thesis_study


def versions() -> pd.DataFrame:
    thesis = {
        "python": THESIS_VERSIONS["python"],
        "pybullet": THESIS_VERSIONS["pybullet"],
        "dm-control": THESIS_VERSIONS["dm-control"],
        "stable-baselines3": "(Stable Baselines 2.10.0)",
    }
    rows = [{"package": package, "version": version} for package, version in software_versions().items()]
    rows += [{"package": p, "version": "(not used)"} for p in ("stable-baselines", "tensorflow-gpu", "gym")]
    for row in rows:
        row["thesis"] = thesis.get(row["package"], THESIS_VERSIONS.get(row["package"], ""))
    return pd.DataFrame(rows)


def _leaves(tree: Mapping[str, Any], prefix: tuple[str, ...] = ()):
    for key, value in tree.items():
        if isinstance(value, Mapping) and key != "net_arch":
            yield from _leaves(value, prefix + (key,))
        else:
            yield prefix + (key,), value


def _get(tree: Mapping[str, Any], path: Sequence[str]) -> Any:
    found, value = lookup(tree, path)
    return value if found else "(class default)"


def _networks(config: Mapping[str, Any], algo: str, variant: str, models: Sequence[Mapping[str, Any]]) -> str:
    """The networks an algorithm runs with: its runs' models' (policy.net_arch), else its resolved entry's, else the class's default."""
    recorded = sorted({show(m["policy.net_arch"]) for m in models if "policy.net_arch" in m})
    if recorded:
        return f"the networks its runs' models recorded, net_arch {' and '.join(recorded)}"
    found, value = lookup(resolve_algorithm(config, algo, variant), ("hyperparameters", "policy_kwargs", "net_arch"))
    return f"its entry's networks, net_arch {show(value)}" if found else "the class's default networks"


def _unscaled_rows(config: Mapping[str, Any], models_of: Mapping[tuple[str, str], Sequence[Mapping[str, Any]]]) -> list[dict[str, str]]:
    """Each studied algorithm with no scaling overrides, its own or by scale_like: it runs at its entry's values beside scaled ones."""
    rows, overrides, studied = [], config["scaling"]["algorithms"], {}
    for study in config["studies"].values():
        for algo in study["algorithms"]:
            studied.setdefault(algo, study["variants"][0])
    for algo, variant in studied.items():
        if config["algorithms"][algo].get("scale_like", algo) in overrides:
            continue
        rows.append(
            {
                "what": f"{algo} (no scaling.algorithms.{algo}, no scale_like)",
                "thesis": "as here" if algo in THESIS_ALGORITHMS else "(not in the thesis)",
                "here": f"runs unscaled, with {_networks(config, algo, variant, models_of.get((algo, variant), ()))}",
            }
        )
    return rows


def _warmup_rows(config: Mapping[str, Any]) -> list[dict[str, str]]:
    """CrossQ's batch renormalization warm-up where a study's runs do not reach it. Its layers use
    each batch's statistics alone for their first renorm_warmup_steps training-mode passes: the
    critics make one per gradient step (the joint pass), the actor one per policy_delay."""
    thesis_config = deep_merge(config, {"scaling": {"enabled": False}})
    rows = []
    for name, study in config["studies"].items():
        thesis = thesis_study(name)
        for algo in study["algorithms"]:
            entry = resolve_algorithm(config, algo, study["variants"][0])
            if policy_type_name(entry) != "crossq":
                continue
            found, warmup = lookup(entry, entry_path("policy.renorm_warmup_steps"))
            warmup = warmup if found else signature_default(entry, "policy.renorm_warmup_steps")
            kwargs = entry["hyperparameters"].get("policy_kwargs", {})
            if warmup is None or kwargs.get("batch_norm", True) is False:
                continue
            here = gradient_steps(entry, study["epochs"] * epoch_steps_of(config, study))
            if here > warmup:
                continue
            at_scale = gradient_steps(resolve_algorithm(thesis_config, algo, study["variants"][0]), thesis["epochs"] * thesis["epoch_steps"])
            delay = hyperparameter(entry, "policy_delay")
            rows.append(
                {
                    "what": f"{algo}: batch renormalization warm-up (policy_kwargs.renorm_warmup_steps), studies.{name}",
                    "thesis": f"{warmup:,} training-mode passes: the critics' after {warmup:,} gradient steps, the actor's (1 per policy_delay "
                    f"{delay}) after {warmup * delay:,}; a run at the thesis's scale makes {at_scale:,}",
                    "here": f"never reached: {here:,} gradient steps per run, so its batch renormalization normalizes by each batch's "
                    "statistics alone (plain batch normalization) for the whole run",
                }
            )
    return rows


def scaling_rows(config: Mapping[str, Any], models_of: Mapping[tuple[str, str], Sequence[Mapping[str, Any]]] | None = None) -> pd.DataFrame:
    """Every value that differs from the thesis's: protocol, study sizes, scaled hyperparameters;
    with scaling enabled, each studied algorithm that runs unscaled (with its networks: its runs'
    models', models_of: (algo, variant) -> their manifests' `model`, else its entry's) and what
    its runs cannot reach (CrossQ's batch renormalization warm-up)."""
    rows = []
    if config["protocol"]["eval_steps"] != THESIS_PROTOCOL["eval_steps"]:
        rows.append({"what": "protocol.eval_steps", "thesis": THESIS_PROTOCOL["eval_steps"], "here": config["protocol"]["eval_steps"]})
    for name, study in config["studies"].items():
        thesis = THESIS_STUDIES.get(name)
        if thesis is None:
            continue
        here = {"epochs": study["epochs"], "epoch_steps": epoch_steps_of(config, study), "seeds": len(seeds_of(study))}
        rows += [{"what": f"studies.{name}.{key}", "thesis": thesis[key], "here": here[key]} for key in here if here[key] != thesis[key]]
        for key in ("environments", "algorithms"):  # what the miniature cut
            if list(study[key]) != list(thesis[key]):
                left_out = [item for item in thesis[key] if item not in study[key]]
                rows.append(
                    {
                        "what": f"studies.{name}.{key}",
                        "thesis": ", ".join(thesis[key]),
                        "here": ", ".join(study[key]) + (f" (left out: {', '.join(left_out)})" if left_out else ""),
                    }
                )
    if config["scaling"]["enabled"]:
        for field, base_of in (("algorithms", lambda n: config["algorithms"][n]), ("variants", lambda n: deep_merge({}, config["variants"][n]))):
            for name, override in config["scaling"][field].items():
                for path, value in _leaves(override):
                    thesis = _get(base_of(name), path)
                    if thesis != value:
                        rows.append({"what": f"{name}.{'.'.join(path)}", "thesis": show(thesis), "here": show(value)})
        for name, algorithm in config["algorithms"].items():  # an entry scaled as another (scale_like), set against its own values
            like = algorithm.get("scale_like")
            for path, value in _leaves(config["scaling"]["algorithms"].get(like, {}) if like else {}):
                if _get(algorithm, path) != value:
                    rows.append({"what": f"{name}.{'.'.join(path)} (scale_like: {like})", "thesis": show(_get(algorithm, path)), "here": show(value)})
        rows += _unscaled_rows(config, models_of or {})
    rows += _warmup_rows(config)
    return pd.DataFrame(rows, columns=["what", "thesis", "here"]).astype(str)


def gradient_steps(algorithm: Mapping[str, Any], total_steps: int) -> int:
    """An off-policy run's gradient steps in `total_steps`: one update of gradient_steps every train_freq steps after learning_starts."""
    learning = max(0, total_steps - hyperparameter(algorithm, "learning_starts"))
    return learning // hyperparameter(algorithm, "train_freq") * hyperparameter(algorithm, "gradient_steps")


def updates(algorithm: Mapping[str, Any], total_steps: int) -> str:
    """How much learning a run of `total_steps` gets: on-policy updates, or off-policy gradient steps."""
    if policy_type(algorithm).on_policy:
        return f"{total_steps // (hyperparameter(algorithm, 'n_steps') * algorithm['n_envs'])} updates"
    return f"{gradient_steps(algorithm, total_steps):,} gradient steps"


def updates_table(config: Mapping[str, Any]) -> pd.DataFrame:
    """Per study and algorithm: the learning one run gets here and at the thesis's scale."""
    thesis_config = deep_merge(config, {"scaling": {"enabled": False}})
    rows = []
    for name, study in config["studies"].items():
        here_steps = study["epochs"] * epoch_steps_of(config, study)
        thesis = THESIS_STUDIES.get(name)
        for algo in study["algorithms"]:
            variant = study["variants"][0]
            row = {"study": name, "algorithm": algo, "here": updates(resolve_algorithm(config, algo, variant), here_steps)}
            if thesis:
                row["thesis"] = updates(resolve_algorithm(thesis_config, algo, variant), thesis["epochs"] * thesis["epoch_steps"])
            rows.append(row)
    return pd.DataFrame(rows)


def hyperparameter_table(manifests: Mapping[str, Mapping[str, Any]], indexes: pd.DataFrame) -> pd.DataFrame:
    """Rows: every hyperparameter; columns: algo (variant); cells: the values the models ran
    with. A value that depends on the environment (e.g. SAC's target entropy, -dim(A)) is shown
    per environment. manifests: run key -> manifest; indexes: the studies' indexes. Columns are
    named as every table names an arm (arm_names)."""
    cells: dict[str, dict[str, dict[str, str]]] = {}  # column -> name -> environment -> value
    arms = arm_names(indexes)
    pairs = indexes[indexes["run"].isin(set(manifests))][["library", "task", "algo", "variant", "run"]].drop_duplicates()
    for row in pairs.itertuples(index=False):
        manifest = manifests[row.run]
        identity = manifest["identity"]
        values = dict(manifest["model"]) | {
            "class": real_path(identity["algorithm"]["class"]),  # the identity spells a moved class's old path
            "n_envs (training)": identity["algorithm"]["n_envs"],
            "observation normalization": identity["algorithm"]["normalize"],
            "time limits": identity["algorithm"]["time_limits"],
            "torch threads": identity["threads"],
        }
        column = cells.setdefault(arms[(row.algo, row.variant)], {})
        for name, value in values.items():
            column.setdefault(name, {})[f"{row.library}/{row.task}"] = show(value)

    def cell(by_environment: Mapping[str, str] | None) -> str:
        if not by_environment:
            return "–"
        distinct = set(by_environment.values())
        if len(distinct) == 1:
            return distinct.pop()
        return "; ".join(f"{env}: {value}" for env, value in by_environment.items())

    names = sorted({name for column in cells.values() for name in column})
    return pd.DataFrame({"hyperparameter": names} | {col: [cell(vals.get(n)) for n in names] for col, vals in cells.items()})


def _used(values: Sequence[Any]) -> str:
    """Distinct recorded values, in order: '1000' or '1000 and 2000'."""
    distinct = sorted(set(values), key=str)
    return " and ".join(map(str, distinct)) if distinct else "(no finished run)"


def protocol_used(manifests: Sequence[Mapping[str, Any]]) -> dict[str, str]:
    """The protocol's numbers as the runs recorded them in their manifests (identity.evaluation,
    execution), not as the config says today: the method text states what the runs did.

    Keys: eval_steps, eval_envs, and sac_entropy, a sentence per estimate the SAC runs used
    (none where no SAC run finished)."""
    evaluation = [m["identity"]["evaluation"] for m in manifests]
    sac = [e for e in evaluation if "sac_entropy" in e]
    sentences = []
    if any(e["sac_entropy"] == "gaussian" for e in sac):
        sentences.append(
            "for SAC, the entropy of its Gaussian before the tanh, in closed form (protocol.sac_entropy: gaussian; "
            "the entropy Stable Baselines 2's SAC policy exposes)"
        )
    squashed = [e for e in sac if e["sac_entropy"] == "squashed"]
    if squashed:
        sentences.append(
            "for SAC, the entropy of its tanh-squashed Gaussian, a Monte-Carlo estimate of -E[log pi] with "
            f"{_used([e['entropy_samples'] for e in squashed])} fixed samples per state from seed "
            f"{_used([e['entropy_seed'] for e in squashed])}, in the [-1, 1] action scale (protocol.sac_entropy: squashed)"
        )
    return {
        "eval_steps": _used([e["eval_steps"] for e in evaluation]),
        "eval_envs": _used([m["execution"]["eval_envs"] for m in manifests]),
        "sac_entropy": "; ".join(sentences) if sentences else "no SAC run has finished",
    }


def policy_type_rows(config: Mapping[str, Any]) -> list[tuple[str, str, Any]]:
    """(policy type, the studied algorithms of that type, its POLICY_TYPES entry), for the
    method text: each fact stated once, in the registry."""
    studied = dict.fromkeys(algo for study in config["studies"].values() for algo in study["algorithms"])
    by_type: dict[str, list[str]] = {}
    for algo in studied:
        by_type.setdefault(policy_type_name(config["algorithms"][algo]), []).append(algo)
    return [(name, ", ".join(by_type[name]), entry) for name, entry in POLICY_TYPES.items() if name in by_type]


def kinds_section(tables: Mapping[str, pd.DataFrame]) -> dict[str, Any]:
    """The section on the kinds of CPU behind each study's runs (tables: {study: its cpu_kinds
    table}): per study and kind the runs, then the runs that ran on more than one kind, if any."""
    per_study = cpu_kind_text.kinds_per_study(tables)
    spanning = cpu_kind_text.spanning_table(tables)
    return section(
        "The kinds of CPU behind the runs",
        text(cpu_kind_text.INTRO),
        table(per_study, "Per study, the kinds of CPU its finished runs ran on: the runs of each, a run of two kinds counted under both.")
        if len(per_study)
        else text("No run has finished yet."),
        table(spanning, "The runs that ran on more than one kind of CPU (resumed elsewhere): their rows come from each, in this order.")
        if len(spanning)
        else None,
    )


def chapters(inputs: Inputs) -> list[dict[str, Any]]:
    config, environments = inputs.config, inputs.environments
    differing = environments[(environments["obs_dim"] != environments["thesis_obs_dim"]) | (environments["act_dim"] != environments["thesis_act_dim"])]
    scaled = scaling_rows(config, inputs.models_of)
    manifests = {m["key"]: m for m in inputs.manifests}
    hyperparameters = hyperparameter_table(manifests, inputs.all_index) if manifests else None
    contenders = {algo: study["variants"][0] for study in config["studies"].values() for algo in study["contenders"]}
    stack = software_versions()  # what is installed, as the versions table reads it
    protocol = macro("protocol", protocol=protocol_used(inputs.manifests), thesis_protocol=THESIS_PROTOCOL, policy_types=policy_type_rows(config))
    differences = macro(
        "differences", stack=stack, differences=DIFFERENCES, known_differences=[(what, stack_text(words, stack)) for what, words in KNOWN_DIFFERENCES]
    )
    sections = [
        section("Software", table(versions(), "Library versions here and in the thesis (Section 3.1).")),
        section(
            "Environments",
            macro("environments_intro"),
            table(
                environments[
                    ["environment", "id", "kwargs", "obs_dim", "act_dim", "episode_limit", "fixed_horizon", "thesis_id", "thesis_obs_dim", "thesis_act_dim"]
                ],
                "Table 2.1, measured: every dimension and limit read off the built environment.",
            ),
            *[
                text(
                    f"{row.environment}: {row.obs_dim}/{row.act_dim} dimensions here, {row.thesis_obs_dim}/{row.thesis_act_dim} in "
                    f"Table 2.1 ({row.thesis_id}). {row.note or 'No explanation is recorded in the config for this difference.'}",
                    note=True,
                )
                for row in differing.itertuples()
            ],
        ),
        section("Protocol (Section 3.1)", protocol),
        kinds_section(inputs.cpu_kinds),
        section(
            "What is scaled down, and what a miniature can show",
            macro("scaled_intro"),
            table(scaled, "Every value that differs from the thesis's.") if len(scaled) else None,
            table(updates_table(config), "Learning per run, here and at the thesis's scale.") if len(scaled) else None,
        )
        if len(scaled)
        else section("Scale", text("This run is at the thesis's scale: nothing is scaled down.")),
        section("Table 3.1 in this code base: the mapping", macro("mapping", mapping=[(what, stack_text(words, stack)) for what, words in MAPPING])),
        section("Where Stable Baselines 2.10 and Stable-Baselines3 differ, and what runs here", differences),
        section(
            "The contenders against their papers and their authors' code",
            *[block for algo, variant in contenders.items() for block in deviation_blocks(config, [algo], variant, inputs.models_of)],
        ),
        section(
            "Hyperparameters: every value the models ran with",
            macro("hyperparameters_intro"),
            table(hyperparameters, "Every hyperparameter of every algorithm and variant, read off the constructed models.")
            if hyperparameters is not None
            else text("No run has finished yet."),
        ),
    ]
    return [chapter("method", "Method and setup", [], sections)]
