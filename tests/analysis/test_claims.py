"""drlbench.analysis.claims and drlbench.plan.thesis_claims: the thesis's claims file against its schema and the thesis configuration, and
verdicts on toy per-seed tables built so that the answer is known (confirmed, contradicted, not
significant, not reached yet, not run here), with Holm's correction over a section's family; the
mapping of the thesis's epoch windows and the per-study k of "the later epochs"."""

import copy

import numpy as np
import pandas as pd
import pytest
import yaml
from helpers import ROOT
from scipy import stats

from drlbench.analysis import claims as claims_module
from drlbench.analysis.claims import claim_epochs, decide, verdicts
from drlbench.plan.config import METRICS, ConfigError, check_config, fill_defaults, last_k_of, load_config
from drlbench.plan.thesis_claims import VERDICTS, check_claims, load_claims
from drlbench.stats import hypothesis

# --- the claims file -------------------------------------------------------------------------


def test_claims_file_is_valid_and_fits_the_thesis_configuration(thesis_config):
    claims = load_claims()
    assert len(claims) >= 40
    assert len({c["id"] for c in claims}) == len(claims)
    for claim in claims:
        assert claim["quote"].strip(), claim["id"]
        assert claim["metric"] in METRICS, claim["id"]
        assert claim["study"] in thesis_config["studies"], claim["id"]
    # every environment, algorithm and variant registered, and run by the claim's study
    check_claims(claims, thesis_config, strict=True)
    assert {c["claim"] for c in claims} >= {"better", "worse", "best", "normalization_better", "big_better", "underestimates"}


def claim(**fields):
    """A schema-valid claim of the general study, with fields replaced."""
    return {
        "id": "toy-claim",
        "section": "4.1.1",
        "quote": "SAC performs better than TD3 on Hopper.",
        "study": "general",
        "environment": "gym/hopper",
        "metric": "return",
        "epochs": "final",
        "claim": "better",
        "algorithm": "sac",
        "versus": ["td3"],
    } | fields


def write_claims(tmp_path, entries):
    path = tmp_path / "claims.yaml"
    path.write_text(yaml.safe_dump({"claims": entries}, sort_keys=False))
    return path


def test_toy_claim_is_schema_valid(tmp_path):
    # the helper's claim passes, so the failures below are each due to the one change they make
    assert load_claims(write_claims(tmp_path, [claim()]))[0]["id"] == "toy-claim"


@pytest.mark.parametrize(
    "change, words",
    [
        ({"quote": None}, ["claims[1] (toy-claim)", "'quote' is a required property"]),
        ({"claim": "bigger"}, ["claims[1] (toy-claim).claim", "'bigger' is not one of"]),
        ({"environment": "gym/humanoid"}, ["claims[1] (toy-claim).environment"]),
        ({"variant": "normalized"}, ["claims[1] (toy-claim)"]),  # a variant is not allowed in the general study
        ({"versus": None}, ["claims[1] (toy-claim)", "'versus' is a required property"]),  # better needs its versus
    ],
)
def test_schema_violations_name_the_entry(tmp_path, change, words):
    """The bad entry is the second: named by its position and id, the good one not at all."""
    entry = {k: v for k, v in (claim() | change).items() if v is not None}
    with pytest.raises(ConfigError) as error:
        load_claims(write_claims(tmp_path, [claim(id="fine"), entry]))
    for word in words:
        assert word in str(error.value)
    assert "claims[0]" not in str(error.value) and "(fine)" not in str(error.value)


def test_duplicate_ids_are_named(tmp_path):
    with pytest.raises(ConfigError, match="ids used twice: toy-claim"):
        load_claims(write_claims(tmp_path, [claim(), claim(algorithm="td3", versus=["sac"])]))


