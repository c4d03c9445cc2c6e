"""Batch sweeps on Ray: one closed-loop run per Ray task, gathered into one table.

A sweep runs scenario files, seeded random scenarios, or a parameter grid over either, as Ray
tasks, and returns the runs' metrics dicts in a fixed order — the dicts of ``navband batch``'s
runs.json, so that a sweep without a grid gives exactly the results of ``navband batch`` for the
same scenarios and seeds (every field but the measured ``cycle_ms``; use a ``deadline_ms`` that
cannot bind, e.g. 1000, so that a loaded worker does not cut a cycle short).

On one machine::

    import navband.sweep
    rows = navband.sweep.sweep(random=40, seed=1, deadline_ms=1e7, num_cpus=2)

On a cluster, start Ray there (``ray start --head`` on one node, ``ray start --address=HEAD:6379``
on the others) and pass ``address="auto"`` (on a node) or ``address="ray://HEAD:10001"`` (Ray
Client). Every worker needs ``navband`` installed; scenario files are sent as their text, so the
workers need no shared folder unless a scenario names a map file (then the map must be at the
same path on every worker).

From the shell::

    python -m navband.sweep --random 40 --seed 1 --deadline-ms 1e7 --num-cpus 2 --csv sweep.csv
    python -m navband.sweep scenarios/ --grid max_vel_x=0.3,0.4 --grid min_obstacle_dist=0.3,0.5 --json
"""

from __future__ import annotations

import argparse
import csv
import io
import itertools
import json
import os
import sys
import tempfile
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple, Union

import navband

Task = Tuple[str, Union[str, Dict[str, Any]], Dict[str, Any]]


def _tasks(
    scenarios: Union[None, str, os.PathLike, Sequence[Any]],
    random: Optional[int],
    seed: int,
    grid: Optional[Dict[str, Sequence[Any]]],
) -> List[Task]:
    """(name, scenario as TOML text or dict, parameter overrides) per run, in the sweep's order:
    scenarios outer, grid points inner (the grid's keys in the order given)."""
    specs: List[Tuple[str, Union[str, Dict[str, Any]]]] = []
    if random is not None and scenarios is not None:
        raise ValueError("give either scenarios (a folder or a list) or random=N, not both")
    if random is not None:
        if random < 0:
            raise ValueError(f"random: expected a number of runs >= 0, found {random}")
        specs = [(f"random-{seed}-{i}", navband.random_scenario(seed, i)) for i in range(random)]
    elif isinstance(scenarios, (str, os.PathLike)) and Path(scenarios).is_dir():
        for f in navband.scenario_files(scenarios):
            specs.append((str(f), _file_spec(Path(f))))
    elif isinstance(scenarios, (list, tuple)):
        for s in scenarios:
            if isinstance(s, dict):
                specs.append((str(s.get("name", "scenario")), s))
            elif isinstance(s, str) and "\n" in s:
                specs.append(("scenario", s))
            else:
                specs.append((str(s), _file_spec(Path(s))))
    else:
        raise ValueError("give either scenarios (a folder or a list of scenarios) or random=N")
    points = _grid_points(grid)
    return [(name, spec, point) for (name, spec) in specs for point in points]


def _file_spec(path: Path) -> str:
    """A scenario file as TOML text that runs the same anywhere (its map path made absolute)."""
    return navband.scenario_toml(path)


def _grid_points(grid: Optional[Dict[str, Sequence[Any]]]) -> List[Dict[str, Any]]:
    if not grid:
        return [{}]
    keys = list(grid)
    for k in keys:
        if isinstance(grid[k], (str, bytes)) or not isinstance(grid[k], Iterable):
            raise ValueError(f"grid: `{k}`: expected a list of values")
    return [dict(zip(keys, values)) for values in itertools.product(*(list(grid[k]) for k in keys))]


def _run_one(name: str, spec: Union[str, Dict[str, Any]], params: Dict[str, Any], deadline_ms: Optional[float]) -> Dict[str, Any]:
    """One run; a scenario that cannot run becomes a row with outcome "error" and the reason."""
    try:
        row = navband.run(spec, deadline_ms=deadline_ms, params=params or None, single_thread=True)
    except Exception as e:  # kept as a row: a sweep reports every failure with its scenario
        row = {"scenario": name, "outcome": "error", "reason": f"{type(e).__name__}: {e}"}
    if params:
        row["params"] = dict(params)
    return row


