# Type stubs of navband's native module. Units: m, s, rad. Arrays are float64 unless noted.
from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathArg = Union[str, "PathLike[str]"]
Pose = Union[Tuple[float, float], Tuple[float, float, float], Sequence[float], npt.NDArray[np.float64]]
Points = Union[Sequence[Sequence[float]], npt.NDArray[np.float64]]
# A list of Obstacle, or an (N, 3 | 5 | 7) array: x, y, radius[, vx, vy[, ax, ay]].
Obstacles = Union[Sequence["Obstacle"], npt.NDArray[np.float64], Sequence[Sequence[float]], None]
ScenarioArg = Union[PathArg, str, Dict[str, Any]]

class NavbandError(Exception):
    """Base class of navband's own errors."""

class PlanningError(NavbandError):
    """A plan that could not be made."""

    status: str  # start_blocked, goal_blocked, no_path, traceback_failed

class Map:
    """An occupancy grid (-1 unknown, 0 free .. 100 occupied), occupancy[y, x], row 0 at the origin."""

    @staticmethod
    def load(path: PathArg) -> "Map": ...
    @staticmethod
    def from_array(occupancy: npt.ArrayLike, resolution: float, origin: Optional[Pose] = None) -> "Map": ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def resolution(self) -> float: ...
    @property
    def origin(self) -> Tuple[float, float, float]: ...
    @property
    def is_movingai(self) -> bool: ...
    @property
    def occupancy(self) -> npt.NDArray[np.int8]:
        """(H, W) int8, read-only."""

class Costmap:
    """costmap_2d costs (0 free, 253 inscribed, 254 lethal, 255 unknown) with inflation."""

    def __init__(
        self,
        map: Map,
        *,
        robot_radius: float = ...,
        inflation_radius: float = ...,
        cost_scaling_factor: float = ...,
        lethal_cost_threshold: int = ...,
        track_unknown_space: bool = ...,
        trinary_costmap: bool = ...,
    ) -> None: ...
    @property
    def costs(self) -> npt.NDArray[np.uint8]:
        """(H, W) uint8, read-only."""
    @property
    def resolution(self) -> float: ...
    @property
    def origin(self) -> Tuple[float, float, float]: ...
    def distance_field(self, unknown_is_wall: bool = True) -> "DistanceField": ...

class DistanceField:
    """Signed distance to the walls (m)."""

    def distance(self, points: Points) -> npt.NDArray[np.float64]:
        """(N, 2) points -> (N,) distances."""

class GlobalPlan:
    status: str
    message: Optional[str]
    length_m: float
    expanded_cells: int
    plan_ms: float
    goal_used: Optional[Tuple[float, float, float]]
    path: npt.NDArray[np.float64]  # (N, 3) x, y, yaw
    @property
    def smoothness(self) -> Optional[Dict[str, float]]: ...
    def __len__(self) -> int: ...

class GlobalPlanner:
    """ROS global_planner's parameters as keyword arguments."""

    def __init__(self, *, params_file: Optional[PathArg] = None, **params: Any) -> None: ...
    def plan(self, costmap: Costmap, start: Pose, goal: Pose, *, octile: bool = False, check: bool = True) -> GlobalPlan: ...
    @property
    def potential(self) -> npt.NDArray[np.float32]:
        """(H, W) float32 potential of the last plan."""

class Obstacle:
    def __init__(
        self,
        position: Pose,
        *,
        radius: Optional[float] = None,
        polygon: Optional[Points] = None,
        segment: Optional[Points] = None,
        velocity: Optional[Pose] = None,
        acceleration: Optional[Pose] = None,
    ) -> None: ...
    @staticmethod
    def from_samples(
        times: Sequence[float], positions: Points, *, radius: Optional[float] = None, polygon: Optional[Points] = None
    ) -> "Obstacle": ...
    @property
    def position(self) -> Tuple[float, float]: ...
    @property
    def is_dynamic(self) -> bool: ...
    @property
    def shape(self) -> Dict[str, Any]: ...
    @property
    def motion(self) -> Optional[Dict[str, Any]]: ...
    def at(self, times: Sequence[float]) -> npt.NDArray[np.float64]:
        """(N, 2) predicted positions."""

class Band:
    @property
    def poses(self) -> npt.NDArray[np.float64]:
        """(N, 3) x, y, yaw."""
    @property
    def dt(self) -> npt.NDArray[np.float64]:
        """(N-1,) time intervals (s)."""
    @property
    def times(self) -> npt.NDArray[np.float64]:
        """(N,) time of each pose (s)."""
    @property
    def trajectory(self) -> npt.NDArray[np.float64]:
        """(N, 4) rows as `navband optimize --json` prints them."""
    @property
    def status(self) -> str: ...
    @property
    def reason(self) -> Optional[str]: ...
    @property
    def infeasibility(self) -> Optional[Dict[str, Any]]: ...
    @property
    def duration_s(self) -> float: ...
    @property
    def figures(self) -> Dict[str, float]: ...
    @property
    def classes(self) -> int: ...
    @property
    def selected(self) -> int: ...
    @property
    def candidates(self) -> List[Dict[str, Any]]: ...
    def command(self) -> Tuple[float, float, Optional[float]]: ...
    def __len__(self) -> int: ...

