//! The main job: the paper's motion-planning scenarios driven closed-loop (static, constant
//! velocity, constant acceleration, all three, test_optim), its Table 2 with the homotopy
//! planner, Fig. 1 on the built-in parking lot — gradient path vs grid path — and its three
//! Kalman filter experiments, and the ETH/UCY pedestrian prediction benchmark, written to
//! `navband-out/` with an index.html.

use crate::cli_map::write_out;
use crate::Outcome;
use navband::eval::filters::{self, FilterKind};
use navband::eval::tracebacks::compare_tracebacks;
use navband::global::{GlobalPlanner, GlobalPlannerParams, POT_HIGH};
use navband::map::Costmap;
use navband::report::filter_plot::figure;
use navband::report::index::{index_html, Entry, SummaryRow};
use navband::report::svg::comparison_svg;
use navband::report::words::count;
use navband::scenario::parking;
use navband::track::Formulation;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband demo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder.
    #[arg(long, default_value = "navband-out")]
    out: PathBuf,
}

impl Default for Args {
    fn default() -> Self {
        Self {
            out: PathBuf::from("navband-out"),
        }
    }
}

/// Runs per generator in the main job's random batches.
const BATCH_RUNS: u64 = 20;

/// Runs the main job.
pub fn run(a: Args) -> Outcome {
    let grid = parking::occupancy();
    let cm = Costmap::from_occupancy(&grid, &parking::costmap_params());
    let mut planner = GlobalPlanner::new(GlobalPlannerParams::default())?;
    let (start, goal) = (parking::START, parking::GOAL);
    let c = compare_tracebacks(&mut planner, &cm, start, goal, cm.info.resolution)?;
    let svg = comparison_svg(&cm, planner.potential(), POT_HIGH, &c, start, goal);
    std::fs::create_dir_all(&a.out)?;
    let file = a.out.join("fig1-parking.svg");
    write_out(&file, svg.as_bytes())?;
    outln!("navband main job: the paper's Fig. 1 on the built-in parking lot (40 m x 30 m, 0.1 m cells)");
    outln!(
        "{:<10} {:>9} {:>15} {:>18} {:>6}",
        "path",
        "length_m",
        "total_turn_rad",
        "max_curvature_1pm",
        "kinks"
    );
    for (name, s) in [("gradient", &c.gradient_smoothness), ("grid", &c.grid_smoothness)] {
        outln!(
            "{:<10} {:>9.2} {:>15.2} {:>18.2} {:>6}",
            name,
            s.length_m,
            s.total_turn_rad,
            s.max_curvature,
            s.kinks
        );
    }
    outln!("expanded cells: {}", c.gradient.expanded_cells);
    outln!("figure: {}", file.display());
    outln!();
    outln!("the paper's Kalman filter experiments (constant-acceleration filter, standard equations)");
    outln!(
        "{:<18} {:>16} {:>14} {:>16} {:>18}",
        "experiment",
        "measured_pos_m",
        "pos_m",
        "vel_mps",
        "acc_mps2"
    );
    for e in filters::builtin() {
        let name = &e.name;
        let r = filters::run(&e, FilterKind::Ca(Formulation::Standard));
        let fig = a.out.join(format!("{name}.svg"));
        write_out(&fig, figure(&e.name, "constant-acceleration (standard)", &r).as_bytes())?;
        let m = &r.rmse;
        let pair = |v: [f64; 2]| format!("{:.3}/{:.3}", v[0], v[1]);
        outln!(
            "{:<18} {:>16} {:>14} {:>16} {:>18}",
            name,
            pair(m.measured_pos),
            pair(m.pos),
            pair(m.vel),
            pair(m.acc)
        );
    }
    outln!("(x/y per column; figures: {}/kf-*.svg)", a.out.display());
    let mut kf_entries = Vec::new();
    for e in filters::builtin() {
        kf_entries.push(Entry {
            title: e.name.clone(),
            summary: "constant-acceleration filter: truth, measurements, estimates".into(),
            links: vec![("figure".into(), format!("{}.svg", e.name))],
        });
    }

    outln!();
    outln!("the paper's motion-planning scenarios, closed loop (homotopy TEB at 10 Hz, ground-truth perception)");
    let runs = navband::report::paper_report::closed_loop(&a.out, &mut |name| eprintln!("navband: driving {name}"))?;
    outln!(
        "{:<28} {:>9} {:>10} {:>13} {:>10} {:>12} {:>10}",
        "scenario",
        "outcome",
        "time_s",
        "clearance_m",
        "path_m",
        "cycle_med_ms",
        "safe_stops"
    );
    let mut run_entries = Vec::new();
    for m in &runs {
        outln!(
            "{:<28} {:>9} {:>10} {:>13.3} {:>10.2} {:>12.2} {:>10}",
            m.scenario,
            m.outcome,
            m.time_to_goal_s.map_or("-".into(), |t| format!("{t:.2}")),
            m.min_clearance_m,
            m.path_length_m,
            m.cycle_ms.median,
            m.safe_stops
        );
        let d = &m.scenario;
        run_entries.push(Entry {
            title: d.clone(),
            summary: format!(
                "{} ({}), min clearance {:.3} m, path {:.2} m",
                m.outcome, m.reason, m.min_clearance_m, m.path_length_m
            ),
            links: [
                "replay.html",
                "run.svg",
                "xyt.svg",
                "timeseries.svg",
                "metrics.json",
                "log.csv",
            ]
            .iter()
            .map(|f| (f.to_string(), format!("{d}/{f}")))
            .collect(),
        });
    }
    outln!();
    outln!("the navigator on real maps (../shared/data: Nav2's TurtleBot3 sandbox; with people walking: a warehouse, a depot, the sandbox, Willow Garage; homotopy TEB at 10 Hz)");
    let mut summary: Vec<SummaryRow> = runs.iter().map(SummaryRow::of).collect();
    let mut map_entries = Vec::new();
    for file in navband::report::paper_report::MAP_SCENARIOS {
        let path = PathBuf::from(file);
        if !path.exists() {
            outln!("{file}: skipped (run from the repository root)");
            continue;
        }
        match navband::report::paper_report::drive_on_map(&a.out, &path)? {
            None => outln!("{file}: skipped: its map is not there (../shared/data absent)"),
            Some(m) => {
                summary.push(SummaryRow::of(&m));
                outln!(
                    "{:<28} {:>9} {:>10} {:>13.3}  {}{}",
                    m.scenario,
                    m.outcome,
                    m.time_to_goal_s.map_or("-".into(), |t| format!("{t:.2}")),
                    m.min_clearance_m,
                    m.reason,
                    if m.collision { " (COLLISION)" } else { "" }
                );
                map_entries.push(Entry {
                    title: m.scenario.clone(),
                    summary: format!("{} ({})", m.outcome, m.reason),
                    links: ["replay.html", "run.svg", "timeseries.svg", "metrics.json"]
                        .iter()
                        .map(|f| (f.to_string(), format!("{}/{f}", m.scenario)))
                        .collect(),
                });
            }
        }
    }
    outln!();
    outln!("seeded random batches (seed 1, {BATCH_RUNS} runs each, deadline 1 s: the scenarios' own figures; `navband batch` for more)");
    let batches =
        navband::report::paper_report::random_batches(&a.out, BATCH_RUNS, &mut |l| eprintln!("navband: batch {l}"))?;
    outln!(
        "{:<20} {:>5} {:>8} {:>11} {:>11} {:>16}",
        "generator",
        "runs",
        "reached",
        "collisions",
        "safe_stops",
        "deadline_misses"
    );
    let mut batch_entries = Vec::new();
    for (label, s) in &batches {
        outln!(
            "{:<20} {:>5} {:>8} {:>11} {:>11} {:>16}",
            label,
            s.runs,
            s.reached_goal,
            s.collisions,
            s.safe_stops,
            s.deadline_misses
        );
        batch_entries.push(Entry {
            title: label.clone(),
            summary: format!(
                "{} of {} reached the goal, {}, {}; failed: {}",
                s.reached_goal,
                s.runs,
                count(s.collisions, "collision", "collisions"),
                count(s.safe_stops, "safe stop", "safe stops"),
                s.failed_list()
            ),
            links: ["summary.json", "runs.json"]
                .iter()
                .map(|f| (f.to_string(), format!("batch-{label}/{f}")))
                .collect(),
        });
    }
    let prediction_entries = prediction_section(&a.out)?;
    let crowd_entries = crowd_section(&a.out)?;
    let commonroad_entries = commonroad_section(&a.out)?;
    let ros2_entries = crate::demo_ros2::ros2_section(&a.out)?;
    let limit_entries = limits_section(&a.out)?;
    let rows = navband::report::paper_report::write_report(&a.out.join("paper"), 200, &mut |_| {})?;
    outln!();
    outln!("Table 2 (homotopy planner, 200 warm cycles from the fixed start; the paper's figures in brackets)");
    print!("{}", navband::eval::paper::markdown(&rows));
    let table_entries: Vec<Entry> = rows
        .iter()
        .map(|r| Entry {
            title: r.scenario.clone(),
            summary: format!(
                "{}, {} states, {:.2} s",
                count(r.classes, "class", "classes"),
                r.states,
                r.duration_s
            ),
            links: vec![
                ("Fig. 5".into(), format!("paper/{}-fig5.svg", r.scenario)),
                ("x-y-t".into(), format!("paper/{}-xyt.svg", r.scenario)),
            ],
        })
        .collect();
    let sections = vec![
        ("Closed-loop runs".to_string(), run_entries),
        ("The navigator on real maps (../shared/data)".to_string(), map_entries),
        ("Seeded random batches".to_string(), batch_entries),
        (
            "Pedestrian prediction (ETH/UCY, ../shared/data)".to_string(),
            prediction_entries,
        ),
        ("A robot among recorded crowds (ETH/UCY)".to_string(), crowd_entries),
        (
            "CommonRoad traffic (../shared/data/commonroad)".to_string(),
            commonroad_entries,
        ),
        ("ROS 2 node on the wire (Cyclone DDS peer)".to_string(), ros2_entries),
        (
            "Table 2 (open loop, warm-started)".to_string(),
            std::iter::once(Entry {
                title: "table".into(),
                summary: "navband beside the paper".into(),
                links: vec![
                    ("table.md".into(), "paper/table.md".into()),
                    ("table.json".into(), "paper/table.json".into()),
                ],
            })
            .chain(table_entries)
            .collect(),
        ),
        (
            "Global planning".to_string(),
            vec![Entry {
                title: "Fig. 1, parking lot".into(),
                summary: "gradient path vs grid path on the potential".into(),
                links: vec![("figure".into(), "fig1-parking.svg".into())],
            }],
        ),
        ("Kalman filter experiments".to_string(), kf_entries),
        ("Resource limits (hostile input)".to_string(), limit_entries),
    ];
    let index = a.out.join("index.html");
    write_out(
        &index,
        index_html("navband: the paper's experiments", &summary, &sections, &a.out).as_bytes(),
    )?;
    outln!();
    outln!("open {}", index.display());
    let ok = runs.iter().all(|m| m.reached_goal && !m.collision);
    Ok(if ok { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

/// The resource limits in force (`navband limits`), written to OUT/limits.json: what this run
/// would have refused, and how to raise each.
fn limits_section(out: &std::path::Path) -> anyhow::Result<Vec<Entry>> {
    let rows = navband::limits::table();
    outln!();
    outln!("resource limits in force (input above one is refused with exit 2 naming it; `navband --limit NAME=VALUE` raises one)");
    for r in &rows {
        let set = if r.value == r.default { "" } else { " (set)" };
        outln!("{:<18} {:>12}{set}  {}", r.name, r.value, r.about);
    }
    write_out(
        &out.join("limits.json"),
        serde_json::to_string_pretty(&rows)?.as_bytes(),
    )?;
    Ok(rows
        .iter()
        .map(|r| Entry {
            title: r.name.to_string(),
            summary: format!("{} (default {}): {}", r.value, r.default, r.about),
            links: vec![("limits.json".into(), "limits.json".into())],
        })
        .collect())
}

/// The ETH/UCY prediction benchmark on the shared scenes (skipped with a note when absent): a
/// table printed and the index entries.
fn prediction_section(out: &std::path::Path) -> anyhow::Result<Vec<Entry>> {
    use navband::report::prediction_report::{shared_scenes, write_report};
    outln!();
    outln!("pedestrian prediction, ETH/UCY (observe 3.2 s, predict 4.8 s; ADE/FDE in m; `navband predict` for more)");
    let Some(files) = shared_scenes(std::path::Path::new("../shared/data/pedestrians")) else {
        outln!("skipped: ../shared/data/pedestrians not found");
        return Ok(Vec::new());
    };
    let r = write_report(out, &files)?;
    let mut text = format!("{:<14} {:>9} {:>8}", "scene", "rule", "windows");
    for m in &r.scores[0].1.models {
        text += &format!(" {:>13}", m.model);
    }
    let mut entries = Vec::new();
    for (scene, s) in &r.scores {
        text += &format!("\n{:<14} {:>9} {:>8}", scene, s.protocol.name(), s.windows);
        let mut summary = format!("{} rule, {} windows:", s.protocol.name(), s.windows);
        for m in &s.models {
            let pair = format!("{:.3}/{:.3}", m.errors.ade, m.errors.fde);
            text += &format!(" {pair:>13}");
            summary += &format!(" {} {pair}", m.model);
        }
        entries.push(Entry {
            title: scene.clone(),
            summary,
            links: vec![
                ("figure".into(), "prediction.svg".into()),
                ("scores".into(), "prediction.json".into()),
            ],
        });
    }
    outln!("{text}");
    for t in &r.leave_one_out {
        let beaten = t
            .scores
            .iter()
            .filter(|s| !s.tuning_scene && s.acv.0 < s.cvm.0 && s.acv.1 < s.cvm.1)
            .count();
        let held = t.scores.iter().filter(|s| !s.tuning_scene).count();
        let line = format!(
            "acv tuned on {}: beats cvm in ADE and FDE on {beaten} of {held} held-out scene-rules",
            t.tuned_on
        );
        outln!("{line}");
        entries.push(Entry {
            title: format!("leave-one-out: tuned on {}", t.tuned_on),
            summary: line,
            links: vec![("table".into(), "prediction-loo.json".into())],
        });
    }
    Ok(entries)
}

/// Every shared CommonRoad scenario with each prediction (skipped with a note when the data is
/// absent): a table printed and the index entries.
fn commonroad_section(out: &std::path::Path) -> anyhow::Result<Vec<Entry>> {
    use navband::report::commonroad_report::{scenario_files, write_report};
    outln!();
    outln!("CommonRoad traffic, vehicle 2 (BMW_320i), KS model; solutions written only where every planning problem was solved (the official checker judges them in the tests; `navband commonroad` for one file); recorded+via: with via-points every metre along the lane route (`--viapoint-sep 1`, not the default; docs/commonroad.md)");
    let Some(files) = scenario_files(std::path::Path::new("../shared/data/commonroad")) else {
        outln!("skipped: ../shared/data/commonroad not found");
        return Ok(Vec::new());
    };
    eprintln!("navband: commonroad ({} scenarios)", files.len());
    let rows = write_report(&out.join("commonroad"), &files)?;
    outln!(
        "{:<24} {:>10} {:>18} {:>11} {:>16} {:>10}",
        "scenario",
        "prediction",
        "status",
        "clearance",
        "cycle med/p99",
        "real time"
    );
    let mut entries = Vec::new();
    for r in &rows {
        let pred = if r.viapoint_sep > 0.0 {
            format!("{}+via", r.prediction.name())
        } else {
            r.prediction.name().to_string()
        };
        let clear = r
            .summary
            .min_clearance_m
            .map_or("-".to_string(), |m| format!("{m:.2} m"));
        let cycle = format!("{:.1}/{:.1} ms", r.summary.plan_ms.median, r.summary.plan_ms.p99);
        let fast = r
            .summary
            .realtime_factor
            .map_or("-".to_string(), |f| format!("{f:.0}x"));
        outln!(
            "{:<24} {:>10} {:>18} {:>11} {:>16} {:>10}",
            r.scenario,
            pred,
            r.summary.status,
            clear,
            cycle,
            fast
        );
        let mut links = vec![
            ("figure".to_string(), format!("commonroad/{}", r.figure)),
            ("summary".to_string(), "commonroad/summary.json".to_string()),
        ];
        if let Some(page) = &r.replay {
            links.push(("replay".into(), format!("commonroad/{page}")));
        }
        if let Some(sol) = &r.solution {
            links.push(("solution".into(), format!("commonroad/{sol}")));
        }
        entries.push(Entry {
            title: format!("{} ({pred})", r.scenario),
            summary: format!(
                "{}, min clearance {clear}, cycle median/p99 {cycle}, {fast} real time",
                r.summary.status
            ),
            links,
        });
    }
    let solved = rows.iter().filter(|r| r.solution.is_some()).count();
    outln!("{solved} of {} scenario-predictions solved", rows.len());
    Ok(entries)
}

/// Pairs per shared scene in the main job's crowd runs.
const CROWD_PAIRS: u64 = 3;

/// A robot among the recorded people of each shared scene, every prediction variant on the same
/// pairs (skipped with a note when the data is absent): a table printed and the index entries.
fn crowd_section(out: &std::path::Path) -> anyhow::Result<Vec<Entry>> {
    use navband::report::crowd_report::{run_crowd, CrowdSpec};
    use navband::report::prediction_report::shared_scenes;
    use navband::sim::crowd::Variant;
    outln!();
    outln!("a robot among recorded crowds (seed 1, {CROWD_PAIRS} pairs per scene, each prediction on the same pairs; `navband crowd` for more)");
    let Some(files) = shared_scenes(std::path::Path::new("../shared/data/pedestrians")) else {
        outln!("skipped: ../shared/data/pedestrians not found");
        return Ok(Vec::new());
    };
    let spec = CrowdSpec {
        pairs: CROWD_PAIRS,
        seed: 1,
        variants: Variant::ALL.iter().map(|(_, v)| *v).collect(),
        threads: 0,
        deadline_ms: 1000.0,
        replays: 1,
        social_force: None,
    };
    outln!(
        "{:<14} {:<13} {:>5} {:>8} {:>10} {:>9} {:>14} {:>11}",
        "scene",
        "variant",
        "runs",
        "reached",
        "robot_hits",
        "standing",
        "min_dist_med_m",
        "personal_s"
    );
    let mut entries = Vec::new();
    for f in &files {
        let stem = f
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        eprintln!("navband: crowd {stem}");
        // The replayed crowd with every prediction, then the interactive one (people give way
        // by the social force) with navband's predictor.
        let interactive = CrowdSpec {
            variants: vec![Variant::Acv],
            social_force: Some(navband::scenario::file::SocialForce::default()),
            ..spec.clone()
        };
        for (sp, folder, label) in [
            (&spec, format!("crowd-{stem}"), ""),
            (&interactive, format!("crowd-{stem}-interactive"), " (people give way)"),
        ] {
            let dir = out.join(&folder);
            let r = run_crowd(f, sp, &dir, &|| {})?;
            for s in &r.variants {
                let v = s.variant_name();
                outln!(
                    "{:<14} {:<13} {:>5} {:>8} {:>10} {:>9} {:>14.2} {:>11.2}",
                    r.scene,
                    if label.is_empty() {
                        v.to_string()
                    } else {
                        format!("{v}+social")
                    },
                    s.runs,
                    s.reached_goal,
                    s.robot_collisions,
                    s.standing_contacts,
                    s.min_distance_m.median,
                    s.personal_space_intrusions_s
                );
                let replay = format!("{v}/runs/crowd-{stem}-0-{v}/replay.html");
                let mut links = vec![
                    ("all runs".to_string(), format!("{folder}/{v}/runs.svg")),
                    ("summary".to_string(), format!("{folder}/summary.json")),
                ];
                if dir.join(&replay).exists() {
                    links.push(("replay of pair 0".into(), format!("{folder}/{replay}")));
                }
                entries.push(Entry {
                    title: format!("{} / {v}{label}", r.scene),
                    summary: format!(
                        "{} of {} reached, {} robot collisions, {} standing contacts; failed: {}",
                        s.reached_goal,
                        s.runs,
                        s.robot_collisions,
                        s.standing_contacts,
                        if s.failed.is_empty() {
                            "none".to_string()
                        } else {
                            s.failed.join(", ")
                        }
                    ),
                    links,
                });
            }
        }
    }
    Ok(entries)
}
