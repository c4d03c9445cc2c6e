"""Runs N warm TEB cycles of a scenario one way — `rust` (inside the library) or `python`
(TebPlanner.plan called from Python, reading .poses each time) — for instruction counts under
callgrind (see overhead_callgrind.py)."""

import gc
import sys
from pathlib import Path

import navband._navband
from overhead import planner_and_request

scenario, kind, way, n = Path(sys.argv[1]), sys.argv[2], sys.argv[3], int(sys.argv[4])
if way == "rust":
    navband._navband.bench_teb_cycles(scenario, n, kind)
else:
    # The cyclic collector's passes fall at points that vary from run to run; without it the
    # count is the calls' own.
    gc.disable()
    planner, req = planner_and_request(scenario, kind)
    start, goal = req.pop("start"), req.pop("goal")
    for _ in range(n):
        planner.plan(start, goal, **req).poses