class _LocalPlanner:
    def __init__(
        self,
        *,
        kinematics: Union[None, str, Dict[str, Any]] = None,
        footprint: Union[None, float, Dict[str, Any]] = None,
        params_file: Optional[PathArg] = None,
        **params: Any,
    ) -> None: ...
    def plan(
        self,
        start: Pose,
        goal: Pose,
        *,
        obstacles: Obstacles = None,
        via: Optional[Points] = None,
        distance_field: Union[DistanceField, Costmap, None] = None,
        start_vel: Tuple[float, float] = (0.0, 0.0),
        initial_path: Optional[Points] = None,
        now: float = 0.0,
        cycles: int = 1,
    ) -> Band: ...
    def reset(self) -> None: ...
    @property
    def params(self) -> Dict[str, Any]: ...

class TebPlanner(_LocalPlanner):
    """One Timed Elastic Band (teb_local_planner's parameters)."""

class HomotopyPlanner(_LocalPlanner):
    """Bands in several homotopy classes, the cheapest selected."""

class Track:
    @property
    def id(self) -> int: ...
    @property
    def position(self) -> Tuple[float, float]: ...
    @property
    def velocity(self) -> Tuple[float, float]: ...
    @property
    def acceleration(self) -> Tuple[float, float]: ...
    @property
    def covariance(self) -> npt.NDArray[np.float64]:
        """(2, 3, 3): the x and y filters' covariances."""
    @property
    def radius(self) -> float: ...
    @property
    def confirmed(self) -> bool: ...
    @property
    def moving(self) -> bool: ...
    @property
    def age(self) -> int: ...
    @property
    def misses(self) -> int: ...
    def predict(self, times: Sequence[float]) -> npt.NDArray[np.float64]: ...
    def obstacle(self) -> Obstacle: ...

class Tracker:
    def __init__(self, **params: Any) -> None: ...
    def update(self, t: float, detections: Points) -> List[Track]: ...
    @property
    def tracks(self) -> List[Track]: ...
    def obstacles(self) -> List[Obstacle]: ...

class Command:
    v: float
    omega: float
    steering: Optional[float]
    mode: str  # follow, evade, escape, align, safe_stop, reached
    class_id: Optional[int]
    reason: Optional[str]
    is_final: bool
    @property
    def mode_info(self) -> Dict[str, Any]: ...

class Navigator:
    def __init__(
        self,
        *,
        kinematics: Union[None, str, Dict[str, Any]] = None,
        footprint: Union[None, float, Dict[str, Any]] = None,
        costmap: Optional[Costmap] = None,
        nav: Optional[Dict[str, Any]] = None,
        params_file: Optional[PathArg] = None,
        **params: Any,
    ) -> None: ...
    def set_goal(self, goal: Pose) -> None: ...
    def plan_route(self, start: Pose, t: float) -> None: ...
    def update(self, t: float, odom: Sequence[float], obstacles: Obstacles = None) -> Command: ...
    def set_speed_limit(self, limit: Optional[float]) -> None: ...
    def cancel(self) -> None: ...
    def goal_reached(self, odom: Sequence[float]) -> bool: ...
    @property
    def stats(self) -> Dict[str, int]: ...
    @property
    def route(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def last_band(self) -> Optional[Band]: ...

def load_teb_yaml(path: PathArg) -> Dict[str, Any]: ...
def teb_defaults() -> Dict[str, Any]: ...
def run(
    scenario: ScenarioArg,
    *,
    deadline_ms: Optional[float] = None,
    params: Optional[Dict[str, Any]] = None,
    out: Optional[PathArg] = None,
    single_thread: bool = False,
) -> Dict[str, Any]: ...
def batch(
    scenarios: Union[None, PathArg, Sequence[ScenarioArg]] = None,
    *,
    random: Optional[int] = None,
    seed: int = 1,
    generator: str = "mixed",
    perception: Optional[str] = None,
    jobs: int = 0,
    deadline_ms: Optional[float] = None,
    params: Optional[Dict[str, Any]] = None,
    out: Optional[PathArg] = None,
    keep_all: bool = False,
) -> List[Dict[str, Any]]: ...
def summarize(runs: Sequence[Dict[str, Any]]) -> Dict[str, Any]: ...
def random_scenario(seed: int, index: int, generator: str = "mixed") -> str: ...
def crowd(
    file: PathArg,
    *,
    pairs: int = 20,
    seed: int = 1,
    variants: Optional[Sequence[str]] = None,
    jobs: int = 0,
    deadline_ms: float = 1000.0,
    replays: int = 2,
    social_force: bool = False,
    out: PathArg = "navband-out/crowd",
) -> Dict[str, Any]: ...
def predict(
    history: Points, model: str = "acv", period_s: float = 0.4, steps: int = 12
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def predict_benchmark(
    files: Sequence[PathArg], protocol: str = "schoeller", models: Optional[Sequence[str]] = None
) -> Dict[str, Any]: ...
def scenario_files(dir: PathArg) -> List[str]: ...
def scenario_toml(path: PathArg) -> str: ...
def set_limit(name: str, value: Union[int, str]) -> None: ...
def limits() -> Dict[str, int]: ...
def bench_teb_cycles(scenario: PathArg, cycles: int, planner: str = "teb") -> List[float]: ...