def sweep(
    scenarios: Union[None, str, os.PathLike, Sequence[Any]] = None,
    *,
    random: Optional[int] = None,
    seed: int = 1,
    grid: Optional[Dict[str, Sequence[Any]]] = None,
    deadline_ms: Optional[float] = None,
    address: Optional[str] = None,
    num_cpus: Optional[int] = None,
    out: Union[None, str, os.PathLike] = None,
    progress: Optional[bool] = None,
) -> List[Dict[str, Any]]:
    """Runs a sweep as Ray tasks (one run per task) and returns the rows in order.

    scenarios: a folder of scenario files (as ``navband batch DIR``) or a list of scenarios
    (paths, TOML text, dicts); or ``random`` seeded random scenarios from ``seed`` (as ``navband
    batch --random N --seed S``). ``grid`` maps teb parameter names to lists of values; every
    scenario runs at every point, and its rows carry the point under ``"params"``.
    ``deadline_ms`` overrides the compute deadline per cycle (ms). ``address`` and ``num_cpus``
    go to ``ray.init`` when Ray is not initialised yet. ``out`` writes the rows as CSV (``.csv``)
    or JSON (any other name), whole or not at all. ``progress`` prints a count to stderr
    (default: when stderr is a terminal).
    """
    import ray

    tasks = _tasks(scenarios, random, seed, grid)
    if not ray.is_initialized():
        ray.init(
            address=address,
            num_cpus=num_cpus,
            include_dashboard=False,
            log_to_driver=False,
            configure_logging=False,
        )
    remote = ray.remote(num_cpus=1)(_run_one)
    refs = [remote.remote(name, spec, params, deadline_ms) for (name, spec, params) in tasks]
    show = sys.stderr.isatty() if progress is None else progress
    pending = list(refs)
    done = 0
    while pending:
        ready, pending = ray.wait(pending, num_returns=min(len(pending), 8), timeout=None)
        done += len(ready)
        if show:
            print(f"\r{done}/{len(refs)} runs", end="", file=sys.stderr, flush=True)
    if show:
        print(file=sys.stderr)
    rows = ray.get(refs)
    if out is not None:
        write(rows, out)
    return rows


def _flat(row: Dict[str, Any], prefix: str = "") -> Dict[str, Any]:
    flat: Dict[str, Any] = {}
    for k, v in row.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            flat.update(_flat(v, key + "."))
        else:
            flat[key] = v
    return flat


def write(rows: List[Dict[str, Any]], path: Union[str, os.PathLike]) -> None:
    """Writes rows as CSV (nested keys joined with dots) when `path` ends in .csv, else as JSON;
    through a temporary file and a rename, so the file is written whole or not at all."""
    path = Path(path)
    if path.suffix.lower() == ".csv":
        flat = [_flat(r) for r in rows]
        columns: List[str] = []
        for r in flat:
            for k in r:
                if k not in columns:
                    columns.append(k)
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
        w.writeheader()
        for r in flat:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in columns})
        text = buf.getvalue()
    else:
        text = json.dumps(rows, indent=2) + "\n"
    directory = path.parent if str(path.parent) else Path(".")
    directory.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _parse_grid(items: Sequence[str]) -> Dict[str, List[Any]]:
    grid: Dict[str, List[Any]] = {}
    for item in items:
        if "=" not in item:
            raise SystemExit(f"--grid {item!r}: expected NAME=V1,V2,...")
        name, values = item.split("=", 1)
        grid[name.strip()] = [json.loads(v) if v.strip() not in ("",) else v for v in values.split(",")]
    return grid


def main(argv: Optional[Sequence[str]] = None) -> int:
    """`python -m navband.sweep`: the sweep from the shell; prints a summary (or the rows as JSON)."""
    ap = argparse.ArgumentParser(
        prog="python -m navband.sweep",
        description="Closed-loop runs as Ray tasks: a folder of scenarios or seeded random ones, over a parameter grid.",
    )
    ap.add_argument("scenarios", nargs="?", help="a folder of scenario files (instead of --random)")
    ap.add_argument("--random", type=int, help="number of seeded random scenarios")
    ap.add_argument("--seed", type=int, default=1, help="seed of the random scenarios (default 1)")
    ap.add_argument("--grid", action="append", default=[], metavar="NAME=V1,V2", help="a teb parameter and its values (repeatable)")
    ap.add_argument("--deadline-ms", type=float, help="compute deadline per cycle (ms)")
    ap.add_argument("--address", help="Ray cluster address (e.g. auto, ray://head:10001); default: a local Ray")
    ap.add_argument("--num-cpus", type=int, help="CPUs of the local Ray (default: all)")
    ap.add_argument("--csv", help="write the rows as CSV here")
    ap.add_argument("--json", action="store_true", help="print the rows as JSON")
    a = ap.parse_args(argv)
    try:
        grid = _parse_grid(a.grid)
    except json.JSONDecodeError as e:
        print(f"navband.sweep: --grid: expected numbers or JSON values: {e}", file=sys.stderr)
        return 2
    try:
        rows = sweep(
            a.scenarios,
            random=a.random,
            seed=a.seed,
            grid=grid or None,
            deadline_ms=a.deadline_ms,
            address=a.address,
            num_cpus=a.num_cpus,
            out=a.csv,
        )
    except (ValueError, TypeError, FileNotFoundError) as e:
        print(f"navband.sweep: {e}", file=sys.stderr)
        return 2
    if a.json:
        print(json.dumps(rows))
    else:
        ok = [r for r in rows if r.get("outcome") != "error"]
        errors = len(rows) - len(ok)
        s = navband.summarize(ok) if ok else {"runs": 0, "reached_goal": 0, "collisions": 0, "safe_stops": 0}
        print(
            f"{len(rows)} runs: {s['reached_goal']} reached the goal, {s['collisions']} collisions, "
            f"{s['safe_stops']} safe stops, {errors} errors"
        )
    return 0 if all(r.get("outcome") != "error" and not r.get("collision") for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
