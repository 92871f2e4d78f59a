"""The thesis-style report: one self-contained HTML file (figures embedded as data URIs)."""

from __future__ import annotations

import base64
import datetime
import html
import json
import platform
from importlib import metadata
from pathlib import Path
from typing import Any, Mapping, Sequence

import pandas as pd

from drlbench.config import METRICS, seeds_of
from drlbench.plots import METRIC_LABELS

#: Versions of Section 3.1, for comparison.
THESIS_VERSIONS = {
    "python": "3.7.4",
    "tensorflow-gpu": "1.15.0",
    "stable-baselines": "2.10.0",
    "gym": "0.17.2",
    "pybullet": "3.0.4",
    "dm-control": "0.0.322773188",
}
PACKAGES = (
    "torch", "stable-baselines3", "sb3-contrib", "gymnasium", "mujoco", "pybullet", "pybullet-envs-gymnasium",
    "dm-control", "shimmy", "snakemake", "numpy", "pandas", "pyarrow", "scipy", "matplotlib", "seaborn",
)
#: The thesis's protocol numbers (Sections 3.1 and 4.1).
THESIS_PROTOCOL = {"epoch_steps": 32768, "eval_steps": 16384, "epochs": 100, "seeds": 25}
#: Which thesis figure each of ours answers (Chapter 4.1), by task and metric.
THESIS_FIGURES = {
    ("hopper", "discounted_return"): "4.1", ("hopper", "return"): "4.2", ("hopper", "length"): "4.3",
    ("hopper", "value_estimate"): "4.4", ("hopper", "entropy"): "4.5",
    ("walker", "discounted_return"): "4.6", ("walker", "return"): "4.7", ("walker", "length"): "4.8",
    ("walker", "value_estimate"): "4.9", ("walker", "entropy"): "4.10",
    ("cheetah", "discounted_return"): "4.11", ("cheetah", "return"): "4.12",
    ("cheetah", "value_estimate"): "4.13", ("cheetah", "entropy"): "4.14",
    ("ant", "discounted_return"): "4.15", ("ant", "return"): "4.16", ("ant", "length"): "4.17",
    ("ant", "value_estimate"): "4.18", ("ant", "entropy"): "4.19",
}

MAPPING = [
    ("All", "Stable Baselines 2.10.0 (TensorFlow) is replaced by Stable-Baselines3 and sb3-contrib (PyTorch). "
     "Every hyperparameter of Table 3.1 and Section 3.2.1 is set explicitly; everything else runs at "
     "Stable-Baselines3's default, which can differ from Stable Baselines' (the full table below lists every "
     "value a model ran with). Policy and value networks are separate (net_arch with distinct pi and vf/qf "
     "lists, no shared layers), with ReLU activations."),
    ("A2C", "n_steps 32 on one environment (batch 32); learning rate 0.001 under Stable Baselines' 'linear' "
     "schedule, i.e. 0.001 times the remaining fraction of training; vf_coef 0.5, ent_coef 0. One optimizer "
     "updates actor and critic, so their learning rate is the same, as in Table 3.1."),
    ("TRPO", "sb3-contrib's TRPO: n_steps 2048, target_kl 0.01 (the 'max KL' of Table 3.1), critic learning "
     "rate 0.00025 with 5 critic updates per rollout (vf_iters), GAE lambda 0.98. Where sb3-contrib's defaults "
     "differ from Stable Baselines' TRPO, the latter's are set: conjugate-gradient damping 0.01 and 10 "
     "iterations, line-search step shrinking by 0.5."),
    ("PPO1 / PPO2", "Stable-Baselines3 has one PPO; ppo1 and ppo2 are two configurations of it mirroring how "
     "Stable Baselines' PPO1 and PPO2 differ. Both: 2048 steps per update, 64 minibatches (batch_size 32), 10 "
     "epochs, learning rate 3e-4, clip range 0.2, GAE lambda 0.95, vf_coef 0.5, ent_coef 0. ppo1 collects on "
     "one environment, does not clip the value function, and anneals its learning rate and clip range "
     "linearly to zero over training (Stable Baselines' PPO1 default schedule='linear'); ppo2 collects on "
     "n_envs vectorized environments (n_steps x n_envs = 2048), clips the value function at the clip range "
     "(clip_range_vf 0.2; PPO2's cliprange_vf=None meant the same) and keeps both constant, as PPO2 did."),
    ("DDPG", "batch 64, tau 0.001, replay buffer 500000, Gaussian action noise sigma 0.2, normalized "
     "observations. Stable-Baselines3's DDPG has one learning rate; drlbench.algorithms.DDPG gives the actor "
     "(1e-4) and the critic (1e-3) an optimizer learning rate each. Its saved models load with "
     "stable_baselines3.DDPG alone. Stable Baselines' DDPG (unlike SB3's, one gradient step per step) trained "
     "50 gradient steps after every 100 environment steps (nb_train_steps, nb_rollout_steps); this is mapped to "
     "train_freq 128 with 64 gradient steps, the same ratio on a period that divides the epoch."),
    ("TD3", "batch 128, learning rate 1e-3, tau 0.005, learning_starts 8192, train_freq 1024 with 1024 "
     "gradient steps, Gaussian action noise sigma 0.1, replay buffer 500000."),
    ("SAC", "batch 256, learning rate 3e-4, entropy coefficient 'auto', tau 0.01, learning_starts 10000, one "
     "gradient step per environment step, replay buffer 500000."),
    ("Input normalization", "VecNormalize on observations only (rewards stay raw: no reward scaling). "
     "Evaluation normalizes with the statistics frozen in each snapshot; rewards are always the raw ones."),
]

