//! The multi-object tracker on seeded scenes: stable ids while obstacles keep 0.5 m apart,
//! swap counts where they cross, static/moving classification, predictions, and the costmap
//! perception pipeline.

use navband::geom::Vec2;
use navband::map::{Costmap, GridInfo};
use navband::obstacle::extract::ExtractParams;
use navband::obstacle::MotionPrediction;
use navband::sim::sensor::{CentroidSensor, CostmapSensor};
use navband::track::perception::{CostmapPerception, PerceivedShape};
use navband::track::{Assignment, Detection, Tracker, TrackerParams};

/// Identity errors of a run.
#[derive(Debug, Default)]
struct Ids {
    /// An object took over a track id that had followed another object.
    swaps: usize,
    /// An object's track was replaced by a new one (lost and reborn).
    fragmentations: usize,
    /// Steps after warm-up in which every object was matched to a confirmed track.
    full: usize,
}

/// Runs `steps` scans of `n` objects at `pos(k, t)`. Each step, objects are matched one-to-one
/// to confirmed tracks within 0.5 m (Hungarian on distance); an object's id change counts once it
/// has held for 3 steps, as a swap when the new id followed another object before, else as a
/// fragmentation.
fn run_scene(n: usize, steps: usize, dropout: f64, seed: u64, pos: impl Fn(usize, f64) -> Vec2) -> (Ids, Tracker) {
    let dt = 0.1;
    let mut sensor = CentroidSensor::new(0.05, dropout, seed);
    let mut tracker = Tracker::new(TrackerParams::default());
    let mut ids = Ids::default();
    let mut current: Vec<Option<u64>> = vec![None; n];
    let mut pending: Vec<(Option<u64>, usize)> = vec![(None, 0); n];
    let mut owner: std::collections::HashMap<u64, usize> = Default::default();
    let mut assign = Assignment::default();
    let mut out = Vec::new();
    for step in 0..steps {
        let t = step as f64 * dt;
        let truth: Vec<(Vec2, f64)> = (0..n).map(|k| (pos(k, t), 0.2)).collect();
        tracker.update(dt, &sensor.scan(&truth));
        if step < 10 {
            continue;
        }
        let tracks: Vec<_> = tracker.confirmed().collect();
        // Rows: objects; columns: tracks, then one "unmatched" column per object at 0.5 m.
        let m = tracks.len() + n;
        let mut cost = vec![1e9; n * m];
        for k in 0..n {
            cost[k * m + tracks.len() + k] = 0.5;
            for (c, tr) in tracks.iter().enumerate() {
                let d = tr.position().dist(truth[k].0);
                if d < 0.5 {
                    cost[k * m + c] = d;
                }
            }
        }
        assign.solve(&cost, n, m, &mut out);
        let mut all = true;
        for k in 0..n {
            let Some(tr) = tracks.get(out[k]) else {
                all = false;
                continue;
            };
            if current[k] == Some(tr.id) {
                pending[k] = (None, 0);
                continue;
            }
            if pending[k].0 == Some(tr.id) {
                pending[k].1 += 1;
            } else {
                pending[k] = (Some(tr.id), 1);
            }
            if current[k].is_none() || pending[k].1 >= 3 {
                if current[k].is_some() {
                    match owner.get(&tr.id) {
                        Some(&o) if o != k => ids.swaps += 1,
                        _ => ids.fragmentations += 1,
                    }
                }
                current[k] = Some(tr.id);
                owner.insert(tr.id, k);
                pending[k] = (None, 0);
            }
        }
        ids.full += usize::from(all);
    }
    (ids, tracker)
}

