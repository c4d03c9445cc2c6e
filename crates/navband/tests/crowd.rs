//! Robots among recorded people: recorded obstacles replayed with their presence, contacts at
//! rest counted apart from the robot's collisions, a crowd run on a shared recording.

mod common;

use navband::obstacle::recorded::Recording;
use navband::obstacle::Shape;
use navband::report::crowd_report::{run_crowd, CrowdSpec};
use navband::scenario::file::{ObstacleSpec, Scenario, SocialForce, TruthMotion};
use navband::sim::crowd::Variant;
use navband::sim::{run, Outcome};
use std::path::Path;

/// A robot that barely moves (0.04 m/s: at rest by the contact rule) and a person walking through it from t = 2 s to 6 s.
fn walked_through(count_at_rest: bool) -> Scenario {
    let text = r#"
name = "walked-through"
start = [0.0, 0.0, 0.0]
goal = [8.0, 0.0, 0.0]
[vehicle]
footprint = { type = "circular", radius = 0.3 }
[planner]
max_vel_x = 0.04
penalty_epsilon = 0.01
[sim]
max_time_s = 8.0
"#;
    let mut sc = Scenario::parse(Path::new("walked.toml"), text).unwrap();
    sc.obstacles.push(ObstacleSpec {
        shape: Shape::Circle { radius: 0.25 },
        position: [0.0, 0.0],
        velocity: None,
        acceleration: None,
        truth: Some(TruthMotion::Recorded {
            samples: vec![[2.0, 0.0, -3.0], [6.0, 0.0, 3.0]],
        }),
        label: Some("person 7".into()),
    });
    sc.sim.count_contacts_not_at_fault = count_at_rest;
    sc
}

#[test]
fn a_person_walking_into_a_standing_robot_is_a_standing_contact_not_a_collision() {
    let counted = run(&walked_through(true), None).unwrap();
    let m = &counted.metrics;
    assert_eq!(m.standing_contacts, 1, "{m:?}");
    assert!(!m.collision && m.outcome == Outcome::SafeStop, "{m:?}");
    assert!(m.min_clearance_m < 0.0 && m.close_s > 0.5);
    // Not present before 2 s: the start is clear although the person's first sample is at the robot.
    let first = &counted.steps[0];
    assert!(!first.present[0] && first.clearance > 1e6);
    assert!(counted.steps.iter().any(|r| r.present[0]));
    let strict = run(&walked_through(false), None).unwrap();
    assert!(strict.metrics.collision && strict.metrics.standing_contacts == 0);
    // The log leaves an absent person's columns empty.
    assert!(counted.csv().lines().nth(1).unwrap().contains(",,"));
}