CSS = """
body{font-family:Georgia,'Times New Roman',serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1,h2,h3{font-family:Helvetica,Arial,sans-serif}
table{border-collapse:collapse;margin:0.8em 0;font-size:0.85em}
th,td{border:1px solid #ccc;padding:3px 7px;text-align:left;vertical-align:top;max-width:24em;overflow-wrap:anywhere}
.scroll{overflow-x:auto;max-width:100%}
th{background:#f2f2f2}
td.num{text-align:right;font-variant-numeric:tabular-nums}
figure{margin:1.2em 0}
figcaption{font-size:0.9em;color:#444}
img{max-width:100%}
.note{background:#fff8e0;border-left:4px solid #e0b000;padding:0.5em 1em}
code{font-size:0.9em}
"""


def _table(frame: pd.DataFrame) -> str:
    return '<div class="scroll">' + frame.to_html(index=False, escape=True, na_rep="–", border=0) + "</div>"


def _p(text: str) -> str:
    return f"<p>{html.escape(text)}</p>"


def _figure(path: str, caption: str) -> str:
    data = base64.b64encode(Path(path).read_bytes()).decode()
    return f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}"><figcaption>{html.escape(caption)}</figcaption></figure>'


def versions() -> pd.DataFrame:
    rows = [{"package": "python", "version": platform.python_version(), "thesis": THESIS_VERSIONS["python"]}]
    for package in PACKAGES:
        try:
            version = metadata.version(package)
        except metadata.PackageNotFoundError:
            version = "not installed"
        rows.append({"package": package, "version": version, "thesis": ""})
    for package in ("stable-baselines", "tensorflow-gpu", "gym"):
        rows.append({"package": package, "version": "(not used)", "thesis": THESIS_VERSIONS[package]})
    thesis = {"pybullet": THESIS_VERSIONS["pybullet"], "dm-control": THESIS_VERSIONS["dm-control"], "stable-baselines3": "(Stable Baselines 2.10.0)"}
    for row in rows:
        row["thesis"] = row["thesis"] or thesis.get(row["package"], "")
    return pd.DataFrame(rows)


