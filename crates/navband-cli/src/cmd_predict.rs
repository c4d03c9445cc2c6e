//! `navband predict`: score pedestrian predictors on ETH/UCY files (observe 8, predict 12).

use crate::Outcome;
use navband::eval::prediction::{self, Protocol, EXPECTED_1SIGMA, EXPECTED_2SIGMA};
use navband::obstacle::recorded::Recording;
use navband::track::predict::Predictor;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `navband predict`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Recordings (tab-separated `frame ped_id x y`); several files form one scene.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Window rule: schoeller (every start, clipped, at least 10 positions) or sgan
    /// (20-frame windows with more than one complete pedestrian).
    #[arg(long, default_value = "schoeller")]
    protocol: Protocol,
    /// Model to score (repeatable): cvm, kf-cv, kf-ca, acv; all when absent.
    #[arg(long = "model", value_parser = Predictor::named)]
    models: Vec<Predictor>,
    /// Instead: treat each file as its own scene, tune acv on each in turn and score the
    /// tuned settings on every scene under both rules.
    #[arg(long)]
    leave_one_out: bool,
    /// Print JSON: {"protocol", "files", "windows", "models": [{"model", "ade", "fde", ...}]}.
    #[arg(long)]
    json: bool,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Outcome {
    let recordings = a
        .files
        .iter()
        .map(|f| Recording::load(f))
        .collect::<Result<Vec<_>, _>>()?;
    if a.leave_one_out {
        return leave_one_out(&recordings, a.json);
    }
    let models = if a.models.is_empty() {
        Predictor::all().to_vec()
    } else {
        a.models
    };
    let s = prediction::evaluate(&recordings, a.protocol, &models);
    if a.json {
        outln!("{}", serde_json::to_string(&s)?);
        return Ok(ExitCode::SUCCESS);
    }
    outln!(
        "{} windows under the {} rule (observe 8, predict 12 at 0.4 s); errors in metres",
        s.windows,
        s.protocol.name()
    );
    outln!(
        "{:<8} {:>7} {:>7} {:>10} {:>11} {:>13}",
        "model",
        "ade_m",
        "fde_m",
        "us/window",
        "in_1sigma",
        "in_2sigma"
    );
    for m in &s.models {
        let e = &m.errors;
        let (c1, c2) = e.calibration.as_ref().map_or(("-".into(), "-".into()), |c| {
            let mean = |v: &[f64]| format!("{:.3}", v.iter().sum::<f64>() / v.len() as f64);
            (mean(&c.within_1sigma), mean(&c.within_2sigma))
        });
        outln!(
            "{:<8} {:>7.3} {:>7.3} {:>10.3} {:>11} {:>13}",
            m.model,
            e.ade,
            e.fde,
            m.us_per_prediction,
            c1,
            c2
        );
    }
    outln!("(in_1sigma / in_2sigma: mean over the 12 steps; a calibrated Gaussian gives {EXPECTED_1SIGMA:.3} / {EXPECTED_2SIGMA:.3})");
    Ok(ExitCode::SUCCESS)
}

fn leave_one_out(recordings: &[Recording], json: bool) -> Outcome {
    let table = prediction::leave_one_out(recordings);
    if json {
        outln!("{}", serde_json::to_string(&table)?);
        return Ok(ExitCode::SUCCESS);
    }
    for t in &table {
        let p = &t.params;
        outln!(
            "tuned on {}: smoothing_window {}, heading_change_gain {}, heading_diffusion {} rad²/s, velocity_std_per_speed {}",
            t.tuned_on,
            p.smoothing_window,
            p.heading_change_gain,
            p.heading_diffusion,
            p.velocity_std_per_speed
        );
        outln!(
            "  {:<44} {:>9} {:>13} {:>13}",
            "scene",
            "rule",
            "acv ade/fde",
            "cvm ade/fde"
        );
        for s in &t.scores {
            let mark = if s.tuning_scene { " (tuned)" } else { "" };
            outln!(
                "  {:<44} {:>9} {:>6.3}/{:.3} {:>6.3}/{:.3}{mark}",
                s.scene,
                s.protocol.name(),
                s.acv.0,
                s.acv.1,
                s.cvm.0,
                s.cvm.1
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
