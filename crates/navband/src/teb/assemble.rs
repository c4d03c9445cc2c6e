//! The band's cost: every term of teb_local_planner evaluated on a band and handed to a [`Sink`],
//! which sums the cost and, when asked, assembles the gradient Jᵀr and the banded Gauss-Newton
//! matrix JᵀJ — what the optimiser's Levenberg-Marquardt iterations solve with.

use super::band::Band;
use super::params::TebParams;
use super::problem::Context;
use super::solver::BandMatrix;
use super::terms::{self, pdt, px, Sink};

/// Per-evaluation buffers: each pose's (sin θ, cos θ) and each interval's rates; across the
/// evaluations of one optimisation, per pose index a lower bound on the wall clearance (m) and
/// the pose it holds at.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    trig: Vec<(f64, f64)>,
    rates: Vec<terms::velocity::Rates>,
    walls: Vec<Option<(f64, crate::geom::Pose2)>>,
}

/// The weights and margins in force during one outer iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Stage {
    /// Clearance weight (teb's weight_obstacle, adapted).
    pub w_obst: f64,
    /// Turning-radius weight.
    pub w_turn: f64,
    /// Margin of the velocity and acceleration limits [m/s, rad/s, m/s², rad/s²].
    pub eps: f64,
    /// Margin of the clearance over min_obstacle_dist (m).
    pub eps_obst: f64,
    /// Moving-obstacle clearance weight (weight_dynamic_obstacle, adapted).
    pub w_dyn: f64,
}

impl Stage {
    /// teb's stage: penalty_epsilon on every limit, the teb weights.
    pub fn teb(p: &TebParams) -> Self {
        Self {
            w_obst: p.optim.weight_obstacle,
            w_turn: p.optim.weight_kinematics_turning_radius,
            eps: p.optim.penalty_epsilon,
            eps_obst: p.optim.penalty_epsilon,
            w_dyn: p.optim.weight_dynamic_obstacle,
        }
    }
}

/// The specs of every term at one stage, built once per evaluation.
struct Specs {
    velocity: terms::velocity::VelocitySpec,
    kinematics: terms::kinematics::KinematicsSpec,
    acceleration: terms::acceleration::AccelerationSpec,
    clearance: terms::obstacle::ClearanceSpec,
    dynamic: terms::obstacle::ClearanceSpec,
}

impl Specs {
    fn new(p: &TebParams, stage: &Stage, r_min: f64) -> Self {
        let clearance = terms::obstacle::ClearanceSpec {
            min_dist: p.obstacles.min_obstacle_dist,
            inflation: p.obstacles.inflation_dist,
            eps: stage.eps_obst,
            w_o: stage.w_obst,
            w_inf: p.optim.weight_inflation,
        };
        Self {
            velocity: terms::velocity::VelocitySpec {
                max_fwd: p.robot.max_vel_x,
                max_back: p.robot.max_vel_x_backwards,
                max_w: p.robot.max_vel_theta,
                eps: stage.eps,
                w_v: p.optim.weight_max_vel_x,
                w_w: p.optim.weight_max_vel_theta,
            },
            kinematics: terms::kinematics::KinematicsSpec {
                r_min,
                w_nh: p.optim.weight_kinematics_nh,
                w_fd: p.optim.weight_kinematics_forward_drive,
                w_tr: stage.w_turn,
            },
            acceleration: terms::acceleration::AccelerationSpec {
                acc: p.robot.acc_lim_x,
                acc_th: p.robot.acc_lim_theta,
                eps: stage.eps,
                w_a: p.optim.weight_acc_lim_x,
                w_th: p.optim.weight_acc_lim_theta,
            },
            clearance,
            dynamic: terms::obstacle::ClearanceSpec {
                inflation: p.obstacles.dynamic_obstacle_inflation_dist,
                w_o: stage.w_dyn,
                w_inf: p.optim.weight_dynamic_obstacle_inflation,
                ..clearance
            },
        }
    }
}

/// Evaluates the cost of `band`; with `lin`, also fills the gradient and the normal matrix.
pub(crate) fn evaluate(
    band: &Band,
    ctx: &Context,
    weights: &[f64],
    stage: &Stage,
    frozen_t: Option<&[f64]>,
    scratch: &mut Scratch,
    lin: Option<(&mut BandMatrix, &mut [f64])>,
) -> f64 {
    let specs = Specs::new(ctx.params, stage, ctx.r_min);
    let mut sink = Sink { cost: 0.0, lin };
    scratch.fill(band);
    motion_pass(&mut sink, band, ctx, weights, &specs, scratch);
    clearance_pass(&mut sink, band, ctx, &specs, frozen_t, &mut scratch.walls);
    path_pass(&mut sink, band, ctx);
    sink.cost
}

impl Scratch {
    /// Forgets the wall-clearance bounds (the field may differ from the last optimisation's).
    pub(crate) fn forget_walls(&mut self) {
        self.walls.clear();
    }

