"""One module per chapter of the report, each `chapters(inputs: Inputs) -> list of chapters`
(none, one, or one per study), building its own tables and captions from the named inputs
(drlbench.report.inputs.Inputs); drlbench.report.document puts them in order."""
