//! Perception from a costmap: clusters extracted each scan, small ones tracked, and the result
//! told apart into moving obstacles (a track whose velocity is significant) and static shapes
//! (map structure and obstacles that do not move).

use super::{Detection, Tracker, TrackerParams};
use crate::geom::Vec2;
use crate::map::Costmap;
use crate::obstacle::extract::{extract, Cluster, ExtractParams};
use crate::obstacle::{ObstacleMotion, PredictedObstacle, Shape};

/// The shape of a perceived obstacle.
#[derive(Debug, Clone, PartialEq)]
pub enum PerceivedShape {
    /// A convex polygon, counter-clockwise (m).
    Polygon(Vec<Vec2>),
    /// A circle: centre (m) and radius (m).
    Circle(Vec2, f64),
}

/// One obstacle as perception reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct PerceivedObstacle {
    /// Its shape now.
    pub shape: PerceivedShape,
    /// Its predicted motion from now.
    pub motion: ObstacleMotion,
    /// The track behind it, if any.
    pub track_id: Option<u64>,
}

impl PerceivedObstacle {
    /// The obstacle as the planners take it: a tracked circle moving at its tracked velocity (a
    /// track's noisy acceleration, extrapolated over a 20 s band, would move it metres off), a
    /// polygon fixed where it is (its vertices about their mean).
    pub fn predicted(&self) -> PredictedObstacle {
        match &self.shape {
            PerceivedShape::Circle(_, r) => {
                let shape = Shape::Circle { radius: *r };
                match self.motion.clone() {
                    ObstacleMotion::Static { position } => PredictedObstacle::fixed(shape, position),
                    ObstacleMotion::ConstantAcceleration { position, velocity, .. } => {
                        PredictedObstacle::moving(shape, ObstacleMotion::ConstantVelocity { position, velocity })
                    }
                    m => PredictedObstacle::moving(shape, m),
                }
            }
            PerceivedShape::Polygon(v) => {
                let c = v.iter().fold(Vec2::default(), |a, &p| a + p) * (1.0 / v.len().max(1) as f64);
                let vertices = v.iter().map(|&p| p - c).collect();
                PredictedObstacle::fixed(Shape::Polygon { vertices }, c)
            }
        }
    }
}

/// Costmap-based perception with its tracker.
#[derive(Debug)]
pub struct CostmapPerception {
    /// Clustering parameters.
    pub extract: ExtractParams,
    tracker: Tracker,
}

impl CostmapPerception {
    /// A perception stage with the given clustering and tracking parameters.
    pub fn new(extract: ExtractParams, tracking: TrackerParams) -> Self {
        Self {
            extract,
            tracker: Tracker::new(tracking),
        }
    }

    /// The tracker.
    pub fn tracker(&self) -> &Tracker {
        &self.tracker
    }

    /// Processes one costmap `dt` (s) after the previous one.
    pub fn update(&mut self, dt: f64, cm: &Costmap) -> Vec<PerceivedObstacle> {
        let clusters = extract(cm, &self.extract);
        let candidates: Vec<&Cluster> = clusters.iter().filter(|c| !c.structure).collect();
        let dets: Vec<Detection> = candidates
            .iter()
            .map(|c| Detection {
                position: c.centroid,
                radius: c.radius,
            })
            .collect();
        self.tracker.update(dt, &dets);
        let moving: Vec<_> = self.tracker.confirmed().filter(|t| t.moving).collect();
        let mut out: Vec<PerceivedObstacle> = moving
            .iter()
            .map(|t| PerceivedObstacle {
                shape: PerceivedShape::Circle(t.position(), t.radius),
                motion: t.motion(),
                track_id: Some(t.id),
            })
            .collect();
        for c in &clusters {
            // A candidate explained by a moving track is reported as that track.
            let explained = !c.structure
                && moving
                    .iter()
                    .any(|t| t.position().dist(c.centroid) <= c.radius.max(t.radius) + 0.1);
            if explained {
                continue;
            }
            out.push(PerceivedObstacle {
                shape: PerceivedShape::Polygon(c.hull.clone()),
                motion: ObstacleMotion::Static { position: c.centroid },
                track_id: None,
            });
        }
        out
    }
}