def test_check_claims_names_the_claim(config):
    with pytest.raises(ConfigError, match=r"claims\[1\] \(bad-algo\): algorithm sacc is not registered"):
        check_claims([claim(), claim(id="bad-algo", algorithm="sacc")], config)
    with pytest.raises(ConfigError, match=r"claims\[0\] \(bad-versus\): algorithm ppo3 is not registered"):
        check_claims([claim(id="bad-versus", versus=["td3", "ppo3"])], config)


def test_check_claims_strict_requires_the_study_to_run_it(config):
    # the embedded default's general study runs gym/hopper but not gym/walker: fine unless strict
    walker = claim(id="walker", environment="gym/walker")
    check_claims([walker], config)
    with pytest.raises(ConfigError, match=r"claims\[0\] \(walker\): study general does not run environment gym/walker"):
        check_claims([walker], config, strict=True)
    config["studies"]["general"]["algorithms"] = ["sac", "ddpg"]
    with pytest.raises(ConfigError, match="study general does not run algorithm td3"):
        check_claims([claim()], config, strict=True)


def test_claim_epochs():
    # final: the last epoch reached; last_k: the last k up to it
    assert claim_epochs(claim(), 10, 7, 3) == [7]
    assert claim_epochs(claim(epochs="last_k"), 10, 7, 3) == [5, 6, 7]
    assert claim_epochs(claim(epochs="last_k"), 10, 2, 3) == [1, 2]  # never epoch 0


@pytest.mark.parametrize(
    "study, first, last, epochs, expected",
    [
        # thesis epoch k of E_T is training ((k-1)/E_T, k/E_T]; the window ((a-1)/E_T, b/E_T] reads
        # the study epochs j of E with ((j-1)/E, j/E] overlapping it:
        # floor((a-1)E/E_T) + 1 .. ceil(bE/E_T)
        ("general", 81, 100, 10, [9, 10]),  # (0.8, 1]: floor(8) + 1 = 9 .. ceil(10) = 10; epoch 8 is (0.7, 0.8]
        ("general", 81, 100, 5, [5]),  # floor(4) + 1 = 5 .. 5
        ("general", 1, 20, 5, [1]),  # (0, 0.2]: epoch 1 of 5 is (0, 0.2] exactly
        ("general", 1, 20, 10, [1, 2]),
        ("general", 1, 10, 5, [1]),  # ceil(0.5) = 1
        ("general", 1, 10, 18, [1, 2]),  # ceil(1.8) = 2: epoch 2 of 18 is (0.056, 0.111], overlapping (0, 0.1]
        ("general", 41, 60, 18, [8, 9, 10, 11]),  # floor(7.2) + 1 = 8 .. ceil(10.8) = 11
        ("general", 81, 100, 100, list(range(81, 101))),  # the thesis's own schedule: the window itself
        ("normalization", 1, 70, 18, [1, 2, 3, 4]),  # (0, 0.2] of 350: ceil(3.6) = 4
        ("normalization", 71, 140, 18, [4, 5, 6, 7, 8]),  # floor(3.6) + 1 = 4 .. ceil(7.2) = 8
        ("normalization", 1, 70, 350, list(range(1, 71))),
        ("general", 50, 50, 5, [3]),  # one thesis epoch, (0.49, 0.5]: floor(2.45) + 1 = 3 .. ceil(2.5) = 3
        ("general", 101, 120, 10, [10]),  # beyond the thesis's epochs: clamped to the last
    ],
)
def test_claim_epochs_map_intervals_onto_intervals(study, first, last, epochs, expected):
    assert claim_epochs(claim(study=study, epochs={"from": first, "to": last}), epochs, epochs, 3) == expected


