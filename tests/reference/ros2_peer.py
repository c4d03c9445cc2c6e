"""The other side of navband-ros2's wire test: Eclipse Cyclone DDS (PyPI `cyclonedds`) with the
ROS 2 message types written as its IDL dataclasses under ROS 2's naming rules (topic `rt/cmd_vel`,
type `geometry_msgs::msg::dds_::Twist_`).

It plays the robot and its world for a navband scenario file (TOML): publishes the map (transient
local, as map_server does), odometry of a unicycle that integrates the /cmd_vel it receives,
the scenario's obstacles moving by their declared motion as costmap_converter_msgs/ObstacleArrayMsg
with velocities, and the goal; it checks the clearance to every obstacle each simulation step,
counts /plan, /local_plan and status messages, and measures the round trip from an odometry
message out to the command that answers it (TwistStamped carries the odometry's stamp).
Several legs (the robot put back at the start, the obstacles' clock reset) gather enough cycles.
Prints one JSON object. Discovery on 127.0.0.1 only: no multicast, the peer list is loopback.
"""

import argparse
import collections
import json
import math
import os
import statistics
import sys
import time
import tomllib
from dataclasses import dataclass, field

LOOPBACK = """<CycloneDDS><Domain Id="any"><General><Interfaces>
<NetworkInterface address="127.0.0.1"/></Interfaces><AllowMulticast>false</AllowMulticast></General>
<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
<Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>"""
os.environ["CYCLONEDDS_URI"] = LOOPBACK

from cyclonedds.core import Listener, Policy, Qos  # noqa: E402
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.idl import IdlStruct  # noqa: E402
from cyclonedds.idl.types import array, float32, float64, int8, int32, int64, sequence, uint32  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402
from cyclonedds.util import duration  # noqa: E402


def ros(pkg, name):
    return f"{pkg}::msg::dds_::{name}_"


@dataclass
class Time(IdlStruct, typename=ros("builtin_interfaces", "Time")):
    sec: int32 = 0
    nanosec: uint32 = 0


@dataclass
class Header(IdlStruct, typename=ros("std_msgs", "Header")):
    stamp: Time = field(default_factory=Time)
    frame_id: str = ""


@dataclass
class SpeedLimit(IdlStruct, typename=ros("nav2_msgs", "SpeedLimit")):
    header: Header = field(default_factory=Header)
    percentage: bool = False
    speed_limit: float64 = 0.0


@dataclass
class StringMsg(IdlStruct, typename=ros("std_msgs", "String")):
    data: str = ""


@dataclass
class Vector3(IdlStruct, typename=ros("geometry_msgs", "Vector3")):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@dataclass
class Point(IdlStruct, typename=ros("geometry_msgs", "Point")):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@dataclass
class Point32(IdlStruct, typename=ros("geometry_msgs", "Point32")):
    x: float32 = 0.0
    y: float32 = 0.0
    z: float32 = 0.0


@dataclass
class Quaternion(IdlStruct, typename=ros("geometry_msgs", "Quaternion")):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0
    w: float64 = 1.0


@dataclass
class Pose(IdlStruct, typename=ros("geometry_msgs", "Pose")):
    position: Point = field(default_factory=Point)
    orientation: Quaternion = field(default_factory=Quaternion)


@dataclass
class PoseStamped(IdlStruct, typename=ros("geometry_msgs", "PoseStamped")):
    header: Header = field(default_factory=Header)
    pose: Pose = field(default_factory=Pose)


@dataclass
class Twist(IdlStruct, typename=ros("geometry_msgs", "Twist")):
    linear: Vector3 = field(default_factory=Vector3)
    angular: Vector3 = field(default_factory=Vector3)


@dataclass
class TwistStamped(IdlStruct, typename=ros("geometry_msgs", "TwistStamped")):
    header: Header = field(default_factory=Header)
    twist: Twist = field(default_factory=Twist)


@dataclass
class PoseWithCovariance(IdlStruct, typename=ros("geometry_msgs", "PoseWithCovariance")):
    pose: Pose = field(default_factory=Pose)
    covariance: array[float64, 36] = field(default_factory=lambda: [0.0] * 36)


@dataclass
class TwistWithCovariance(IdlStruct, typename=ros("geometry_msgs", "TwistWithCovariance")):
    twist: Twist = field(default_factory=Twist)
    covariance: array[float64, 36] = field(default_factory=lambda: [0.0] * 36)


@dataclass
class Odometry(IdlStruct, typename=ros("nav_msgs", "Odometry")):
    header: Header = field(default_factory=Header)
    child_frame_id: str = ""
    pose: PoseWithCovariance = field(default_factory=PoseWithCovariance)
    twist: TwistWithCovariance = field(default_factory=TwistWithCovariance)


