"""The figures on small hand-made tables (libraries gym and pybullet, algorithms td3 and sac, seeds
0-2, epochs 0-2, one episode per seed and epoch, so that a seed's mean is its episode's value):
each draws its panels and lines, where the numbers say, names what it cannot draw, and says so
when it has nothing to draw."""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
from helpers import ALGORITHMS, EPOCH_STEPS, FIGURE, episodes, index, profiles, score_intervals, timing

from drlbench.analysis.aggregation import aggregate, seed_means
from drlbench.report.figures.cost import cost_figure
from drlbench.report.figures.curves import bias_figure, run_band, study_figure
from drlbench.report.figures.lines import seed_interval
from drlbench.report.figures.normalized_scores import profile_figure, score_interval_figure
from drlbench.stats.intervals import t_interval


def study(bands=("confidence", "runs"), nonfinite=None):
    rows = episodes(nonfinite)
    return study_figure(aggregate(rows), index(), FIGURE, ALGORITHMS, {}, epoch_steps=EPOCH_STEPS, seeds=seed_means(rows), bands=bands)


def mean_lines(ax):
    return {line.get_label(): line for line in ax.lines if not line.get_label().startswith("_")}


def run_lines(ax, bound):
    return [line for line in ax.lines if line.get_gid() == f"runs-{bound}"]


def texts(fig):
    return [text.get_text() for ax in fig.axes for text in ax.texts]


def saved(fig, tmp_path, name):
    fig.savefig(tmp_path / f"{name}.png", dpi=60)
    plt.close(fig)
    return (tmp_path / f"{name}.png").stat().st_size > 1000


def test_study_figure_draws_the_mean_its_confidence_band_and_the_runs_percentiles(tmp_path):
    fig = study()
    assert [ax.get_title() for ax in fig.axes] == ["gym: R (undiscounted return)", "pybullet: R (undiscounted return)"]
    for ax in fig.axes:
        means = mean_lines(ax)
        assert sorted(means) == ["sac", "td3"] and len(ax.lines) == 2 + 2 * 2 and len(ax.collections) == 2
        np.testing.assert_allclose(means["td3"].get_ydata(), [4.0, 14.0, 24.0])  # mean of 0, 3, 9 (+ 10 x epoch)
        for algo, offset in [("td3", 0.0), ("sac", 100.0)]:
            # the 10th percentile of (0, 3, 9) lies 0.2 of the way from 0 to 3, the 90th 0.8 of the way from 3 to 9
            low, high = ([line for line in run_lines(ax, bound) if line.get_color() == means[algo].get_color()] for bound in ("low", "high"))
            assert len(low) == len(high) == 1
            np.testing.assert_allclose(low[0].get_ydata(), np.array([0.6, 10.6, 20.6]) + offset)
            np.testing.assert_allclose(high[0].get_ydata(), np.array([7.8, 17.8, 27.8]) + offset)
    assert fig.axes[0].get_xlabel() == "epoch (× 1,000 training steps)" and fig.axes[0].get_ylabel() == "R (sum of rewards)"
    assert "band: 95% CI of the mean; dotted: 10th-90th percentile of runs" in fig.get_suptitle()
    legend = [text.get_text() for text in fig.legends[0].get_texts()]
    assert legend == ["td3", "sac", "band: 95% CI of the mean", "dotted: 10th-90th\npercentile of runs"]
    assert texts(fig) == []
    assert saved(fig, tmp_path, "study")


def test_a_band_is_the_student_t_interval_of_its_seeds():
    """seed_interval (the bias and cost figures' bands) is t_interval of each group, to the bit: a
    non-finite seed leaves a non-finite mean and no band, one seed no band either."""
    frame = pd.DataFrame({"group": [*"aaa", *"bb", "c"], "value": [1.0, 2.0, 4.0, 1.0, np.inf, 3.0]})
    rows = seed_interval(frame, "value", ["group"]).set_index("group")
    for group, values in frame.groupby("group")["value"]:
        n, mean, _, low, high = t_interval(values.to_numpy())
        assert rows.loc[group, "n"] == n
        np.testing.assert_array_equal(rows.loc[group, ["mean", "low", "high"]].to_numpy(float), [mean, low, high])


def test_run_band_is_the_percentiles_over_seeds():
    band = run_band(seed_means(episodes()), "return", (10, 90)).set_index(["library", "algo", "epoch"])
    assert band.loc[("gym", "td3", 2), ["low", "high"]].tolist() == pytest.approx([20.6, 27.8])
    assert run_band(seed_means(episodes()), "entropy").set_index("algo").index.unique().tolist() == ["sac"]  # td3 has none


