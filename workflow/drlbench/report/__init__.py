"""Tables to figures and the HTML report: figures, metric labels, tables and captions, the planner's printout, the thesis's reference data, the template, headless Chromium."""
