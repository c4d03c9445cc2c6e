//! A robot among a recorded crowd: the people of an ETH/UCY recording replayed as the true
//! obstacles (circles of [`PERSON_RADIUS_M`] moving along their recorded tracks, linearly
//! interpolated, present only while their track lasts; they do not react to the robot), and a
//! differential-drive robot driving between seeded start and goal points across the scene.
//!
//! Pairs: start and goal uniform in the box between the 5th and 95th percentiles of every recorded
//! position, at least half the box's diagonal apart; the start time uniform over the recording;
//! the start at least 1 m from everyone present then. Perception: noisy centroids (0.05 m)
//! through the tracker, whose prediction each [`Variant`] chooses. A contact while the robot
//! stands still or gives way (moves towards the person at 0.05 m/s or less) is counted and the
//! run goes on (the person walks through); a contact while it moves into the person ends the run
//! as the robot's collision.

use super::batch::{failed_names, worst_cycle_p99_ms, Job};
use super::log::Metrics;
use super::outcome::{Outcome, RunStop};
use crate::obstacle::recorded::{Recording, SAMPLE_PERIOD_S};
use crate::obstacle::{MotionPrediction, Shape};
use crate::scenario::file::{ObstacleSpec, PerceptionKind, Scenario, TruthMotion};
use crate::vehicle::Footprint;
use rand::{Rng, SeedableRng};
use serde::Serialize;

/// A person's radius (m).
pub const PERSON_RADIUS_M: f64 = 0.25;
/// The robot's radius (m).
pub const ROBOT_RADIUS_M: f64 = 0.3;
/// The robot's top speed (m/s).
pub const ROBOT_MAX_SPEED: f64 = 1.0;
/// Seed salt of the pairs, so that crowd pairs do not repeat another generator's draws.
const SALT: u64 = 0x0c40_d5ee_d000_0001;

/// How the planner is told the people will move: the side-by-side comparison of a crowd run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Variant {
    /// navband's predictor for people (`acv`).
    Acv,
    /// `acv`, its uncertainty kept as extra clearance (1σ, at most 0.5 m).
    AcvInflated,
    /// The paper's constant-acceleration filter, extrapolating its acceleration.
    PaperCa,
    /// People frozen where they are seen (what teb_local_planner does with costmap obstacles).
    Frozen,
}

impl Variant {
    /// Every variant with its name, in report order.
    pub const ALL: [(&'static str, Variant); 4] = [
        ("acv", Variant::Acv),
        ("acv-inflated", Variant::AcvInflated),
        ("paper-ca", Variant::PaperCa),
        ("frozen", Variant::Frozen),
    ];

    /// The variant's name.
    pub fn name(self) -> &'static str {
        Self::ALL.iter().find(|(_, v)| *v == self).map_or("", |(n, _)| n)
    }

    fn prediction(self) -> (MotionPrediction, f64) {
        match self {
            Self::Acv => (MotionPrediction::Acv, 0.0),
            Self::AcvInflated => (MotionPrediction::Acv, 1.0),
            Self::PaperCa => (MotionPrediction::ConstantAcceleration, 0.0),
            Self::Frozen => (MotionPrediction::Frozen, 0.0),
        }
    }
}

impl std::str::FromStr for Variant {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        crate::fsio::parse_named(&Self::ALL, s)
    }
}

/// One start-goal pair in a recording.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pair {
    /// Index in the draw.
    pub index: u64,
    /// Recording time at which the robot starts (s).
    pub start_s: f64,
    /// Start [x m, y m, θ rad] (facing the goal).
    pub start: [f64; 3],
    /// Goal [x m, y m, θ rad].
    pub goal: [f64; 3],
}

impl Pair {
    /// The straight-line distance from start to goal (m).
    pub fn distance(&self) -> f64 {
        (self.goal[0] - self.start[0]).hypot(self.goal[1] - self.start[1])
    }
}

/// The recording's tracks as timed samples [t (s), x (m), y (m)].
fn timed(rec: &Recording) -> Vec<Vec<[f64; 3]>> {
    let per_frame = SAMPLE_PERIOD_S / rec.frame_step.max(1) as f64;
    rec.tracks
        .iter()
        .map(|t| {
            t.frames
                .iter()
                .zip(&t.positions)
                .map(|(&f, p)| [f as f64 * per_frame, p.x, p.y])
                .collect()
        })
        .collect()
}

/// Position of a timed track at `t` if it is present then.
fn at(track: &[[f64; 3]], t: f64) -> Option<(f64, f64)> {
    let k = track.partition_point(|s| s[0] <= t);
    if k == 0 || (k == track.len() && t > track[k - 1][0]) {
        return None;
    }
    if k == track.len() {
        return Some((track[k - 1][1], track[k - 1][2]));
    }
    let (a, b) = (track[k - 1], track[k]);
    let f = (t - a[0]) / (b[0] - a[0]);
    Some((a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])))
}