def environments_section(environments: pd.DataFrame) -> str:
    table = environments[["environment", "id", "obs_dim", "act_dim", "episode_limit", "fixed_horizon", "thesis_id", "thesis_obs_dim", "thesis_act_dim"]]
    parts = [
        "<h3>Environments (Table 2.1, measured)</h3>",
        _p("Every dimension and limit below is read off the built environment, never typed in. DeepMind Control "
           "observations are dictionaries, flattened into one vector; their 1000-step limit is dm_control's own "
           "(the Gymnasium spec has none). Episode length is not plotted for fixed horizons."),
        _table(table),
    ]
    differing = environments[
        (environments["obs_dim"] != environments["thesis_obs_dim"]) | (environments["act_dim"] != environments["thesis_act_dim"])
    ]
    for row in differing.itertuples():
        parts.append(
            f'<p class="note"><b>{html.escape(row.environment)}</b>: {row.obs_dim}/{row.act_dim} dimensions here, '
            f"{row.thesis_obs_dim}/{row.thesis_act_dim} in Table 2.1 ({html.escape(str(row.thesis_id))}). "
            f"{html.escape(row.note or 'No explanation is recorded in the config for this difference.')}</p>"
        )
    return "\n".join(parts)


def scaling_rows(config: Mapping[str, Any]) -> pd.DataFrame:
    """Every value the scaling block changes, next to the registry's (thesis) value."""
    rows = []
    for key in ("epoch_steps", "eval_steps"):
        if config["protocol"][key] != THESIS_PROTOCOL[key]:
            rows.append({"what": f"protocol.{key}", "thesis": THESIS_PROTOCOL[key], "here": config["protocol"][key]})
    for name, study in config["studies"].items():
        for key, value in (("epochs", study["epochs"]), ("seeds", len(seeds_of(study)))):
            if value != THESIS_PROTOCOL[key]:
                rows.append({"what": f"studies.{name}.{key}", "thesis": THESIS_PROTOCOL[key], "here": value})
    if config["scaling"]["enabled"]:
        for algo, override in config["scaling"].get("algorithms", {}).items():
            base = config["algorithms"][algo]
            for path, value in _leaves(override):
                thesis = _get(base, path)
                if thesis != value:
                    rows.append({"what": f"{algo}.{'.'.join(path)}", "thesis": _show(thesis), "here": _show(value)})
    return pd.DataFrame(rows, columns=["what", "thesis", "here"]).astype(str)


def _leaves(tree: Mapping[str, Any], prefix: tuple[str, ...] = ()):
    for key, value in tree.items():
        if isinstance(value, Mapping) and key != "net_arch":
            yield from _leaves(value, prefix + (key,))
        else:
            yield prefix + (key,), value


def _show(value: Any) -> str:
    return value if isinstance(value, str) else json.dumps(value)


def _get(tree: Mapping[str, Any], path: Sequence[str]) -> Any:
    for key in path:
        if not isinstance(tree, Mapping) or key not in tree:
            return "(class default)"
        tree = tree[key]
    return tree


def hyperparameter_table(records: Sequence[Mapping[str, Any]]) -> pd.DataFrame:
    """Rows: every hyperparameter; columns: algo (variant); cells: the values the models ran
    with. A value that depends on the environment (e.g. SAC's target entropy, -dim(A)) is shown
    per environment."""
    cells: dict[str, dict[str, dict[str, str]]] = {}  # column -> name -> environment -> value
    for record in records:
        spec = record["spec"]
        run = spec["run"]
        column = run["algo"] if run["variant"] == "default" else f"{run['algo']} ({run['variant']})"
        values = dict(record["model"]) | {
            "class": spec["algorithm"]["class"],
            "n_envs (training)": spec["algorithm"]["n_envs"],
            "observation normalization": spec["algorithm"]["normalize"],
            "torch threads": record["threads"],
        }
        environment = f"{run['library']}/{run['task']}"
        for name, value in values.items():
            cells.setdefault(column, {}).setdefault(name, {})[environment] = _show(value)

    def cell(by_environment: Mapping[str, str] | None) -> str:
        if not by_environment:
            return "–"
        distinct = set(by_environment.values())
        if len(distinct) == 1:
            return distinct.pop()
        return "; ".join(f"{env}: {value}" for env, value in by_environment.items())

    names = sorted({name for column in cells.values() for name in column})
    return pd.DataFrame({"hyperparameter": names} | {col: [cell(vals.get(n)) for n in names] for col, vals in cells.items()})


