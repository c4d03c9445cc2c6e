//! A second generator of random scenarios, with motion patterns the first
//! ([`super::random`]) does not draw: people in streams, head-on, overtaking, walking at random
//! and bouncing (`navband batch --random N --generator patterns`).
//!
//! Scenario `i` of seed `S` is drawn from ChaCha8 seeded with `S · 1_000_003 + i` XOR
//! [`SALT`] (so it shares no draws with the first generator):
//! - start (-6, U(-1, 1), 0), goal (6, U(-1, 1), 0); a differential-drive vehicle with a circular
//!   footprint of radius 0.2 m and teb's default limits (0.4 m/s forward, 0.2 m/s backwards);
//!   90 s of simulated time;
//! - 0 to 2 static circles (radius U(0.2, 0.4) m) at x in U(-3, 3), y in U(-1.5, 1.5);
//! - walkers: circles of radius U(0.15, 0.3) m in one pattern, drawn uniformly:
//!   - **stream**: 3 to 5 walkers in a column crossing the route at x in U(-3, 3) (each ±0.3 m),
//!     U(2.0, 3.5) m apart, all at one speed U(0.25, 0.45) m/s, up or down;
//!   - **head-on**: 1 to 3 walkers from x in U(1, 5) near the route (±0.4 m) toward the start
//!     at U(0.2, 0.5) m/s — as fast as the robot, faster than it backs away;
//!   - **overtaking**: 1 or 2 walkers from behind the start (x in U(-9.5, -8)) along the route
//!     at U(0.5, 0.7) m/s, faster than the robot drives;
//!   - **random walkers**: 3 to 6 walkers anywhere in x in U(-4, 4), y in U(-3, 3), their
//!     velocity redrawn every U(1, 3) s (σ 0.15 m/s per axis, capped at 0.45 m/s);
//!   - **bouncers**: 2 to 4 walkers at U(0.2, 0.45) m/s in any direction, bouncing in the box
//!     (-7, -3)-(7, 3);
//! - no walker within 1.5 m of the start, and no obstacle within 1.2 m of the start or the goal
//!   at t = 0.
//!
//! Walkers do not react to the robot. The result is an ordinary scenario: written as TOML it
//! replays exactly with `navband run`.

use crate::obstacle::Shape;
use crate::scenario::file::{ObstacleSpec, Scenario, TruthMotion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Mixed into the seed so this generator's draws differ from the first's.
pub const SALT: u64 = 0x7061_7474_6572_6e73;

/// The motion pattern of a scenario's walkers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pattern {
    /// A column crossing the route.
    Stream,
    /// Walkers toward the robot along the route.
    HeadOn,
    /// Walkers from behind, faster than the robot.
    Overtaking,
    /// Walkers whose velocity is redrawn every few seconds.
    RandomWalkers,
    /// Walkers bouncing in a box.
    Bouncers,
}

impl Pattern {
    /// A short stable name (it appears in the scenario's description).
    pub fn name(self) -> &'static str {
        match self {
            Self::Stream => "stream",
            Self::HeadOn => "head-on",
            Self::Overtaking => "overtaking",
            Self::RandomWalkers => "random walkers",
            Self::Bouncers => "bouncers",
        }
    }
}

fn walker(position: [f64; 2], velocity: [f64; 2], radius: f64, truth: Option<TruthMotion>) -> ObstacleSpec {
    ObstacleSpec {
        shape: Shape::Circle { radius },
        position,
        velocity: Some(velocity),
        acceleration: None,
        truth,
        label: None,
    }
}

/// A velocity of `speed` (m/s) in a uniformly drawn direction.
fn any_direction(rng: &mut ChaCha8Rng, speed: f64) -> [f64; 2] {
    let a = rng.random_range(0.0..std::f64::consts::TAU);
    [speed * a.cos(), speed * a.sin()]
}