@dataclass
class MapMetaData(IdlStruct, typename=ros("nav_msgs", "MapMetaData")):
    map_load_time: Time = field(default_factory=Time)
    resolution: float32 = 0.05
    width: uint32 = 0
    height: uint32 = 0
    origin: Pose = field(default_factory=Pose)


@dataclass
class OccupancyGrid(IdlStruct, typename=ros("nav_msgs", "OccupancyGrid")):
    header: Header = field(default_factory=Header)
    info: MapMetaData = field(default_factory=MapMetaData)
    data: sequence[int8] = field(default_factory=list)


@dataclass
class Path(IdlStruct, typename=ros("nav_msgs", "Path")):
    header: Header = field(default_factory=Header)
    poses: sequence[PoseStamped] = field(default_factory=list)


@dataclass
class LaserScan(IdlStruct, typename=ros("sensor_msgs", "LaserScan")):
    header: Header = field(default_factory=Header)
    angle_min: float32 = 0.0
    angle_max: float32 = 0.0
    angle_increment: float32 = 0.0
    time_increment: float32 = 0.0
    scan_time: float32 = 0.0
    range_min: float32 = 0.0
    range_max: float32 = 0.0
    ranges: sequence[float32] = field(default_factory=list)
    intensities: sequence[float32] = field(default_factory=list)


@dataclass
class Polygon(IdlStruct, typename=ros("geometry_msgs", "Polygon")):
    points: sequence[Point32] = field(default_factory=list)


@dataclass
class ObstacleMsg(IdlStruct, typename=ros("costmap_converter_msgs", "ObstacleMsg")):
    header: Header = field(default_factory=Header)
    polygon: Polygon = field(default_factory=Polygon)
    radius: float64 = 0.0
    id: int64 = 0
    orientation: Quaternion = field(default_factory=Quaternion)
    velocities: TwistWithCovariance = field(default_factory=TwistWithCovariance)


@dataclass
class ObstacleArrayMsg(IdlStruct, typename=ros("costmap_converter_msgs", "ObstacleArrayMsg")):
    header: Header = field(default_factory=Header)
    obstacles: sequence[ObstacleMsg] = field(default_factory=list)


def qos_reliable():
    return Qos(Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.Durability.Volatile,
               Policy.History.KeepLast(10))


def qos_latched():
    """As map_server publishes the map: reliable, transient local, the last one kept."""
    return Qos(Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.Durability.TransientLocal,
               Policy.History.KeepLast(1))


def stamp(t):
    sec = math.floor(t)
    return Time(sec=int(sec), nanosec=min(int(round((t - sec) * 1e9)), 999_999_999))


def yaw_quaternion(yaw):
    return Quaternion(x=0.0, y=0.0, z=math.sin(0.5 * yaw), w=math.cos(0.5 * yaw))


class Obstacle:
    """A scenario obstacle: a point or circle moving at constant velocity or acceleration."""

    def __init__(self, spec):
        shape = spec.get("shape", {"type": "point"})
        kind = shape.get("type", "point")
        if kind not in ("point", "circle"):
            raise SystemExit(f"obstacle shape {kind}: the peer moves points and circles only")
        self.radius = float(shape.get("radius", 0.0))
        self.p = [float(v) for v in spec["position"]]
        self.v = [float(v) for v in spec.get("velocity", [0.0, 0.0])]
        self.a = [float(v) for v in spec.get("acceleration", [0.0, 0.0])]

    def at(self, t):
        return [self.p[i] + self.v[i] * t + 0.5 * self.a[i] * t * t for i in range(2)]

    def velocity(self, t):
        return [self.v[i] + self.a[i] * t for i in range(2)]


def scan(x, y, th, circles, rays=360, max_range=10.0):
    """A 360° scan from (x, y, th) of `circles` [(cx, cy, r)]: the nearest hit of each ray."""
    inc = 2.0 * math.pi / rays
    ranges = []
    for k in range(rays):
        a = th - math.pi + k * inc
        dx, dy = math.cos(a), math.sin(a)
        best = math.inf
        for cx, cy, r in circles:
            fx, fy = x - cx, y - cy
            b = fx * dx + fy * dy
            c = fx * fx + fy * fy - r * r
            disc = b * b - c
            if disc >= 0.0:
                t = -b - math.sqrt(disc)
                if 0.0 < t < best:
                    best = t
        ranges.append(best if best <= max_range else math.inf)
    return LaserScan(header=Header(stamp=stamp(time.time()), frame_id="base_link"), angle_min=-math.pi,
                     angle_max=math.pi - inc, angle_increment=inc, scan_time=0.1, range_min=0.05,
                     range_max=max_range, ranges=ranges)


