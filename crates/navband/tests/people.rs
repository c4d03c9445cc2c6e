//! People walking on the four real ROS maps (scenarios/people/, the main job's map section):
//! every walk keeps clear of the walls, the people do come near the robot, and the robot reaches
//! each goal without touching anyone; a walk through a wall and a costmap table out of its
//! domain are refused by name.

mod common;

use navband::map::DistanceField;
use navband::report::paper_report::MAP_SCENARIOS;
use navband::scenario::file::Scenario;
use navband::sim::{run, Outcome};
use std::path::{Path, PathBuf};

fn root(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(file)
}

#[test]
fn people_walk_the_free_space_of_four_ros_maps_and_the_robot_reaches_every_goal_without_contact() {
    if common::shared_data("maps/warehouse.yaml").is_none() {
        return;
    }
    let people: Vec<&str> = MAP_SCENARIOS
        .iter()
        .copied()
        .filter(|f| f.starts_with("scenarios/people/"))
        .collect();
    assert_eq!(people.len(), 4, "warehouse, depot, sandbox, willow");
    let mut maps = std::collections::BTreeSet::new();
    for file in people {
        let path = root(file);
        let sc = Scenario::load(&path).unwrap();
        maps.insert(sc.map.clone());
        let cm = sc.costmap(&path).unwrap().expect("a map");
        assert!(
            sc.costmap.is_some(),
            "{file}: the costmap parameters are the scenario's"
        );
        let field = DistanceField::from_costmap(&cm, true);
        let log = run(&sc, Some(&cm)).unwrap();
        let m = &log.metrics;
        eprintln!(
            "{}: {} ({}), clearance {:.3} m, close {:.1} s",
            m.scenario, m.outcome, m.reason, m.min_clearance_m, m.close_s
        );
        assert_eq!(m.outcome, Outcome::Reached, "{file}: {}", m.reason);
        assert!(!m.collision && m.min_clearance_m > 0.0, "{file}: {}", m.min_clearance_m);
        // The people walked clear of the walls at every step, and at least one came within
        // 2 m of the robot (the scenario tests something).
        let mut nearest = f64::INFINITY;
        for r in &log.steps {
            for ((o, shape), &here) in r.obstacles.iter().zip(&log.shapes).zip(&r.present) {
                assert!(here);
                let d = field.query(*o).0;
                assert!(
                    d >= shape.extent() - 1e-6,
                    "{file}: a person at ({:.2}, {:.2}) at {:.2} s is {d:.3} m from a wall",
                    o.x,
                    o.y,
                    r.t
                );
                nearest = nearest.min(o.dist(r.state.pose.pos()));
            }
        }
        assert!(nearest < 2.0, "{file}: nobody came within 2 m ({nearest:.2} m)");
        // Constraints re-checked on the output: the driven speeds within the planner's limits.
        assert!(m.limit_violation <= 0.01, "{file}: {}", m.limit_violation);
    }
    assert_eq!(maps.len(), 4, "four different maps: {maps:?}");
}

#[test]
fn a_walk_through_a_wall_is_refused_naming_the_obstacle_and_the_leg() {
    if common::shared_data("maps/warehouse.yaml").is_none() {
        return;
    }
    let path = root("scenarios/people/warehouse-aisles.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    // The picker's walk moved across the rack at x = -3..-1.
    let text = text.replace("points = [[2.3, -21.0]]", "points = [[-5.0, -12.0]]");
    assert!(text.contains("[[-5.0, -12.0]]"));
    let sc = Scenario::parse(&path, &text).unwrap();
    let e = sc.costmap(&path).unwrap_err().to_string();
    assert!(
        e.contains("warehouse-aisles.toml") && e.contains("obstacles[0].truth") && e.contains("position -> points[0]"),
        "{e}"
    );
}

#[test]
fn a_walk_a_costmap_and_a_social_force_out_of_their_domain_are_refused_by_field() {
    let base = "name = \"w\"\nstart = [0.0, 0.0, 0.0]\ngoal = [4.0, 0.0, 0.0]\n";
    for (extra, field) in [
        (
            "[[obstacles]]\nposition = [1.0, 1.0]\ntruth = { kind = \"walk\", points = [], speed = 1.0 }\n",
            "obstacles[0].truth.points",
        ),
        (
            "[[obstacles]]\nposition = [1.0, 1.0]\ntruth = { kind = \"walk\", points = [[2.0, 1.0]], speed = 0.0 }\n",
            "obstacles[0].truth.speed",
        ),
        (
            "[[obstacles]]\nposition = [1.0, 1.0]\nvelocity = [0.1, 0.0]\ntruth = { kind = \"walk\", points = [[2.0, 1.0]], speed = 1.0 }\n",
            "obstacles[0]",
        ),
        (
            "[[obstacles]]\nposition = [1.0, 1.0]\ntruth = { kind = \"walk\", points = [[2.0, 1.0]], speed = 1.0, repeat = \"twice\" }\n",
            "repeat",
        ),
        (
            "map = \"m.yaml\"\n[costmap]\nrobot_radius = 0.5\ninflation_radius = 0.2\n",
            "costmap.inflation_radius",
        ),
        ("map = \"m.yaml\"\n[costmap]\ninflation = 0.2\n", "inflation"),
        ("[costmap]\nrobot_radius = 0.2\n", "costmap"),
        ("[sim]\nsocial_force = { strength = -1.0 }\n", "sim.social_force.strength"),
        ("[sim]\nsocial_force = { range = 0.0 }\n", "sim.social_force.range"),
        ("[sim]\nsocial_force = { push = 1.0 }\n", "push"),
    ] {
        let text = format!("{base}{extra}");
        let e = Scenario::parse(Path::new("w.toml"), &text).unwrap_err().to_string();
        assert!(e.contains("w.toml") && e.contains(field), "{field}: {e}");
    }
}
