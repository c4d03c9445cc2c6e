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
                    velocity: Vec2::new(now.orientation.cos(), now.orientation.sin()) * now.velocity,
                },
            };
            out.push(PredictedObstacle::moving(shape, motion));
        }
    }
    out
}