def test_study_figure_bands_alone():
    confidence, runs = study(bands=("confidence",)), study(bands=("runs",))
    for ax in confidence.axes:
        assert not run_lines(ax, "low") and not run_lines(ax, "high") and len(ax.collections) == 2 and len(ax.lines) == 2
    for ax in runs.axes:
        assert len(run_lines(ax, "low")) == len(run_lines(ax, "high")) == 2 and not ax.collections
    assert "dotted" not in confidence.get_suptitle() and "CI" not in runs.get_suptitle()
    assert "dotted" in runs.get_suptitle() and "CI" in confidence.get_suptitle()


def test_study_figure_without_seeds_draws_no_runs_band():
    fig = study_figure(aggregate(episodes()), index(), FIGURE, ALGORITHMS, {"gym/hopper": False}, epoch_steps=EPOCH_STEPS)
    assert all(not run_lines(ax, "low") for ax in fig.axes) and "percentile" not in fig.get_suptitle()


def test_a_nonfinite_seed_leaves_its_epoch_out_and_is_named(tmp_path):
    fig = study(nonfinite=("gym", "td3", 1, 1))
    gym, pybullet = fig.axes
    y = mean_lines(gym)["td3"].get_ydata()
    assert np.isfinite(y[[0, 2]]).all() and np.isnan(y[1])
    bands = [
        np.asarray(line.get_ydata(), float) for line in run_lines(gym, "low") + run_lines(gym, "high") if line.get_color() == mean_lines(gym)["td3"].get_color()
    ]
    assert len(bands) == 2 and all(np.isnan(b[1]) and np.isfinite(b[[0, 2]]).all() for b in bands)  # not a percentile of 2 seeds
    assert [t.get_text() for t in gym.texts] == ["non-finite mean, not drawn: td3 at epochs 1"] and not pybullet.texts
    assert saved(fig, tmp_path, "nonfinite")


def test_bias_figure_draws_the_mean_of_v_minus_j(tmp_path):
    fig = bias_figure(seed_means(episodes()), index(), "hopper", ALGORITHMS, epoch_steps=EPOCH_STEPS)
    assert len(fig.axes) == 2
    for ax in fig.axes:
        means = mean_lines(ax)
        assert sorted(means) == ["sac", "td3"] and len(ax.collections) == 2
        np.testing.assert_allclose(means["td3"].get_ydata(), [1.0, 2.0, 3.0])  # epoch + mean of seeds 0, 1, 2
        assert [line.get_ydata()[0] for line in ax.lines if line.get_gid() == "zero"] == [0.0]
    assert fig.axes[0].get_ylabel().replace("\n", " ") == "V − J (value estimate minus discounted return)"
    assert saved(fig, tmp_path, "bias")


def test_bias_figure_names_a_nonfinite_value():
    rows = episodes()
    rows.loc[(rows["library"] == "pybullet") & (rows["algo"] == "sac") & (rows["epoch"] == 2) & (rows["seed"] == 0), "value_estimate"] = np.inf
    fig = bias_figure(seed_means(rows), index(), "hopper", ALGORITHMS, epoch_steps=EPOCH_STEPS)
    assert [t for t in texts(fig) if t != "95% band cut at the axis"] == ["non-finite mean, not drawn: sac at epochs 2"]
    assert np.isnan(mean_lines(fig.axes[1])["sac"].get_ydata()[2])


def test_cost_figure_puts_the_return_at_the_mean_cumulative_hours(tmp_path):
    fig = cost_figure(seed_means(episodes()), timing(), index(), "hopper", ALGORITHMS)
    assert len(fig.axes) == 4  # wall-clock and CPU rows, gym and pybullet
    (wall_gym, wall_pybullet), (cpu_gym, cpu_pybullet) = np.reshape(fig.axes, (2, 2))
    for ax, hours in [(wall_gym, [0.0, 2.0, 4.0]), (wall_pybullet, [0.0, 2.0, 4.0]), (cpu_gym, [0.0, 8.0, 16.0])]:
        means = mean_lines(ax)
        assert sorted(means) == ["sac", "td3"]
        np.testing.assert_allclose(means["td3"].get_xdata(), hours)  # seeds' 0, 1 + s, 3 + s hours
        np.testing.assert_allclose(means["td3"].get_ydata(), [4.0, 14.0, 24.0])
    assert "wall-clock hours" in wall_gym.get_xlabel() and "CPU-hours" in cpu_gym.get_xlabel()
    assert saved(fig, tmp_path, "cost")


def test_profile_figure_draws_a_panel_per_scope_with_all_libraries_last(tmp_path):
    fig = profile_figure(profiles(), ALGORITHMS)
    assert [ax.get_title() for ax in fig.axes] == ["gym", "pybullet", "all libraries"]
    for ax in fig.axes:
        means = mean_lines(ax)
        assert sorted(means) == ["sac", "td3"] and len(ax.collections) == 2
        np.testing.assert_allclose(means["sac"].get_ydata(), [1.0, 0.75, 0.5])
    assert fig.axes[0].get_xlabel() == "normalized score τ" and fig.axes[0].get_ylabel() == "fraction of runs with score > τ"
    assert saved(fig, tmp_path, "profile")


