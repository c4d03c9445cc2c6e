//! What rviz users look at: every candidate band as a line strip (the followed one green and
//! wider, infeasible ones red), and each obstacle as the planner predicts it (a disc now and its
//! path over the next 5 s). Each array starts with DELETEALL so markers of a past cycle vanish.

use crate::msg::{ColorRgba, Header, Marker, MarkerArray, Point, Time, Vector3};
use navband::obstacle::{PredictedObstacle, Shape};
use navband::teb::LocalPlan;

const fn rgba(r: f32, g: f32, b: f32, a: f32) -> ColorRgba {
    ColorRgba { r, g, b, a }
}
const GREEN: ColorRgba = rgba(0.1, 0.8, 0.2, 1.0);
const GREY: ColorRgba = rgba(0.6, 0.6, 0.6, 0.8);
const RED: ColorRgba = rgba(0.9, 0.2, 0.1, 0.8);
const ORANGE: ColorRgba = rgba(1.0, 0.6, 0.0, 0.6);

fn header(frame: &str) -> Header {
    Header {
        stamp: Time::default(),
        frame_id: frame.into(),
    }
}

fn delete_all(frame: &str, ns: &str) -> Marker {
    Marker {
        header: header(frame),
        ns: ns.into(),
        action: Marker::DELETEALL,
        ..Default::default()
    }
}

/// The candidates of `plan`; `followed` is the index of the one the robot follows.
pub fn candidates(plan: &LocalPlan, followed: usize, frame: &str) -> MarkerArray {
    let mut markers = vec![delete_all(frame, "candidates")];
    for (i, c) in plan.candidates.iter().enumerate() {
        let chosen = i == followed;
        let color = if chosen {
            GREEN
        } else if matches!(c.plan.status, navband::teb::Status::Ok) {
            GREY
        } else {
            RED
        };
        markers.push(Marker {
            header: header(frame),
            ns: "candidates".into(),
            id: i32::try_from(c.id % (i32::MAX as u64)).unwrap_or(0),
            r#type: Marker::LINE_STRIP,
            scale: Vector3 {
                x: if chosen { 0.05 } else { 0.02 },
                y: 0.0,
                z: 0.0,
            },
            color,
            points: c
                .plan
                .band
                .poses
                .iter()
                .map(|q| Point { x: q.x, y: q.y, z: 0.0 })
                .collect(),
            pose: crate::convert::pose_msg(navband::geom::Pose2::new(0.0, 0.0, 0.0)),
            ..Default::default()
        });
    }
    MarkerArray { markers }
}

/// The obstacles as predicted: a disc of each one's radius now and its path over 5 s.
pub fn predicted(obstacles: &[PredictedObstacle], frame: &str) -> MarkerArray {
    let mut markers = vec![delete_all(frame, "obstacles"), delete_all(frame, "predictions")];
    for (i, o) in obstacles.iter().enumerate() {
        let id = i32::try_from(i).unwrap_or(i32::MAX);
        let p = o.at(0.0);
        let d = 2.0 * marker_radius(&o.shape).max(0.05);
        markers.push(Marker {
            header: header(frame),
            ns: "obstacles".into(),
            id,
            r#type: Marker::CYLINDER,
            pose: crate::convert::pose_msg(navband::geom::Pose2::new(p.x, p.y, 0.0)),
            scale: Vector3 { x: d, y: d, z: 0.1 },
            color: ORANGE,
            ..Default::default()
        });
        if o.motion.is_some() {
            markers.push(Marker {
                header: header(frame),
                ns: "predictions".into(),
                id,
                r#type: Marker::LINE_STRIP,
                pose: crate::convert::pose_msg(navband::geom::Pose2::new(0.0, 0.0, 0.0)),
                scale: Vector3 {
                    x: 0.02,
                    y: 0.0,
                    z: 0.0,
                },
                color: ORANGE,
                points: (0..=10)
                    .map(|k| o.at(0.5 * k as f64))
                    .map(|q| Point { x: q.x, y: q.y, z: 0.0 })
                    .collect(),
                ..Default::default()
            });
        }
    }
    MarkerArray { markers }
}

/// The radius a marker draws for `shape` (m).
fn marker_radius(shape: &Shape) -> f64 {
    match shape {
        Shape::Point => 0.05,
        Shape::Circle { radius } => *radius,
        Shape::Segment { a, b } => a.norm().max(b.norm()),
        Shape::Polygon { vertices } => vertices.iter().map(|v| v.norm()).fold(0.0, f64::max),
    }
}
