//! `navband commonroad`: drive a CommonRoad scenario's planning problems and write the solution.

use crate::cmd_optimize::PlannerKind;
use crate::Outcome;
use navband::nav::LocalPlannerKind;
use navband::scenario::commonroad::{self, vehicle};
use navband::sim::commonroad::{solve, CrOptions, CrPrediction};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband commonroad`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scenario (CommonRoad XML, format 2018b or 2020a).
    scenario: PathBuf,
    /// CommonRoad vehicle type: 1 FORD_ESCORT, 2 BMW_320i, 3 VW_VANAGON.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(1..=3))]
    vehicle: u8,
    /// How the others are predicted: recorded (their recorded future), cv (constant velocity
    /// from their present state) or ca (constant acceleration from it and the previous step's
    /// velocity, until they stand).
    #[arg(long, default_value = "recorded", value_parser = CrPrediction::named)]
    prediction: CrPrediction,
    /// Write the solution here (only when every planning problem reached its goal).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write the figure of the drive here (SVG: the road, the others' swept paths, the ego
    /// trajectory coloured by time).
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Write the replay page of the first planning problem's drive here (HTML: the road, the
    /// others' outlines and the ego's rectangle each step, the followed band and the mode).
    #[arg(long)]
    replay: Option<PathBuf>,
    /// The navigator's compute deadline per cycle (ms). The default cannot bind, so the output is
    /// the same on any machine; the scenario step (100) emulates real time.
    #[arg(long, default_value_t = 1e5)]
    deadline_ms: f64,
    /// Local planner: teb (one band) or homotopy (several classes, the cheapest followed).
    #[arg(long, value_enum, default_value = "homotopy")]
    planner: PlannerKind,
    /// teb's global_plan_viapoint_sep along the lane route (m): via-points every that many metres
    /// pull the band toward the lane centre (each weight_viapoint 1); 0 or less: none (default).
    /// docs/commonroad.md has what 1 m does on the shared scenarios.
    #[arg(long, default_value_t = -0.1, allow_negative_numbers = true)]
    viapoint_sep: f64,
    /// Print JSON: {"status", "benchmark_id", "goal_reached_step", "min_clearance_m", "plan_ms", "plan_s", "driven_s", "realtime_factor", "solution", ...}.
    #[arg(long)]
    json: bool,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Outcome {
    check_viapoint_sep(a.viapoint_sep)?;
    let sc = commonroad::read(&a.scenario)?;
    if !(a.deadline_ms.is_finite() && a.deadline_ms > 0.0 && a.deadline_ms <= 1e6) {
        anyhow::bail!("--deadline-ms: expected a number in (0, 1e6] ms, got {}", a.deadline_ms);
    }
    let v = vehicle::vehicle(a.vehicle).ok_or_else(|| anyhow::anyhow!("--vehicle: 1, 2 or 3"))?;
    let opts = CrOptions {
        deadline_ms: a.deadline_ms,
        viapoint_sep: a.viapoint_sep,
        planner: match a.planner {
            PlannerKind::Teb => LocalPlannerKind::Teb,
            PlannerKind::Homotopy => LocalPlannerKind::Homotopy,
        },
        ..CrOptions::new(v, a.prediction)
    };
    let (summary, xml) = solve(&sc, &opts);
    if let Some(p) = &a.svg {
        let fig = navband::report::commonroad_svg::commonroad_svg(&sc, &opts.vehicle, opts.prediction, &summary);
        navband::fsio::write_file(p, fig.as_bytes())?;
    }
    if let (Some(p), Some(run)) = (&a.replay, summary.problems.first()) {
        let page = navband::report::commonroad_replay::commonroad_replay_html(&sc, &opts.vehicle, opts.prediction, run);
        navband::fsio::write_file(p, page.as_bytes())?;
    }
    let written = match (&a.out, &xml) {
        (Some(p), Some(x)) => {
            navband::fsio::write_file(p, x.as_bytes())?;
            Some(p.display().to_string())
        }
        _ => None,
    };
    if a.json {
        let mut v = serde_json::to_value(&summary)?;
        v["solution"] = serde_json::json!(written);
        outln!("{}", serde_json::to_string(&v)?);
    } else {
        outln!(
            "{}: {} ({} planning problem(s)), goal steps {:?}, min clearance {}, cycle median {:.2} ms p99 {:.2} ms, {} real time",
            sc.benchmark_id,
            summary.status,
            summary.problems.len(),
            summary.goal_reached_step,
            summary.min_clearance_m.map_or("-".into(), |m| format!("{m:.2} m")),
            summary.plan_ms.median,
            summary.plan_ms.p99,
            summary.realtime_factor.map_or("-".into(), |f| format!("{f:.0}x"))
        );
        for (name, n) in &summary.ignored {
            outln!("  not used: {n} x <{name}>");
        }
        if let Some(p) = written {
            outln!("solution: {p}");
        }
    }
    Ok(if summary.solved {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// `--viapoint-sep` must be a finite number of at most 1000 m (0 or less: no via-points).
pub(crate) fn check_viapoint_sep(m: f64) -> anyhow::Result<()> {
    if !(m.is_finite() && m <= 1e3) {
        anyhow::bail!("--viapoint-sep: expected a finite spacing of at most 1000 m (0 or less: none), got {m}");
    }
    Ok(())
}
