"""The report's experiments, rerun (scripts/evaluate.py): runs explore.launch variants, reads their
bags and results JSON and writes report.md, PNG plots and CSV tables. One module per
experiment (slam, beacons, exploration, control, planners); runner, bagdata, stats and report
are shared."""
