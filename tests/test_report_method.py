"""The report's method text says what the runs recorded (their manifests), not today's config:
a run made with `protocol.sac_entropy: squashed` gives the Monte-Carlo sentence, one made with
`gaussian` the closed-form one."""

import jinja2

from drlbench.plan.thesis import THESIS_PROTOCOL
from drlbench.report import tables
from drlbench.report.document import TEMPLATE


def manifest(evaluation, eval_envs=2):
    return {"identity": {"evaluation": evaluation}, "execution": {"eval_envs": eval_envs}}


GAUSSIAN = manifest({"eval_steps": 1000, "sac_entropy": "gaussian"})
SQUASHED = manifest({"eval_steps": 1000, "sac_entropy": "squashed", "entropy_samples": 64, "entropy_seed": 0}, eval_envs=4)
PPO = manifest({"eval_steps": 2000})


def protocol_text(used):
    env = jinja2.Environment(loader=jinja2.PackageLoader("drlbench.report", "."))
    return env.get_template(TEMPLATE).make_module({"protocol": used, "thesis_protocol": THESIS_PROTOCOL}).protocol_text()


def test_the_entropy_sentence_follows_what_the_sac_runs_used():
    gaussian, squashed = tables.protocol_used([GAUSSIAN, PPO]), tables.protocol_used([SQUASHED, PPO])
    assert "before the tanh" in gaussian["sac_entropy"] and "Monte-Carlo" not in gaussian["sac_entropy"]
    assert "Monte-Carlo estimate" in squashed["sac_entropy"] and "64 fixed samples per state from seed 0" in squashed["sac_entropy"]
    assert "before the tanh" not in squashed["sac_entropy"]
    both = tables.protocol_used([GAUSSIAN, SQUASHED])["sac_entropy"]
    assert "before the tanh" in both and "Monte-Carlo" in both
    assert tables.protocol_used([PPO])["sac_entropy"] == "no SAC run has finished"


def test_the_method_text_prints_the_recorded_numbers():
    used = tables.protocol_used([SQUASHED, PPO])
    assert used["eval_steps"] == "1000 and 2000" and used["eval_envs"] == "2 and 4"
    text = protocol_text(used)
    assert "Monte-Carlo estimate of -E[log pi] with 64 fixed samples" in text and "before the tanh" not in text
    assert "over 1000 and 2000 environment steps (thesis: 16384)" in text
    assert "ran on 2 and 4 environments side by side" in text
    assert "before the tanh" in protocol_text(tables.protocol_used([GAUSSIAN]))
