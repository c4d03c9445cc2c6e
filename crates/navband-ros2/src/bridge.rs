//! The node without the wire: decoded messages in, the messages to publish out. It keeps the
//! latest odometry, obstacles and goal with the time each arrived, holds the robot still while
//! any of them is missing or stale, and otherwise hands them to the [`Navigator`], which makes
//! every decision. Frames: the map frame is the planning frame; odometry and obstacles given in
//! the odom frame are taken there by the static map_to_odom transform (no tf2), the laser sits
//! at base_to_laser on the robot.

use crate::convert::{self, Transform};
use crate::msg;
use crate::params::{Config, ObstacleSource};
use navband::geom::{Pose2, Vec2};
use navband::map::Costmap;
use navband::nav::{Mode, Navigator, Odometry};
use navband::obstacle::{ObstacleMotion, PredictedObstacle};
use navband::track::perception::CostmapPerception;
use navband::track::scan::ScanPerception;
use navband::track::TrackerParams;
use serde::Serialize;

/// Why the robot is held still, or that it drives.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum State {
    /// No map has arrived on map_topic.
    WaitingForMap,
    /// No odometry has arrived.
    WaitingForOdometry,
    /// The last odometry is older than odom_timeout.
    StaleOdometry {
        /// Its age (s).
        age_s: f64,
        /// The timeout (s).
        timeout_s: f64,
    },
    /// No obstacles (scan, local costmap) have arrived from the obstacle source.
    WaitingForObstacles,
    /// The last obstacles are older than obstacles_timeout.
    StaleObstacles {
        /// Their age (s).
        age_s: f64,
        /// The timeout (s).
        timeout_s: f64,
    },
    /// The navigator is in charge: `mode` says what it does.
    Navigating,
}

/// One message that could not be used, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rejection {
    /// The topic.
    pub topic: String,
    /// What was wrong (names the field).
    pub reason: String,
    /// When (s since the node started).
    pub at_s: f64,
}

/// What the status topic carries each cycle (one JSON object).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Status {
    /// Time since the node started (s).
    pub t: f64,
    /// Held or navigating.
    pub state: State,
    /// The navigator's mode and its reasons (a stop's reason, the followed class).
    pub mode: Option<Mode>,
    /// The goal in force (map frame: m, m, rad).
    pub goal: Option<[f64; 3]>,
    /// The command sent: v (m/s), ω (rad/s).
    pub cmd: [f64; 2],
    /// Planning time of the last cycle (ms).
    pub compute_ms: Option<f64>,
    /// Planning cycles so far.
    pub cycles: usize,
    /// The last message refused (a goal off the map, a malformed message).
    pub last_rejection: Option<Rejection>,
    /// Samples that did not decode as their topic's type, so far.
    pub undecodable: u64,
    /// The speed limit in force from speed_limit_topic (m/s).
    pub speed_limit_mps: Option<f64>,
}

/// What one control cycle publishes.
#[derive(Debug, Clone, Default)]
pub struct Output {
    /// v (m/s), ω (rad/s).
    pub cmd: (f64, f64),
    /// The odometry stamp the command answers (the stamp of a TwistStamped).
    pub cmd_stamp: msg::Time,
    /// The global path, when it changed.
    pub plan: Option<msg::Path>,
    /// The selected band, when planned this cycle.
    pub local_plan: Option<msg::Path>,
    /// Every candidate band, when planned this cycle.
    pub candidates: Option<msg::MarkerArray>,
    /// The obstacles as predicted, when planned this cycle.
    pub predicted: Option<msg::MarkerArray>,
    /// The status.
    pub status: Option<Status>,
}

enum Perception {
    Messages,
    Scan(Box<ScanPerception>),
    Costmap(Box<CostmapPerception>),
    None,
}

