//! Hostile input, one regression test per class found by generated and mutated inputs: every
//! one is refused at once with exit 2 and a message naming the file, field or flag and the limit
//! — never a panic (101), an abort (134), a hang or an unbounded allocation.

mod common;

use common::{navband, refused};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn tmp(name: &str) -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("navband-hostile-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(name)
}

/// `scenario`'s text with `from` replaced by `to` (which must occur) and `extra` appended.
fn mutated(dir: &Path, file: &str, from: &str, to: &str, extra: &str) -> String {
    let text = std::fs::read_to_string(scenario("car-like.toml")).unwrap();
    assert!(text.contains(from), "car-like.toml lacks `{from}`");
    let p = dir.join(file);
    std::fs::write(&p, text.replace(from, to) + extra).unwrap();
    p.display().to_string()
}

#[test]
fn a_movingai_header_larger_than_its_file_is_refused() {
    let d = tmp("movingai");
    let f = d.join("big.map");
    std::fs::write(&f, "type octile\nheight 3\nwidth 99999999999\nmap\n...\n").unwrap();
    let o = navband(&["plan", "--map", f.to_str().unwrap(), "--start", "0,0", "--goal", "1,1"]);
    refused(&o, "more cells than the file");
}

#[test]
fn non_finite_or_absurd_scenario_values_name_their_field() {
    let d = tmp("values");
    let cases = [
        ("start = [-4.0", "start = [-4e300", "", "`start`"),
        (
            "position = [0.0, 0.5]",
            "position = [0.0, 0.5]\nacceleration = [1e308, 0.0]",
            "",
            "obstacles[0].acceleration",
        ),
        (
            "position = [0.0, 0.5]",
            "position = [0.0, 0.5]\nshape = { type = \"segment\", a = { x = 0.0, y = 0.0 }, b = { x = 1e308, y = 0.0 } }",
            "",
            "obstacles[0]",
        ),
        ("wheelbase = 1.0", "wheelbase = 0.0", "", "vehicle.kinematics"),
        ("wheelbase = 1.0", "wheelbase = -1.0", "", "vehicle.kinematics"),
        ("min_turning_radius = 1.5\n", "min_turning_radius = 1.5\nacc_lim_x = 1e-300\n", "", "planner.acc_lim_x"),
        ("min_turning_radius = 1.5\n", "min_turning_radius = 1.5\nmax_samples = 100000000\n", "", "planner.max_samples"),
        ("name = \"car-like\"", "name = \"car-like\"", "\n[sim]\nstep_s = 1e-9\n", "sim.step_s"),
        ("name = \"car-like\"", "name = \"car-like\"", "\n[sim]\nmax_time_s = 90000\n", "sim.max_time_s"),
        (
            "position = [0.0, 0.5]",
            "position = [900000.0, 0.5]",
            "\n[sim]\nperception = \"costmap\"\n",
            "sim.perception",
        ),
    ];
    for (i, (from, to, extra, needle)) in cases.into_iter().enumerate() {
        let f = mutated(&d, &format!("case{i}.toml"), from, to, extra);
        refused(&navband(&["run", &f, "--out", d.join("out").to_str().unwrap()]), needle);
    }
}

