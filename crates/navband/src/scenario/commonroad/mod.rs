//! CommonRoad benchmark scenarios (format 2018b and 2020a): what a scenario file holds
//! ([`CrScenario`]: the lanelet network, the other road users, the planning problems), the
//! reader ([`read`]), the vehicles the official checker knows ([`vehicle`]), the road as a map
//! and a route over its lanelet graph ([`road`]), and the solution writer ([`solution`]).
//!
//! Positions are in the scenario's frame (m), angles in rad, times as the scenario's time steps
//! of `dt` (s).

mod xml;

pub mod road;
pub mod solution;
pub mod vehicle;

pub use xml::{parse, read, CrError};

use crate::geom::{normalize_angle, Vec2};

/// A lanelet: a lane segment between a left and a right bound, driven from their first point
/// to their last.
#[derive(Debug, Clone, PartialEq)]
pub struct Lanelet {
    /// The lanelet's id.
    pub id: i64,
    /// Left bound, in driving direction (m).
    pub left: Vec<Vec2>,
    /// Right bound, in driving direction (m).
    pub right: Vec<Vec2>,
    /// Lanelets that continue this one.
    pub successors: Vec<i64>,
    /// Lanelets this one continues.
    pub predecessors: Vec<i64>,
    /// The lanelet to the left and whether it runs the same way.
    pub adjacent_left: Option<(i64, bool)>,
    /// The lanelet to the right and whether it runs the same way.
    pub adjacent_right: Option<(i64, bool)>,
}

impl Lanelet {
    /// The outline: the left bound then the right bound backwards (m).
    pub fn polygon(&self) -> Vec<Vec2> {
        self.left.iter().chain(self.right.iter().rev()).copied().collect()
    }
}

/// A shape in the scenario's frame (m, rad).
#[derive(Debug, Clone, PartialEq)]
pub enum CrShape {
    /// A rectangle of `length` along `orientation` and `width` across, about `center`.
    Rectangle {
        /// Length (m).
        length: f64,
        /// Width (m).
        width: f64,
        /// Centre (m).
        center: Vec2,
        /// Direction of the length (rad).
        orientation: f64,
    },
    /// A circle of `radius` about `center`.
    Circle {
        /// Radius (m).
        radius: f64,
        /// Centre (m).
        center: Vec2,
    },
    /// A polygon (vertices in order, m).
    Polygon {
        /// Vertices (m).
        vertices: Vec<Vec2>,
    },
}

impl CrShape {
    /// Whether `p` lies inside (or on) the shape.
    pub fn contains(&self, p: Vec2) -> bool {
        match self {
            CrShape::Rectangle {
                length,
                width,
                center,
                orientation,
            } => {
                let d = p - *center;
                let (s, c) = orientation.sin_cos();
                let (u, v) = (c * d.x + s * d.y, -s * d.x + c * d.y);
                u.abs() <= 0.5 * length && v.abs() <= 0.5 * width
            }
            CrShape::Circle { radius, center } => p.dist(*center) <= *radius,
            CrShape::Polygon { vertices } => crate::geom::point_in_polygon(p, vertices.len(), &|i| vertices[i]),
        }
    }

    /// The shape's outline as a polygon (m); a circle as 16 vertices outside it.
    pub fn outline(&self) -> Vec<Vec2> {
        match self {
            CrShape::Rectangle {
                length,
                width,
                center,
                orientation,
            } => [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
                .iter()
                .map(|&(a, b)| *center + Vec2::new(0.5 * length * a, 0.5 * width * b).rotated(*orientation))
                .collect(),
            CrShape::Circle { radius, center } => {
                let r = radius / (std::f64::consts::PI / 16.0).cos();
                (0..16)
                    .map(|k| {
                        let a = k as f64 * std::f64::consts::TAU / 16.0;
                        *center + Vec2::new(r * a.cos(), r * a.sin())
                    })
                    .collect()
            }
            CrShape::Polygon { vertices } => vertices.clone(),
        }
    }

    /// The outline (m) of the shape — given in an obstacle's frame — with every vertex moved
    /// `grow` (m) farther from the shape's centre, rotated by `theta` (rad) and translated to
    /// `at` (m): the obstacle's occupancy at a state.
    pub fn placed(&self, at: Vec2, theta: f64, grow: f64) -> Vec<Vec2> {
        let c = self.center();
        self.outline()
            .into_iter()
            .map(|v| {
                let r = v - c;
                let n = r.norm();
                let v = if n > 1e-9 { c + r * ((n + grow) / n) } else { v };
                at + v.rotated(theta)
            })
            .collect()
    }

    /// The shape's centre: the rectangle's or circle's, a polygon's vertex mean (m).
    pub fn center(&self) -> Vec2 {
        match self {
            CrShape::Rectangle { center, .. } | CrShape::Circle { center, .. } => *center,
            CrShape::Polygon { vertices } => {
                let n = vertices.len().max(1) as f64;
                vertices.iter().fold(Vec2::default(), |a, &v| a + v) * (1.0 / n)
            }
        }
    }
}

/// Whether an obstacle moves (CommonRoad's obstacle role).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Never moves.
    Static,
    /// Moves along its trajectory.
    Dynamic,
}