def summary_table(aggregate: pd.DataFrame, metric: str) -> pd.DataFrame:
    """Final-epoch mean ± half-width of the 95% CI per algorithm (rows) and environment (columns)."""
    data = aggregate[aggregate["metric"] == metric]
    final = data[data["epoch"] == data.groupby(["library", "task"])["epoch"].transform("max")].copy()
    final["environment"] = final["library"] + "/" + final["task"]
    final["row"] = final["algo"] + final["variant"].map(lambda v: "" if v == "default" else f" ({v})")
    final["cell"] = [f"{m:.2f} ± {(hi - lo) / 2:.2f}" for m, lo, hi in zip(final["mean"], final["ci_low"], final["ci_high"])]
    table = final.pivot(index="row", columns="environment", values="cell")
    order = list(dict.fromkeys(final["row"]))
    table = table.loc[order].reset_index().rename(columns={"row": "algorithm"})
    table.columns.name = None  # else to_html prints the pivot's column name as an empty column
    return table


def cost_table(timing: pd.DataFrame) -> pd.DataFrame:
    grouped = timing.groupby(["library", "task", "algo", "variant"], sort=False)
    table = grouped[["train_cpu_s", "eval_cpu_s", "train_wall_s", "eval_wall_s"]].sum().reset_index()
    seeds = grouped["seed"].nunique().to_numpy()
    for column in ("train_cpu_s", "eval_cpu_s", "train_wall_s", "eval_wall_s"):
        table[column] = (table[column] / seeds).round(1)
    table.columns = ["library", "task", "algo", "variant", "train CPU s / run", "eval CPU s / run", "train wall s / run", "eval wall s / run"]
    return table


