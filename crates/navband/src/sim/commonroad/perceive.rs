//! What the planner is told about the other road users at a step: each vehicle as circles
//! covering its rectangle, moving as recorded (or at constant velocity from now), grown by the
//! recorded position and orientation uncertainty; static ones as polygons.

use super::CrPrediction;
use crate::geom::Vec2;
use crate::obstacle::{ObstacleMotion, PredictedObstacle, Shape};
use crate::scenario::commonroad::{CrScenario, CrShape, Role};

/// The circles (offset along the length (m), radius (m)) that cover a shape of the obstacle frame.
fn cover(shape: &CrShape) -> Vec<(Vec2, f64)> {
    match shape {
        CrShape::Rectangle { length, width, .. } => {
            let k = ((length / width).ceil() as usize + 1).clamp(1, 12);
            let seg = length / k as f64;
            let r = ((0.5 * seg).powi(2) + (0.5 * width).powi(2)).sqrt();
            (0..k)
                .map(|i| (Vec2::new(-0.5 * length + (i as f64 + 0.5) * seg, 0.0), r))
                .collect()
        }
        CrShape::Circle { radius, .. } => vec![(Vec2::default(), *radius)],
        CrShape::Polygon { vertices } => {
            let c = shape.center();
            let r = vertices.iter().map(|v| v.dist(c)).fold(0.0, f64::max);
            vec![(Vec2::default(), r)]
        }
    }
}

/// Unit vector of heading `psi` (rad).
fn heading(psi: f64) -> Vec2 {
    Vec2::new(psi.cos(), psi.sin())
}

/// How far ahead the constant-acceleration prediction is sampled (s), and how often (s).
const CA_HORIZON_S: f64 = 12.0;
const CA_SAMPLE_S: f64 = 0.25;

/// Samples (time (s), position (m), heading (rad)) of a motion from `p` at velocity `v` with the
/// constant acceleration `a` (m/s²) until its velocity turns against `v` — a braking car stops,
/// it does not back up — then standing; the heading follows the velocity (`psi` while it is
/// below 0.1 m/s).
fn ca_until_standstill(p: Vec2, v: Vec2, a: Vec2, psi: f64) -> impl Iterator<Item = (f64, Vec2, f64)> {
    // When the velocity's component along v reaches zero (v·(v + a t) = 0), if it does.
    let va = v.dot(a);
    let stop = if va < 0.0 { -v.dot(v) / va } else { f64::INFINITY };
    let n = (CA_HORIZON_S / CA_SAMPLE_S) as usize;
    (0..=n).map(move |k| {
        let t = k as f64 * CA_SAMPLE_S;
        let tt = t.min(stop);
        let vel = v + a * tt;
        let h = if vel.norm() > 0.1 { vel.angle() } else { psi };
        (t, p + v * tt + a * (0.5 * tt * tt), h)
    })
}

/// What the planner is told about the others at `step`.
pub(super) fn perceive(sc: &CrScenario, step: i64, prediction: CrPrediction) -> Vec<PredictedObstacle> {
    let dt = sc.dt;
    let mut out = Vec::new();
    for o in &sc.obstacles {
        if o.kind == "roadBoundary" {
            continue;
        }
        let Some(now) = o.state_at(step) else { continue };
        if o.role == Role::Static {
            let poly = o.shape.placed(now.position, now.orientation, now.position_spread);
            let vertices = poly.iter().map(|&p| p - now.position).collect();
            out.push(PredictedObstacle::fixed(Shape::Polygon { vertices }, now.position));
            continue;
        }
        let c0 = o.shape.center();
        for (off, r) in cover(&o.shape) {
            let grow = now.position_spread + off.norm() * now.orientation_spread.sin();
            let shape = Shape::Circle { radius: r + grow };
            let at = |p: Vec2, psi: f64| p + (off + c0).rotated(psi);
            let motion = match prediction {
                CrPrediction::Recorded => ObstacleMotion::Samples {
                    samples: o
                        .states
                        .iter()
                        .filter(|s| s.time_step >= step)
                        .map(|s| ((s.time_step - step) as f64 * dt, at(s.position, s.orientation)))
                        .collect(),
                },
                CrPrediction::ConstantVelocity => ObstacleMotion::ConstantVelocity {
                    position: at(now.position, now.orientation),
                    velocity: heading(now.orientation) * now.velocity,
                },
                CrPrediction::ConstantAcceleration => {
                    // The acceleration from this step's and the previous step's velocity.
                    let v = heading(now.orientation) * now.velocity;
                    let a = o.state_at(step - 1).map_or(Vec2::default(), |p| {
                        (v - heading(p.orientation) * p.velocity) * (1.0 / dt)
                    });
                    ObstacleMotion::Samples {
                        samples: ca_until_standstill(now.position, v, a, now.orientation)
                            .map(|(t, p, psi)| (t, at(p, psi)))
                            .collect(),
                    }
                }
            };
            out.push(PredictedObstacle::moving(shape, motion));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_braking_car_predicted_at_constant_acceleration_stops_and_stands() {
        // 10 m/s braking at 4 m/s²: stands after 2.5 s, 12.5 m on.
        let s: Vec<_> = ca_until_standstill(Vec2::default(), Vec2::new(10.0, 0.0), Vec2::new(-4.0, 0.0), 0.0).collect();
        let at = |t: f64| s.iter().find(|x| (x.0 - t).abs() < 1e-9).unwrap().1;
        assert!((at(1.0).x - 8.0).abs() < 1e-9);
        assert!((at(2.5).x - 12.5).abs() < 1e-9);
        assert!((at(10.0).x - 12.5).abs() < 1e-9, "it does not back up");
        assert_eq!(s.last().unwrap().0, CA_HORIZON_S);
        // Without acceleration it is constant velocity; turning, the heading follows the velocity.
        let cv: Vec<_> = ca_until_standstill(Vec2::default(), Vec2::new(3.0, 0.0), Vec2::default(), 0.0).collect();
        assert!((cv[8].1.x - 3.0 * cv[8].0).abs() < 1e-9);
        let turn: Vec<_> =
            ca_until_standstill(Vec2::default(), Vec2::new(3.0, 0.0), Vec2::new(0.0, 3.0), 0.0).collect();
        assert!((turn[4].2 - std::f64::consts::FRAC_PI_4).abs() < 1e-9, "{}", turn[4].2);
    }
}