/// The node's state.
pub struct Bridge {
    cfg: Config,
    nav: Option<Navigator>,
    /// The map the navigator was built on.
    map: Option<navband::map::OccupancyGrid>,
    map_to_odom: Transform,
    /// Odometry in the map frame, its stamp, and when it arrived (s).
    odom: Option<(Odometry, msg::Time, f64)>,
    /// The obstacles as of their last message (obstacles, scan or costmap), and when (s).
    perceived: Option<(Vec<PredictedObstacle>, f64)>,
    perception: Perception,
    goal: Option<Pose2>,
    route_due: bool,
    published_route: Option<Vec<Vec2>>,
    last_rejection: Option<Rejection>,
    undecodable: u64,
    /// The speed limit in force (m/s), from speed_limit_topic.
    speed_limit: Option<f64>,
}

impl Bridge {
    /// A bridge for `cfg` (checked); without a map topic the navigator starts now, map-less.
    pub fn new(cfg: Config) -> Result<Self, navband::nav::NavError> {
        let tracking = TrackerParams::default();
        let perception = match cfg.node.obstacle_source {
            ObstacleSource::Obstacles => Perception::Messages,
            ObstacleSource::Scan => Perception::Scan(Box::new(ScanPerception::new(cfg.node.scan.clone(), tracking))),
            ObstacleSource::Costmap => Perception::Costmap(Box::new(CostmapPerception::new(
                navband::obstacle::extract::ExtractParams::default(),
                tracking,
            ))),
            ObstacleSource::None => Perception::None,
        };
        let map_to_odom = Transform::from_array(cfg.node.map_to_odom);
        let mut b = Self {
            nav: None,
            map: None,
            map_to_odom,
            odom: None,
            perceived: None,
            perception,
            goal: None,
            route_due: false,
            published_route: None,
            last_rejection: None,
            undecodable: 0,
            speed_limit: None,
            cfg,
        };
        if b.cfg.node.map_topic.is_empty() {
            b.nav = Some(b.navigator(None)?);
        }
        Ok(b)
    }

    /// Counts the samples that did not decode (the wire's tally), for the status.
    pub fn set_undecodable(&mut self, n: u64) {
        self.undecodable = n;
    }

    /// The configuration.
    pub fn config(&self) -> &Config {
        &self.cfg
    }

    fn navigator(&self, map: Option<Costmap>) -> Result<Navigator, navband::nav::NavError> {
        let c = &self.cfg;
        let mut nav = Navigator::new(
            c.teb.clone(),
            c.node.navigator.clone(),
            c.teb.kinematics(),
            c.footprint.clone(),
            map,
        )?;
        nav.set_speed_limit(self.speed_limit)?;
        Ok(nav)
    }

    /// A speed limit (Nav2's): in percent of max_vel_x or in m/s, 0 lifting it; it caps the
    /// band from the next cycle and holds across new maps. Refused with the reason unless finite,
    /// a percentage in 0-100 or at least 0.001 m/s.
    pub fn on_speed_limit(&mut self, m: &msg::SpeedLimit, now_s: f64) {
        let topic = self.cfg.node.speed_limit_topic.clone();
        let (v, pct) = (m.speed_limit, m.percentage);
        let limit = if v == 0.0 {
            None
        } else if pct && v.is_finite() && v > 0.0 && v <= 100.0 {
            Some(self.cfg.teb.robot.max_vel_x * v / 100.0)
        } else if !pct && v.is_finite() && v >= 1e-3 {
            Some(v)
        } else {
            let want = if pct {
                "a percentage in (0, 100], or 0 for none"
            } else {
                "a speed of at least 0.001 m/s, or 0 for none"
            };
            return self.reject(&topic, format!("speed_limit: expected {want}, found {v}"), now_s);
        };
        if let Some(nav) = self.nav.as_mut() {
            if let Err(e) = nav.set_speed_limit(limit) {
                return self.reject(&topic, e.to_string(), now_s);
            }
        }
        self.speed_limit = limit;
    }