/// `n` seeded start-goal pairs across the recording (module doc).
pub fn pairs(rec: &Recording, n: u64, seed: u64) -> Vec<Pair> {
    let tracks = timed(rec);
    let pct = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (crate::stats::percentile(&v, 0.05), crate::stats::percentile(&v, 0.95))
    };
    let xs: Vec<f64> = tracks.iter().flatten().map(|s| s[1]).collect();
    let ys: Vec<f64> = tracks.iter().flatten().map(|s| s[2]).collect();
    let ts: Vec<f64> = tracks.iter().flatten().map(|s| s[0]).collect();
    let ((x0, x1), (y0, y1)) = (pct(xs), pct(ys));
    let t0 = ts.iter().copied().fold(f64::INFINITY, f64::min);
    let t1 = ts.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let diagonal = (x1 - x0).hypot(y1 - y0);
    let mut out = Vec::new();
    for index in 0..n {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64((seed ^ SALT).wrapping_mul(1_000_003).wrapping_add(index));
        // A draw that finds no clear start after many tries is skipped (a scene packed wall to
        // wall); the pairs keep their indices.
        for _ in 0..1000 {
            let start_s = if t1 > t0 { rng.random_range(t0..t1) } else { t0 };
            let s = (rng.random_range(x0..=x1), rng.random_range(y0..=y1));
            let g = (rng.random_range(x0..=x1), rng.random_range(y0..=y1));
            let d = (g.0 - s.0).hypot(g.1 - s.1);
            let clear = tracks
                .iter()
                .filter_map(|tr| at(tr, start_s))
                .all(|p| (p.0 - s.0).hypot(p.1 - s.1) >= 1.0);
            if d >= 0.5 * diagonal && clear {
                let heading = (g.1 - s.1).atan2(g.0 - s.0);
                out.push(Pair {
                    index,
                    start_s,
                    start: [s.0, s.1, heading],
                    goal: [g.0, g.1, heading],
                });
                break;
            }
        }
    }
    out
}

/// The closed-loop scenario of `pair` in `rec` under `variant`: the people whose tracks overlap
/// the run, the robot (differential drive, radius 0.3 m, 1 m/s), centroid perception.
pub fn scenario(rec: &Recording, name: &str, pair: &Pair, variant: Variant) -> Scenario {
    let max_time = 3.0 * pair.distance() / ROBOT_MAX_SPEED + 20.0;
    let obstacles = timed(rec)
        .into_iter()
        .zip(&rec.tracks)
        .filter(|(tr, _)| {
            let (first, last) = (tr[0][0], tr[tr.len() - 1][0]);
            last >= pair.start_s && first <= pair.start_s + max_time
        })
        .map(|(tr, track)| {
            let samples: Vec<[f64; 3]> = tr.iter().map(|s| [s[0] - pair.start_s, s[1], s[2]]).collect();
            ObstacleSpec {
                shape: Shape::Circle {
                    radius: PERSON_RADIUS_M,
                },
                position: [samples[0][1], samples[0][2]],
                velocity: None,
                acceleration: None,
                truth: Some(TruthMotion::Recorded { samples }),
                label: Some(format!("{}", track.id)),
            }
        })
        .collect();
    let mut sc = super::random::frame(
        format!("crowd-{name}-{}-{}", pair.index, variant.name()),
        format!(
            "navband crowd: {} at {:.1} s, pair {}, {}",
            rec.path.display(),
            pair.start_s,
            pair.index,
            variant.name()
        ),
        (pair.start, pair.goal),
        obstacles,
    );
    sc.vehicle.footprint = Footprint::Circular { radius: ROBOT_RADIUS_M };
    let r = &mut sc.planner.robot;
    r.max_vel_x = ROBOT_MAX_SPEED;
    r.max_vel_x_backwards = 0.3;
    r.max_vel_theta = 1.0;
    r.acc_lim_x = 1.0;
    r.acc_lim_theta = 2.0;
    sc.planner.obstacles.min_obstacle_dist = 0.25;
    sc.planner.obstacles.inflation_dist = 0.35;
    let (prediction, sigmas) = variant.prediction();
    sc.sim.perception = PerceptionKind::Centroids;
    sc.sim.noise_std_m = 0.05;
    sc.sim.prediction = prediction;
    sc.sim.prediction_margin_sigmas = sigmas;
    sc.sim.count_contacts_not_at_fault = true;
    sc.sim.max_time_s = max_time;
    sc
}

/// The jobs of `pairs` in `rec` under each of `variants`, variant-major.
pub fn jobs(rec: &Recording, name: &str, pairs: &[Pair], variants: &[Variant]) -> Vec<Job> {
    variants
        .iter()
        .flat_map(|&v| pairs.iter().map(move |p| (scenario(rec, name, p, v), None)))
        .collect()
}

/// A median and a 5th percentile (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread2 {
    /// Median.
    pub median: f64,
    /// 5th percentile.
    pub p5: f64,
}

/// A median (s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Median {
    /// Median.
    pub median: f64,
}