def test_last_k_scales_with_the_study(default_config, thesis_config):
    # k = max(1, round(last_fraction x epochs)), halves up
    studies = thesis_config["studies"]
    assert thesis_config["statistics"]["last_fraction"] == 0.1
    assert last_k_of(thesis_config, studies["general"]) == 10  # 0.1 x 100
    assert last_k_of(thesis_config, studies["normalization"]) == 35  # 0.1 x 350, not 10 of 350
    studies = default_config["studies"]
    assert default_config["statistics"]["last_fraction"] == 0.5
    assert studies["general"]["epochs"] == 2 and studies["normalization"]["epochs"] == 7
    assert last_k_of(default_config, studies["general"]) == 1  # 0.5 x 2
    assert last_k_of(default_config, studies["normalization"]) == 4  # 0.5 x 7 = 3.5, halves up
    learn = load_config(ROOT / "config.yaml", ROOT / "config" / "learn.yaml")
    assert [last_k_of(learn, learn["studies"][name]) for name in ("learning", "learning_on_policy")] == [2, 2]  # 0.3 x 6, 0.3 x 8
    statistics = {"statistics": {"last_fraction": 0.35}}
    assert last_k_of(statistics, {"epochs": 10}) == 4  # 3.5 exactly, up (in floats 0.35 x 10 is 3.4999...)
    assert last_k_of({"statistics": {"last_fraction": 0.25}}, {"epochs": 6}) == 2  # 1.5, up
    assert last_k_of({"statistics": {"last_fraction": 0.01}}, {"epochs": 5}) == 1  # at least one epoch
    assert last_k_of({"statistics": {"last_fraction": 1}}, {"epochs": 5}) == 5


def test_the_old_last_epochs_key_is_refused_by_name(config):
    config["statistics"]["last_epochs"] = 2
    with pytest.raises(ConfigError) as error:
        check_config(config)
    assert "config key 'statistics'" in str(error.value) and "'last_epochs' was unexpected" in str(error.value)
    assert "statistics.last_fraction" in str(error.value)  # and says what replaced it
    del config["statistics"]["last_fraction"]
    with pytest.raises(ConfigError, match="'last_fraction' is a required property"):
        check_config(config)
    del config["statistics"]["last_epochs"]
    for bad in (0, 1.5):
        config["statistics"]["last_fraction"] = bad
        with pytest.raises(ConfigError, match="statistics.last_fraction"):
            check_config(config)


# --- verdicts on toy data --------------------------------------------------------------------

SEEDS, EPOCHS = 5, 5
NOISE = np.array([-0.3, 0.1, 0.4, -0.2, 0.0])  # per seed; reversed it is another order of the same values
BIAS = np.array([2.0, 2.5, 1.5, 3.0, 2.2])  # V - J per seed at the final epoch


def toy_seeds(levels, noise=None, bias=None):
    """The general study on gym/hopper: per algorithm, return = level + epoch + noise[seed],
    J = return / 10, V = J + bias[seed] (bias 0 where not given)."""
    noise, bias = noise or {}, bias or {}
    rows = []
    for algo, level in levels.items():
        for seed in range(SEEDS):
            for epoch in range(EPOCHS + 1):
                value = level + epoch + noise.get(algo, NOISE)[seed]
                rows.append(
                    {
                        "study": "general",
                        "library": "gym",
                        "task": "hopper",
                        "algo": algo,
                        "variant": "default",
                        "epoch": epoch,
                        "seed": seed,
                        "timesteps": 1024 * epoch,
                        "episodes": 2,
                        "discounted_return": value / 10,
                        "return": value,
                        "length": 1000.0,
                        "value_estimate": value / 10 + bias.get(algo, np.zeros(SEEDS))[seed],
                        "entropy": np.nan,
                        **{f"{m}_nonfinite": 0 for m in METRICS},
                    }
                )
    return {"general": pd.DataFrame(rows)}


@pytest.fixture
def toy_config(default_config):
    """The embedded default with its studies replaced by the toy's general study."""
    config = copy.deepcopy(default_config)
    config["studies"] = {
        "general": {
            "title": "toy",
            "environments": ["gym/hopper", "dmc/cheetah"],
            "algorithms": ["sac", "td3", "ddpg"],
            "variants": ["default"],
            "seeds": SEEDS,
            "epochs": EPOCHS,
        }
    }
    return fill_defaults(config)  # a study written by hand: its defaults, as loading fills them