/// The walkers of `pattern`, with the route's y at x (m).
fn walkers(rng: &mut ChaCha8Rng, pattern: Pattern, route_y: impl Fn(f64) -> f64) -> Vec<ObstacleSpec> {
    let mut out = Vec::new();
    match pattern {
        Pattern::Stream => {
            let x = rng.random_range(-3.0..3.0);
            let up = rng.random_bool(0.5);
            let s = if up { 1.0 } else { -1.0 };
            let gap = rng.random_range(2.0..3.5);
            let v = rng.random_range(0.25..0.45);
            let y0 = -s * rng.random_range(2.0..4.0);
            for k in 0..rng.random_range(3..=5) {
                let r = rng.random_range(0.15..0.3);
                let jitter = rng.random_range(-0.3..0.3);
                out.push(walker([x + jitter, y0 - s * gap * k as f64], [0.0, s * v], r, None));
            }
        }
        Pattern::HeadOn => {
            for _ in 0..rng.random_range(1..=3) {
                let x = rng.random_range(1.0..5.0);
                let y = route_y(x) + rng.random_range(-0.4..0.4);
                let v = rng.random_range(0.2..0.5);
                let vy = rng.random_range(-0.03..0.03);
                let r = rng.random_range(0.15..0.3);
                out.push(walker([x, y], [-v, vy], r, None));
            }
        }
        Pattern::Overtaking => {
            for _ in 0..rng.random_range(1..=2) {
                let x = rng.random_range(-9.5..-8.0);
                let y = route_y(-6.0) + rng.random_range(-0.3..0.3);
                let v = rng.random_range(0.5..0.7);
                let r = rng.random_range(0.15..0.3);
                out.push(walker([x, y], [v, 0.0], r, None));
            }
        }
        Pattern::RandomWalkers => {
            for _ in 0..rng.random_range(3..=6) {
                let p = [rng.random_range(-4.0..4.0), rng.random_range(-3.0..3.0)];
                let speed = rng.random_range(0.1..0.4);
                let v = any_direction(rng, speed);
                let r = rng.random_range(0.15..0.3);
                let truth = TruthMotion::RandomVelocity {
                    period: rng.random_range(1.0..3.0),
                    sigma: 0.15,
                    max_speed: 0.45,
                    seed: rng.random(),
                };
                out.push(walker(p, v, r, Some(truth)));
            }
        }
        Pattern::Bouncers => {
            for _ in 0..rng.random_range(2..=4) {
                let p = [rng.random_range(-5.0..5.0), rng.random_range(-2.5..2.5)];
                let speed = rng.random_range(0.2..0.45);
                let v = any_direction(rng, speed);
                let r = rng.random_range(0.15..0.3);
                let truth = TruthMotion::Bounce {
                    min: [-7.0, -3.0],
                    max: [7.0, 3.0],
                };
                out.push(walker(p, v, r, Some(truth)));
            }
        }
    }
    out
}

/// The pattern of scenario `index` of `seed`.
pub fn pattern(seed: u64, index: u64) -> Pattern {
    draw(seed, index).1
}

/// The scenario `index` of `seed`.
pub fn scenario(seed: u64, index: u64) -> Scenario {
    draw(seed, index).0
}

fn draw(seed: u64, index: u64) -> (Scenario, Pattern) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(1_000_003).wrapping_add(index) ^ SALT);
    let start = [-6.0, rng.random_range(-1.0..1.0), 0.0];
    let goal = [6.0, rng.random_range(-1.0..1.0), 0.0];
    let dist = |x: f64, y: f64, p: [f64; 3]| ((x - p[0]).powi(2) + (y - p[1]).powi(2)).sqrt();
    let route_y = |x: f64| start[1] + (goal[1] - start[1]) * (x - start[0]) / (goal[0] - start[0]);
    let mut obstacles = Vec::new();
    for _ in 0..rng.random_range(0..=2) {
        let (x, y) = (rng.random_range(-3.0..3.0), rng.random_range(-1.5..1.5));
        let r = rng.random_range(0.2..0.4);
        if dist(x, y, start) > 1.2 + r && dist(x, y, goal) > 1.2 + r {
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
    let pattern = [
        Pattern::Stream,
        Pattern::HeadOn,
        Pattern::Overtaking,
        Pattern::RandomWalkers,
        Pattern::Bouncers,
    ][rng.random_range(0..5)];
    for w in walkers(&mut rng, pattern, route_y) {
        let [x, y] = w.position;
        if dist(x, y, start) > 1.5 && dist(x, y, goal) > 1.2 {
            obstacles.push(w);
        }
    }
    let mut sc = super::random::frame(
        format!("patterns-{seed}-{index}"),
        format!(
            "navband batch --random --generator patterns, seed {seed}, scenario {index}: {}",
            pattern.name()
        ),
        (start, goal),
        obstacles,
    );
    sc.sim.max_time_s = 90.0;
    (sc, pattern)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_pattern_is_drawn_and_scenarios_are_valid_and_reproducible() {
        let mut seen = std::collections::BTreeSet::new();
        for i in 0..60 {
            let sc = scenario(3, i);
            assert_eq!(sc, scenario(3, i));
            let text = toml::to_string(&sc).unwrap();
            let back = Scenario::parse(std::path::Path::new("patterns.toml"), &text)
                .unwrap_or_else(|e| panic!("{}: {e}", sc.name));
            assert_eq!(back, sc, "the TOML replays the scenario");
            assert!(
                sc.obstacles.iter().any(|o| o.velocity.is_some()),
                "{} has walkers",
                sc.name
            );
            seen.insert(pattern(3, i).name());
        }
        assert_eq!(seen.len(), 5, "{seen:?}");
        assert_ne!(scenario(3, 0).start, crate::sim::random::scenario(3, 0).start);
    }
}