/// A recorded state of another road user.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrState {
    /// Time step.
    pub time_step: i64,
    /// Position (m): the exact value, or the centre of the uncertain region.
    pub position: Vec2,
    /// Half the extent of the position's uncertainty region (m); 0 when exact.
    pub position_spread: f64,
    /// Length and width (m) of the uncertainty region's bounding box along and across the
    /// state's orientation; 0 when exact.
    pub position_extent: [f64; 2],
    /// Orientation (rad): the exact value or the interval's middle.
    pub orientation: f64,
    /// Half the orientation interval (rad); 0 when exact.
    pub orientation_spread: f64,
    /// Speed (m/s), 0 when not given.
    pub velocity: f64,
}

/// Another road user: a shape (in its own frame, x along its orientation) and its states.
#[derive(Debug, Clone, PartialEq)]
pub struct CrObstacle {
    /// The obstacle's id.
    pub id: i64,
    /// CommonRoad's obstacle type (`car`, `truck`, `parkedVehicle`, `roadBoundary`, ...).
    pub kind: String,
    /// Static or dynamic.
    pub role: Role,
    /// Shape in the obstacle's frame (centre at the origin, orientation 0).
    pub shape: CrShape,
    /// The initial state, then the trajectory's states in time order.
    pub states: Vec<CrState>,
}

impl CrObstacle {
    /// The state at `time_step`, if the obstacle exists then (a static obstacle always).
    pub fn state_at(&self, time_step: i64) -> Option<&CrState> {
        if self.role == Role::Static {
            return self.states.first();
        }
        self.states.iter().find(|s| s.time_step == time_step)
    }

    /// The region the obstacle occupies in state `st` (m): its shape placed at the state; for an
    /// uncertain position or orientation the rectangle that encloses every placement, as the
    /// official checker (commonroad-io's occupancy of a state) and Althoff and Dolan (2014, IEEE
    /// T-RO 30(4), Sec. IV.C) compute it: the shape's bounding box lengthened by the region's
    /// extent and by what the orientation interval's half-width sweeps at the ends.
    pub fn occupancy(&self, st: &CrState) -> Vec<Vec2> {
        if st.position_spread == 0.0 && st.orientation_spread == 0.0 {
            return self.shape.placed(st.position, st.orientation, 0.0);
        }
        let (lo, hi) = self.shape.outline().iter().fold(
            (
                Vec2::new(f64::INFINITY, f64::INFINITY),
                Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
            ),
            |(lo, hi), v| {
                (
                    Vec2::new(lo.x.min(v.x), lo.y.min(v.y)),
                    Vec2::new(hi.x.max(v.x), hi.y.max(v.y)),
                )
            },
        );
        let (l_v, w_v) = (hi.x - lo.x, hi.y - lo.y);
        let dpsi = st.orientation_spread;
        let (dl, dw) = (dpsi.min((w_v / l_v).atan()), dpsi.min((l_v / w_v).atan()));
        let l_psi = ((1.0 - dl.cos()) * l_v - dl.sin() * w_v).abs();
        let w_psi = ((1.0 - dw.cos()) * w_v - dw.sin() * l_v).abs();
        let rect = CrShape::Rectangle {
            length: st.position_extent[0] + l_v + l_psi,
            width: st.position_extent[1] + w_v + w_psi,
            center: Vec2::default(),
            orientation: 0.0,
        };
        rect.placed(st.position, st.orientation, 0.0)
    }
}

/// An interval [start, end].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval<T> {
    /// Lower end.
    pub start: T,
    /// Upper end.
    pub end: T,
}

impl Interval<f64> {
    /// Whether `x` lies in the interval.
    pub fn contains(&self, x: f64) -> bool {
        self.start <= x && x <= self.end
    }

    /// Whether the angle `a` (rad) lies in the interval read as an angle interval.
    pub fn contains_angle(&self, a: f64) -> bool {
        let width = self.end - self.start;
        if width >= std::f64::consts::TAU {
            return true;
        }
        let off = (normalize_angle(a - self.start) + std::f64::consts::TAU) % std::f64::consts::TAU;
        off <= width + 1e-12 || (std::f64::consts::TAU - off) < 1e-12
    }

    /// The middle.
    pub fn mid(&self) -> f64 {
        0.5 * (self.start + self.end)
    }
}

impl Interval<i64> {
    /// Whether `x` lies in the interval.
    pub fn contains(&self, x: i64) -> bool {
        self.start <= x && x <= self.end
    }
}

/// Where a goal lies.
#[derive(Debug, Clone, PartialEq)]
pub enum GoalPosition {
    /// Inside any of these shapes.
    Shapes(Vec<CrShape>),
    /// On any of these lanelets.
    Lanelets(Vec<i64>),
}