BETTER = claim(id="sac-better-td3")
BEST = claim(id="sac-best", claim="best", versus=None)
BEST = {k: v for k, v in BEST.items() if v is not None}
OVER = claim(id="sac-over", section="4.1.2", metric="value_estimate", claim="overestimates", versus=None)
OVER = {k: v for k, v in OVER.items() if v is not None}
UNDER = OVER | {"id": "sac-under", "claim": "underestimates"}


def verdict_of(table):
    return dict(zip(table["id"], table["verdict"]))


def test_toy_claims_are_valid(tmp_path, toy_config):
    claims = load_claims(write_claims(tmp_path, [BETTER, BEST, OVER, UNDER]))
    check_claims(claims, toy_config, strict=True)


def test_better_flips_with_the_data(toy_config):
    # sac 100 + noise against td3 50 + noise: confirmed; swapped: contradicted
    ahead = verdicts([BETTER], toy_config, toy_seeds({"sac": 100.0, "td3": 50.0, "ddpg": 20.0})).iloc[0]
    assert ahead["verdict"] == "confirmed" and ahead["difference"] == pytest.approx(50.0)
    assert ahead["window"] == "epoch 5" and ahead["n"] == SEEDS and ahead["tests"] == 1
    behind = verdicts([BETTER], toy_config, toy_seeds({"sac": 50.0, "td3": 100.0, "ddpg": 20.0})).iloc[0]
    assert behind["verdict"] == "contradicted" and behind["difference"] == pytest.approx(-50.0)
    # the same values in another seed order: equal means, t = 0, p = 1
    equal = verdicts([BETTER], toy_config, toy_seeds({"sac": 80.0, "td3": 80.0, "ddpg": 20.0}, noise={"td3": NOISE[::-1]})).iloc[0]
    assert equal["verdict"] == "not significant" and equal["p"] == pytest.approx(1.0) and equal["difference"] == pytest.approx(0.0)


def test_better_p_is_welchs_at_the_final_epoch(toy_config):
    row = verdicts([BETTER], toy_config, toy_seeds({"sac": 60.0, "td3": 59.0, "ddpg": 20.0}, noise={"td3": NOISE[::-1] * 2})).iloc[0]
    expected = stats.ttest_ind(60 + 5 + NOISE, 59 + 5 + 2 * NOISE[::-1], equal_var=False).pvalue
    assert row["p"] == pytest.approx(expected) and row["p_holm"] == pytest.approx(expected)  # a family of one
    assert expected < 0.05 and row["verdict"] == "confirmed"


def test_better_last_k_window(toy_config):
    # the later epochs, the last 2 of 5 (statistics.last_fraction 0.4): per seed the mean of epochs 4 and 5
    toy_config["statistics"]["last_fraction"] = 0.4
    row = verdicts([claim(id="late", epochs="last_k")], toy_config, toy_seeds({"sac": 60.0, "td3": 59.0, "ddpg": 20.0}, noise={"td3": NOISE[::-1] * 2})).iloc[0]
    assert row["window"] == "epochs 4-5"
    expected = stats.ttest_ind(60 + 4.5 + NOISE, 59 + 4.5 + 2 * NOISE[::-1], equal_var=False).pvalue
    assert row["p"] == pytest.approx(expected)


def test_best_is_an_intersection_union_test(toy_config):
    # above both: confirmed
    assert verdict_of(verdicts([BEST], toy_config, toy_seeds({"sac": 100.0, "td3": 50.0, "ddpg": 20.0}))) == {"sac-best": "confirmed"}
    # clearly above ddpg but level with td3: one test is not significant, so the claim is not
    table = verdicts([BEST], toy_config, toy_seeds({"sac": 100.0, "td3": 100.0, "ddpg": 20.0}, noise={"td3": NOISE[::-1]}))
    row = table.iloc[0]
    assert row["verdict"] == "not significant" and row["tests"] == 2 and row["p"] == pytest.approx(1.0)
    # below one of them: contradicted
    assert verdict_of(verdicts([BEST], toy_config, toy_seeds({"sac": 100.0, "td3": 50.0, "ddpg": 120.0}))) == {"sac-best": "contradicted"}


