"""Tables to figures and the HTML report: document (the page, its chapters in order), chapters (one
module each), blocks, format, scale and deviations (what chapters share), inputs, figures (a
package), labels, reference (the thesis's data), plan_tables (the planner's printout), the
template, headless Chromium (browser)."""
