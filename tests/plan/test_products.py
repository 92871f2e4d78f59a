"""The planner's numbers follow from the config and the throughput table; every thesis figure
has its figure."""

import pytest
from helpers import uniform_throughput

from drlbench.plan import runs
from drlbench.plan.products import figures_of
from drlbench.plan.studies import labels_of, plan_of, study_steps
from drlbench.report.plan_tables import plan_text, planned_costs
from drlbench.report.reference import THESIS_FIGURES


def test_steps_with_and_without_sharing(thesis_config):
    plan = plan_of(thesis_config)
    text = plan_text(thesis_config, plan, uniform_throughput(thesis_config, plan, 1000.0, 1000.0, 10))
    without = sum(len(labels_of(thesis_config, s)) * study_steps(thesis_config, s)[1] for s in thesis_config["studies"])
    first = {}
    for label, key in plan.labels.items():
        first[key] = max(first.get(key, 0), study_steps(thesis_config, label.study)[1])
    shared = sum(first.values())
    assert f"Training steps: {shared:,} with sharing, {without:,} without" in text
    assert f"Distinct runs (training jobs): {len(plan.specs)} for {len(plan.labels)} runs asked for." in text


def test_core_hours_and_disk_come_from_the_table(default_config):
    plan = plan_of(default_config)
    costs = planned_costs(default_config, plan, uniform_throughput(default_config, plan, 3600.0, 7200.0, 100))
    for row in costs.itertuples():
        points = runs.Schedule.from_data(plan.specs[row.run]["schedule"]).points()
        assert row.eval_steps == len(points) * default_config["protocol"]["eval_steps"]
        assert row.core_hours == pytest.approx((row.train_steps / 3600 + row.eval_steps / 7200) / 3600)
        assert row.snapshot_bytes == 100 * len(points)  # protocol.snapshots: all


def test_unmeasured_runs_are_counted_not_guessed(default_config):
    plan = plan_of(default_config)
    table = uniform_throughput(default_config, plan, 1000.0, 1000.0, 10).drop(index="sac", level="algo")
    costs = planned_costs(default_config, plan, table)
    assert costs.loc[costs["algo"] == "sac", "core_hours"].isna().all() and not costs["measured"].all()
    assert f"{int((costs['algo'] == 'sac').sum())} runs have no measurement" in plan_text(default_config, plan, table)


def test_every_thesis_figure_is_drawn(thesis_config):
    thesis_studies = ("general", "normalization", "network")  # the port study is beyond the thesis
    drawn = {(figure.study, figure.task, figure.name) for study in thesis_studies for figure in figures_of(thesis_config, study)}
    assert set(THESIS_FIGURES) == drawn  # 4.1-4.34, no more, no fewer
    assert len(drawn) == 34
    assert THESIS_FIGURES[("general", "ant", "value_estimate")] == "4.17" and THESIS_FIGURES[("general", "ant", "length")] == "4.18"
    assert THESIS_FIGURES[("general", "cheetah", "entropy")] == "4.14"  # no length figure for the fixed-horizon Cheetah


def test_every_run_of_the_thesis_plan_is_priced_from_a_measurement(thesis_config):
    """The contenders too: a cluster request is priced from the throughput table, never guessed."""
    from drlbench.plan.products import first_labels, run_cost, throughput_rows
    from drlbench.plan.studies import plan_of

    plan = plan_of(thesis_config)
    rows, first = throughput_rows(), first_labels(plan)
    costs = [run_cost(key, spec, first[key], rows, "final") for key, spec in plan.specs.items()]
    assert {cost["algo"] for cost in costs} >= {"tqc", "crossq"}
    assert all(cost["measured"] for cost in costs), sorted({(c["environment"], c["algo"], c["net"]) for c in costs if not c["measured"]})
