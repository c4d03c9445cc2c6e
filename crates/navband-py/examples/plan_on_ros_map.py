"""Plan on a ROS map and draw it: the costmap, the global path, and a Timed Elastic Band that
passes a walking person — the Python version of `cargo run --example plan_on_ros_map`.

    python crates/navband-py/examples/plan_on_ros_map.py [MAP.yaml] [--out plan.png]

Without a map argument it uses Nav2's TurtleBot3 sandbox from ../shared/data/maps, or a
generated room when that folder is absent.
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import navband  # noqa: E402

REPO = Path(__file__).resolve().parents[3]
SANDBOX = REPO.parent / "shared" / "data" / "maps" / "tb3_sandbox.yaml"


def room() -> navband.Map:
    occ = np.zeros((80, 120), dtype=np.int8)
    occ[[0, -1], :] = 100
    occ[:, [0, -1]] = 100
    occ[20:60, 55:65] = 100
    return navband.Map.from_array(occ, 0.05, origin=(-3.0, -2.0, 0.0))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("map", nargs="?", type=Path)
    ap.add_argument("--out", type=Path, default=Path("plan.png"))
    a = ap.parse_args()
    if a.map:
        m = navband.Map.load(a.map)
    elif SANDBOX.exists():
        m = navband.Map.load(SANDBOX)
    else:
        m = room()
    # A TurtleBot3-sized robot: the sandbox's pillar gaps (0.75 m) admit 2 x (0.15 + 0.1) m.
    cm = navband.Costmap(m, robot_radius=0.15, inflation_radius=0.35, cost_scaling_factor=5.0)
    free = np.argwhere(cm.costs == 0)  # (row = y, col = x) cells with no cost
    res, (ox, oy, _) = cm.resolution, cm.origin
    cells = free[np.argsort(free[:, 1])]
    start_cell, goal_cell = cells[len(cells) // 20], cells[-len(cells) // 20]
    start = (ox + (start_cell[1] + 0.5) * res, oy + (start_cell[0] + 0.5) * res, 0.0)
    goal = (ox + (goal_cell[1] + 0.5) * res, oy + (goal_cell[0] + 0.5) * res, 0.0)
    plan = navband.GlobalPlanner().plan(cm, start, goal)
    print(f"global path: {len(plan)} poses, {plan.length_m:.2f} m, {plan.plan_ms:.1f} ms")

    # A person walks across the path beyond its middle, from a free spot to one side; the band
    # starts along the global path.
    field = cm.distance_field()
    k = len(plan) * 2 // 3
    at, heading = plan.path[k, :2], plan.path[k, 2]
    side = np.array([-np.sin(heading), np.cos(heading)])
    spots = [at + s * d * side for d in (1.4, 1.2, 1.0, 0.8) for s in (-1.0, 1.0)]
    spot = max(spots, key=lambda p: field.distance([p])[0])
    person = navband.Obstacle(spot, radius=0.2, velocity=0.2 * (at - spot) / np.linalg.norm(at - spot))
    teb = navband.HomotopyPlanner(footprint=0.15, min_obstacle_dist=0.1, max_vel_x=0.26)
    band = teb.plan(
        plan.path[0],
        plan.path[-1],
        obstacles=[person],
        distance_field=field,
        initial_path=plan.path[:, :2],
        cycles=20,
    )
    print(
        f"band: {band.status}{' (' + band.reason + ')' if band.reason else ''}, {len(band)} poses, "
        f"{band.duration_s:.2f} s, {band.classes} classes, "
        f"clearance to the person {band.figures['min_predicted_clearance_m']:.2f} m"
    )

    h, w = cm.costs.shape
    extent = (ox, ox + w * res, oy, oy + h * res)
    known = np.argwhere(cm.costs < 255)
    (r0, c0), (r1, c1) = known.min(axis=0), known.max(axis=0)
    fig, ax = plt.subplots(figsize=(8, 7))
    shown = np.where(cm.costs == 255, 128, cm.costs)  # unknown space mid-grey
    ax.imshow(shown, origin="lower", extent=extent, cmap="Greys", vmin=0, vmax=255)
    ax.set_xlim(ox + c0 * res - 0.2, ox + (c1 + 1) * res + 0.2)
    ax.set_ylim(oy + r0 * res - 0.2, oy + (r1 + 1) * res + 0.2)
    ax.set_aspect("equal")
    ax.plot(plan.path[:, 0], plan.path[:, 1], "-", color="#1f78b4", lw=1.5, label="global path")
    for c in band.candidates:
        if c["id"] != band.candidates[band.selected]["id"]:
            ax.plot(c["poses"][:, 0], c["poses"][:, 1], "--", color="#999999", lw=1, label="other classes")
    sc = ax.scatter(band.poses[:, 0], band.poses[:, 1], c=band.times, cmap="viridis", s=12, label="band (colour: time)")
    trail = person.at(band.times)
    ax.plot(trail[:, 0], trail[:, 1], ":", color="#e31a1c", label="person, predicted")
    ax.add_patch(plt.Circle(person.position, 0.2, color="#e31a1c", alpha=0.6))
    ax.plot(*start[:2], "o", color="green", label="start")
    ax.plot(*goal[:2], "*", color="green", ms=12, label="goal")
    handles, labels = ax.get_legend_handles_labels()
    uniq = dict(zip(labels, handles))
    ax.legend(uniq.values(), uniq.keys(), loc="upper right", fontsize=8)
    fig.colorbar(sc, ax=ax, label="time along the band (s)", shrink=0.7)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"navband on {a.map.name if a.map else 'the TurtleBot3 sandbox' if SANDBOX.exists() else 'a room'}")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
