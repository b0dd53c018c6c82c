"""The markdown reports of bench directories: ``python3 -m basereact.reports NAME ARGS...``.

REPORTS maps each report's name to its module (imported on demand); every module has a
function that returns the markdown text and a ``main(argv)`` (argv: the arguments after NAME).
The planners' order is the results' own (as first run), sorted by ``basereact list --json``'s
when the binary answers (common.planner_order); no planner list is written down here.
"""

REPORTS = {
    "realism": "realism",
    "monte-carlo": "monte_carlo",
    "station": "station",
    "fastest": "fastest",
    "robustness": "robustness",
    "planning-cost": "planning_cost",
    "local-readings": "local_readings",
    "compare-results": "compare_results",
    "compare-logs": "compare_logs",
}
