"""The bindings' overhead on a warm TEB cycle in instructions (callgrind counts are repeatable on
a noisy machine, wall time is not): per warm cycle, (count of 101 cycles - count of 1) / 100,
inside Rust (`bench_teb_cycles`) and called from Python (`TebPlanner.plan(...).poses` in a loop),
on the same scenario and parameters.

    python crates/navband-py/bench/overhead_callgrind.py [--json]
"""

import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[2]
CASES = [("paper-static", "teb"), ("test-optim", "teb"), ("paper-all", "teb"), ("test-optim", "homotopy")]


def count(scenario: str, kind: str, way: str, n: int) -> int:
    with tempfile.TemporaryDirectory() as d:
        r = subprocess.run(
            [
                "valgrind",
                "--tool=callgrind",
                f"--callgrind-out-file={d}/cg.out",
                sys.executable,
                str(HERE / "cycle_driver.py"),
                str(REPO / "scenarios" / f"{scenario}.toml"),
                kind,
                way,
                str(n),
            ],
            capture_output=True,
            text=True,
            check=True,
            # numpy's idle OpenBLAS threads spin for a varying while (millions of instructions);
            # hash randomisation moves dict probes: both out, the count repeats to 0.1%.
            env={**os.environ, "OPENBLAS_NUM_THREADS": "1", "PYTHONHASHSEED": "0"},
        )
    m = re.search(r"Collected : (\d+)", r.stderr)
    if not m:
        raise SystemExit(f"no callgrind count in:\n{r.stderr[-2000:]}")
    return int(m.group(1))


def main():
    rows = []
    for scenario, kind in CASES:
        per = {}
        for way in ("rust", "python"):
            per[way] = (count(scenario, kind, way, 101) - count(scenario, kind, way, 1)) / 100
        rows.append(
            {
                "scenario": scenario,
                "planner": kind,
                "rust_instructions": per["rust"],
                "python_instructions": per["python"],
                "overhead": per["python"] / per["rust"] - 1.0,
            }
        )
        print(f"{scenario} {kind}: {per['rust']:.0f} vs {per['python']:.0f}", file=sys.stderr)
    if "--json" in sys.argv:
        print(json.dumps(rows))
        return
    print("| warm cycle | inside Rust (instructions) | called from Python, .poses read | overhead |")
    print("| --- | --- | --- | --- |")
    for r in rows:
        print(
            f"| {r['scenario']} ({r['planner']}) | {r['rust_instructions'] / 1e6:.3f} M | "
            f"{r['python_instructions'] / 1e6:.3f} M | {100 * r['overhead']:+.2f}% |"
        )


if __name__ == "__main__":
    main()
