"""What the bindings add to a warm TEB cycle: the same scenario planned in Rust (timed inside
the library, `navband.bench_teb_cycles`) and from Python (`TebPlanner.plan`, timed around the
call), alternated in the same process, median of the warm cycles 2..N of each round, best round.

    python crates/navband-py/bench/overhead.py [--cycles 201] [--rounds 7] [--json]
"""

import argparse
import json
import statistics
import sys
import time
import tomllib
from pathlib import Path

import navband
import navband._navband

REPO = Path(__file__).resolve().parents[3]


def planner_and_request(path: Path, kind: str):
    sc = tomllib.loads(path.read_text())
    vehicle = sc.get("vehicle", {})
    cls = navband.TebPlanner if kind == "teb" else navband.HomotopyPlanner
    planner = cls(kinematics=vehicle.get("kinematics"), footprint=vehicle.get("footprint"), **sc.get("planner", {}))
    obstacles = []
    for o in sc.get("obstacles", []):
        shape = o.get("shape", {"type": "point"})
        kw = {"radius": shape["radius"]} if shape["type"] == "circle" else {}
        obstacles.append(navband.Obstacle(o["position"], velocity=o.get("velocity"), acceleration=o.get("acceleration"), **kw))
    request = dict(
        start=sc["start"],
        goal=sc["goal"],
        obstacles=obstacles,
        via=sc.get("via_points") or None,
        start_vel=tuple(sc.get("start_velocity", (0.0, 0.0))),
    )
    return planner, request


def python_cycles(path: Path, kind: str, cycles: int, read_poses: bool):
    planner, req = planner_and_request(path, kind)
    ms = []
    start, goal = req.pop("start"), req.pop("goal")
    for _ in range(cycles):
        t0 = time.perf_counter()
        band = planner.plan(start, goal, **req)
        if read_poses:
            band.poses
        ms.append((time.perf_counter() - t0) * 1e3)
    return ms


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cycles", type=int, default=201)
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    rows = []
    for name, kind in [("paper-static", "teb"), ("test-optim", "teb"), ("paper-all", "teb"), ("test-optim", "homotopy")]:
        path = REPO / "scenarios" / f"{name}.toml"
        best = {"rust": float("inf"), "python": float("inf"), "python_poses": float("inf")}
        for _ in range(a.rounds):
            runs = {
                "rust": navband._navband.bench_teb_cycles(path, a.cycles, kind),
                "python": python_cycles(path, kind, a.cycles, False),
                "python_poses": python_cycles(path, kind, a.cycles, True),
            }
            for k, ms in runs.items():
                best[k] = min(best[k], statistics.median(ms[1:]))
        rows.append(
            {
                "scenario": name,
                "planner": kind,
                "rust_us": best["rust"] * 1e3,
                "python_us": best["python"] * 1e3,
                "python_with_poses_us": best["python_poses"] * 1e3,
                "overhead": best["python"] / best["rust"] - 1.0,
                "overhead_with_poses": best["python_poses"] / best["rust"] - 1.0,
            }
        )
    if a.json:
        print(json.dumps(rows))
        return
    print("| scenario | planner | Rust warm cycle (us) | from Python (us) | overhead | with .poses read (us) | overhead |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        print(
            f"| {r['scenario']} | {r['planner']} | {r['rust_us']:.1f} | {r['python_us']:.1f} | {100 * r['overhead']:+.1f}% "
            f"| {r['python_with_poses_us']:.1f} | {100 * r['overhead_with_poses']:+.1f}% |"
        )


if __name__ == "__main__":
    sys.exit(main())
