//! Multi-object tracker: detections (centroid, optional extent) in, tracks out.
//!
//! Each update: every track is predicted by Δt with its per-axis constant-acceleration filters;
//! detection-track pairs are gated by the Mahalanobis distance of the innovation
//! (d² = Σ_axis y² / S, chi-square with 2 degrees of freedom); gated pairs fall into independent
//! clusters (union-find), and each cluster is assigned optimally (Hungarian, a track may stay
//! unassigned at the gate's cost); assigned tracks are updated, the rest count a miss. A new
//! track is born tentative from every unassigned detection and confirmed after `birth_hits` hits
//! in its last `birth_window` updates; a track dies after `death_misses` misses in a row (a
//! tentative one as soon as it can no longer reach its quota). Ids are never reused. A confirmed
//! track is moving when the velocity of a smoother constant-velocity filter run beside the CA
//! state is significant (vᵀ P_v⁻¹ v above `moving_significance`) and faster than
//! `min_moving_speed`: the CA velocity alone is too noisy to tell a still obstacle from a slow one.
//! A constant-velocity prediction extrapolates a third estimate, an IMM of a quiet and a
//! manoeuvring constant-velocity model ([`super::imm`]): smooth while the obstacle keeps its
//! course, quick after it turns.
//!
//! Each track also keeps its last [`HISTORY`] positions sampled every `history_period_s` (the
//! detection when hit, else the estimate): the history the `acv` predictor of people
//! ([`MotionPrediction::Acv`], `track::predict`) works on.

use super::assign::Assignment;
use super::imm::{Imm, ImmParams};
use super::kalman::{CaFilter, CvFilter, Formulation};
use super::predict::{acv_estimate, AcvParams};
use crate::geom::Vec2;
use crate::obstacle::{MotionPrediction, ObstacleMotion, PredictedObstacle, Shape, Spread};
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// A detection: an obstacle's centroid (m) and, if known, its radius (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Detection {
    /// Centroid (m).
    pub position: Vec2,
    /// Radius of the detected extent (m), 0 when unknown.
    pub radius: f64,
}

/// Positions a track keeps for the `acv` predictor (3.2 s at 0.4 s, as the ETH/UCY benchmark).
pub const HISTORY: usize = 8;

/// Tracker parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackerParams {
    /// White-acceleration standard deviation of the motion model (m/s²).
    pub sigma_a: f64,
    /// Standard deviation of a detection's position (m).
    pub measurement_std: f64,
    /// Mahalanobis gate (chi-square, 2 dof); 11.8 keeps 99.7% of true detections.
    pub gate: f64,
    /// Hits needed to confirm a track (M of N).
    pub birth_hits: u32,
    /// Window of updates for the hit count (N), at most 32.
    pub birth_window: u32,
    /// Consecutive misses after which a confirmed track is deleted (K).
    pub death_misses: u32,
    /// Chi-square (2 dof) threshold on vᵀ P_v⁻¹ v for "moving"; 9.21 is 99%.
    pub moving_significance: f64,
    /// Speed below which a track is static whatever its significance (m/s).
    pub min_moving_speed: f64,
    /// White-acceleration standard deviation of the constant-velocity filter that decides
    /// moving or static (m/s²): smoother than the CA state, so a still obstacle does not flicker.
    pub classifier_sigma_a: f64,
    /// Standard deviation of a new track's velocity (m/s).
    pub initial_velocity_std: f64,
    /// Standard deviation of a new track's acceleration (m/s²).
    pub initial_acceleration_std: f64,
    /// The optimiser counts the clearance to a moving track less this many standard deviations
    /// of its predicted position (its covariance propagated at constant velocity); 0: none.
    pub prediction_margin_sigmas: f64,
    /// Largest such margin (m).
    pub prediction_margin_max_m: f64,
    /// How a moving track's motion is predicted for the planners.
    pub prediction: MotionPrediction,
    /// Settings of the `acv` prediction.
    pub acv: AcvParams,
    /// Settings of the IMM velocity estimate a `constant_velocity` prediction extrapolates.
    pub imm: ImmParams,
    /// Time between two samples of a track's history (s).
    pub history_period_s: f64,
}