def free_map(points, margin=3.0, res=0.05):
    x0 = min(p[0] for p in points) - margin
    y0 = min(p[1] for p in points) - margin
    x1 = max(p[0] for p in points) + margin
    y1 = max(p[1] for p in points) + margin
    w, h = int(math.ceil((x1 - x0) / res)), int(math.ceil((y1 - y0) / res))
    info = MapMetaData(resolution=res, width=w, height=h, origin=Pose(position=Point(x=x0, y=y0)))
    return OccupancyGrid(header=Header(frame_id="map"), info=info, data=[0] * (w * h))


@dataclass
class ShortOdometry(IdlStruct, typename=ros("nav_msgs", "Odometry")):
    """An Odometry cut short after its header: what a broken publisher sends."""
    header: Header = field(default_factory=Header)


def hostile(args, dp, reliable, latched):
    """Sends the node what it must refuse, one after another, and reports each status."""
    w_map = DataWriter(dp, Topic(dp, "rt/map", OccupancyGrid), qos=latched)
    w_odom = DataWriter(dp, Topic(dp, "rt/odom", Odometry), qos=reliable)
    w_obst = DataWriter(dp, Topic(dp, "rt/obstacles", ObstacleArrayMsg), qos=reliable)
    w_goal = DataWriter(dp, Topic(dp, "rt/goal_pose", PoseStamped), qos=reliable)
    w_speed = DataWriter(dp, Topic(dp, "rt/speed_limit", SpeedLimit), qos=reliable)
    r_status = DataReader(dp, Topic(dp, "rt/navband/status", StringMsg), qos=reliable)
    r_cmd = DataReader(dp, Topic(dp, "rt/cmd_vel", TwistStamped), qos=reliable)
    dp_short = DomainParticipant(args.domain)
    w_short = DataWriter(dp_short, Topic(dp_short, "rt/odom", ShortOdometry), qos=reliable)

    def latest(wait=0.6):
        t_end = time.monotonic() + wait
        last = None
        while time.monotonic() < t_end:
            for s in r_status.take(N=100):
                last = json.loads(s.data)
            r_cmd.take(N=100)
            time.sleep(0.01)
        return last

    t_start = time.monotonic()
    while latest(0.1) is None:
        if time.monotonic() - t_start > args.discovery_timeout:
            return {"error": "no status from navband-ros2 within the discovery timeout"}
    bad_map = free_map([[0, 0], [4, 4]])
    bad_map.data = bad_map.data[:-7]
    steps = {}
    w_map.write(bad_map)
    steps["map_short_data"] = latest()
    w_map.write(free_map([[0, 0], [4, 4]]))
    steps["map_good"] = latest()
    w_speed.write(SpeedLimit(percentage=True, speed_limit=150.0))
    steps["speed_limit_bad"] = latest()
    w_speed.write(SpeedLimit(percentage=False, speed_limit=0.1))
    steps["speed_limit_good"] = latest()

    def odom(x, frame="odom"):
        return Odometry(header=Header(stamp=stamp(time.time()), frame_id=frame), child_frame_id="base_link",
                        pose=PoseWithCovariance(pose=Pose(position=Point(x=x, y=1.0))))

    w_odom.write(odom(float("nan")))
    steps["odom_nan"] = latest()
    w_odom.write(odom(1.0, frame="camera"))
    steps["odom_unknown_frame"] = latest()
    for _ in range(5):
        w_short.write(ShortOdometry(header=Header(stamp=stamp(time.time()), frame_id="odom")))
    steps["odom_truncated"] = latest()
    w_odom.write(odom(1.0))
    w_goal.write(PoseStamped(header=Header(frame_id="map"), pose=Pose(position=Point(x=50.0, y=1.0))))
    steps["goal_off_map"] = latest()
    nan_obstacle = ObstacleMsg(header=Header(frame_id="map"), polygon=Polygon(points=[Point32(x=float("nan"), y=0.0)]))
    w_obst.write(ObstacleArrayMsg(header=Header(frame_id="map"), obstacles=[nan_obstacle]))
    steps["obstacle_nan"] = latest()
    w_goal.write(PoseStamped(header=Header(frame_id="map"), pose=Pose(position=Point(x=3.0, y=1.0))))
    steps["goal_good_odometry_stale"] = latest(1.0)
    return {"steps": steps}