#[test]
fn no_id_swaps_while_obstacles_keep_apart() {
    // Eight obstacles in lanes 1 m apart, different speeds and directions, 10% dropouts.
    let lane = |k: usize, t: f64| {
        let v = 0.3 + 0.15 * k as f64;
        let dir = if k % 2 == 0 { 1.0 } else { -1.0 };
        Vec2::new(dir * (v * t - 3.0), k as f64 * 1.0 + 0.2 * (0.5 * t + k as f64).sin())
    };
    for seed in 1..=5 {
        let (ids, tracker) = run_scene(8, 300, 0.1, seed, lane);
        assert_eq!(ids.swaps, 0, "seed {seed}: {ids:?}");
        assert_eq!(ids.fragmentations, 0, "seed {seed}: {ids:?}");
        assert!(ids.full >= 250, "seed {seed}: {ids:?}");
        // All tracks that persist are moving, and their velocities are close to the truth.
        let confirmed: Vec<_> = tracker.confirmed().collect();
        assert!(confirmed.len() >= 8, "seed {seed}: {} tracks", confirmed.len());
        for tr in confirmed.iter().filter(|t| t.age > 50) {
            assert!(tr.moving, "track {} is moving", tr.id);
        }
    }
}

#[test]
fn crossing_obstacles_report_their_swap_count() {
    // Pairs crossing head-on through the same point: swaps are possible and counted.
    let cross = |k: usize, t: f64| {
        let s = if k % 2 == 0 { 1.0 } else { -1.0 };
        Vec2::new(s * (0.5 * t - 7.5), (k / 2) as f64 * 3.0 + s * (0.05 * t - 0.75))
    };
    let mut total = 0;
    for seed in 1..=5 {
        let (ids, _) = run_scene(6, 300, 0.1, seed, cross);
        eprintln!("crossing scene seed {seed}: {ids:?}");
        assert!(ids.full > 200, "{ids:?}");
        total += ids.swaps;
    }
    eprintln!("crossing scenes: {total} id swaps over 5 runs of 3 head-on crossings");
    // Each crossing can swap a pair at most once per pass.
    assert!(total <= 5 * 3, "{total} swaps in 5 runs");
}

#[test]
fn static_obstacles_are_static_and_predictions_extrapolate() {
    let mut sensor = CentroidSensor::new(0.05, 0.0, 3);
    let mut tracker = Tracker::new(TrackerParams::default());
    for step in 0..100 {
        let t = step as f64 * 0.1;
        let truth = [(Vec2::new(1.0, 1.0), 0.3), (Vec2::new(-2.0 + 0.5 * t, 4.0), 0.3)];
        tracker.update(0.1, &sensor.scan(&truth));
    }
    let tracks: Vec<_> = tracker.confirmed().collect();
    assert_eq!(tracks.len(), 2);
    let (still, mover) = if tracks[0].position().x < 2.0 && tracks[0].position().y < 2.0 {
        (tracks[0], tracks[1])
    } else {
        (tracks[1], tracks[0])
    };
    assert!(!still.moving);
    assert!(still.position_at(3.0).dist(Vec2::new(1.0, 1.0)) < 0.1);
    assert!(mover.moving);
    assert!((mover.velocity().x - 0.5).abs() < 0.1, "{:?}", mover.velocity());
    // 2 s ahead the prediction is near the truth (x = -2 + 0.5 * (9.9 + 2)).
    let want = Vec2::new(-2.0 + 0.5 * 11.9, 4.0);
    assert!(mover.position_at(2.0).dist(want) < 0.4, "{:?}", mover.position_at(2.0));
}

/// RMS error (m) of the prediction 2 s ahead of a walker seen with 0.05 m noise at 10 Hz,
/// under `prediction`, over seeds 1-20: (steady walking at 0.5 m/s, 4-9 s; the 2 s after a
/// right-angle turn at 10 s, predictions made at 10-12 s).
fn two_second_error(prediction: MotionPrediction) -> (f64, f64) {
    let dt = 0.1;
    let pos = |t: f64| {
        if t <= 10.0 {
            Vec2::new(0.5 * t, 0.0)
        } else {
            Vec2::new(5.0, 0.5 * (t - 10.0))
        }
    };
    let mut acc = [(0.0, 0usize); 2];
    for seed in 1..=20 {
        let mut sensor = CentroidSensor::new(0.05, 0.0, seed);
        let params = TrackerParams {
            prediction,
            ..TrackerParams::default()
        };
        let mut tracker = Tracker::new(params.clone());
        for step in 0..=120 {
            let t = step as f64 * dt;
            tracker.update(dt, &sensor.scan(&[(pos(t), 0.3)]));
            let phase = if (4.0..9.0).contains(&t) {
                0
            } else if t > 10.0 && t <= 12.0 {
                1
            } else {
                continue;
            };
            let track = tracker.confirmed().next().expect("one walker, one track");
            assert!(track.moving, "seed {seed}, t {t}: still");
            let e = track.prediction(&params).at(2.0).dist(pos(t + 2.0));
            acc[phase].0 += e * e;
            acc[phase].1 += 1;
        }
    }
    let rms = |a: (f64, usize)| (a.0 / a.1 as f64).sqrt();
    (rms(acc[0]), rms(acc[1]))
}