    /// Each pose's sin/cos and each interval's speed and turn rate, once per evaluation.
    fn fill(&mut self, band: &Band) {
        if self.walls.len() < band.len() {
            self.walls.resize(band.len(), None);
        }
        self.trig.clear();
        self.trig.extend(band.poses.iter().map(|q| q.theta.sin_cos()));
        self.rates.clear();
        for k in 0..band.len() - 1 {
            let (a, b, dt) = (band.poses[k], band.poses[k + 1], band.dts[k]);
            let (s0, c0) = self.trig[k];
            let r = terms::velocity::rates(&[a.x, a.y, a.theta, b.x, b.y, b.theta, dt], c0, s0);
            self.rates.push(r);
        }
    }
}

/// The variables of interval k: x_k y_k θ_k x_k+1 y_k+1 θ_k+1 ΔT_k.
fn interval_vars(k: usize) -> [usize; 7] {
    [
        px(k),
        px(k) + 1,
        px(k) + 2,
        px(k + 1),
        px(k + 1) + 1,
        px(k + 1) + 2,
        pdt(k),
    ]
}

/// Velocity, kinematics, time and acceleration terms of every interval.
#[allow(clippy::needless_range_loop)] // k indexes poses, intervals and weights together
fn motion_pass(sink: &mut Sink, band: &Band, ctx: &Context, weights: &[f64], specs: &Specs, scratch: &Scratch) {
    use terms::acceleration::{add_boundary_rates, add_rates, Boundary};
    let p = ctx.params;
    let n = band.len();
    let (trig, rates) = (&scratch.trig, &scratch.rates);
    for k in 0..n - 1 {
        let (a, b, dt) = (band.poses[k], band.poses[k + 1], band.dts[k]);
        let i7 = interval_vars(k);
        let r = &rates[k];
        terms::velocity::add_rates(sink, r, i7, &specs.velocity);
        let z6 = [a.x, a.y, a.theta, b.x, b.y, b.theta];
        let i6 = [i7[0], i7[1], i7[2], i7[3], i7[4], i7[5]];
        let ((s0, c0), (s1, c1)) = (trig[k], trig[k + 1]);
        terms::kinematics::add_sc(sink, &z6, [s0, c0, s1, c1], i6, &specs.kinematics);
        terms::time_optimal::add(sink, dt, pdt(k), p.optim.weight_optimaltime, weights[k]);
        if k == 0 {
            let start = Boundary {
                v: ctx.start_vel.0,
                w: ctx.start_vel.1,
                at_start: true,
            };
            add_boundary_rates(sink, r, dt, i7, start, &specs.acceleration);
        }
        if k == n - 2 && !p.goal_tolerance.free_goal_vel {
            let goal = Boundary {
                v: 0.0,
                w: 0.0,
                at_start: false,
            };
            add_boundary_rates(sink, r, dt, i7, goal, &specs.acceleration);
        }
        if k + 2 < n {
            let b0 = px(k);
            let i11: [usize; 11] = std::array::from_fn(|i| b0 + i);
            add_rates(
                sink,
                (r, &rates[k + 1]),
                (dt, band.dts[k + 1]),
                i11,
                &specs.acceleration,
            );
        }
    }
}

/// Clearance of every interior pose from the obstacles it is associated with (moving ones at the
/// pose's time, or the frozen time) and from the walls.
fn clearance_pass(
    sink: &mut Sink,
    band: &Band,
    ctx: &Context,
    specs: &Specs,
    frozen_t: Option<&[f64]>,
    walls: &mut [Option<(f64, crate::geom::Pose2)>],
) {
    let p = ctx.params;
    let n = band.len();
    let reach = p.obstacles.obstacle_association_cutoff_factor * p.obstacles.min_obstacle_dist
        + ctx.footprint.bounding_radius();
    let predict = p.obstacles.include_dynamic_obstacles;
    let mut t_k = 0.0;
    for k in 1..n - 1 {
        t_k += band.dts[k - 1];
        let q = band.poses[k];
        let idx = [px(k), px(k) + 1, px(k) + 2];
        for o in ctx.obstacles {
            if predict && o.is_dynamic() {
                let t = frozen_t.map_or(t_k, |f| f[k]);
                if o.shape.distance(o.at(t), q.pos()).0 <= reach {
                    let with_time = frozen_t.is_none();
                    terms::dynamic_obstacle::add(sink, ctx.footprint, q, k, o, t, idx, &specs.dynamic, with_time);
                }
            } else if o.shape.distance(o.position, q.pos()).0 <= reach {
                terms::obstacle::add(sink, ctx.footprint, q, &o.shape, o.position, idx, &specs.clearance);
            }
        }
        if let Some(f) = ctx.field {
            terms::costmap::add(sink, ctx.footprint, f, q, idx, &specs.clearance, &mut walls[k]);
        }
    }
}