def build_report(
    config: Mapping[str, Any],
    environments: str,
    aggregates: Sequence[str],
    timings: Sequence[str],
    figures: Sequence[str],
    hyperparameters: Sequence[str],
) -> str:
    protocol = config["protocol"]
    records = [json.loads(Path(path).read_text()) for path in hyperparameters]
    hyper = hyperparameter_table(records)
    body = [
        "<h1>Benchmarking Deep Reinforcement Learning Algorithms: a re-run</h1>",
        _p(f"Built {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC by the drlbench Snakemake pipeline. "
           "It re-creates the protocol of the thesis 'Benchmarking Deep Reinforcement Learning Algorithms' "
           "(Chapters 2.3, 3 and 4) with Stable-Baselines3; every number below was measured by this run, and the "
           "method is stated next to it."),
        "<h2>1 Setup</h2>",
        "<h3>Software</h3>",
        _table(versions()),
        environments_section(pd.read_parquet(environments)),
        "<h3>Protocol (Section 3.1)</h3>",
        "<ul>",
        f"<li>An epoch is {protocol['epoch_steps']} training steps (thesis: 32768). Before training (epoch 0) and after "
        f"every epoch, the policy is frozen and evaluated greedily over {protocol['eval_steps']} environment steps "
        "(thesis: 16384). Episodes run in index order until their lengths sum past the budget; the episodes that "
        "complete within it count, the one cut off does not.</li>",
        "<li>Evaluation episode <i>i</i> at epoch <i>e</i> of a run with seed <i>s</i> starts from "
        "<code>reset(seed=SeedSequence(s, spawn_key=(e, i)).generate_state(1)[0])</code>, the same for every algorithm. "
        f"The episodes run on {protocol['eval_envs']} environments side by side with one batched forward pass per step; "
        "the counted episodes are exactly those of the sequential protocol. Every environment is reset once right after "
        "it is built, so that each episode is a function of its seed alone (PyBullet's first episode otherwise differs).</li>",
        "<li>Per episode: undiscounted return R; discounted return J = sum of gamma^t r_t with the run's gamma; length; "
        "the value estimate V at the initial state (on-policy: the critic's V(s0); DDPG: Q(s0, mu(s0)); TD3 and SAC: "
        "the smaller critic at (s0, greedy action)); and the policy's entropy averaged over the episode's states "
        "(diagonal Gaussians exactly; SAC's tanh-squashed Gaussian by a Monte-Carlo estimate of -E[log pi] with "
        f"{protocol['entropy_samples']} fixed samples from seed {protocol['entropy_seed']}, in the [-1, 1] action scale; "
        "DDPG and TD3 have none).</li>",
        "<li>Every metric is first averaged over a run's counted episodes; the figures and tables show the mean over "
        "seeds with the 95% Student-t interval x&#772; &plusmn; t<sub>n-1</sub> s/&radic;n of those per-seed means.</li>",
        "<li>Rewards are always the environment's raw rewards; with observation normalization, evaluation uses the "
        "snapshot's frozen statistics.</li>",
        "</ul>",
    ]
    for name, study in config["studies"].items():
        body.append(
            _p(f"Study '{name}': environments {', '.join(study['environments'])}; algorithms {', '.join(study['algorithms'])}; "
               f"variants {', '.join(study['variants'])}; seeds {seeds_of(study)}; {study['epochs']} epochs "
               f"({study['epochs'] * protocol['epoch_steps']} training steps per run).")
        )
    scaled = scaling_rows(config)
    if len(scaled):
        body += [
            "<h3>What is scaled down</h3>",
            '<p class="note">This run is smaller than the thesis. Each value below differs from the thesis\'s; '
            "the thesis-scale configuration is <code>config/thesis.yaml</code>. Curves from a scaled run are "
            "not comparable in level to the thesis's figures.</p>",
            _table(scaled),
        ]
    body += ["<h3>Stable Baselines to Stable-Baselines3: the mapping</h3>", "<table><tr><th>algorithm</th><th>mapping</th></tr>"]
    body += [f"<tr><td>{html.escape(a)}</td><td>{html.escape(t)}</td></tr>" for a, t in MAPPING]
    body += [
        "</table>",
        "<h3>Hyperparameters: every value the models ran with</h3>",
        _p("Read off the constructed models (Stable-Baselines3's defaults included), not off the config; "
           "values that depend on the environment are shown per environment. The thesis lists only the "
           "values it changed (Table 3.1); this table lists all."),
    ]
    body.append(_table(hyper))

    aggregate = pd.concat([pd.read_parquet(path) for path in aggregates], ignore_index=True)
    timing = pd.concat([pd.read_parquet(path) for path in timings], ignore_index=True)
    body.append("<h2>2 Results</h2>")
    by_study: dict[str, list[str]] = {}
    for path in figures:
        by_study.setdefault(Path(path).parts[-4], []).append(path)
    for study, paths in by_study.items():
        body.append(f"<h3>Study '{html.escape(study)}'</h3>")
        task = None
        for path in paths:
            figure_task, metric = Path(path).parts[-2], Path(path).stem
            if figure_task != task:
                task = figure_task
                body.append(f"<h4>{html.escape(task.capitalize())}</h4>")
            n = aggregate[(aggregate["study"] == study) & (aggregate["task"] == task)]["n"].max()
            thesis = THESIS_FIGURES.get((task, metric))
            caption = (f"{METRIC_LABELS[metric]} on {task}, mean over {n} seeds with 95% confidence bands, per epoch of "
                       f"{protocol['epoch_steps']} steps." + (f" Thesis: Figure {thesis}." if thesis else ""))
            body.append(_figure(path, caption))
        study_aggregate = aggregate[aggregate["study"] == study]
        for metric in METRICS:
            if (study_aggregate["metric"] == metric).any():
                body += [
                    f"<h4>Final epoch: {html.escape(METRIC_LABELS[metric])}, mean ± 95% CI half-width over seeds</h4>",
                    _table(summary_table(study_aggregate, metric)),
                ]
        body += [
            "<h4>Compute per run (mean over seeds)</h4>",
            _table(cost_table(timing[timing["study"] == study])),
        ]
    return (
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
        "<title>Benchmarking Deep RL Algorithms: report</title>"
        f"<style>{CSS}</style></head><body>" + "\n".join(body) + "</body></html>"
    )
