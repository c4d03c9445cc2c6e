//! The `navband` binary's contract: JSON shapes, exit codes (0 ok, 1 no plan, 2 bad input) and
//! error messages that name the file or argument.

mod common;

use common::navband;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Output;

fn parking() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/maps/parking.yaml")
        .display()
        .to_string()
}

fn shared(sub: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data")
        .join(sub);
    p.exists().then_some(p).or_else(|| {
        eprintln!("skipped: shared data {sub} not found");
        None
    })
}

fn json(o: &Output) -> Value {
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("stdout is not JSON ({e}): {}", String::from_utf8_lossy(&o.stdout)))
}

fn tmp(name: &str) -> PathBuf {
    let d =
        std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("navband-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn plan_prints_the_documented_json() {
    let svg = tmp("plan").join("p.svg");
    let o = navband(&[
        "plan",
        "--map",
        &parking(),
        "--start",
        "2,8,0",
        "--goal",
        "24.25,17.6,-1.57",
        "--json",
        "--svg",
        svg.to_str().unwrap(),
        "--compare",
        "--robot-radius",
        "0.9",
        "--inflation-radius",
        "2.0",
        "--cost-scaling-factor",
        "2.5",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v["status"], "ok");
    let path = v["path"].as_array().unwrap();
    assert!(path.len() > 20);
    assert_eq!(path[0].as_array().unwrap().len(), 3);
    assert_eq!(path[0][0], 2.0);
    let last = path.last().unwrap();
    assert_eq!((last[0].as_f64(), last[1].as_f64()), (Some(24.25), Some(17.6)));
    assert!(v["length_m"].as_f64().unwrap() > 30.0);
    assert!(v["expanded_cells"].as_u64().unwrap() > 100);
    // The documented keys, all there; the length is the path's own.
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "expanded_cells",
            "goal_used",
            "length_m",
            "path",
            "plan_ms",
            "smoothness",
            "status"
        ]
    );
    assert!(v["plan_ms"].as_f64().is_some_and(f64::is_finite), "{}", v["plan_ms"]);
    let xy: Vec<(f64, f64)> = path
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    let walked: f64 = xy.windows(2).map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1)).sum();
    let length = v["length_m"].as_f64().unwrap();
    assert!((walked - length).abs() < 0.01 * length, "{walked} vs {length}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("grid path") && text.contains("gradient path"));
}

#[test]
fn blocked_and_unreachable_requests_exit_1_with_status() {
    let m = parking();
    // (0.1, 0.1) is in the wall; (9.25, 13.0) is inside a parked car.
    for (start, goal, status) in [
        ("0.1,0.1", "24.25,17.6", "start_blocked"),
        ("2,8", "9.25,13.0", "goal_blocked"),
    ] {
        let o = navband(&["plan", "--map", &m, "--start", start, "--goal", goal, "--json"]);
        assert_eq!(o.status.code(), Some(1), "{start} -> {goal}");
        assert_eq!(json(&o)["status"], status);
    }
}

#[test]
fn no_path_exits_1() {
    let d = tmp("nopath");
    // A 12x8 map split by a wall at column 6.
    let mut pgm = b"P2\n12 8\n255\n".to_vec();
    for _y in 0..8 {
        for x in 0..12 {
            pgm.extend_from_slice(if x == 6 { b"0 " } else { b"254 " });
        }
        pgm.push(b'\n');
    }
    std::fs::write(d.join("w.pgm"), &pgm).unwrap();
    std::fs::write(
        d.join("w.yaml"),
        "image: w.pgm\nresolution: 1.0\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    let m = d.join("w.yaml");
    let o = navband(&[
        "plan",
        "--map",
        m.to_str().unwrap(),
        "--start",
        "2.5,3.5",
        "--goal",
        "9.5,3.5",
        "--json",
        "--robot-radius",
        "0",
        "--inflation-radius",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(json(&o)["status"], "no_path");
}

#[test]
fn bad_input_exits_2_naming_the_problem() {
    let m = parking();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "plan".into(),
                "--map".into(),
                "nope.yaml".into(),
                "--start".into(),
                "0,0".into(),
                "--goal".into(),
                "1,1".into(),
            ],
            "nope.yaml",
        ),
        (
            vec![
                "plan".into(),
                "--map".into(),
                m.clone(),
                "--start".into(),
                "-5,2".into(),
                "--goal".into(),
                "2,8".into(),
            ],
            "outside the map",
        ),
        (
            vec![
                "plan".into(),
                "--map".into(),
                m.clone(),
                "--start".into(),
                "2,x".into(),
                "--goal".into(),
                "2,8".into(),
            ],
            "--start",
        ),
        (
            vec![
                "plan".into(),
                "--map".into(),
                m.clone(),
                "--start".into(),
                "2,8".into(),
                "--goal".into(),
                "3,8".into(),
                "--robot-radius".into(),
                "-1".into(),
            ],
            "robot_radius",
        ),
        (vec!["movingai".into(), "missing.map.scen".into()], "missing.map.scen"),
    ];
    for (args, needle) in cases {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        common::refused(&navband(&a), needle);
    }
}