/// One goal state: a state reaches it when it meets every part that is given.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GoalState {
    /// Where.
    pub position: Option<GoalPosition>,
    /// Heading (rad).
    pub orientation: Option<Interval<f64>>,
    /// Speed (m/s).
    pub velocity: Option<Interval<f64>>,
    /// When (time steps).
    pub time_step: Option<Interval<i64>>,
}

/// The ego's initial state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialState {
    /// Position of the vehicle's centre (m).
    pub position: Vec2,
    /// Heading (rad).
    pub orientation: f64,
    /// Speed (m/s).
    pub velocity: f64,
    /// Yaw rate (rad/s).
    pub yaw_rate: f64,
    /// Slip angle (rad).
    pub slip_angle: f64,
    /// Time step.
    pub time_step: i64,
}

/// A planning problem: an initial state and goal states (any one of them reached solves it).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanningProblem {
    /// The problem's id.
    pub id: i64,
    /// Where the ego starts.
    pub initial: InitialState,
    /// Goal states.
    pub goals: Vec<GoalState>,
}

/// A CommonRoad scenario as read from its file.
#[derive(Debug, Clone, PartialEq)]
pub struct CrScenario {
    /// The benchmark id of the file (`USA_US101-3_3_T-1`).
    pub benchmark_id: String,
    /// The format version (`2018b`, `2020a`).
    pub version: String,
    /// The time step (s).
    pub dt: f64,
    /// The lanelet network.
    pub lanelets: Vec<Lanelet>,
    /// The other road users (static and dynamic).
    pub obstacles: Vec<CrObstacle>,
    /// The planning problems.
    pub problems: Vec<PlanningProblem>,
    /// Elements the reader read past without using, with how many of each (e.g. traffic signs).
    pub ignored: Vec<(String, usize)>,
}

impl CrScenario {
    /// The lanelet of `id`.
    pub fn lanelet(&self, id: i64) -> Option<&Lanelet> {
        self.lanelets.iter().find(|l| l.id == id)
    }
}

/// The ego state a goal is judged on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EgoState {
    /// Time step.
    pub time_step: i64,
    /// Position of the vehicle's centre (m).
    pub position: Vec2,
    /// Heading (rad).
    pub orientation: f64,
    /// Speed (m/s).
    pub velocity: f64,
}

impl GoalState {
    /// Whether `s` meets every given part of this goal state (a lanelet position: inside the
    /// lanelet's outline).
    pub fn reached(&self, s: &EgoState, sc: &CrScenario) -> bool {
        let pos = match &self.position {
            None => true,
            Some(GoalPosition::Shapes(v)) => v.iter().any(|g| g.contains(s.position)),
            Some(GoalPosition::Lanelets(ids)) => ids.iter().any(|&id| {
                sc.lanelet(id).is_some_and(|l| {
                    let poly = l.polygon();
                    crate::geom::point_in_polygon(s.position, poly.len(), &|i| poly[i])
                })
            }),
        };
        pos && self.time_step.is_none_or(|i| i.contains(s.time_step))
            && self.orientation.is_none_or(|i| i.contains_angle(s.orientation))
            && self.velocity.is_none_or(|i| i.contains(s.velocity))
    }
}

impl PlanningProblem {
    /// Whether `s` reaches any of the goal states.
    pub fn reached(&self, s: &EgoState, sc: &CrScenario) -> bool {
        self.goals.iter().any(|g| g.reached(s, sc))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shape_is_placed_rotated_about_the_obstacle_origin_and_grown_about_its_centre() {
        // A polygon given away from the obstacle's origin (a road boundary) stays where it is at
        // the origin; grown by 1 m, its vertices move 1 m out from its centre.
        let square = CrShape::Polygon {
            vertices: vec![
                Vec2::new(9.0, -1.0),
                Vec2::new(11.0, -1.0),
                Vec2::new(11.0, 1.0),
                Vec2::new(9.0, 1.0),
            ],
        };
        assert_eq!(square.placed(Vec2::default(), 0.0, 0.0), square.outline());
        let grown = square.placed(Vec2::default(), 0.0, 1.0);
        assert!((grown[0].dist(Vec2::new(10.0, 0.0)) - (2f64.sqrt() + 1.0)).abs() < 1e-12);
        // A car rectangle at (1, 2) heading +90°: its front-left corner at (1 - 0.9, 2 + 2.25).
        let car = CrShape::Rectangle {
            length: 4.5,
            width: 1.8,
            center: Vec2::default(),
            orientation: 0.0,
        };
        let c = car.placed(Vec2::new(1.0, 2.0), std::f64::consts::FRAC_PI_2, 0.0);
        assert!(c[0].dist(Vec2::new(0.1, 4.25)) < 1e-12, "{c:?}");
        assert!(car.contains(Vec2::new(2.2, 0.8)) && !car.contains(Vec2::new(0.0, 1.0)));
    }
}