#[test]
fn a_crowd_run_on_a_recording_is_deterministic_and_writes_its_replays() {
    let Some(file) = common::shared_data("pedestrians/biwi_hotel.txt") else {
        return;
    };
    let out = common::temp_dir("crowd");
    let spec = CrowdSpec {
        pairs: 2,
        seed: 3,
        variants: vec![Variant::Acv, Variant::Frozen],
        threads: 2,
        deadline_ms: 1e7,
        replays: 1,
        social_force: None,
    };
    let a = run_crowd(&file, &spec, &out.join("a"), &|| {}).unwrap();
    let b = run_crowd(&file, &spec, &out.join("b"), &|| {}).unwrap();
    assert_eq!(a.pairs.len(), 2);
    assert_eq!(a.variants.len(), 2);
    for (x, y) in a.variants.iter().zip(&b.variants) {
        assert_eq!(x.runs, 2);
        assert_eq!(
            (
                x.reached_goal,
                x.robot_collisions,
                x.standing_contacts,
                x.min_distance_m
            ),
            (
                y.reached_goal,
                y.robot_collisions,
                y.standing_contacts,
                y.min_distance_m
            )
        );
    }
    // The same runs but for the measured wall time.
    let runs = |d: &str| {
        let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join(d)).unwrap()).unwrap();
        v.as_array_mut().unwrap().iter_mut().for_each(|m| {
            m.as_object_mut().unwrap().remove("cycle_ms");
        });
        v
    };
    assert_eq!(runs("a/acv/runs.json"), runs("b/acv/runs.json"));
    let replay = out.join("a/acv/runs/crowd-biwi_hotel-0-acv/replay.html");
    assert!(replay.exists(), "{}", replay.display());
    // Failures are written as scenario files that load again.
    for v in ["acv", "frozen"] {
        for f in std::fs::read_dir(out.join(format!("a/{v}/failed"))).unwrap() {
            Scenario::load(&f.unwrap().path()).unwrap();
        }
    }
    // The interactive crowd is recorded in the summary and in every scenario file it writes, so
    // a failure replays with the people giving way as they did.
    let sf = CrowdSpec {
        variants: vec![Variant::Frozen],
        social_force: Some(SocialForce::default()),
        ..spec.clone()
    };
    run_crowd(&file, &sf, &out.join("sf"), &|| {}).unwrap();
    let summary = std::fs::read_to_string(out.join("sf/summary.json")).unwrap();
    assert!(summary.contains("\"social_force\""), "{summary}");
    assert!(!std::fs::read_to_string(out.join("a/summary.json"))
        .unwrap()
        .contains("social_force"));
    for f in std::fs::read_dir(out.join("sf/frozen/failed")).unwrap() {
        let sc = Scenario::load(&f.unwrap().path()).unwrap();
        assert_eq!(sc.sim.social_force, Some(SocialForce::default()));
    }
    let rec = Recording::load(&file).unwrap();
    assert!(rec.tracks.len() > 300);
    // Each variant's figure: one grey track per person, one path per run in its outcome's
    // colour, the counts in the title; the same bytes from the same runs.
    for (v, s) in ["acv", "frozen"].iter().zip(&a.variants) {
        let svg = std::fs::read_to_string(out.join(format!("a/{v}/runs.svg"))).unwrap();
        assert_eq!(
            svg,
            std::fs::read_to_string(out.join(format!("b/{v}/runs.svg"))).unwrap()
        );
        assert_eq!(svg.matches("stroke=\"#d0d0d0\"").count(), rec.tracks.len(), "{v}");
        // (Only a path's polyline has a stroke colour followed by a dash array.)
        let paths = |c: &str| svg.matches(&format!("stroke=\"{c}\" stroke-dasharray")).count();
        let runs: usize = ["#1a9641", "#d7191c", "#fdae61"].iter().map(|c| paths(c)).sum();
        assert_eq!(runs, s.runs, "{v}: a path per run");
        assert_eq!(paths("#1a9641"), s.reached_goal, "{v}");
        assert_eq!(paths("#d7191c"), s.robot_collisions, "{v}");
        assert!(
            svg.contains(&format!("{} of {} reached", s.reached_goal, s.runs)),
            "{v}: the counts in the title"
        );
    }
}

/// Two pairs of `navband crowd --pairs 100 --seed 1` that gave up before the navigator's arrival
/// turn and stall reset: on HOTEL the robot stood 0.15 m from its goal, 0.5 rad off its heading,
/// for 8 s (its band would not turn it on the spot); on ETH feasible bands kept it at rest with
/// nobody near (warm starts waiting at their first interval). All reach now.
#[test]
fn robots_that_stood_at_their_goal_or_behind_a_waiting_band_reach_it() {
    let cases = [("biwi_hotel", 53), ("biwi_eth", 22), ("biwi_eth", 27)];
    for (scene, index) in cases {
        let Some(file) = common::shared_data(&format!("pedestrians/{scene}.txt")) else {
            return;
        };
        let rec = Recording::load(&file).unwrap();
        let pair = navband::sim::crowd::pairs(&rec, index + 1, 1).pop().unwrap();
        assert_eq!(pair.index, index);
        let mut sc = navband::sim::crowd::scenario(&rec, scene, &pair, Variant::Acv);
        sc.sim.deadline_ms = 1e7;
        let log = run(&sc, None).unwrap();
        assert_eq!(
            log.metrics.outcome,
            Outcome::Reached,
            "{scene} {index}: {}",
            log.metrics.reason
        );
    }
}