impl Default for TrackerParams {
    fn default() -> Self {
        Self {
            sigma_a: 0.2,
            measurement_std: 0.1,
            gate: 11.8,
            birth_hits: 3,
            birth_window: 5,
            death_misses: 10,
            moving_significance: 9.21,
            min_moving_speed: 0.1,
            classifier_sigma_a: 0.05,
            initial_velocity_std: 1.0,
            initial_acceleration_std: 1.0,
            prediction_margin_sigmas: 1.0,
            prediction_margin_max_m: 0.5,
            prediction: MotionPrediction::ConstantVelocity,
            acv: AcvParams::default(),
            imm: ImmParams::default(),
            history_period_s: 0.4,
        }
    }
}

/// One tracked obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Stable id, never reused.
    pub id: u64,
    fx: CaFilter,
    fy: CaFilter,
    /// Constant-velocity filters that decide moving or static.
    cx: CvFilter,
    cy: CvFilter,
    /// The IMM velocity estimate (quiet and manoeuvring constant-velocity models).
    imm: Imm,
    /// Whether the track has reached its hit quota.
    pub confirmed: bool,
    /// Bit k set: hit k updates ago.
    hits: u32,
    /// Consecutive misses.
    pub misses: u32,
    /// Updates since birth.
    pub age: u32,
    /// Last detected radius (m).
    pub radius: f64,
    /// Whether the velocity estimate is significant (see the module doc).
    pub moving: bool,
    /// The sampled history, oldest first (`history[..history_len]`).
    history: [Vec2; HISTORY],
    history_len: usize,
    /// Time since the last history sample (s).
    since_sample: f64,
    /// This update's detection, if the track was hit.
    detected: Option<Vec2>,
}

impl Track {
    /// Position estimate (m).
    pub fn position(&self) -> Vec2 {
        Vec2::new(self.fx.position(), self.fy.position())
    }
    /// Velocity estimate (m/s).
    pub fn velocity(&self) -> Vec2 {
        Vec2::new(self.fx.velocity(), self.fy.velocity())
    }
    /// Acceleration estimate (m/s²).
    pub fn acceleration(&self) -> Vec2 {
        Vec2::new(self.fx.acceleration(), self.fy.acceleration())
    }
    /// Covariance of (x, y, vx, vy, ax, ay) per axis: the x filter's and the y filter's 3x3.
    pub fn covariance(&self) -> (Matrix3<f64>, Matrix3<f64>) {
        (self.fx.p, self.fy.p)
    }
    /// The track's predicted motion from now: constant acceleration when moving, static otherwise.
    pub fn motion(&self) -> ObstacleMotion {
        if self.moving {
            ObstacleMotion::ConstantAcceleration {
                position: self.position(),
                velocity: self.velocity(),
                acceleration: self.acceleration(),
            }
        } else {
            ObstacleMotion::Static {
                position: self.position(),
            }
        }
    }
    /// The track as the planners are given it, without an uncertainty margin: a circle of its
    /// radius, predicted at the IMM velocity when moving (its noisy
    /// acceleration, extrapolated over a 20 s band, would move it metres off), fixed otherwise.
    pub fn predicted_obstacle(&self) -> PredictedObstacle {
        let shape = Shape::Circle { radius: self.radius };
        if self.moving {
            PredictedObstacle::moving(shape, self.cv_motion())
        } else {
            PredictedObstacle::fixed(shape, self.position())
        }
    }
    /// The sampled history of positions (m), oldest first, every `history_period_s`.
    pub fn history(&self) -> &[Vec2] {
        &self.history[..self.history_len]
    }

