"""Speed-up of a Ray sweep with 2 workers against 1 on the same 40 seeded random runs, in the
same run, and `navband.batch` (rayon threads in one process) beside it; the rows are checked
equal to the batch's (every field but the measured cycle times).

    python crates/navband-py/bench/sweep_speedup.py [--runs 40] [--seed 1] [--json]
"""

import argparse
import json
import time

import ray

import navband
import navband.sweep


def strip(rows):
    return [{k: v for k, v in r.items() if k != "cycle_ms"} for r in rows]


def timed_sweep(cpus: int, runs: int, seed: int):
    ray.init(num_cpus=cpus, include_dashboard=False, log_to_driver=False, configure_logging=False)
    try:
        # Start the workers and import navband in them before the clock starts.
        navband.sweep.sweep(random=cpus, seed=seed + 1000, deadline_ms=1e7)
        t0 = time.perf_counter()
        rows = navband.sweep.sweep(random=runs, seed=seed, deadline_ms=1e7)
        return time.perf_counter() - t0, rows
    finally:
        ray.shutdown()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    t1, rows1 = timed_sweep(1, a.runs, a.seed)
    t2, rows2 = timed_sweep(2, a.runs, a.seed)
    out = {"runs": a.runs, "seed": a.seed, "ray_1_worker_s": t1, "ray_2_workers_s": t2, "ray_speedup": t1 / t2}
    for jobs in (1, 2):
        t0 = time.perf_counter()
        batch = navband.batch(random=a.runs, seed=a.seed, deadline_ms=1e7, jobs=jobs)
        out[f"batch_{jobs}_threads_s"] = time.perf_counter() - t0
    out["batch_speedup"] = out["batch_1_threads_s"] / out["batch_2_threads_s"]
    out["equal_to_batch"] = strip(rows1) == strip(batch) and strip(rows2) == strip(batch)
    if a.json:
        print(json.dumps(out))
        return
    print(
        f"{a.runs} runs (seed {a.seed}): Ray 1 worker {t1:.2f} s, 2 workers {t2:.2f} s -> {out['ray_speedup']:.2f}x; "
        f"navband.batch 1 thread {out['batch_1_threads_s']:.2f} s, 2 threads {out['batch_2_threads_s']:.2f} s -> "
        f"{out['batch_speedup']:.2f}x; rows equal to the batch's: {out['equal_to_batch']}"
    )


if __name__ == "__main__":
    main()