    fn reject(&mut self, topic: &str, reason: String, now_s: f64) {
        self.last_rejection = Some(Rejection {
            topic: topic.into(),
            reason,
            at_s: now_s,
        });
    }

    /// The transform from `frame` to the map frame, or None for a frame the node does not know.
    fn to_map(&self, frame: &str) -> Option<Transform> {
        let f = frame.trim_start_matches('/');
        if f.is_empty() || f == self.cfg.node.global_frame {
            Some(Transform::default())
        } else if f == self.cfg.node.odom_frame {
            Some(self.map_to_odom)
        } else {
            None
        }
    }

    fn frame_error(&self, frame: &str) -> String {
        format!(
            "header.frame_id: expected `{}` or `{}` (no tf2: only the static map_to_odom is known), found `{frame}`",
            self.cfg.node.global_frame, self.cfg.node.odom_frame
        )
    }

    /// A map: the navigator is (re)built on it; a goal in force is kept when it is still valid.
    pub fn on_map(&mut self, m: &msg::OccupancyGrid, now_s: f64) {
        let topic = self.cfg.node.map_topic.clone();
        if self.to_map(&m.header.frame_id) != Some(Transform::default()) {
            let e = format!(
                "header.frame_id: expected the global frame `{}`, found `{}`",
                self.cfg.node.global_frame, m.header.frame_id
            );
            return self.reject(&topic, e, now_s);
        }
        let grid = match convert::grid(m) {
            Ok(g) => g,
            Err(e) => return self.reject(&topic, e, now_s),
        };
        // map_server may publish the same map again: the navigator keeps its warm bands.
        if self.map.as_ref() == Some(&grid) && self.nav.is_some() {
            return;
        }
        let cm = Costmap::from_occupancy_static(&grid, &self.cfg.node.costmap);
        match self.navigator(Some(cm)) {
            Ok(nav) => self.nav = Some(nav),
            Err(e) => return self.reject(&topic, e.to_string(), now_s),
        }
        self.map = Some(grid);
        self.published_route = None;
        if let Some(g) = self.goal.take() {
            self.set_goal(g, now_s);
        }
    }

    /// Odometry: the robot's pose (taken to the map frame) and its speeds.
    pub fn on_odom(&mut self, m: &msg::Odometry, now_s: f64) {
        let topic = self.cfg.node.odom_topic.clone();
        let Some(tf) = self.to_map(&m.header.frame_id) else {
            let e = self.frame_error(&m.header.frame_id);
            return self.reject(&topic, e, now_s);
        };
        let pose = match convert::pose(&m.pose.pose, "pose.pose") {
            Ok(p) => tf.pose(p),
            Err(e) => return self.reject(&topic, e, now_s),
        };
        let (v, omega) = (m.twist.twist.linear.x, m.twist.twist.angular.z);
        if !(v.is_finite() && omega.is_finite()) {
            return self.reject(
                &topic,
                "twist.twist: expected finite linear.x and angular.z".into(),
                now_s,
            );
        }
        self.odom = Some((Odometry { pose, v, omega }, m.header.stamp, now_s));
    }

    /// A goal pose: checked against the map by the navigator; refused with the reason.
    pub fn on_goal(&mut self, m: &msg::PoseStamped, now_s: f64) {
        let topic = self.cfg.node.goal_topic.clone();
        let Some(tf) = self.to_map(&m.header.frame_id) else {
            let e = self.frame_error(&m.header.frame_id);
            return self.reject(&topic, e, now_s);
        };
        match convert::pose(&m.pose, "pose") {
            Ok(p) => self.set_goal(tf.pose(p), now_s),
            Err(e) => self.reject(&topic, e, now_s),
        }
    }

    fn set_goal(&mut self, goal: Pose2, now_s: f64) {
        let topic = self.cfg.node.goal_topic.clone();
        let Some(nav) = self.nav.as_mut() else {
            // Kept until the map arrives.
            self.goal = Some(goal);
            return;
        };
        if let Err(e) = nav.set_goal(goal) {
            nav.cancel();
            self.goal = None;
            return self.reject(&topic, e.to_string(), now_s);
        }
        self.goal = Some(goal);
        self.route_due = true;
        self.published_route = None;
    }