/// The shortest-path term and the via-points (each pulls its nearest interior pose, teb's
/// association redone per evaluation).
fn path_pass(sink: &mut Sink, band: &Band, ctx: &Context) {
    let p = ctx.params;
    let n = band.len();
    let pose = |k: usize| band.poses[k];
    if p.optim.weight_shortest_path > 0.0 {
        for k in 0..n - 1 {
            let i = [px(k), px(k) + 1, px(k + 1), px(k + 1) + 1];
            terms::path::add_length(sink, pose(k).pos(), pose(k + 1).pos(), i, p.optim.weight_shortest_path);
        }
    }
    if n > 2 {
        for &v in ctx.via_points {
            let k = (1..n - 1)
                .min_by(|&a, &b| pose(a).pos().dist(v).total_cmp(&pose(b).pos().dist(v)))
                .unwrap_or(1);
            terms::path::add_via(sink, pose(k).pos(), v, [px(k), px(k) + 1], p.optim.weight_viapoint);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Pose2;
    use crate::geom::Vec2;
    use crate::obstacle::PredictedObstacle;
    use crate::obstacle::{ObstacleMotion, Shape};
    use rand::{Rng, SeedableRng};

    #[allow(clippy::needless_range_loop)]
    /// The assembled gradient 2 Jᵀr equals the finite-difference gradient of the cost, and JᵀJ is
    /// symmetric positive semi-definite: every term's Jacobian is wired to the right variables.
    #[test]
    fn assembled_gradient_matches_finite_differences() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
        let mut band = Band::straight(Pose2::new(-1.0, 0.0, 0.2), Pose2::new(1.5, 0.3, -0.1), 0.2, 0.3, 3);
        for q in band.poses.iter_mut().skip(1).rev().skip(1) {
            q.x += rng.random_range(-0.05..0.05);
            q.y += rng.random_range(-0.05..0.05);
            q.theta += rng.random_range(-0.3..0.3);
        }
        for dt in &mut band.dts {
            *dt = rng.random_range(0.2..0.5);
        }
        let mut params = TebParams::default();
        params.robot.max_vel_x = 0.3;
        params.optim.weight_shortest_path = 0.5;
        let obstacles = [
            PredictedObstacle::fixed(Shape::Circle { radius: 0.1 }, Vec2::new(0.2, 0.45)),
            PredictedObstacle::moving(
                Shape::Point,
                ObstacleMotion::ConstantAcceleration {
                    position: Vec2::new(1.0, -0.5),
                    velocity: Vec2::new(-0.1, 0.3),
                    acceleration: Vec2::new(0.05, 0.0),
                },
            ),
        ];
        let ctx = Context {
            params: &params,
            obstacles: &obstacles,
            footprint: &crate::vehicle::Footprint::TwoCircles {
                front_offset: 0.2,
                front_radius: 0.1,
                rear_offset: 0.1,
                rear_radius: 0.1,
            },
            start_vel: (0.1, 0.0),
            r_min: 0.0,
            field: None,
            via_points: &[Vec2::new(0.5, 0.1)],
            deadline: None,
            budget: crate::teb::Budget::of(&params),
        };
        let weights: Vec<f64> = (0..band.dts.len()).map(|k| band.density_weight(k, true, 1.0)).collect();
        let stage = Stage::teb(&params);
        let n = band.len();
        let dim = 4 * n - 1;
        let mut h = BandMatrix::default();
        h.reset(dim);
        let mut g = vec![0.0; dim];
        let mut sc = Scratch::default();
        evaluate(&band, &ctx, &weights, &stage, None, &mut sc, Some((&mut h, &mut g)));
        let get = |b: &Band, i: usize| {
            if i % 4 == 3 {
                b.dts[i / 4]
            } else {
                [b.poses[i / 4].x, b.poses[i / 4].y, b.poses[i / 4].theta][i % 4]
            }
        };
        let set = |b: &mut Band, i: usize, v: f64| {
            if i % 4 == 3 {
                b.dts[i / 4] = v;
            } else {
                let q = &mut b.poses[i / 4];
                match i % 4 {
                    0 => q.x = v,
                    1 => q.y = v,
                    _ => q.theta = v,
                }
            }
        };
        let eps = 1e-6;
        for i in 0..dim {
            let x = get(&band, i);
            let mut b1 = band.clone();
            set(&mut b1, i, x + eps);
            let mut b2 = band.clone();
            set(&mut b2, i, x - eps);
            let num = (evaluate(&b1, &ctx, &weights, &stage, None, &mut sc, None)
                - evaluate(&b2, &ctx, &weights, &stage, None, &mut sc, None))
                / (2.0 * eps);
            assert!(
                (2.0 * g[i] - num).abs() <= 1e-4 * (1.0 + num.abs()),
                "variable {i}: 2Jᵀr {} vs numeric {num}",
                2.0 * g[i]
            );
        }
        let mut f = h.clone();
        for i in 0..dim {
            f.add(i, i, 1e-9);
        }
        assert!(f.cholesky(), "JᵀJ + εI is positive definite");
    }
}
