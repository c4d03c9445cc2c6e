//! Seeded random dynamic scenarios for batch runs (`navband batch --random N --seed S`).
//!
//! Scenario `i` of seed `S` is drawn from ChaCha8 seeded with `S · 1_000_003 + i`:
//! - start (-5, U(-1, 1), 0) and goal (5, U(-1, 1), 0), a differential-drive vehicle with a
//!   circular footprint of radius 0.2 m, teb's default limits;
//! - 0 to 3 static circles (radius U(0.1, 0.3) m) with x in U(-3, 3), y in U(-1.5, 1.5);
//! - 1 to 3 moving point obstacles starting at x in U(-3, 3), y = ±U(2, 4), heading for the
//!   start-goal line at U(0.1, 0.35) m/s, each of one kind: constant velocity, constant
//!   acceleration (U(-0.02, 0.02) m/s² per axis), bouncing in the box (-6, -4)-(6, 4), or a
//!   random velocity redrawn every U(2, 5) s (σ 0.1 m/s, capped at 0.35 m/s);
//! - no obstacle within 1.2 m of the start or the goal; 60 s of simulated time.
//!
//! The result is an ordinary scenario: written as TOML it replays exactly with `navband run`.

use crate::obstacle::Shape;
use crate::scenario::file::{ObstacleSpec, Scenario, SimSpec, TruthMotion, VehicleSpec};
use crate::teb::TebParams;
use crate::vehicle::{Footprint, Kinematics};
use rand::{Rng, SeedableRng};

/// Which generator draws the random scenarios.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Generator {
    /// This module's: points crossing at constant velocity or acceleration, bouncing or
    /// walking at random, and static circles.
    #[default]
    Mixed,
    /// [`super::patterns`]: streams, head-on, overtaking, random walkers and bouncers.
    Patterns,
}

impl Generator {
    /// Every generator with its name.
    pub const ALL: [(&'static str, Generator); 2] = [("mixed", Generator::Mixed), ("patterns", Generator::Patterns)];

    /// The scenario `index` of `seed` from this generator.
    pub fn scenario(self, seed: u64, index: u64) -> Scenario {
        match self {
            Self::Mixed => scenario(seed, index),
            Self::Patterns => super::patterns::scenario(seed, index),
        }
    }

    /// The generator's name.
    pub fn name(self) -> &'static str {
        Self::ALL.iter().find(|(_, g)| *g == self).map_or("mixed", |(n, _)| n)
    }
}

impl std::str::FromStr for Generator {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        crate::fsio::parse_named(&Self::ALL, s)
    }
}

/// The random scenario `index` of `seed`.
pub fn scenario(seed: u64, index: u64) -> Scenario {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed.wrapping_mul(1_000_003).wrapping_add(index));
    let start = [-5.0, rng.random_range(-1.0..1.0), 0.0];
    let goal = [5.0, rng.random_range(-1.0..1.0), 0.0];
    let far = |x: f64, y: f64| {
        ((x - start[0]).powi(2) + (y - start[1]).powi(2)).sqrt() > 1.2
            && ((x - goal[0]).powi(2) + (y - goal[1]).powi(2)).sqrt() > 1.2
    };
    let mut obstacles = Vec::new();
    for _ in 0..rng.random_range(0..=3) {
        let (x, y) = (rng.random_range(-3.0..3.0), rng.random_range(-1.5..1.5));
        let r = rng.random_range(0.1..0.3);
        if far(x, y) {
            obstacles.push(ObstacleSpec {
                shape: Shape::Circle { radius: r },
                position: [x, y],
                velocity: None,
                acceleration: None,
                truth: None,
                label: None,
            });
        }
    }
    for _ in 0..rng.random_range(1..=3) {
        let x: f64 = rng.random_range(-3.0..3.0);
        let side = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let y = side * rng.random_range(2.0..4.0);
        let speed = rng.random_range(0.1..0.35);
        // Heading for a point on the start-goal line.
        let tx: f64 = rng.random_range(-3.0..3.0);
        let (dx, dy) = (tx - x, -y);
        let n = (dx * dx + dy * dy).sqrt();
        let v = [speed * dx / n, speed * dy / n];
        let kind = rng.random_range(0..4);
        let (acceleration, truth) = match kind {
            0 => (None, None),
            1 => (
                Some([rng.random_range(-0.02..0.02), rng.random_range(-0.02..0.02)]),
                None,
            ),
            2 => (
                None,
                Some(TruthMotion::Bounce {
                    min: [-6.0, -4.0],
                    max: [6.0, 4.0],
                }),
            ),
            _ => (
                None,
                Some(TruthMotion::RandomVelocity {
                    period: rng.random_range(2.0..5.0),
                    sigma: 0.1,
                    max_speed: 0.35,
                    seed: rng.random(),
                }),
            ),
        };
        if far(x, y) {
            obstacles.push(ObstacleSpec {
                shape: Shape::Point,
                position: [x, y],
                velocity: Some(v),
                acceleration,
                truth,
                label: None,
            });
        }
    }
    frame(
        format!("random-{seed}-{index}"),
        format!("navband batch --random, seed {seed}, scenario {index}"),
        (start, goal),
        obstacles,
    )
}

/// A generated scenario around its `obstacles`: a differential-drive vehicle with a circular
/// footprint of radius 0.2 m, at rest at `start`, teb's default parameters, default sim settings.
pub(crate) fn frame(
    name: String,
    description: String,
    (start, goal): ([f64; 3], [f64; 3]),
    obstacles: Vec<ObstacleSpec>,
) -> Scenario {
    Scenario {
        name,
        description,
        start,
        goal,
        start_velocity: [0.0, 0.0],
        vehicle: VehicleSpec {
            kinematics: Kinematics::DiffDrive,
            footprint: Footprint::Circular { radius: 0.2 },
            plant_limits: None,
        },
        obstacles,
        via_points: Vec::new(),
        map: None,
        costmap: None,
        planner: TebParams::default(),
        sim: SimSpec::default(),
    }
}