def percentile(xs, q):
    s = sorted(xs)
    return s[min(len(s) - 1, int(math.ceil(q * len(s))) - 1)] if s else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("--domain", type=int, default=0)
    ap.add_argument("--odom-rate", type=float, default=20.0)
    ap.add_argument("--obstacle-rate", type=float, default=10.0)
    ap.add_argument("--step", type=float, default=0.01, help="unicycle integration step (s)")
    ap.add_argument("--leg-timeout", type=float, default=60.0)
    ap.add_argument("--min-cycles", type=int, default=0, help="legs until this many answered odometry messages")
    ap.add_argument("--max-legs", type=int, default=10)
    ap.add_argument("--discovery-timeout", type=float, default=30.0)
    ap.add_argument("--goal-tolerance", type=float, default=0.2)
    ap.add_argument("--hostile", action="store_true", help="send what the node must refuse instead")
    ap.add_argument("--scan-radius", type=float, default=None,
                    help="publish /scan instead of /obstacles, every obstacle a circle of at least this radius (m)")
    args = ap.parse_args()

    if args.hostile:
        dp = DomainParticipant(args.domain)
        print(json.dumps(hostile(args, dp, qos_reliable(), qos_latched())))
        return 0
    with open(args.scenario, "rb") as f:
        sc = tomllib.load(f)
    if "map" in sc:
        raise SystemExit("scenarios with a map file: not supported by this peer")
    start, goal = sc["start"], sc["goal"]
    obstacles = [Obstacle(o) for o in sc.get("obstacles", [])]
    if args.scan_radius is not None:
        for o in obstacles:
            o.radius = max(o.radius, args.scan_radius)
    robot_radius = 0.0  # paper scenarios: a point robot

    dp = DomainParticipant(args.domain)
    reliable, latched = qos_reliable(), qos_latched()
    w_map = DataWriter(dp, Topic(dp, "rt/map", OccupancyGrid), qos=latched)
    w_odom = DataWriter(dp, Topic(dp, "rt/odom", Odometry), qos=reliable)
    w_obst = DataWriter(dp, Topic(dp, "rt/obstacles", ObstacleArrayMsg), qos=reliable)
    w_scan = DataWriter(dp, Topic(dp, "rt/scan", LaserScan), qos=reliable)
    w_goal = DataWriter(dp, Topic(dp, "rt/goal_pose", PoseStamped), qos=reliable)
    # Commands are timed as they arrive, in Cyclone's listener thread, not when this loop looks.
    arrivals = collections.deque()

    def on_cmd(reader):
        t = time.monotonic()
        for c in reader.take(N=100):
            arrivals.append((c, t))

    r_cmd = DataReader(dp, Topic(dp, "rt/cmd_vel", TwistStamped), qos=reliable,
                       listener=Listener(on_data_available=on_cmd))
    r_plan = DataReader(dp, Topic(dp, "rt/plan", Path), qos=reliable)
    r_local = DataReader(dp, Topic(dp, "rt/local_plan", Path), qos=reliable)
    r_status = DataReader(dp, Topic(dp, "rt/navband/status", StringMsg), qos=reliable)

    pts = [start, goal] + [o.p for o in obstacles]
    w_map.write(free_map(pts))

    # Discovery: wait for the node's status.
    t_start = time.monotonic()
    status = None
    while status is None:
        for s in r_status.take(N=50):
            status = json.loads(s.data)
        if time.monotonic() - t_start > args.discovery_timeout:
            print(json.dumps({"error": "no status from navband-ros2 within the discovery timeout"}))
            return 1
        time.sleep(0.02)

    legs, latencies, compute = [], [], []
    seen_cycles = 0
    counts = {"plan": 0, "local_plan": 0, "status": 0, "cmd_vel": 0}
    modes = {}
    while len(legs) < args.max_legs and (not legs or len(latencies) < args.min_cycles):
        x, y, th = float(start[0]), float(start[1]), float(start[2])
        v = w = 0.0
        # What the node said about the previous leg is not about this one.
        arrivals.clear()
        while r_status.take(N=100):
            pass
        sent = {}
        min_clearance = math.inf
        leg = {"reached": False, "collision": False}
        t0 = time.monotonic()
        next_odom = next_obst = t0
        next_goal = t0
        goal_taken = False
        reached_at = None
        last_status = None
        last = t0
        while True:
            now = time.monotonic()
            t = now - t0
            # Integrate the unicycle up to now with the last command.
            while last + args.step <= now:
                th_mid = th + 0.5 * w * args.step
                x += v * math.cos(th_mid) * args.step
                y += v * math.sin(th_mid) * args.step
                th = math.atan2(math.sin(th + w * args.step), math.cos(th + w * args.step))
                last += args.step
                for o in obstacles:
                    ox, oy = o.at(last - t0)
                    c = math.hypot(ox - x, oy - y) - o.radius - robot_radius
                    min_clearance = min(min_clearance, c)
                    if c <= 0.0:
                        leg["collision"] = True
            if now >= next_obst and args.scan_radius is not None:
                w_scan.write(scan(x, y, th, [(*o.at(t), o.radius) for o in obstacles]))
                next_obst += 1.0 / args.obstacle_rate
            if now >= next_obst:
                msgs = []
                for i, o in enumerate(obstacles):
                    ox, oy = o.at(t)
                    vx, vy = o.velocity(t)
                    tw = TwistWithCovariance(twist=Twist(linear=Vector3(x=vx, y=vy)))
                    msgs.append(ObstacleMsg(header=Header(stamp=stamp(time.time()), frame_id="map"),
                                            polygon=Polygon(points=[Point32(x=ox, y=oy)]),
                                            radius=o.radius, id=i, velocities=tw))
                w_obst.write(ObstacleArrayMsg(header=Header(stamp=stamp(time.time()), frame_id="map"), obstacles=msgs))
                next_obst += 1.0 / args.obstacle_rate
            if now >= next_odom:
                wall = time.time()
                st = stamp(wall)
                sent[(st.sec, st.nanosec)] = time.monotonic()
                pose = Pose(position=Point(x=x, y=y), orientation=yaw_quaternion(th))
                w_odom.write(Odometry(header=Header(stamp=st, frame_id="odom"), child_frame_id="base_link",
                                      pose=PoseWithCovariance(pose=pose),
                                      twist=TwistWithCovariance(twist=Twist(linear=Vector3(x=v), angular=Vector3(z=w)))))
                # Paced from now: a late loop does not send a burst to catch up.
                next_odom = now + 1.0 / args.odom_rate
            if not goal_taken and now >= next_goal:
                g = PoseStamped(header=Header(stamp=stamp(time.time()), frame_id="map"),
                                pose=Pose(position=Point(x=goal[0], y=goal[1]), orientation=yaw_quaternion(goal[2])))
                w_goal.write(g)
                next_goal += 0.5
            while arrivals:
                c, arrived = arrivals.popleft()
                key = (c.header.stamp.sec, c.header.stamp.nanosec)
                if key in sent and goal_taken and reached_at is None:
                    latencies.append(arrived - sent.pop(key))
                v, w = c.twist.linear.x, c.twist.angular.z
                counts["cmd_vel"] += 1
            counts["plan"] += len(r_plan.take(N=50))
            counts["local_plan"] += len(r_local.take(N=50))
            for s in r_status.take(N=50):
                counts["status"] += 1
                st = json.loads(s.data)
                if st.get("goal") is not None and abs(st["goal"][0] - goal[0]) < 1e-6:
                    goal_taken = True
                mode = (st.get("mode") or {}).get("mode")
                last_status = st
                if goal_taken and reached_at is None and st.get("compute_ms") is not None and st["cycles"] > seen_cycles:
                    compute.append(st["compute_ms"])
                    seen_cycles = st["cycles"]
                if goal_taken and mode:
                    modes[mode] = modes.get(mode, 0) + 1
                if goal_taken and mode == "reached" and reached_at is None and t > 1.0:
                    reached_at = t
            if reached_at is not None and t - reached_at > 0.3:
                break
            if t > args.leg_timeout:
                break
            time.sleep(0.001)
        leg["reached"] = reached_at is not None and math.hypot(x - goal[0], y - goal[1]) <= args.goal_tolerance
        leg["time_s"] = reached_at
        leg["final"] = [x, y, th]
        leg["min_clearance_m"] = min_clearance
        # What the node said last: its mode with the reason, when a leg does not reach the goal.
        leg["last_mode"] = last_status.get("mode") if last_status else None
        legs.append(leg)
        # Stop the robot between legs.
        v = w = 0.0

    ms = [1e3 * s for s in latencies]
    out = {
        "legs": legs,
        "reached": all(leg["reached"] for leg in legs),
        "collision": any(leg["collision"] for leg in legs),
        "min_clearance_m": min(leg["min_clearance_m"] for leg in legs),
        "counts": counts,
        "modes": modes,
        "latency_ms": {
            "cycles": len(ms),
            "median": statistics.median(ms) if ms else None,
            "p99": percentile(ms, 0.99),
            "max": max(ms) if ms else None,
        },
        "compute_ms": {
            "cycles": len(compute),
            "median": statistics.median(compute) if compute else None,
            "p99": percentile(compute, 0.99),
            "max": max(compute) if compute else None,
        },
    }
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