    /// Obstacles with velocities (when obstacle_source is `obstacles`).
    pub fn on_obstacles(&mut self, m: &msg::ObstacleArrayMsg, now_s: f64) {
        let topic = self.cfg.node.obstacles_topic.clone();
        let Some(tf) = self.to_map(&m.header.frame_id) else {
            let e = self.frame_error(&m.header.frame_id);
            return self.reject(&topic, e, now_s);
        };
        // Converted once, on arrival: a malformed message never replaces a good one, and each
        // cycle advances the obstacles by their age as it does the perceived ones.
        match convert::obstacles(m, tf) {
            Ok(o) => self.perceived = Some((o, now_s)),
            Err(e) => self.reject(&topic, e, now_s),
        }
    }

    /// A laser scan (when obstacle_source is `scan`): needs odometry to place it.
    pub fn on_scan(&mut self, m: &msg::LaserScan, now_s: f64) {
        let topic = self.cfg.node.scan_topic.clone();
        let Perception::Scan(sp) = &mut self.perception else {
            return;
        };
        let Some((odom, _, _)) = self.odom else { return };
        let laser = Transform(odom.pose).pose(Transform::from_array(self.cfg.node.base_to_laser).0);
        let pts = match convert::scan_points(m, laser) {
            Ok(p) => p,
            Err(e) => return self.reject(&topic, e, now_s),
        };
        let dt = self.perceived.as_ref().map_or(0.1, |(_, t)| (now_s - t).max(1e-3));
        let field = self.nav.as_ref().and_then(Navigator::field);
        let seen = sp.update(dt, odom.pose.pos(), &pts, field);
        self.perceived = Some((seen.iter().map(|o| o.predicted()).collect(), now_s));
    }

    /// A local costmap (when obstacle_source is `costmap`).
    pub fn on_costmap(&mut self, m: &msg::OccupancyGrid, now_s: f64) {
        let topic = self.cfg.node.costmap_topic.clone();
        let Perception::Costmap(cp) = &mut self.perception else {
            return;
        };
        let grid = match convert::grid(m) {
            Ok(g) => g,
            Err(e) => return self.reject(&topic, e, now_s),
        };
        let cm = Costmap::from_occupancy_static(&grid, &self.cfg.node.costmap);
        let dt = self.perceived.as_ref().map_or(0.1, |(_, t)| (now_s - t).max(1e-3));
        let seen = cp.update(dt, &cm);
        self.perceived = Some((seen.iter().map(|o| o.predicted()).collect(), now_s));
    }

    /// The obstacles now, or why the robot must not move.
    fn obstacles_now(&self, now_s: f64) -> Result<Vec<PredictedObstacle>, State> {
        let timeout_s = self.cfg.node.obstacles_timeout;
        let stale = |at: f64| {
            let age_s = now_s - at;
            (age_s > timeout_s).then_some(State::StaleObstacles { age_s, timeout_s })
        };
        match &self.perception {
            Perception::None => Ok(Vec::new()),
            Perception::Messages | Perception::Scan(_) | Perception::Costmap(_) => {
                let Some((o, at)) = &self.perceived else {
                    return Err(State::WaitingForObstacles);
                };
                if let Some(s) = stale(*at) {
                    return Err(s);
                }
                let age = now_s - at;
                Ok(o.iter().map(|o| advance(o, age)).collect())
            }
        }
    }

