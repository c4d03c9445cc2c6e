//! What the simulated vehicle perceives each control cycle (`sim.perception`): the true obstacles
//! predicted at their declared constant velocity / acceleration, noisy centroids through the
//! Kalman tracker (predicted as `sim.prediction` says), or a noisy costmap scan through cluster
//! extraction and the tracker — always as the optimiser's obstacles with their predicted motion
//! from now. Obstacles not in the scene (a recorded person outside their track) are not seen.

use super::outcome::SimError;
use super::world::TrueObstacle;
use crate::geom::Vec2;
use crate::map::{Costmap, GridInfo};
use crate::obstacle::extract::ExtractParams;
use crate::obstacle::ObstacleMotion;
use crate::obstacle::PredictedObstacle;
use crate::scenario::file::{PerceptionKind, SimSpec};
use crate::sim::sensor::{CentroidSensor, CostmapSensor};
use crate::track::perception::{CostmapPerception, PerceivedObstacle};
use crate::track::{Tracker, TrackerParams};

/// Cell side of the perception costmap (m).
const COSTMAP_RESOLUTION: f64 = 0.1;

/// The perception stage and its state (sensors, trackers).
#[derive(Debug)]
pub enum Perceiver {
    /// Ground truth.
    Truth,
    /// Noisy centroids and a tracker.
    Centroids(CentroidSensor, Box<Tracker>),
    /// A costmap over the area, its sensor, and extraction + tracking.
    Costmap(Costmap, CostmapSensor, Box<CostmapPerception>),
}

impl Perceiver {
    /// The perception of `sim`; a costmap covers `area` and the obstacles with a 6 m margin,
    /// refused above [`crate::limits::Limit::PerceptionCells`].
    pub fn new(sim: &SimSpec, area: &[Vec2], truth: &[TrueObstacle]) -> Result<Self, SimError> {
        Ok(match sim.perception {
            PerceptionKind::GroundTruth => Self::Truth,
            PerceptionKind::Centroids => Self::Centroids(
                CentroidSensor::new(sim.noise_std_m, sim.dropout, sim.seed),
                Box::new(Tracker::new(TrackerParams {
                    measurement_std: sim.noise_std_m.max(1e-3),
                    prediction: sim.prediction,
                    prediction_margin_sigmas: sim.prediction_margin_sigmas,
                    ..TrackerParams::default()
                })),
            ),
            PerceptionKind::Costmap => {
                let pts: Vec<Vec2> = area.iter().copied().chain(truth.iter().map(|o| o.position)).collect();
                let x0 = pts.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
                let y0 = pts.iter().map(|p| p.y).fold(f64::INFINITY, f64::min);
                let x1 = pts.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
                let y1 = pts.iter().map(|p| p.y).fold(f64::NEG_INFINITY, f64::max);
                let res = COSTMAP_RESOLUTION;
                let (w, h) = (((x1 - x0 + 12.0) / res).ceil(), ((y1 - y0 + 12.0) / res).ceil());
                let limit = crate::limits::Limit::PerceptionCells.get();
                if !(w * h <= limit as f64) {
                    return Err(SimError::PerceptionTooLarge {
                        width: w.min(usize::MAX as f64) as usize,
                        height: h.min(usize::MAX as f64) as usize,
                        limit,
                    });
                }
                let info = GridInfo {
                    width: w as usize,
                    height: h as usize,
                    resolution: res,
                    origin: Vec2::new(x0 - 6.0, y0 - 6.0),
                    origin_yaw: 0.0,
                };
                Self::Costmap(
                    Costmap::free(info),
                    CostmapSensor::new(sim.dropout, 0.0, sim.seed),
                    Box::new(CostmapPerception::new(
                        ExtractParams::default(),
                        TrackerParams {
                            measurement_std: res,
                            ..TrackerParams::default()
                        },
                    )),
                )
            }
        })
    }

    /// The obstacles as perceived now, `dt` (s) after the previous call.
    pub fn perceive(&mut self, truth: &[TrueObstacle], dt: f64) -> Vec<PredictedObstacle> {
        match self {
            Self::Truth => truth.iter().filter(|o| o.present).map(true_obstacle).collect(),
            Self::Centroids(sensor, tracker) => {
                let circles: Vec<(Vec2, f64)> = truth
                    .iter()
                    .filter(|o| o.present)
                    .map(|o| (o.position, o.radius()))
                    .collect();
                let scan = sensor.scan(&circles);
                tracker.update(dt, &scan);
                tracker.predicted_obstacles().collect()
            }
            Self::Costmap(base, sensor, perception) => {
                // A point obstacle still covers a few cells of the scan.
                let circles: Vec<(Vec2, f64)> = truth
                    .iter()
                    .filter(|o| o.present)
                    .map(|o| (o.position, o.radius().max(0.1)))
                    .collect();
                let scan = sensor.scan(base, &circles);
                perception
                    .update(dt, &scan)
                    .iter()
                    .map(PerceivedObstacle::predicted)
                    .collect()
            }
        }
    }
}

/// Tracks are predicted at constant velocity: their noisy accelerations, extrapolated over a
/// 20 s band, would move them metres off.
fn cv(position: Vec2, velocity: Vec2) -> ObstacleMotion {
    ObstacleMotion::ConstantVelocity { position, velocity }
}

/// A true obstacle as the planner is told it: its declared motion from now.
fn true_obstacle(o: &TrueObstacle) -> PredictedObstacle {
    if !o.moving() {
        return PredictedObstacle::fixed(o.shape.clone(), o.position);
    }
    let motion = if o.acceleration.norm() > 1e-12 {
        ObstacleMotion::ConstantAcceleration {
            position: o.position,
            velocity: o.velocity,
            acceleration: o.acceleration,
        }
    } else {
        cv(o.position, o.velocity)
    };
    PredictedObstacle::moving(o.shape.clone(), motion)
}