    /// The track as the planners are given it under `p.prediction`: a circle of its radius,
    /// fixed when not moving (or frozen), else predicted by the chosen model; with the
    /// uncertainty of its predicted position when `p.prediction_margin_sigmas` > 0 (the
    /// covariance of the filter whose velocity the prediction uses).
    pub fn prediction(&self, p: &TrackerParams) -> PredictedObstacle {
        let shape = Shape::Circle { radius: self.radius };
        if !self.moving || p.prediction == MotionPrediction::Frozen {
            return PredictedObstacle::fixed(shape, self.position());
        }
        let (px, py) = self.covariance();
        let ca = |m: &Matrix3<f64>| (m[(0, 0)], m[(0, 1)], m[(1, 1)]);
        let ((vx, cx), (vy, cy)) = (self.imm.axis(0), self.imm.axis(1));
        let cv = |m: &Matrix2<f64>| (m[(0, 0)], m[(0, 1)], m[(1, 1)]);
        let smooth = [cv(&cx), cv(&cy)];
        let imm = ObstacleMotion::ConstantVelocity {
            position: self.position(),
            velocity: Vec2::new(vx[1], vy[1]),
        };
        let (motion, axes) = match p.prediction {
            MotionPrediction::ConstantAcceleration => (self.motion(), [ca(&px), ca(&py)]),
            MotionPrediction::CaVelocity => (self.ca_velocity_motion(), [ca(&px), ca(&py)]),
            MotionPrediction::Acv if self.history_len >= 3 && p.history_period_s > 0.0 => {
                match acv_estimate(&p.acv, self.history(), p.history_period_s) {
                    Some(e) => (
                        ObstacleMotion::DiffusingHeading {
                            position: self.position(),
                            velocity: e.velocity,
                            diffusion: e.diffusion,
                        },
                        [(e.position_var, 0.0, e.velocity_var); 2],
                    ),
                    None => (imm, smooth),
                }
            }
            _ => (imm, smooth),
        };
        let o = PredictedObstacle::moving(shape, motion);
        if p.prediction_margin_sigmas > 0.0 {
            o.with_spread(Spread {
                axes,
                sigmas: p.prediction_margin_sigmas,
                max_m: p.prediction_margin_max_m,
            })
        } else {
            o
        }
    }

    /// The IMM velocity estimate (m/s): what a constant-velocity prediction extrapolates.
    pub fn imm_velocity(&self) -> Vec2 {
        let v = self.imm.velocity();
        Vec2::new(v[0], v[1])
    }

    /// Constant velocity at the IMM velocity.
    fn cv_motion(&self) -> ObstacleMotion {
        ObstacleMotion::ConstantVelocity {
            position: self.position(),
            velocity: self.imm_velocity(),
        }
    }

    /// Constant velocity at the CA filter's velocity.
    fn ca_velocity_motion(&self) -> ObstacleMotion {
        ObstacleMotion::ConstantVelocity {
            position: self.position(),
            velocity: self.velocity(),
        }
    }

    /// Predicted position `t` (s) from now (m).
    pub fn position_at(&self, t: f64) -> Vec2 {
        self.motion().position_at(t)
    }
    fn hit_count(&self, window: u32) -> u32 {
        let mask = if window >= 32 { u32::MAX } else { (1u32 << window) - 1 };
        (self.hits & mask).count_ones()
    }
}

/// The tracker, with buffers reused across updates.
#[derive(Debug, Default)]
pub struct Tracker {
    params: TrackerParams,
    tracks: Vec<Track>,
    next_id: u64,
    order: Vec<u32>,
    pairs: Vec<(u32, u32, f64)>,
    parent: Vec<u32>,
    det_used: Vec<bool>,
    assign: Assignment,
    cost: Vec<f64>,
    out: Vec<usize>,
}

impl Tracker {
    /// A tracker with `params`.
    pub fn new(params: TrackerParams) -> Self {
        Self {
            params,
            ..Self::default()
        }
    }

    /// All tracks, tentative ones included, in id order.
    pub fn tracks(&self) -> &[Track] {
        &self.tracks
    }

    /// Confirmed tracks in id order.
    pub fn confirmed(&self) -> impl Iterator<Item = &Track> {
        self.tracks.iter().filter(|t| t.confirmed)
    }