#[test]
fn absurd_flags_are_refused_or_bounded() {
    let sc = scenario("paper-static.toml");
    let sc = sc.to_str().unwrap();
    refused(&navband(&["optimize", sc, "--cycles", "99999999999"]), "--cycles");
    for bad in ["nan", "inf", "1e9"] {
        refused(
            &navband(&["commonroad", "no-such.xml", "--viapoint-sep", bad]),
            "--viapoint-sep",
        );
    }
    let d = tmp("flags");
    let out = d.join("b");
    let out = out.to_str().unwrap();
    refused(
        &navband(&["batch", "--random", "4", "--jobs", "100000", "--out", out]),
        "--jobs",
    );
    refused(&navband(&["batch", "--random", "4000000", "--out", out]), "--random");
    // A deadline too long for a Duration is no deadline: the run completes.
    let short = mutated(
        &d,
        "short.toml",
        "name = \"car-like\"",
        "name = \"car-like\"",
        "\n[sim]\nmax_time_s = 1\n",
    );
    let o = navband(&[
        "run",
        &short,
        "--deadline-ms",
        "1e300",
        "--out",
        d.join("run").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn a_goal_a_thousand_kilometres_away_gets_a_band_of_max_samples_poses() {
    let d = tmp("far");
    let f = mutated(
        &d,
        "far.toml",
        "goal = [4.0, 1.5, 0.0]",
        "goal = [999000.0, 1.5, 0.0]",
        "",
    );
    let o = navband(&["optimize", &f, "--cycles", "1", "--json"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    // teb's default max_samples is 500; the initial band may hold one more pose than resize adds.
    let poses = v["poses"].as_u64().unwrap();
    assert!((3..=501).contains(&poses), "{poses} poses");
}

/// A PNG of `w` x `h` pixels that holds only its header (no pixel data).
fn png_header(w: u32, h: u32) -> Vec<u8> {
    let mut ihdr = Vec::new();
    ihdr.extend(w.to_be_bytes());
    ihdr.extend(h.to_be_bytes());
    ihdr.extend([8, 0, 0, 0, 0]);
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    // IHDR, then an empty IDAT and IEND: the header is complete, the pixels are missing.
    for (kind, data) in [(&b"IHDR"[..], &ihdr[..]), (b"IDAT", &[]), (b"IEND", &[])] {
        png.extend((data.len() as u32).to_be_bytes());
        let body: Vec<u8> = kind.iter().chain(data).copied().collect();
        png.extend(&body);
        png.extend(crc32fast::hash(&body).to_be_bytes());
    }
    png
}

#[test]
fn map_images_that_would_decode_without_bound_are_refused_from_their_header() {
    let d = tmp("images");
    let bomb = d.join("bomb.png");
    std::fs::write(&bomb, png_header(16_000, 16_000)).unwrap();
    refused(
        &navband(&[
            "plan",
            "--map",
            bomb.to_str().unwrap(),
            "--start",
            "1,1",
            "--goal",
            "2,2",
        ]),
        "above the limit",
    );
    // A map_server YAML whose image is a device or a FIFO: refused, not read forever or blocked on.
    let yaml = |name: &str, image: &str| {
        let p = d.join(name);
        std::fs::write(
            &p,
            format!("image: {image}\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"),
        )
        .unwrap();
        p.display().to_string()
    };
    let zero = yaml("zero.yaml", "/dev/zero");
    refused(
        &navband(&["plan", "--map", &zero, "--start", "1,1", "--goal", "2,2"]),
        "not a regular file",
    );
    let fifo = d.join("fifo.pgm");
    let made = Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success());
    if made {
        let f = yaml("fifo.yaml", fifo.to_str().unwrap());
        refused(
            &navband(&["plan", "--map", &f, "--start", "1,1", "--goal", "2,2"]),
            "not a regular file",
        );
    } else {
        eprintln!("skipped the FIFO case: mkfifo is not available");
    }
}

#[test]
fn stdout_closed_by_the_reader_ends_quietly() {
    let map = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/maps/parking.yaml");
    let mut child = Command::new(env!("CARGO_BIN_EXE_navband"))
        .args([
            "plan",
            "--map",
            map.to_str().unwrap(),
            "--start",
            "2,8,0",
            "--goal",
            "24.25,17.6,-1.57",
        ])
        .arg("--json")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run navband");
    // The reader goes away before navband writes (as `| head -c 0` would).
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(o.status.code(), Some(0), "{err}");
    let _ = std::io::stderr().flush();
}

#[test]
fn nonsense_that_was_silently_accepted_is_refused_naming_the_key() {
    let d = tmp("nonsense");
    let planner = "min_turning_radius = 1.5\n";
    let cases = [
        (
            planner,
            "min_turning_radius = 1.5\nmin_obstacle_dst = 0.15\n",
            "did you mean `min_obstacle_dist`?",
        ),
        (
            planner,
            "min_turning_radius = 1.5\nodom_topic = \"odom\"\n",
            "planner.odom_topic",
        ),
        (
            planner,
            "min_turning_radius = 1.5\nmax_vel_x = \"fast\"\n",
            "planner.max_vel_x`: expected a number",
        ),
        (
            planner,
            "min_turning_radius = 1.5\nxy_goal_tolerance = nan\n",
            "planner.xy_goal_tolerance",
        ),
        (
            planner,
            "min_turning_radius = 1.5\nweight_obstacle = -5.0\n",
            "planner.weight_obstacle",
        ),
        (
            planner,
            "min_turning_radius = 1.5\nweight_kinematics_nh = -5.0\n",
            "planner.weight_kinematics_nh",
        ),
        (
            "start = [-4.0, 0.0, 0.0]",
            "start = [-4.0, 0.0, 0.0, 7.0]",
            "`start`: expected 3 elements, found 4",
        ),
    ];
    for (i, (from, to, needle)) in cases.into_iter().enumerate() {
        let f = mutated(&d, &format!("case{i}.toml"), from, to, "");
        refused(&navband(&["optimize", &f, "--cycles", "1"]), needle);
    }
    // teb YAML: a typo is an error with the closest name; --allow-unknown takes it with a warning;
    // teb names navband does not use are listed; footprint_model becomes the footprint.
    let sc = scenario("test-optim.toml");
    let sc = sc.to_str().unwrap();
    let yaml = d.join("teb.yaml");
    std::fs::write(
        &yaml,
        "TebLocalPlannerROS:\n  max_vel_x: 0.4\n  min_obstacle_dst: 0.2\n",
    )
    .unwrap();
    let y = yaml.to_str().unwrap();
    refused(
        &navband(&["optimize", sc, "--params", y]),
        "did you mean `min_obstacle_dist`?",
    );
    let o = navband(&["optimize", sc, "--params", y, "--allow-unknown", "--cycles", "1"]);
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("min_obstacle_dst"));
    std::fs::write(
        &yaml,
        "TebLocalPlannerROS:\n  odom_topic: odom\n  map_frame: map\n  footprint_model:\n    type: polygon\n    vertices: [[-0.1, -0.1], [-0.1, 0.1], [0.05, 0.1], [0.05, -0.1]]\n",
    )
    .unwrap();
    let o = navband(&["optimize", sc, "--params", y, "--cycles", "1", "--json"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{err}");
    assert!(err.contains("odom_topic") && err.contains("map_frame"), "{err}");
    assert!(err.contains("footprint_model {\"type\":\"polygon\""), "{err}");
    std::fs::write(
        &yaml,
        "TebLocalPlannerROS:\n  footprint_model:\n    type: circular\n    radius: -1\n",
    )
    .unwrap();
    refused(&navband(&["optimize", sc, "--params", y]), "footprint_model");
    // global_planner YAML: the key and the range, not "invalid u8".
    let map = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/maps/parking.yaml");
    let map = map.to_str().unwrap();
    let gp = d.join("gp.yaml");
    std::fs::write(&gp, "GlobalPlanner:\n  lethal_cost: 300\n").unwrap();
    let plan = |extra: &[&str]| {
        let mut a = vec!["plan", "--map", map, "--start", "2,8", "--goal", "3,8"];
        a.extend_from_slice(extra);
        navband(&a)
    };
    refused(
        &plan(&["--params", gp.to_str().unwrap()]),
        "`lethal_cost`: expected a whole number from 0 to 255, found 300",
    );
    refused(
        &plan(&["--robot-radius", "0.5", "--inflation-radius", "0.2"]),
        "inflation_radius",
    );
    let o = navband(&["plan", "--map", map, "--start", "2,8", "--goal", "-5,2"]);
    refused(&o, "goal");
    assert!(!String::from_utf8_lossy(&o.stderr).contains("start"));
}

#[test]
fn a_movingai_query_outside_its_map_is_bad_input_not_unsolved() {
    let Some(src) = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/movingai/arena.map")
        .canonicalize()
        .ok()
    else {
        eprintln!("skipped: shared data movingai/arena.map not found");
        return;
    };
    let d = tmp("movingai-query");
    std::fs::copy(src, d.join("arena.map")).unwrap();
    let scen = d.join("out.map.scen");
    std::fs::write(&scen, "version 1\n0\tarena.map\t49\t49\t1\t11\t500\t12\t1\n").unwrap();
    refused(
        &navband(&["movingai", scen.to_str().unwrap()]),
        "goal (500, 12) lies outside",
    );
    // The line's declared size larger than the map itself: caught against the map.
    std::fs::write(&scen, "version 1\n0\tarena.map\t600\t600\t1\t11\t500\t12\t1\n").unwrap();
    refused(&navband(&["movingai", scen.to_str().unwrap()]), "query 0 goal");
}

/// A small map image: `w` x `h` free pixels as a binary PGM.
fn free_pgm(w: usize, h: usize) -> Vec<u8> {
    let mut b = format!("P5\n{w} {h}\n255\n").into_bytes();
    b.extend(std::iter::repeat_n(254u8, w * h));
    b
}

#[test]
fn limits_are_named_parameters_the_command_line_and_the_environment_set() {
    let d = tmp("limits");
    let map = d.join("free.pgm");
    std::fs::write(&map, free_pgm(40, 40)).unwrap();
    let map = map.to_str().unwrap();
    let plan = [
        "plan",
        "--map",
        map,
        "--start",
        "10.5,10.5",
        "--goal",
        "30.5,20.5",
        "--json",
    ];
    // Within the default the map plans; below a lowered limit it is refused naming the limit and
    // how to raise it, from either the option or the variable.
    let ok = navband(&plan);
    assert_eq!(ok.status.code(), Some(0), "{}", String::from_utf8_lossy(&ok.stderr));
    let low: Vec<&str> = ["--limit", "map-cells=1000"].into_iter().chain(plan).collect();
    refused(&navband(&low), "--limit map-cells=N");
    let o = Command::new(env!("CARGO_BIN_EXE_navband"))
        .args(plan)
        .env("NAVBAND_LIMIT_MAP_CELLS", "1e3")
        .output()
        .unwrap();
    refused(&o, "the map-cells limit is 1000");
    // A raised limit lets through what the default refuses.
    let sc = scenario("paper-static.toml");
    let sc = sc.to_str().unwrap();
    let out = d.join("b");
    let out = out.to_str().unwrap();
    refused(
        &navband(&["--limit", "runs=2", "batch", "--random", "3", "--out", out]),
        "the runs limit is 2",
    );
    refused(
        &navband(&["--limit", "cycles=5", "optimize", sc, "--cycles", "6"]),
        "--cycles",
    );
    let o = navband(&["--limit", "cycles=5", "optimize", sc, "--cycles", "5", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    // Bad settings name what was wrong.
    refused(
        &navband(&["--limit", "map-cell=5", "limits"]),
        "did you mean 'map-cells'",
    );
    refused(&navband(&["--limit", "map-cells=-5", "limits"]), "expected NAME=VALUE");
    let o = Command::new(env!("CARGO_BIN_EXE_navband"))
        .arg("limits")
        .env("NAVBAND_LIMIT_RUNS", "many")
        .output()
        .unwrap();
    refused(&o, "NAVBAND_LIMIT_RUNS");
    // `navband limits --json` lists each with its value in force.
    let o = navband(&["--limit", "sim-steps=64Ki", "limits", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let steps = v.as_array().unwrap().iter().find(|r| r["name"] == "sim-steps").unwrap();
    assert_eq!(steps["value"], 65536);
    assert_eq!(steps["default"], 1_000_000);
}

#[test]
fn an_output_path_that_is_not_a_regular_file_is_refused_not_replaced() {
    let d = tmp("outputs");
    // A socket stands in for a device such as /dev/zero, which this once replaced when run as root.
    let sock = d.join("sock.png");
    let _ = std::fs::remove_file(&sock);
    let _listener = std::os::unix::net::UnixListener::bind(&sock).unwrap();
    let map = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/maps/parking.yaml");
    let costmap_to = |out: &Path| {
        let o = navband(&[
            "costmap",
            "--map",
            map.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        refused(&o, "not a regular file");
    };
    costmap_to(&sock);
    assert!(
        !std::fs::metadata(&sock).unwrap().is_file(),
        "the socket is still a socket"
    );
    let folder = d.join("folder.png");
    std::fs::create_dir_all(&folder).unwrap();
    costmap_to(&folder);
    assert!(folder.is_dir());
}