def test_worse_and_worst_point_the_other_way(toy_config):
    worse = claim(id="td3-worse-sac", algorithm="td3", claim="worse", versus=["sac"])
    worst = {k: v for k, v in claim(id="ddpg-worst", algorithm="ddpg", claim="worst", versus=None).items() if v is not None}
    table = verdicts([worse, worst], toy_config, toy_seeds({"sac": 100.0, "td3": 50.0, "ddpg": 20.0})).set_index("id")
    assert table["verdict"].to_dict() == {"td3-worse-sac": "confirmed", "ddpg-worst": "confirmed"}
    assert table.loc["td3-worse-sac", "difference"] == pytest.approx(50.0)  # claimed higher (sac) - claimed lower (td3)
    assert table.loc["ddpg-worst", "tests"] == 2
    # ddpg above td3: not the worst
    table = verdicts([worst], toy_config, toy_seeds({"sac": 100.0, "td3": 10.0, "ddpg": 20.0}))
    assert verdict_of(table) == {"ddpg-worst": "contradicted"}


def test_over_and_underestimation(toy_config):
    # V - J = BIAS per seed, all positive: overestimates confirmed, underestimates contradicted
    seeds = toy_seeds({"sac": 100.0, "td3": 50.0, "ddpg": 20.0}, bias={"sac": BIAS})
    table = verdicts([OVER, UNDER], toy_config, seeds).set_index("id")
    assert table.loc["sac-over", "verdict"] == "confirmed" and table.loc["sac-under", "verdict"] == "contradicted"
    assert table.loc["sac-over", "difference"] == pytest.approx(BIAS.mean())  # 11.2 / 5 = 2.24
    assert BIAS.mean() == pytest.approx(2.24)
    assert table.loc["sac-over", "p"] == pytest.approx(stats.ttest_1samp(BIAS, 0.0).pvalue)
    assert table.loc["sac-under", "difference"] == pytest.approx(-2.24)
    # flipped: V below J
    table = verdicts([OVER, UNDER], toy_config, toy_seeds({"sac": 100.0, "td3": 50.0, "ddpg": 20.0}, bias={"sac": -BIAS}))
    assert verdict_of(table) == {"sac-over": "contradicted", "sac-under": "confirmed"}
    # centred on 0: neither
    table = verdicts([OVER], toy_config, toy_seeds({"sac": 100.0, "td3": 50.0, "ddpg": 20.0}, bias={"sac": BIAS - BIAS.mean()}))
    assert verdict_of(table) == {"sac-over": "not significant"}


def test_not_run_here(toy_config):
    seeds = toy_seeds({"sac": 100.0, "td3": 50.0, "ddpg": 20.0})
    elsewhere = claim(id="elsewhere", environment="pybullet/hopper")  # the study does not run it
    unknown = claim(id="no-ppo2", versus=["ppo2"])  # nor this algorithm
    no_runs = claim(id="no-runs", environment="dmc/cheetah")  # run by the study, no results yet
    other_study = claim(id="network", study="network", claim="big_better", versus=None)
    other_study = {k: v for k, v in other_study.items() if v is not None}
    table = verdicts([elsewhere, unknown, no_runs, other_study, BETTER], toy_config, seeds).set_index("id")
    assert (table.loc[["elsewhere", "no-ppo2", "no-runs", "network"], "verdict"] == "not run here").all()
    assert "pybullet/hopper" in table.loc["elsewhere", "reason"] and "ppo2" in table.loc["no-ppo2", "reason"]
    assert table.loc["sac-better-td3", "verdict"] == "confirmed"
    # a claim not run here takes no part in its section's family
    assert table.loc["sac-better-td3", "family"] == "section 4.1.1: 1 tests"


