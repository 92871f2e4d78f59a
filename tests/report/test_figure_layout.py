"""The figures' fixed layout (figures.layout.finish, in place of constrained layout) clips nothing: for each
kind of figure, every text it draws (titles, axis and tick labels, legend, notes in the panels)
lies inside the image, no two texts overlap, and no panel's texts or the legend overlap another
panel. Measured with matplotlib's renderer on the texts a draw actually draws, on the small tables
of test_figure_kinds and on wider ones: long labels, large numbers, several rows."""

import matplotlib.pyplot as plt
import pytest
from helpers import ALGORITHMS, EPOCH_STEPS, FIGURE, episodes, index, profiles, score_intervals, timing
from matplotlib.text import Text

from drlbench.analysis.aggregation import aggregate, seed_means
from drlbench.report.figures.cost import cost_figure
from drlbench.report.figures.curves import bias_figure, study_figure
from drlbench.report.figures.normalized_scores import profile_figure, score_interval_figure

METRICS = ["discounted_return", "return", "length", "value_estimate", "entropy"]
LONG = {"sac": "sac (sb2 port, normalized, big network)", "td3": "td3 (sb3, unnormalized)"}


def wide(rows):
    """Returns in the hundreds of thousands, negative: the widest tick labels short of an offset."""
    return rows.assign(**{"return": -1234.5 * rows["return"]})


def study(rows=None, **figure):
    rows = episodes() if rows is None else rows
    return study_figure(aggregate(rows), index(), FIGURE | figure, ALGORITHMS, {"gym/hopper": True}, epoch_steps=EPOCH_STEPS, seeds=seed_means(rows))


def narrow(frame):
    """One library and a long task name: one column, the narrowest figure, and a suptitle wider
    than it was."""
    return frame[frame["library"] == "gym"].assign(task="halfcheetah")


def long_arms(frame):
    return frame.assign(arm=frame["arm"].map(LONG))


FIGURES = {
    "study": lambda: study(),
    "study, every metric, one a fixed horizon": lambda: study(metrics=METRICS),
    "study, wide numbers": lambda: study(wide(episodes())),
    "study, a non-finite mean": lambda: study(episodes(nonfinite=("gym", "td3", 1, 1))),
    "study, no runs": lambda: study(episodes().iloc[:0]),
    "bias": lambda: bias_figure(seed_means(episodes()), index(), "hopper", ALGORITHMS, epoch_steps=EPOCH_STEPS),
    "cost": lambda: cost_figure(seed_means(episodes()), timing(), index(), "hopper", ALGORITHMS),
    "cost, one library": lambda: cost_figure(seed_means(narrow(episodes())), narrow(timing()), narrow(index()), "halfcheetah", ALGORITHMS),
    "cost, wide numbers": lambda: cost_figure(seed_means(wide(episodes())), timing(), index(), "hopper", ALGORITHMS),
    "profiles": lambda: profile_figure(profiles(), ALGORITHMS),
    "profiles, long arms": lambda: profile_figure(long_arms(profiles()), ALGORITHMS),
    "scores": lambda: score_interval_figure(score_intervals(), ALGORITHMS),
    "scores, long arms": lambda: score_interval_figure(long_arms(score_intervals()), ALGORITHMS),
    "scores, none": lambda: score_interval_figure(score_intervals().iloc[:0], ALGORITHMS),
}


def draw(fig):
    """The figure drawn as it is saved, and the texts that draw drew, each with its window extent
    (pixels) and the panel it belongs to (None for the suptitle and the legend's)."""
    texts = []
    draw_text = Text.draw

    def recording(self, renderer):
        draw_text(self, renderer)
        if self.get_visible() and self.get_text().strip():
            texts.append(self)

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(Text, "draw", recording)
        fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    owners = {id(text): ax for ax in fig.axes for text in ax.findobj(Text)}
    return [(text, text.get_window_extent(renderer), owners.get(id(text))) for text in texts]


def overlap(a, b) -> bool:
    """More than a pixel of overlap: texts that merely touch are not clipped."""
    return min(a.x1, b.x1) - max(a.x0, b.x0) > 1 and min(a.y1, b.y1) - max(a.y0, b.y0) > 1


@pytest.fixture(scope="module", params=list(FIGURES))
def drawn(request):
    """A figure of each kind, drawn once for the tests below: (figure, its texts as draw gives them)."""
    fig = FIGURES[request.param]()
    yield fig, draw(fig)
    plt.close(fig)


def test_every_text_lies_inside_the_image(drawn):
    figure, texts = drawn
    assert figure.get_layout_engine() is None  # the fixed layout, not constrained
    assert any(owner is None for _, _, owner in texts) and any(owner is not None for _, _, owner in texts)
    outside = [text.get_text() for text, box, _ in texts if not figure.bbox.contains(box.x0, box.y0) or not figure.bbox.contains(box.x1, box.y1)]
    assert outside == []


def test_no_two_texts_overlap(drawn):
    _, texts = drawn
    clashes = [(a.get_text(), b.get_text()) for i, (a, box_a, _) in enumerate(texts) for b, box_b, _ in texts[i + 1 :] if overlap(box_a, box_b)]
    assert clashes == []


def test_texts_and_the_legend_stay_off_other_panels(drawn):
    """A panel's title, tick and axis labels never reach into another panel, nor the legend into
    any; the legend is in the right margin, beside every panel."""
    figure, texts = drawn
    clashes = [text.get_text() for text, box, owner in texts for ax in figure.axes if ax is not owner and overlap(box, ax.bbox)]
    assert clashes == []
    for legend in figure.legends:
        box = legend.get_window_extent(figure.canvas.get_renderer())
        assert box.x0 > max(ax.bbox.x1 for ax in figure.axes) and box.x1 < figure.bbox.x1


def test_the_margins_follow_the_tick_labels():
    """Wider tick labels get a wider left margin: the margins are measured, not fixed."""
    narrow, wider = study(), study(wide(episodes()))
    assert wider.axes[0].get_position().x0 > narrow.axes[0].get_position().x0
    plt.close(narrow)
    plt.close(wider)