#[test]
fn params_file_with_unknown_key_is_rejected() {
    let d = tmp("params");
    let f = d.join("gp.yaml");
    std::fs::write(&f, "GlobalPlanner:\n  use_dijkstra: true\n  neutral_cst: 3\n").unwrap();
    let o = navband(&[
        "plan",
        "--map",
        &parking(),
        "--start",
        "2,8",
        "--goal",
        "3,8",
        "--params",
        f.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("neutral_cst"));
}

#[test]
fn movingai_scores_a_benchmark() {
    let Some(dir) = shared("movingai") else { return };
    let scen = dir.join("arena.map.scen");
    let o = navband(&["movingai", scen.to_str().unwrap(), "--limit", "50", "--json"]);
    assert_eq!(o.status.code(), Some(0));
    let v = json(&o);
    assert_eq!(v["queries"], 50);
    assert_eq!(v["optimal"], 50);
    for k in ["solved", "max_abs_error", "median_us", "expansions_per_s"] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    // Benchmark cell coordinates on a MovingAI map: the octile length is the published optimum.
    let m = dir.join("arena.map");
    let o = navband(&[
        "plan",
        "--map",
        m.to_str().unwrap(),
        "--start",
        "1,11",
        "--goal",
        "1,12",
        "--path",
        "octile",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0));
    let v = json(&o);
    assert_eq!(v["length_m"], 1.0);
    assert_eq!(v["path"][0][0], 1.0);
    assert_eq!(v["path"][0][1], 11.0);
}

#[test]
fn main_job_writes_the_figure() {
    let d = tmp("demo");
    let o = navband(&["--limit", "runs=50000", "demo", "--out", d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("gradient") && out.contains("grid"));
    assert!(d.join("fig1-parking.svg").exists());
    // The limits in force, the one set marked, and in limits.json.
    assert!(out.contains("runs                      50000 (set)"), "{out}");
    let limits: serde_json::Value = serde_json::from_slice(&std::fs::read(d.join("limits.json")).unwrap()).unwrap();
    let runs = limits.as_array().unwrap().iter().find(|r| r["name"] == "runs").unwrap();
    assert_eq!(
        (runs["value"].as_u64(), runs["default"].as_u64()),
        (Some(50000), Some(100000))
    );
    // The report page: the summary table first, every figure inline and decoded, nothing
    // requested from outside the file.
    let page = d.join("index.html");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.find("id=\"summary\"").unwrap() < html.find("<h2>Closed-loop runs</h2>").unwrap());
    let Some(chrome) = common::chromium() else { return };
    let (r, log) = common::selftest(&chrome, &page);
    assert!(r["images"].as_u64() >= Some(5), "{r}");
    assert_eq!(r["images"], r["decoded"], "an image did not decode: {r}");
    assert!(r["rows"].as_u64() >= Some(5), "{r}");
    assert_eq!(r["external"], 0, "{r}");
    common::no_console_errors(&log);
    let shots =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(if std::env::var("NAVBAND_SCREENSHOTS").is_ok_and(|v| v == "1") {
            "../../docs/img"
        } else {
            "../../target/screenshots"
        });
    common::screenshot(
        &chrome,
        &format!("file://{}", page.display()),
        &shots.join("report.png"),
    );
}

#[test]
fn optimize_prints_the_documented_json() {
    let sc = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/test-optim.toml");
    let svg = tmp("optimize").join("band.svg");
    let o = navband(&[
        "optimize",
        sc.to_str().unwrap(),
        "--cycles",
        "3",
        "--json",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v["status"], "ok");
    for k in [
        "poses",
        "duration_s",
        "min_clearance_m",
        "max_speed_mps",
        "max_abs_omega",
        "max_abs_acc",
        "limit_violation",
    ] {
        assert!(v[k].is_number(), "{k}");
    }
    for k in ["median", "p90", "max"] {
        assert!(v["cycle_ms"][k].is_number(), "cycle_ms.{k}");
    }
    let traj = v["trajectory"].as_array().unwrap();
    assert_eq!(traj.len() as u64, v["poses"].as_u64().unwrap());
    assert_eq!(traj[0].as_array().unwrap().len(), 4);
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    // A teb parameter file: unknown keys are reported, bad values are errors naming the key.
    let d = tmp("tebparams");
    let f = d.join("teb.yaml");
    std::fs::write(&f, "TebLocalPlannerROS:\n  max_vel_x: 0.5\n  odom_topic: odom\n").unwrap();
    // (At 0.5 m/s the cold band meets a moving obstacle: feasible from the 5th warm cycle.)
    let o = navband(&[
        "optimize",
        sc.to_str().unwrap(),
        "--cycles",
        "10",
        "--json",
        "--params",
        f.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(json(&o)["unknown_params"][0], "odom_topic");
    assert!(String::from_utf8_lossy(&o.stderr).contains("odom_topic"));
    std::fs::write(&f, "TebLocalPlannerROS:\n  max_vel_x: -0.5\n").unwrap();
    let o = navband(&["optimize", sc.to_str().unwrap(), "--params", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("max_vel_x"));
}

#[test]
fn optimize_with_the_homotopy_planner_reports_classes_and_predicted_clearance() {
    let sc = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-all.toml");
    let d = tmp("homotopy");
    let (svg, xyt) = (d.join("fig5.svg"), d.join("xyt.svg"));
    let o = navband(&[
        "optimize",
        sc.to_str().unwrap(),
        "--planner",
        "homotopy",
        "--max-classes",
        "3",
        "--cycles",
        "5",
        "--json",
        "--svg",
        svg.to_str().unwrap(),
        "--xyt-svg",
        xyt.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v["status"], "ok");
    let classes = v["classes"].as_u64().unwrap();
    assert!((2..=3).contains(&classes), "{classes} classes with --max-classes 3");
    assert_eq!(v["alternatives"].as_array().unwrap().len() as u64, classes - 1);
    assert!(v["min_predicted_clearance_m"].as_f64().unwrap() >= 0.495);
    for f in [&svg, &xyt] {
        assert!(std::fs::read_to_string(f).unwrap().starts_with("<svg"));
    }
    let o = navband(&["optimize", sc.to_str().unwrap(), "--planner", "fastest"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn paper_writes_the_table_and_figures() {
    let d = tmp("paper");
    let o = navband(&["paper", "--out", d.to_str().unwrap(), "--cycles", "3", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = json(&o);
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 5);
    assert_eq!(rows[0]["scenario"], "paper-static");
    assert_eq!(rows[0]["paper"][0], 81);
    let md = std::fs::read_to_string(d.join("table.md")).unwrap();
    assert!(md.contains("| paper-constant-acceleration | ok |"), "{md}");
    assert!(d.join("table.json").exists());
    for name in ["paper-static", "paper-all", "test-optim"] {
        assert!(d.join(format!("{name}-fig5.svg")).exists());
        assert!(d.join(format!("{name}-xyt.svg")).exists());
    }
}

#[test]
fn run_writes_metrics_log_figures_and_replay() {
    let sc = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-static.toml");
    let d = tmp("run");
    let o = navband(&["run", sc.to_str().unwrap(), "--out", d.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v["reached_goal"], true);
    assert_eq!(v["collision"], false);
    for k in [
        "min_clearance_m",
        "time_to_goal_s",
        "path_length_m",
        "cycles",
        "deadline_misses",
        "limit_violation",
        "safe_stops",
    ] {
        assert!(v[k].is_number(), "{k}");
    }
    for k in ["median", "p90", "max"] {
        assert!(v["cycle_ms"][k].is_number(), "cycle_ms.{k}");
    }
    let file: Value = serde_json::from_str(&std::fs::read_to_string(d.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(file["path_length_m"], v["path_length_m"]);
    let csv = std::fs::read_to_string(d.join("log.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("t,x,y,theta,v,omega,steer,cmd_v,cmd_omega,clearance,obs0_x,obs0_y,class"));
    assert!(lines.count() > 500, "one row per 0.02 s step over ~21 s");
    for f in ["run.svg", "timeseries.svg", "xyt.svg"] {
        assert!(std::fs::read_to_string(d.join(f)).unwrap().starts_with("<svg"), "{f}");
    }
    let html = std::fs::read_to_string(d.join("replay.html")).unwrap();
    assert!(html.contains("<canvas") && !html.contains("http://") && !html.contains("https://"));
    // Bad settings: exit 2 naming the field.
    let bad = d.join("bad.toml");
    std::fs::write(&bad, std::fs::read_to_string(&sc).unwrap() + "\n[sim]\nstep_s = -0.1\n").unwrap();
    let o = navband(&["run", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("sim.step_s"));
    let o = navband(&["run", sc.to_str().unwrap(), "--deadline-ms", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--deadline-ms"));
}

#[test]
fn predict_prints_the_documented_json_and_names_a_bad_line() {
    let d = tmp("predict");
    let file = d.join("walk.txt");
    let mut text = String::new();
    for i in 0..30 {
        text += &format!(
            "{}\t1.0\t{:.2}\t0.00\n{}\t2.0\t0.00\t{:.2}\n",
            10 * i,
            0.4 * i as f64,
            10 * i,
            0.5 * i as f64
        );
    }
    std::fs::write(&file, text).unwrap();
    let f = file.to_str().unwrap();
    let o = navband(&[
        "predict",
        f,
        "--protocol",
        "sgan",
        "--model",
        "cvm",
        "--model",
        "acv",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v["protocol"], "sgan");
    assert_eq!(v["windows"], 2 * 11);
    assert_eq!(v["files"][0], f);
    let models = v["models"].as_array().unwrap();
    assert_eq!(models.len(), 2);
    assert_eq!(models[0]["model"], "cvm");
    for m in models {
        for k in ["ade", "fde", "us_per_prediction"] {
            assert!(m[k].as_f64().is_some_and(f64::is_finite), "{k}: {m}");
        }
        // Straight walkers: acv falls short only by its base heading diffusion.
        assert!(m["ade"].as_f64().unwrap() < 0.1, "straight walkers: {m}");
    }
    assert!(models[0]["calibration"].is_null() && models[1]["calibration"]["within_1sigma"].is_array());
    let o = navband(&["predict", f, "--leave-one-out", "--json"]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(json(&o).as_array().unwrap().len(), 1);

    std::fs::write(&file, "0\t1\t0\t0\n10\t1\t0.4\tnan\n").unwrap();
    let o = navband(&["predict", f]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains(&format!("{f}:2: y `nan`")), "{err}");
    let o = navband(&["predict", f, "--model", "lstm"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("cvm, kf-cv, kf-ca, acv"));
}

#[test]
fn crowd_prints_one_summary_per_variant_and_refuses_a_bad_variant() {
    let Some(file) = shared("pedestrians/biwi_hotel.txt") else {
        return;
    };
    let out = tmp("crowd");
    let f = file.to_str().unwrap();
    let o = navband(&[
        "crowd",
        f,
        "--pairs",
        "2",
        "--variant",
        "frozen",
        "--variant",
        "acv",
        "--replays",
        "0",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v = json(&o);
    assert_eq!(v["scene"], "biwi_hotel");
    assert_eq!(v["pairs"], 2);
    let variants = v["variants"].as_array().unwrap();
    assert_eq!(variants[0]["variant"], "frozen");
    assert_eq!(variants[1]["variant"], "acv");
    for s in variants {
        for k in [
            "runs",
            "reached_goal",
            "robot_collisions",
            "standing_contacts",
            "timeouts",
        ] {
            assert!(s[k].is_u64(), "{k}: {s}");
        }
        for k in ["personal_space_intrusions_s", "path_length_ratio", "cycle_ms_p99"] {
            assert!(s[k].is_number(), "{k}: {s}");
        }
        assert!(s["min_distance_m"]["median"].is_number() && s["time_to_goal_s"]["median"].is_number());
    }
    assert!(out.join("summary.json").exists() && out.join("acv/runs.json").exists());
    let o = navband(&["crowd", f, "--variant", "lstm"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("acv, acv-inflated, paper-ca, frozen"));
}

#[test]
fn commonroad_prints_the_documented_json_writes_the_solution_and_names_a_bad_element() {
    let d = tmp("commonroad");
    if let Some(data) = shared("commonroad") {
        let sc = data.join("USA_US101-3_3_T-1.xml");
        let out = d.join("sol.xml");
        let fig = d.join("fig.svg");
        let o = navband(&[
            "commonroad",
            sc.to_str().unwrap(),
            "--json",
            "--out",
            out.to_str().unwrap(),
            "--svg",
            fig.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let v = json(&o);
        assert_eq!(v["status"], "solved");
        assert_eq!(v["benchmark_id"], "KS2:WX1:USA_US101-3_3_T-1:2020a");
        assert_eq!(v["goal_reached_step"][0], 30);
        assert!(v["min_clearance_m"].as_f64().is_some_and(|m| m > 0.0), "{v}");
        for k in ["median", "p99", "max"] {
            assert!(v["plan_ms"][k].as_f64().is_some_and(f64::is_finite), "{k}: {v}");
        }
        // 30 steps of 0.1 s driven; the planning time is the cycles' sum, the factor their ratio.
        assert!((v["driven_s"].as_f64().unwrap() - 3.0).abs() < 1e-9, "{v}");
        let plan_s = v["plan_s"].as_f64().unwrap();
        assert!(
            plan_s > 0.0 && plan_s >= v["plan_ms"]["max"].as_f64().unwrap() / 1e3,
            "{v}"
        );
        assert!(
            (v["realtime_factor"].as_f64().unwrap() * plan_s - 3.0).abs() < 1e-6,
            "{v}"
        );
        assert_eq!(v["solution"], out.to_str().unwrap());
        let xml = std::fs::read_to_string(&out).unwrap();
        assert!(xml.contains("<ksTrajectory planningProblem=\"396\">"), "{xml}");
        // The figure: the outcome in the title and on the ego's start.
        let svg = std::fs::read_to_string(&fig).unwrap();
        assert!(svg.contains("recorded prediction: solved (goal steps 30)"), "{svg}");
        assert!(svg.contains("ego 396: reached"));
        // Unsolvable (every start in a loading bay off the lanes): exit 1 with the reason, no file.
        let bay = data.join("ZAM_Loading_Bay-1_1_T.xml");
        let none = d.join("none.xml");
        let o = navband(&[
            "commonroad",
            bay.to_str().unwrap(),
            "--json",
            "--out",
            none.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(1));
        assert_eq!(json(&o)["status"], "no_route");
        assert!(!none.exists());
    }
    let bad = d.join("bad.xml");
    std::fs::write(
        &bad,
        "<commonRoad timeStepSize=\"0.1\" commonRoadVersion=\"2020a\">\n<lanelet id=\"x\"/>\n</commonRoad>",
    )
    .unwrap();
    let o = navband(&["commonroad", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.xml:2: <lanelet>: an integer attribute id"), "{err}");
}

#[test]
fn commonroad_batch_drives_a_folder_a_row_per_file_an_unreadable_one_with_its_reason() {
    let Some(data) = shared("commonroad") else { return };
    let d = tmp("commonroad-batch");
    let dir = d.join("in");
    std::fs::create_dir_all(&dir).unwrap();
    for f in ["USA_US101-3_3_T-1.xml", "ZAM_Loading_Bay-1_1_T.xml"] {
        std::fs::copy(data.join(f), dir.join(f)).unwrap();
    }
    std::fs::write(
        dir.join("bad.xml"),
        "<commonRoad timeStepSize=\"0.1\">\n<lanelet id=\"x\"/>\n</commonRoad>",
    )
    .unwrap();
    let out = d.join("out");
    let o = navband(&[
        "commonroad-batch",
        dir.to_str().unwrap(),
        "--jobs",
        "2",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    // Not every file solved: exit 1, each with its row.
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!((v["files"].as_u64(), v["solved"].as_u64()), (Some(3), Some(1)), "{v}");
    let rows = v["rows"].as_array().unwrap();
    let row = |name: &str| rows.iter().find(|r| r["scenario"] == name).unwrap();
    let us = row("USA_US101-3_3_T-1");
    assert_eq!(us["status"], "solved");
    assert!(us["reason"].is_null());
    assert!(out.join(us["solution"].as_str().unwrap()).exists());
    assert!(out.join(us["figure"].as_str().unwrap()).exists());
    let bay = row("ZAM_Loading_Bay-1_1_T");
    assert_eq!(bay["status"], "no_route");
    assert!(
        bay["reason"]
            .as_str()
            .unwrap()
            .contains("no lane leads from the start to the goal"),
        "{bay}"
    );
    assert!(bay["solution"].is_null());
    let bad = row("bad");
    assert_eq!(bad["status"], "unreadable");
    assert!(
        bad["reason"]
            .as_str()
            .unwrap()
            .contains("bad.xml:1: <commonRoad>: commonRoadVersion"),
        "{bad}"
    );
    // batch.json holds the same rows.
    let saved: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("batch.json")).unwrap()).unwrap();
    assert_eq!(&saved, &v["rows"]);
    // A folder that is not there: exit 2 naming it.
    let o = navband(&["commonroad-batch", d.join("nowhere").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("nowhere: cannot read the folder"));
}

#[test]
fn bare_navband_prints_usage_and_writes_nothing() {
    let d = tmp("bare");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_navband"))
        .current_dir(&d)
        .env_remove("CARGO_MANIFEST_DIR")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("Usage:") && out.contains("navband demo"), "{out}");
    assert_eq!(
        std::fs::read_dir(&d).unwrap().count(),
        0,
        "a bare navband wrote into its folder"
    );
}

#[test]
fn schema_without_out_prints_the_shipped_schema() {
    let o = navband(&["schema"]);
    assert_eq!(o.status.code(), Some(0));
    let shipped =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenario.schema.json")).unwrap();
    assert_eq!(String::from_utf8_lossy(&o.stdout), shipped);
}

#[test]
fn run_takes_params_perception_seed_and_max_time() {
    let d = tmp("run-flags");
    let params = d.join("teb.yaml");
    std::fs::write(&params, "TebLocalPlannerROS:\n  max_vel_x: 0.25\n").unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-all.toml");
    let out = d.join("out");
    let o = navband(&[
        "run",
        scenario.to_str().unwrap(),
        "--params",
        params.to_str().unwrap(),
        "--perception",
        "centroids",
        "--seed",
        "3",
        "--max-time",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    // Two simulated seconds are not enough at 0.25 m/s: a time-limit stop, exit 1.
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    let m = json(&o);
    assert_eq!(m["stop"]["kind"], "time_limit", "{m}");
    assert!(m["path_length_m"].as_f64().unwrap() <= 0.25 * 2.0 + 1e-6, "{m}");
    common::refused(
        &navband(&["run", scenario.to_str().unwrap(), "--max-time", "-1"]),
        "--max-time",
    );
    common::refused(
        &navband(&[
            "batch",
            "--random",
            "2",
            "--max-time",
            "0",
            "--out",
            out.to_str().unwrap(),
        ]),
        "--max-time",
    );
}

/// The fields a docs/json.md table lists under `heading`.
fn documented_fields(heading: &str) -> std::collections::BTreeSet<String> {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/json.md")).unwrap();
    let section = doc
        .split(heading)
        .nth(1)
        .unwrap_or_else(|| panic!("docs/json.md lacks {heading}"));
    let section = section.split("\n## ").next().unwrap_or("");
    section
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split('`').next())
        .map(str::to_string)
        .collect()
}

#[test]
fn docs_json_names_exactly_the_fields_run_and_optimize_print() {
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-static.toml");
    let out = tmp("json-doc");
    let run = json(&navband(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]));
    let keys = |v: &Value| {
        v.as_object()
            .unwrap()
            .keys()
            .cloned()
            .collect::<std::collections::BTreeSet<_>>()
    };
    assert_eq!(keys(&run), documented_fields("## `navband run --json`"));
    let opt = json(&navband(&[
        "optimize",
        scenario.to_str().unwrap(),
        "--cycles",
        "2",
        "--json",
    ]));
    assert_eq!(keys(&opt), documented_fields("## `navband optimize --json`"));
}