def test_not_reached_yet(toy_config):
    # partial results: every run has reached epoch 2 of 5
    seeds = toy_seeds({"sac": 100.0, "td3": 50.0, "ddpg": 20.0})
    seeds = {"general": seeds["general"][seeds["general"]["epoch"] <= 2]}
    late = claim(id="late", epochs={"from": 81, "to": 100})  # epoch 5 of 5
    partly = claim(id="partly", epochs={"from": 21, "to": 60})  # epochs 2-3: partly beyond
    early = claim(id="early", epochs={"from": 1, "to": 20})  # epoch 1: reached
    table = verdicts([late, partly, early, BETTER], toy_config, seeds).set_index("id")
    assert table.loc["late", "verdict"] == "not reached yet" and table.loc["late", "window"] == "epoch 5"
    assert table.loc["late", "reason"] == "the window needs epoch 5 of 5; reached so far: sac (default) epoch 2, td3 (default) epoch 2"
    assert table.loc["partly", "verdict"] == "not reached yet" and table.loc["partly", "window"] == "epochs 2-3"
    assert "needs epoch 3 of 5" in table.loc["partly", "reason"]
    assert table.loc["early", "verdict"] == "confirmed" and table.loc["early", "window"] == "epoch 1"
    assert table.loc["sac-better-td3", "verdict"] == "confirmed" and table.loc["sac-better-td3", "window"] == "epoch 2"  # final: the last reached
    # claims not reached take no part in the family
    assert (table.loc[["early", "sac-better-td3"], "family"] == "section 4.1.1: 2 tests").all()
    assert table.loc[["late", "partly"], "family"].isna().all()
    # one arm behind: the reason names it alone; the window is read once both arms reach it
    frame = toy_seeds({"sac": 100.0, "td3": 50.0, "ddpg": 20.0})["general"]
    frame = frame[(frame["algo"] != "td3") | (frame["epoch"] <= 3)]
    table = verdicts([late, partly], toy_config, {"general": frame}).set_index("id")
    assert table.loc["late", "reason"] == "the window needs epoch 5 of 5; reached so far: td3 (default) epoch 3"
    assert table.loc["partly", "verdict"] == "confirmed"
    assert set(table["verdict"]) <= set(VERDICTS)


def test_holm_across_a_section(toy_config):
    # BETTER (1 test) and BEST (2 tests: vs td3 and ddpg) are in section 4.1.1: one family of 3;
    # OVER is alone in 4.1.2
    levels, noise = {"sac": 60.0, "td3": 59.0, "ddpg": 58.5}, {"td3": NOISE[::-1] * 2, "ddpg": np.array([0.5, -0.5, 1.0, 0.0, -1.0])}
    table = verdicts([BETTER, BEST, OVER], toy_config, toy_seeds(levels, noise=noise, bias={"sac": BIAS})).set_index("id")
    assert table.loc["sac-better-td3", "family"] == table.loc["sac-best", "family"] == "section 4.1.1: 3 tests"
    assert table.loc["sac-over", "family"] == "section 4.1.2: 1 tests"
    final = {algo: level + 5 + noise.get(algo, NOISE) for algo, level in levels.items()}
    p = [
        hypothesis.welch_test(final["sac"], final["td3"])[2],  # BETTER
        hypothesis.welch_test(final["sac"], final["td3"])[2],  # BEST vs td3
        hypothesis.welch_test(final["sac"], final["ddpg"])[2],
    ]  # BEST vs ddpg
    adjusted = hypothesis.holm(p)
    assert table.loc["sac-better-td3", "p"] == pytest.approx(p[0])
    assert table.loc["sac-better-td3", "p_holm"] == pytest.approx(adjusted[0])
    assert adjusted[0] > p[0]  # the family makes a difference
    # BEST's deciding test is one of its two, with that test's adjusted p
    best = table.loc["sac-best"]
    assert (best["p"], best["p_holm"]) in [(pytest.approx(p[i]), pytest.approx(adjusted[i])) for i in (1, 2)]
    assert table.loc["sac-over", "p_holm"] == pytest.approx(stats.ttest_1samp(BIAS, 0.0).pvalue)