    /// The confirmed tracks as the planners are given them ([`Track::prediction`] under the
    /// tracker's parameters).
    pub fn predicted_obstacles(&self) -> impl Iterator<Item = PredictedObstacle> + '_ {
        self.confirmed().map(move |t| t.prediction(&self.params))
    }

    fn find(parent: &mut [u32], mut i: u32) -> u32 {
        while parent[i as usize] != i {
            let p = parent[i as usize];
            parent[i as usize] = parent[p as usize];
            i = p;
        }
        i
    }

    /// Advances all tracks by `dt` (s) and incorporates `detections`; non-finite detections are
    /// ignored. Stages: predict, gate, associate, correct, maintain (birth confirmation,
    /// static/moving classification, death), and birth of tracks from unused detections.
    pub fn update(&mut self, dt: f64, detections: &[Detection]) {
        self.predict(dt);
        self.gate(detections);
        let assigned = self.associate(detections.len());
        let hit = self.correct(detections, &assigned);
        self.record(dt);
        self.maintain(&hit);
        self.birth(detections);
    }

    fn predict(&mut self, dt: f64) {
        for t in &mut self.tracks {
            t.fx.predict(dt);
            t.fy.predict(dt);
            t.cx.predict(dt);
            t.cy.predict(dt);
            t.imm.predict(dt, &self.params.imm);
            t.age += 1;
            t.hits <<= 1;
            t.detected = None;
        }
    }

    /// Samples each track's history every `history_period_s`: the detection when hit, else the
    /// estimate.
    fn record(&mut self, dt: f64) {
        let period = self.params.history_period_s;
        for t in &mut self.tracks {
            t.since_sample += dt;
            if t.since_sample < period - 1e-6 {
                continue;
            }
            t.since_sample = 0.0;
            let z = t.detected.unwrap_or_else(|| t.position());
            if t.history_len == HISTORY {
                t.history.copy_within(1.., 0);
                t.history[HISTORY - 1] = z;
            } else {
                t.history[t.history_len] = z;
                t.history_len += 1;
            }
        }
    }

    /// Gated (track, detection, squared Mahalanobis distance) pairs into `self.pairs`.
    fn gate(&mut self, detections: &[Detection]) {
        let p = &self.params;
        let nd = detections.len();
        // Gating: detections sorted by x; each track scans the strip its gate can reach.
        self.order.clear();
        self.order.extend((0..nd as u32).filter(|&j| {
            let d = detections[j as usize].position;
            d.x.is_finite() && d.y.is_finite()
        }));
        self.order.sort_by(|&a, &b| {
            detections[a as usize]
                .position
                .x
                .total_cmp(&detections[b as usize].position.x)
        });
        self.pairs.clear();
        for (i, t) in self.tracks.iter().enumerate() {
            let (sx, sy) = (t.fx.innovation_variance(), t.fy.innovation_variance());
            let reach = (p.gate * sx.max(sy)).sqrt();
            let tp = t.position();
            let lo = self
                .order
                .partition_point(|&j| detections[j as usize].position.x < tp.x - reach);
            for &j in &self.order[lo..] {
                let d = detections[j as usize].position;
                if d.x > tp.x + reach {
                    break;
                }
                let (dx, dy) = (d.x - tp.x, d.y - tp.y);
                let d2 = dx * dx / sx + dy * dy / sy;
                if d2 <= p.gate {
                    self.pairs.push((i as u32, j, d2));
                }
            }
        }
    }

    /// The (track, detection) assignment: single pairs directly, each cluster of tracks and
    /// detections joined by gated pairs by the Hungarian method.
    fn associate(&mut self, nd: usize) -> Vec<(u32, u32)> {
        let nt = self.tracks.len();
        let gate = self.params.gate;
        // Clusters of tracks and detections joined by gated pairs (union-find over nt + nd nodes).
        self.parent.clear();
        self.parent.extend(0..(nt + nd) as u32);
        for &(i, j, _) in &self.pairs {
            let (a, b) = (
                Self::find(&mut self.parent, i),
                Self::find(&mut self.parent, nt as u32 + j),
            );
            if a != b {
                self.parent[a as usize] = b;
            }
        }
        let mut assigned: Vec<(u32, u32)> = Vec::new();
        // Pairs grouped by the root of their cluster.
        let mut by_root: Vec<(u32, u32, u32, f64)> = Vec::with_capacity(self.pairs.len());
        for &(i, j, d2) in &self.pairs {
            by_root.push((Self::find(&mut self.parent, i), i, j, d2));
        }
        by_root.sort_by_key(|e| (e.0, e.1, e.2));
        let mut k = 0;
        while k < by_root.len() {
            let root = by_root[k].0;
            let end = by_root[k..]
                .iter()
                .position(|e| e.0 != root)
                .map_or(by_root.len(), |e| k + e);
            let group = &by_root[k..end];
            if group.len() == 1 {
                assigned.push((group[0].1, group[0].2));
            } else {
                let mut rows: Vec<u32> = group.iter().map(|e| e.1).collect();
                rows.dedup();
                let mut cols: Vec<u32> = group.iter().map(|e| e.2).collect();
                cols.sort_unstable();
                cols.dedup();
                // Columns: the detections, then one "unassigned" column per track at the gate.
                let (n, m) = (rows.len(), cols.len() + rows.len());
                self.cost.clear();
                self.cost.resize(n * m, 1e12);
                for (r, _) in rows.iter().enumerate() {
                    self.cost[r * m + cols.len() + r] = gate;
                }
                for e in group {
                    let r = rows
                        .binary_search(&e.1)
                        .unwrap_or_else(|_| unreachable!("row of its own group"));
                    let c = cols
                        .binary_search(&e.2)
                        .unwrap_or_else(|_| unreachable!("column of its own group"));
                    self.cost[r * m + c] = e.3;
                }
                self.assign.solve(&self.cost, n, m, &mut self.out);
                for (r, &c) in self.out.iter().enumerate() {
                    if c < cols.len() {
                        assigned.push((rows[r], cols[c]));
                    }
                }
            }
            k = end;
        }
        assigned
    }

    /// Updates each assigned track with its detection; which tracks were hit.
    fn correct(&mut self, detections: &[Detection], assigned: &[(u32, u32)]) -> Vec<bool> {
        let (nt, nd) = (self.tracks.len(), detections.len());
        self.det_used.clear();
        self.det_used.resize(nd, false);
        let mut hit = vec![false; nt];
        for &(i, j) in assigned {
            let t = &mut self.tracks[i as usize];
            let d = detections[j as usize];
            // Gated detections are within the filter's own gate (infinite here), so these succeed.
            let _ = t.fx.update(d.position.x);
            let _ = t.fy.update(d.position.y);
            let _ = t.cx.update(d.position.x);
            let _ = t.cy.update(d.position.y);
            t.imm.update(Vector2::new(d.position.x, d.position.y));
            t.radius = d.radius;
            t.detected = Some(d.position);
            t.hits |= 1;
            t.misses = 0;
            hit[i as usize] = true;
            self.det_used[j as usize] = true;
        }
        hit
    }

    /// Misses, birth confirmation, static/moving classification, and death.
    fn maintain(&mut self, hit: &[bool]) {
        let p = &self.params;
        for (t, h) in self.tracks.iter_mut().zip(hit) {
            if !h {
                t.misses += 1;
            }
            if !t.confirmed && t.hit_count(p.birth_window) >= p.birth_hits {
                t.confirmed = true;
            }
            let (vx, vy) = (t.cx.velocity(), t.cy.velocity());
            let sig = vx * vx / t.cx.p[(1, 1)] + vy * vy / t.cy.p[(1, 1)];
            t.moving = t.confirmed && sig > p.moving_significance && vx.hypot(vy) > p.min_moving_speed;
        }
        self.tracks.retain(|t| {
            if t.confirmed {
                t.misses < p.death_misses
            } else {
                // A tentative track dies once its window can no longer hold birth_hits hits.
                let remaining = p.birth_window.saturating_sub(t.age + 1);
                t.hit_count(p.birth_window) + remaining >= p.birth_hits && t.misses < p.death_misses
            }
        });
    }

    /// New tentative tracks from the detections no track took.
    fn birth(&mut self, detections: &[Detection]) {
        let p = self.params.clone();
        let r = p.measurement_std * p.measurement_std;
        let p0 = Matrix3::from_diagonal(&Vector3::new(
            r,
            p.initial_velocity_std.powi(2),
            p.initial_acceleration_std.powi(2),
        ));
        for (j, d) in detections.iter().enumerate() {
            if self.det_used[j] || !(d.position.x.is_finite() && d.position.y.is_finite()) {
                continue;
            }
            let mk = |z: f64| CaFilter::new(Vector3::new(z, 0.0, 0.0), p0, p.sigma_a, r, Formulation::Standard);
            let cv0 = Matrix2::from_diagonal(&Vector2::new(r, p.initial_velocity_std.powi(2)));
            let mkc = |z: f64| {
                CvFilter::new(
                    Vector2::new(z, 0.0),
                    cv0,
                    p.classifier_sigma_a,
                    r,
                    Formulation::Standard,
                )
            };
            self.tracks.push(Track {
                id: self.next_id,
                fx: mk(d.position.x),
                fy: mk(d.position.y),
                cx: mkc(d.position.x),
                cy: mkc(d.position.y),
                imm: Imm::new(
                    Vector2::new(d.position.x, d.position.y),
                    r,
                    p.initial_velocity_std,
                    &p.imm,
                ),
                confirmed: p.birth_hits <= 1,
                hits: 1,
                misses: 0,
                age: 0,
                radius: d.radius,
                moving: false,
                history: [d.position; HISTORY],
                history_len: 1,
                since_sample: 0.0,
                detected: Some(d.position),
            });
            self.next_id += 1;
        }
    }
}
