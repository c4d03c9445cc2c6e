"""navband: motion planning among moving obstacles, from Python.

The potential-field global planner (ROS global_planner's parameters), the Timed Elastic Band and
the homotopy-class planner (teb_local_planner's parameters), the Kalman multi-object tracker, the
Navigator controller and the closed-loop simulator of the Rust library ``navband``, with numpy
arrays in and out. Every behaviour is the Rust library's; every planning call releases the GIL.

Units are SI throughout: metres, seconds, radians.
"""

from ._navband import (
    Band,
    Command,
    Costmap,
    DistanceField,
    GlobalPlan,
    GlobalPlanner,
    HomotopyPlanner,
    Map,
    NavbandError,
    Navigator,
    Obstacle,
    PlanningError,
    TebPlanner,
    Track,
    Tracker,
    __version__,
    batch,
    crowd,
    load_teb_yaml,
    predict,
    predict_benchmark,
    random_scenario,
    run,
    scenario_files,
    scenario_toml,
    set_limit,
    limits,
    summarize,
    teb_defaults,
)

__all__ = [
    "Band",
    "Command",
    "Costmap",
    "DistanceField",
    "GlobalPlan",
    "GlobalPlanner",
    "HomotopyPlanner",
    "Map",
    "NavbandError",
    "Navigator",
    "Obstacle",
    "PlanningError",
    "TebPlanner",
    "Track",
    "Tracker",
    "__version__",
    "batch",
    "crowd",
    "load_teb_yaml",
    "predict",
    "predict_benchmark",
    "random_scenario",
    "run",
    "scenario_files",
    "scenario_toml",
    "set_limit",
    "limits",
    "summarize",
    "teb_defaults",
]