def test_family_counts_only_the_tests_made(toy_config):
    # a claim whose arms have 1 seed each on dmc/cheetah: no test (p NaN), so Holm's m, the level
    # of seeds needed and the family's stated size count only BETTER's test
    seeds = toy_seeds({"sac": 60.0, "td3": 59.0, "ddpg": 20.0}, noise={"td3": NOISE[::-1] * 2})
    one_seed = seeds["general"][seeds["general"]["seed"] == 0].assign(library="dmc", task="cheetah")
    seeds = {"general": pd.concat([seeds["general"], one_seed], ignore_index=True)}
    table = verdicts([BETTER, claim(id="one-seed", environment="dmc/cheetah")], toy_config, seeds).set_index("id")
    assert table.loc["one-seed", "verdict"] == "not significant" and "fewer than 2 seeds" in table.loc["one-seed", "reason"]
    assert (table["family"] == "section 4.1.1: 1 tests").all()
    row = table.loc["sac-better-td3"]
    assert row["p_holm"] == pytest.approx(row["p"])  # m = 1: unchanged
    final_sac, final_td3 = 65 + NOISE, 64 + 2 * NOISE[::-1]
    assert row["seeds_needed"] == hypothesis.seeds_needed(1.0, final_sac.std(ddof=1), final_td3.std(ddof=1), 0.05, 0.8)


def test_decide():
    # one test per dict; difference is claimed higher - claimed lower
    def results(*differences):
        return [{"difference": d, "p": 0.01, "n_a": 5, "n_b": 5, "seeds_needed": 3.0} for d in differences]

    assert decide(results(1.0, 2.0), np.array([0.01, 0.02]), 0.05)["verdict"] == "confirmed"
    assert decide(results(1.0, 2.0), np.array([0.01, 0.2]), 0.05)["verdict"] == "not significant"
    assert decide(results(1.0, -2.0), np.array([0.2, 0.01]), 0.05)["verdict"] == "contradicted"
    # contradicted wins over confirmed tests beside it; the deciding test is the one against
    against = decide(results(1.0, -2.0), np.array([0.001, 0.01]), 0.05)
    assert against["verdict"] == "contradicted" and against["difference"] == -2.0 and against["p_holm"] == 0.01
    # confirmed: the deciding test is the weakest (largest adjusted p)
    assert decide(results(1.0, 2.0), np.array([0.01, 0.03]), 0.05)["difference"] == 2.0
    # a test that could not be made (NaN) is not significant, and says why
    none = decide([{"difference": 1.0, "p": np.nan, "n_a": 1, "n_b": 5, "seeds_needed": np.nan}], np.array([np.nan]), 0.05)
    assert none["verdict"] == "not significant" and none["n"] == 1 and "fewer than 2 seeds" in none["reason"]


def test_verdicts_are_the_listed_ones(toy_config):
    table = verdicts([BETTER, BEST, OVER, UNDER], toy_config, toy_seeds({"sac": 100.0, "td3": 50.0, "ddpg": 20.0}))
    assert list(table.columns) == claims_module.CLAIM_COLUMNS
    assert set(table["verdict"]) <= set(VERDICTS)


def test_the_real_claims_evaluate_on_a_toy():
    # every claim of the file gets a verdict (here mostly 'not run here': only gym/hopper has data)
    config = load_config(ROOT / "config.yaml", ROOT / "config" / "thesis.yaml")
    seeds = toy_seeds({algo: 10.0 * i for i, algo in enumerate(config["studies"]["general"]["algorithms"])})
    table = verdicts(load_claims(), config, seeds)
    assert len(table) == len(load_claims()) and table["verdict"].isin(VERDICTS).all()
    general_hopper = table[(table["study"] == "general") & (table["environment"] == "gym/hopper")]
    assert (general_hopper["verdict"] != "not run here").any()
    assert (table[table["study"] != "general"]["verdict"] == "not run here").all()
