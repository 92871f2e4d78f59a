"""The report's method text says what the runs recorded (their manifests), not today's config:
a run made with `protocol.sac_entropy: squashed` gives the Monte-Carlo sentence, one made with
`gaussian` the closed-form one. Its scaling table says how each algorithm is scaled: a user's
entry scaled as another (`scale_like`), one that runs unscaled and with which networks, and what
a miniature cannot reach (CrossQ's batch renormalization warm-up)."""

import copy

import jinja2
import pytest

from drlbench.plan.config import ConfigError, check_config, resolve_algorithm
from drlbench.plan.thesis import THESIS_PROTOCOL
from drlbench.report.chapters import method
from drlbench.report.document import TEMPLATE


def manifest(evaluation, eval_envs=2):
    return {"identity": {"evaluation": evaluation}, "execution": {"eval_envs": eval_envs}}


GAUSSIAN = manifest({"eval_steps": 1000, "sac_entropy": "gaussian"})
SQUASHED = manifest({"eval_steps": 1000, "sac_entropy": "squashed", "entropy_samples": 64, "entropy_seed": 0}, eval_envs=4)
PPO = manifest({"eval_steps": 2000})


def protocol_text(used):
    env = jinja2.Environment(loader=jinja2.PackageLoader("drlbench.report", "."))
    return env.get_template(TEMPLATE).make_module().protocol_text(protocol=used, thesis_protocol=THESIS_PROTOCOL, policy_types=[])


def test_the_entropy_sentence_follows_what_the_sac_runs_used():
    gaussian, squashed = method.protocol_used([GAUSSIAN, PPO]), method.protocol_used([SQUASHED, PPO])
    assert "before the tanh" in gaussian["sac_entropy"] and "Monte-Carlo" not in gaussian["sac_entropy"]
    assert "Monte-Carlo estimate" in squashed["sac_entropy"] and "64 fixed samples per state from seed 0" in squashed["sac_entropy"]
    assert "before the tanh" not in squashed["sac_entropy"]
    both = method.protocol_used([GAUSSIAN, SQUASHED])["sac_entropy"]
    assert "before the tanh" in both and "Monte-Carlo" in both
    assert method.protocol_used([PPO])["sac_entropy"] == "no SAC run has finished"


def test_the_method_text_prints_the_recorded_numbers():
    used = method.protocol_used([SQUASHED, PPO])
    assert used["eval_steps"] == "1000 and 2000" and used["eval_envs"] == "2 and 4"
    text = protocol_text(used)
    assert "Monte-Carlo estimate of -E[log pi] with 64 fixed samples" in text and "before the tanh" not in text
    assert "over 1000 and 2000 environment steps (thesis: 16384)" in text
    assert "ran on 2 and 4 environments side by side" in text
    assert "before the tanh" in protocol_text(method.protocol_used([GAUSSIAN]))


def with_mine(config, **entry):
    """The embedded default with a user's SAC subclass-like entry `mine` in the general study."""
    config["algorithms"]["mine"] = {"class": "stable_baselines3.SAC", "n_envs": 1, "normalize": False, "time_limits": "bootstrap", "variants": {}}
    config["algorithms"]["mine"]["hyperparameters"] = {"learning_starts": 100, "train_freq": 1, "gradient_steps": 1}
    config["algorithms"]["mine"].update(entry)
    config["studies"]["general"]["algorithms"] = [*config["studies"]["general"]["algorithms"], "mine"]
    return config


def test_scale_like_takes_the_others_overrides_and_leaves_the_identity(config):
    mine = resolve_algorithm(with_mine(config, scale_like="sac"), "mine", "default")
    assert "scale_like" not in mine
    assert mine["hyperparameters"]["policy_kwargs"]["net_arch"] == {"pi": [64, 64], "qf": [64, 64]} and mine["hyperparameters"]["learning_starts"] == 78
    plain = resolve_algorithm(with_mine(copy.deepcopy(config)), "mine", "default")
    assert "policy_kwargs" not in plain["hyperparameters"] and plain["hyperparameters"]["learning_starts"] == 100
    check_config(config)
    rows = method.scaling_rows(config).set_index("what")
    assert rows.loc["mine.hyperparameters.learning_starts (scale_like: sac)", "here"] == "78"
    assert not any(what.startswith("mine (no scaling") for what in rows.index)


@pytest.mark.parametrize("like, says", [("sacc", "unknown 'sacc'"), ("mine", "unknown 'mine'"), (3, "3 is not of type 'string'")])
def test_scale_like_names_another_algorithm(config, like, says):
    with pytest.raises(ConfigError) as raised:
        check_config(with_mine(config, scale_like=like))
    assert "'algorithms.mine.scale_like'" in str(raised.value) and says in str(raised.value)


def test_an_unscaled_algorithm_says_so_with_its_networks(config):
    rows = method.scaling_rows(with_mine(config)).set_index("what")
    assert rows.loc["mine (no scaling.algorithms.mine, no scale_like)", "here"] == "runs unscaled, with the class's default networks"
    assert rows.loc["mine (no scaling.algorithms.mine, no scale_like)", "thesis"] == "(not in the thesis)"
    recorded = {("mine", "default"): [{"policy.net_arch": [256, 256]}]}  # a finished run's model
    assert method.scaling_rows(config, recorded).loc[lambda r: r["what"].str.startswith("mine ("), "here"].item() == (
        "runs unscaled, with the networks its runs' models recorded, net_arch [256, 256]"
    )
    config["algorithms"]["mine"]["hyperparameters"]["policy_kwargs"] = {"net_arch": [400, 300]}
    assert method.scaling_rows(config).set_index("what").loc["mine (no scaling.algorithms.mine, no scale_like)", "here"] == (
        "runs unscaled, with its entry's networks, net_arch [400, 300]"
    )


def test_the_scaling_table_says_a_miniature_never_reaches_crossqs_warmup(config, thesis_config):
    [row] = method.scaling_rows(config).loc[lambda r: r["what"].str.contains("warm-up")].to_dict("records")
    assert row["what"] == "crossq: batch renormalization warm-up (policy_kwargs.renorm_warmup_steps), studies.contenders"
    # 2 epochs of 256 steps after learning_starts 100, one gradient step per step; CrossQPolicy's renorm_warmup_steps
    assert row["here"].startswith("never reached: 412 gradient steps per run")
    assert row["thesis"].startswith("100,000 training-mode passes: the critics' after 100,000 gradient steps, the actor's (1 per policy_delay 3) after 300,000")
    assert row["thesis"].endswith("a run at the thesis's scale makes 3,276,700")
    assert method.scaling_rows(thesis_config).empty  # the thesis's runs pass it: nothing to say
    config["algorithms"]["crossq"]["hyperparameters"]["policy_kwargs"]["renorm_warmup_steps"] = 400
    assert not method.scaling_rows(config)["what"].str.contains("warm-up").any()  # 412 passes reach a warm-up of 400