    /// One control cycle at `now_s` (s since the node started).
    pub fn control(&mut self, now_s: f64) -> Output {
        let mut out = Output::default();
        let (state, mode) = match self.drive(now_s, &mut out) {
            Ok(mode) => (State::Navigating, Some(mode)),
            Err(state) => (state, None),
        };
        let nav = self.nav.as_ref();
        out.status = Some(Status {
            t: now_s,
            state,
            mode,
            goal: self.goal.map(|g| [g.x, g.y, g.theta]),
            cmd: [out.cmd.0, out.cmd.1],
            compute_ms: nav.and_then(|n| n.last_cycle()).map(|c| c.compute_ms),
            cycles: nav.map_or(0, |n| n.stats().cycles),
            last_rejection: self.last_rejection.clone(),
            undecodable: self.undecodable,
            speed_limit_mps: self.speed_limit,
        });
        out
    }

    fn drive(&mut self, now_s: f64, out: &mut Output) -> Result<Mode, State> {
        if self.nav.is_none() {
            return Err(State::WaitingForMap);
        }
        let Some((odom, stamp, at)) = self.odom else {
            return Err(State::WaitingForOdometry);
        };
        out.cmd_stamp = stamp;
        let timeout_s = self.cfg.node.odom_timeout;
        let age_s = now_s - at;
        if age_s > timeout_s {
            return Err(State::StaleOdometry { age_s, timeout_s });
        }
        let obstacles = self.obstacles_now(now_s)?;
        // The pose now: the odometry advanced by its own speeds over its age.
        let odom = Odometry {
            pose: unicycle(odom.pose, odom.v, odom.omega, age_s.max(0.0)),
            ..odom
        };
        let frame = self.cfg.node.global_frame.clone();
        let topic = self.cfg.node.goal_topic.clone();
        let Some(nav) = self.nav.as_mut() else {
            return Err(State::WaitingForMap);
        };
        if std::mem::take(&mut self.route_due) {
            if let Err(e) = nav.plan_route(odom.pose, now_s) {
                nav.cancel();
                self.goal = None;
                self.reject(&topic, e.to_string(), now_s);
                return Ok(Mode::SafeStop(navband::nav::StopReason::NoGlobalPath));
            }
        }
        let before = nav.stats().cycles;
        let c = nav.update(now_s, &odom, &obstacles);
        out.cmd = (c.v, c.omega);
        if let Some(route) = nav.route() {
            if self.published_route.as_deref() != Some(route) {
                out.plan = Some(convert::path(route, &frame, msg::Time::from_secs(now_s)));
                self.published_route = Some(route.to_vec());
            }
        }
        if let Some(cy) = nav.last_cycle().filter(|_| nav.stats().cycles > before) {
            let followed = cy.followed.unwrap_or(cy.plan.selected);
            let band = &cy.plan.candidates[followed].plan.band;
            out.local_plan = Some(convert::band_path(band, &frame, now_s));
            out.candidates = Some(crate::markers::candidates(&cy.plan, followed, &frame));
            out.predicted = Some(crate::markers::predicted(&obstacles, &frame));
        }
        Ok(c.mode)
    }
}

/// `q` driven at `v` (m/s) and `omega` (rad/s) for `t` (s).
fn unicycle(q: Pose2, v: f64, omega: f64, t: f64) -> Pose2 {
    let th = q.theta + omega * t;
    let (dx, dy) = if omega.abs() < 1e-9 {
        (v * t * q.theta.cos(), v * t * q.theta.sin())
    } else {
        let r = v / omega;
        (r * (th.sin() - q.theta.sin()), -r * (th.cos() - q.theta.cos()))
    };
    Pose2::new(q.x + dx, q.y + dy, navband::geom::normalize_angle(th))
}

/// An obstacle perceived `age` (s) ago, predicted from now (perception predicts at constant
/// velocity).
fn advance(o: &PredictedObstacle, age: f64) -> PredictedObstacle {
    match &o.motion {
        Some(ObstacleMotion::ConstantVelocity { position, velocity }) => PredictedObstacle::moving(
            o.shape.clone(),
            ObstacleMotion::ConstantVelocity {
                position: *position + *velocity * age,
                velocity: *velocity,
            },
        ),
        _ => o.clone(),
    }
}

#[cfg(test)]
mod tests;