/// What one variant did over the pairs of a crowd run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrowdSummary {
    /// The variant.
    pub variant: Variant,
    /// Runs.
    pub runs: usize,
    /// Runs that reached the goal.
    pub reached_goal: usize,
    /// Runs that ended in a contact while the robot moved into the person (its collisions).
    pub robot_collisions: usize,
    /// Contacts while the robot stood still or gave way, over all runs (a person walked into it).
    pub standing_contacts: usize,
    /// Runs stopped by the time limit.
    pub timeouts: usize,
    /// Runs the navigator gave up (no progress, no feasible band).
    pub gave_up: usize,
    /// Per run the smallest clearance between robot and person (m; negative: a person walked into it).
    pub min_distance_m: Spread2,
    /// Mean time per run within 0.5 m of a person (clearance below 0.5 m) (s).
    pub personal_space_intrusions_s: f64,
    /// Over the runs that reached the goal.
    pub time_to_goal_s: Median,
    /// Median over reached runs of the driven length over the straight line.
    pub path_length_ratio: f64,
    /// Largest per-run 99th-percentile planning time (ms; wall clock).
    pub cycle_ms_p99: f64,
    /// Runs that failed (not reached or a collision).
    pub failed: Vec<String>,
}

impl CrowdSummary {
    /// The variant's name.
    pub fn variant_name(&self) -> &'static str {
        self.variant.name()
    }
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    crate::stats::percentile(v, 0.5)
}

/// The summary of one variant's runs `metrics` over `pairs` (in the same order).
pub fn summarize(variant: Variant, pairs: &[Pair], metrics: &[Metrics]) -> CrowdSummary {
    let mut clear: Vec<f64> = metrics
        .iter()
        .map(|m| m.min_clearance_m)
        .filter(|c| c.is_finite())
        .collect();
    clear.sort_by(f64::total_cmp);
    let reached: Vec<(&Pair, &Metrics)> = pairs.iter().zip(metrics).filter(|(_, m)| m.reached_goal).collect();
    let mut times: Vec<f64> = reached.iter().filter_map(|(_, m)| m.time_to_goal_s).collect();
    let mut ratios: Vec<f64> = reached
        .iter()
        .map(|(p, m)| m.path_length_m / p.distance().max(1e-9))
        .collect();
    let stopped = |pred: &dyn Fn(&RunStop) -> bool| {
        metrics
            .iter()
            .filter(|m| m.outcome == Outcome::SafeStop && m.stop.as_ref().is_some_and(pred))
            .count()
    };
    CrowdSummary {
        variant,
        runs: metrics.len(),
        reached_goal: metrics.iter().filter(|m| m.reached_goal).count(),
        robot_collisions: metrics.iter().filter(|m| m.collision).count(),
        standing_contacts: metrics.iter().map(|m| m.standing_contacts).sum(),
        timeouts: stopped(&|s| matches!(s, RunStop::TimeLimit { .. })),
        gave_up: stopped(&|s| matches!(s, RunStop::Navigator { .. })),
        min_distance_m: Spread2 {
            median: if clear.is_empty() {
                0.0
            } else {
                crate::stats::percentile(&clear, 0.5)
            },
            p5: if clear.is_empty() {
                0.0
            } else {
                crate::stats::percentile(&clear, 0.05)
            },
        },
        personal_space_intrusions_s: metrics.iter().map(|m| m.close_s).sum::<f64>() / metrics.len().max(1) as f64,
        time_to_goal_s: Median {
            median: median(&mut times),
        },
        path_length_ratio: median(&mut ratios),
        cycle_ms_p99: worst_cycle_p99_ms(metrics),
        failed: failed_names(metrics),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn crossing() -> Recording {
        // Two people crossing a 10 m square for 40 s, and one standing in a corner.
        let mut s = String::new();
        for i in 0..100 {
            let f = 10 * i;
            let x = -5.0 + 0.1 * i as f64;
            s += &format!("{f} 1 {x:.2} 0\n{f} 2 0 {x:.2}\n{f} 3 4.5 4.5\n");
        }
        Recording::parse(Path::new("crossing.txt"), &s).unwrap()
    }

    #[test]
    fn pairs_are_seeded_clear_and_across_the_scene() {
        let r = crossing();
        let p = pairs(&r, 20, 7);
        assert_eq!(p, pairs(&r, 20, 7));
        assert_ne!(p, pairs(&r, 20, 8));
        assert_eq!(p.len(), 20);
        for q in &p {
            assert!(q.distance() >= 4.0, "{q:?}");
            assert!((0.0..40.0).contains(&q.start_s));
            let sc = scenario(&r, "crossing", q, Variant::Acv);
            // Written and read back as a scenario file (the replay of a failure).
            let text = toml::to_string(&sc).unwrap();
            assert_eq!(Scenario::parse(Path::new("crowd.toml"), &text).unwrap(), sc);
            assert_eq!(sc.sim.prediction, MotionPrediction::Acv);
            assert!(!sc.obstacles.is_empty());
        }
        assert_eq!("acv-inflated".parse::<Variant>(), Ok(Variant::AcvInflated));
    }
}