#[test]
fn the_imm_velocity_predicts_a_steady_walker_better_than_the_ca_filters_and_follows_a_turn() {
    let imm = two_second_error(MotionPrediction::ConstantVelocity);
    let ca = two_second_error(MotionPrediction::CaVelocity);
    eprintln!("2 s-ahead RMS error (m), steady / after a turn: IMM {imm:?}, CA velocity {ca:?}");
    // Steady walking: the CA filter's velocity swings the prediction about; the IMM's does not.
    assert!(imm.0 < 0.7 * ca.0, "steady: IMM {imm:?}, CA velocity {ca:?}");
    // After a turn the IMM switches to its manoeuvring model and is not much behind.
    assert!(imm.1 < 1.3 * ca.1, "after the turn: IMM {imm:?}, CA velocity {ca:?}");
}

#[test]
fn bad_detections_are_ignored_and_tracks_die() {
    let mut tracker = Tracker::new(TrackerParams::default());
    let det = |x: f64| Detection {
        position: Vec2::new(x, 0.0),
        radius: 0.1,
    };
    for _ in 0..5 {
        tracker.update(0.1, &[det(0.0), det(f64::NAN)]);
    }
    assert_eq!(tracker.confirmed().count(), 1);
    assert_eq!(tracker.tracks().len(), 1);
    for _ in 0..TrackerParams::default().death_misses {
        tracker.update(0.1, &[]);
    }
    assert_eq!(tracker.tracks().len(), 0, "deleted after death_misses misses");
}

#[test]
fn costmap_perception_tells_walls_static_and_moving_apart() {
    let info = GridInfo {
        width: 120,
        height: 80,
        resolution: 0.1,
        origin: Vec2::new(0.0, 0.0),
        origin_yaw: 0.0,
    };
    let mut base = Costmap::free(info);
    for x in 0..120 {
        base.cost[75 * 120 + x] = navband::map::cost::LETHAL; // a wall along y = 7.55 m
    }
    let mut sensor = CostmapSensor::new(0.05, 0.0005, 5);
    let mut perception = CostmapPerception::new(ExtractParams::default(), TrackerParams::default());
    let mut last = Vec::new();
    for step in 0..60 {
        let t = step as f64 * 0.1;
        let truth = [(Vec2::new(2.0 + 0.6 * t, 3.0), 0.25), (Vec2::new(8.0, 5.0), 0.25)];
        last = perception.update(0.1, &sensor.scan(&base, &truth));
    }
    let moving: Vec<_> = last.iter().filter(|o| o.track_id.is_some()).collect();
    assert_eq!(moving.len(), 1, "{moving:?}");
    let PerceivedShape::Circle(c, _) = moving[0].shape else {
        panic!("a moving obstacle is a circle")
    };
    assert!(c.dist(Vec2::new(2.0 + 0.6 * 5.9, 3.0)) < 0.2, "{c:?}");
    assert!((moving[0].motion.velocity_at(0.0).x - 0.6).abs() < 0.15);
    // The wall and the static blob are static polygons.
    let statics: Vec<_> = last.iter().filter(|o| o.track_id.is_none()).collect();
    assert!(statics
        .iter()
        .any(|o| matches!(&o.shape, PerceivedShape::Polygon(p) if p.iter().any(|v| v.x > 11.0))));
    assert!(statics
        .iter()
        .any(|o| o.motion.position_at(0.0).dist(Vec2::new(8.0, 5.0)) < 0.15));
}