def test_score_interval_figure_draws_a_bar_per_arm_and_statistic(tmp_path):
    fig = score_interval_figure(score_intervals(), ALGORITHMS)
    assert [ax.get_title() for ax in fig.axes] == [f"{scope}: {s}" for scope in ["gym", "all libraries"] for s in ["IQM", "median", "mean", "optimality gap"]]
    for ax in fig.axes[::4]:  # the first column names the arms, for its row
        assert [t.get_text() for t in ax.get_yticklabels()] == ["td3", "sac"]  # algorithm order, top to bottom
    for ax in fig.axes:
        bars = {round(bar.get_y() + bar.get_height() / 2): bar for bar in ax.patches}
        assert (bars[0].get_x(), bars[0].get_width()) == pytest.approx((0.4, 0.4))  # td3: 0.4 to 0.8
        assert (bars[1].get_x(), bars[1].get_width()) == pytest.approx((0.4, 0.3))  # sac: 0.4 to 0.7
        assert sorted(line.get_xdata()[0] for line in ax.lines if line.get_gid() == "estimate") == pytest.approx([0.5, 0.6])
    assert [ax.get_xlabel() for ax in fig.axes[4:]] == ["normalized score"] * 3 + ["optimality gap (lower is better)"]
    assert saved(fig, tmp_path, "scores")


def test_empty_tables_draw_the_placeholder(tmp_path):
    rows, seeds = episodes().iloc[:0], seed_means(episodes()).iloc[:0]
    figures = {
        "study": study_figure(aggregate(rows), index().iloc[:0], FIGURE, ALGORITHMS, {}, epoch_steps=EPOCH_STEPS, seeds=seeds),
        "study (no runs finished)": study_figure(aggregate(rows), index(), FIGURE, ALGORITHMS, {}, epoch_steps=EPOCH_STEPS, seeds=seeds),
        "bias": bias_figure(seeds, index().iloc[:0], "hopper", ALGORITHMS, epoch_steps=EPOCH_STEPS),
        "cost": cost_figure(seeds, timing().iloc[:0], index().iloc[:0], "hopper", ALGORITHMS),
        "profile": profile_figure(profiles().iloc[:0], ALGORITHMS),
        "scores": score_interval_figure(score_intervals().iloc[:0], ALGORITHMS),
    }
    for name, fig in figures.items():
        assert texts(fig) and set(texts(fig)) == {"no finished runs yet"}, name
        fig.canvas.draw()
        plt.close(fig)
    assert len(figures["study (no runs finished)"].axes) == 2


def test_a_band_far_wider_than_the_runs_is_cut_at_the_axis():
    """Two seeds: t at 1 degree of freedom makes the 95% band 12.7 standard errors wide; the axis
    fits the means and run percentiles instead, and the panel says the band is cut."""
    from drlbench.analysis.aggregation import aggregate_seeds

    rows = [
        dict(
            study="general",
            library="gym",
            task="hopper",
            algo="sac",
            variant="default",
            epoch=epoch,
            seed=seed,
            timesteps=epoch,
            episodes=1,
            discounted_return=0.0,
            length=1.0,
            value_estimate=0.0,
            entropy=0.0,
            **{"return": 10.0 * epoch + seed * 4.0},
        )
        for epoch in range(3)
        for seed in range(2)
    ]
    seeds = pd.DataFrame(rows).assign(**{f"{m}_nonfinite": 0 for m in ("discounted_return", "return", "length", "value_estimate", "entropy")})
    index = seeds[seeds["epoch"] == 0][["study", "library", "task", "algo", "variant", "seed"]].assign(run="r", epochs_done=3, finished=True)
    figure = {"task": "hopper", "metrics": ["return"], "algorithms": ["sac"]}
    aggregate = aggregate_seeds(seeds)
    plot = study_figure(aggregate, index, figure, ["sac"], {"gym/hopper": False}, epoch_steps=1, seeds=seeds)
    ax = plot.axes[0]
    low, high = ax.get_ylim()
    band = aggregate[aggregate["metric"] == "return"]
    assert band["ci_low"].min() < low and band["ci_high"].max() > high  # the band is wider than the axis
    assert low <= 0.0 and high >= 24.0  # every mean and run (0 to 24) is inside it
    assert "95% band cut at the axis" in [t.get_text() for t in ax.texts]
    wide = study_figure(aggregate, index, figure, ["sac"], {"gym/hopper": False}, epoch_steps=1, seeds=seeds, bands=("runs",))
    assert "95% band cut at the axis" not in [t.get_text() for t in wide.axes[0].texts]  # no confidence band drawn: nothing cut
