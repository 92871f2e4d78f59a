"""Figures in the thesis's style: a panel per library (LIBRARY_ORDER), a line per algorithm and
variant (mean over seeds) with its 95% confidence band in a transparent version of its color.
Each algorithm keeps its color in every figure (styles); variants differ by line style. The
legend stands outside the data on the right (layout). A non-finite point (inf or NaN) is not
drawn: the line breaks there and the panel names it. A panel without data says so.

png: the saved file. styles: colors, line styles, orders. layout: panels, legend and suptitle
placed. lines: lines with bands, and the per-seed intervals they draw. The kinds: curves
(study_figure, a study's metrics over epochs; bias_figure, V - J over epochs), cost (cost_figure,
the return against the training time), normalized_scores (profile_figure, score_interval_figure).
pool: the figures rule's figures, drawn across processes."""

import matplotlib

matplotlib.use("Agg")  # off screen, before any pyplot import
