//! The replay page of a CommonRoad drive: the road, the other road users' outlines and the ego's
//! rectangle at every scenario step, the band the Navigator followed and its mode, on the same
//! player as a closed-loop run's replay (play, slider, zoom, pan, follow).

use super::replay::{milli, page};
use crate::geom::Vec2;
use crate::scenario::commonroad::vehicle::CrVehicle;
use crate::scenario::commonroad::{CrScenario, CrShape, GoalPosition};
use crate::sim::commonroad::{CrPrediction, ProblemRun};
use serde_json::{json, Value};

/// A world polygon (m) as page points.
fn points(poly: &[Vec2]) -> Vec<[f64; 2]> {
    poly.iter().map(|p| [milli(p.x), milli(p.y)]).collect()
}

/// The replay page of `run` (one planning problem of `sc`, driven with vehicle `v` and
/// `prediction`).
pub fn commonroad_replay_html(sc: &CrScenario, v: &CrVehicle, prediction: CrPrediction, run: &ProblemRun) -> String {
    let others: Vec<_> = sc.obstacles.iter().filter(|o| o.kind != "roadBoundary").collect();
    let mut modes: Vec<String> = Vec::new();
    let frames: Vec<Value> = run
        .states
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let step = s.time_step;
            let cycle = run.cycles.get(k);
            // The last state has no cycle of its own: it keeps the mode that led there.
            let mode = cycle.or(run.cycles.last()).map_or_else(String::new, |c| c.mode.clone());
            let m = modes.iter().position(|x| *x == mode).unwrap_or_else(|| {
                modes.push(mode);
                modes.len() - 1
            });
            let at: Vec<_> = others.iter().map(|o| o.state_at(step)).collect();
            let pose = [s.x, s.y, s.orientation].map(milli);
            json!({
                "t": milli(step as f64 * sc.dt),
                "pose": pose,
                "v": milli(s.velocity),
                "obstacles": at.iter().map(|st| st.map(|st| [milli(st.position.x), milli(st.position.y)])).collect::<Vec<_>>(),
                "outlines": others.iter().zip(&at).map(|(o, st)| st.map(|st| points(&o.shape.placed(st.position, st.orientation, 0.0)))).collect::<Vec<_>>(),
                "ego": points(&v.outline(Vec2::new(s.x, s.y), s.orientation)),
                "band": cycle.map(|c| c.band.iter().map(|p| p.map(milli)).collect::<Vec<_>>()).unwrap_or_default(),
                "candidates": Vec::<Value>::new(),
                "predictions": Vec::<Value>::new(),
                "stop": cycle.is_some_and(|c| c.stop),
                "m": m,
            })
        })
        .collect();
    let problem = sc.problems.iter().find(|p| p.id == run.problem_id);
    // The goal marker: the first goal shape's centre, heading its orientation window's middle.
    let goal = problem.and_then(|p| p.goals.first()).and_then(|g| {
        let c = match &g.position {
            Some(GoalPosition::Shapes(s)) => s.first().map(CrShape::center),
            Some(GoalPosition::Lanelets(ids)) => ids.first().and_then(|id| sc.lanelet(*id)).map(|l| {
                let line = crate::scenario::commonroad::road::centre_line(l);
                line[line.len() / 2]
            }),
            None => None,
        }?;
        Some([c.x, c.y, g.orientation.map_or(0.0, |o| o.mid())].map(milli))
    });
    let start = problem.map(|p| [p.initial.position.x, p.initial.position.y, p.initial.orientation].map(milli));
    let data = json!({
        "metrics": {
            "scenario": sc.benchmark_id,
            "problem": run.problem_id,
            "prediction": prediction.name(),
            "vehicle": v.name,
            "outcome": run.status.kind(),
            "reason": run.status.to_string(),
            "min_clearance_m": run.min_clearance_m,
        },
        "frames": frames,
        "modes": modes,
        "walls": Vec::<[f64; 4]>::new(),
        "road": sc.lanelets.iter().map(|l| points(&l.polygon())).collect::<Vec<_>>(),
        "radius": 0.5 * v.width,
        "safety": 0.3,
        "radii": vec![0.0; others.len()],
        "labels": others.iter().map(|o| o.id.to_string()).collect::<Vec<_>>(),
        "start": start,
        "goal": goal,
        "tolerance": 0.0,
        "path": run.states.iter().map(|s| [milli(s.x), milli(s.y)]).collect::<Vec<_>>(),
    });
    page(&data)
}
