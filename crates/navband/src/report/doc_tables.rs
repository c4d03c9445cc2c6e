//! Tables in docs/ that the code produces. Each sits between `<!-- generated: KEY -->` and
//! `<!-- end generated -->` in its page; [`refresh`] regenerates every block of a page, and a test
//! (crates/navband/tests/docs.rs) fails when a page's blocks differ from what the code gives now,
//! so a figure in the docs is never older than the code.

use crate::eval::density::{compare, DensityError};
use crate::scenario::file::Scenario;
use crate::teb::{run_cycles, TebPlanner};
use std::fmt::Write as _;
use std::path::Path;

const OPEN: &str = "<!-- generated: ";
const CLOSE: &str = "<!-- end generated -->";

/// Why a page's blocks could not be regenerated.
#[derive(Debug, thiserror::Error)]
pub enum DocError {
    /// A block names a generator that does not exist, or is not closed.
    #[error("{0}")]
    Block(String),
    /// A generator failed.
    #[error(transparent)]
    Density(#[from] DensityError),
    /// A scenario or parameter file a generator reads.
    #[error("{0}")]
    Input(String),
}

/// The block `key` generates, from the repository at `root`.
pub fn generate(key: &str, root: &Path) -> Result<String, DocError> {
    match key {
        "density" => density(root),
        "frozen-band" => frozen_band(root),
        "kf-experiments" => Ok(kf_experiments()),
        other => Err(DocError::Block(format!(
            "unknown generated block `{other}` (known: density, frozen-band, kf-experiments)"
        ))),
    }
}

/// `text` with every generated block regenerated.
pub fn refresh(text: &str, root: &Path) -> Result<String, DocError> {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find(OPEN) {
        let after = &rest[i + OPEN.len()..];
        let key_end = after
            .find("-->")
            .ok_or_else(|| DocError::Block("a `<!-- generated:` marker without `-->`".into()))?;
        let key = after[..key_end].trim();
        let body_start = i + OPEN.len() + key_end + 3;
        let close = rest[body_start..]
            .find(CLOSE)
            .ok_or_else(|| DocError::Block(format!("generated block `{key}` is not closed by `{CLOSE}`")))?;
        out.push_str(&rest[..body_start]);
        out.push('\n');
        out.push_str(&generate(key, root)?);
        out.push_str(CLOSE);
        rest = &rest[body_start + close + CLOSE.len()..];
    }
    out.push_str(rest);
    Ok(out)
}

fn load(root: &Path, rel: &str) -> Result<(Scenario, std::path::PathBuf), DocError> {
    let p = root.join(rel);
    let sc = Scenario::load(&p).map_err(|e| DocError::Input(e.to_string()))?;
    Ok((sc, p))
}

/// The trajectory density with and without, on paper-fig2 and paper-all (`navband density`).
fn density(root: &Path) -> Result<String, DocError> {
    let mut t = String::from(
        "| scenario | density | poses | duration [s] | bend length [m] | intervals per m in bends | intervals per m on straights |\n\
         | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    let mut notes = String::new();
    for name in ["paper-fig2", "paper-all"] {
        let (sc, p) = load(root, &format!("scenarios/{name}.toml"))?;
        let rows = compare(&sc, &p, 10)?;
        for r in &rows {
            let s = &r.stats;
            let _ = writeln!(
                t,
                "| {name} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} |",
                if r.trajectory_density {
                    "on (eq. 2-4)"
                } else {
                    "off (eq. 1)"
                },
                s.poses,
                s.duration_s,
                s.bend_length_m,
                s.bend_poses_per_m,
                s.straight_poses_per_m
            );
        }
        if let [off, on] = rows.as_slice() {
            let (a, b) = (&off.stats, &on.stats);
            let pct = |x: f64, y: f64| if x > 0.0 { 100.0 * (y - x) / x } else { 0.0 };
            let _ = writeln!(
                notes,
                "- {name}: intervals per metre in bends {:+.0}%, on straights {:+.0}%; {:+} poses; {:+.2} s ({:+.1}%).",
                pct(a.bend_poses_per_m, b.bend_poses_per_m),
                pct(a.straight_poses_per_m, b.straight_poses_per_m),
                b.poses as i64 - a.poses as i64,
                b.duration_s - a.duration_s,
                pct(a.duration_s, b.duration_s)
            );
        }
    }
    Ok(format!("{t}\n{notes}"))
}

/// A single band with the obstacles frozen on the Table 2 scenarios (`navband optimize
/// scenarios/S.toml --cycles 20 --params scenarios/params/frozen-obstacles.yaml`).
fn frozen_band(root: &Path) -> Result<String, DocError> {
    let params_file = root.join("scenarios/params/frozen-obstacles.yaml");
    let yaml = std::fs::read_to_string(&params_file)
        .map_err(|e| DocError::Input(format!("{}: {e}", params_file.display())))?;
    let mut t = String::from(
        "| scenario | poses | duration [s] | dense clearance [m] | limit violation |\n| --- | --- | --- | --- | --- |\n",
    );
    for name in [
        "paper-static",
        "paper-constant-velocity",
        "paper-constant-acceleration",
        "paper-all",
    ] {
        let (mut sc, p) = load(root, &format!("scenarios/{name}.toml"))?;
        sc.apply_teb_yaml("frozen-obstacles.yaml", &yaml, false)
            .map_err(|e| DocError::Input(e.to_string()))?;
        let obstacles = sc.predicted_obstacles();
        let field = sc.distance_field(&p).map_err(|e| DocError::Input(e.to_string()))?;
        let vias = sc.via_point_list();
        let req = sc.request(&obstacles, field.as_ref(), &vias);
        let mut planner = TebPlanner::new(sc.planner.clone()).map_err(|e| DocError::Input(e.to_string()))?;
        let plan = run_cycles(&mut planner, &req, 0.0, 20).last.best().clone();
        let _ = writeln!(
            t,
            "| {name} | {} | {:.2} | {:.3} | {:.4} |",
            plan.band.len(),
            plan.band.duration(),
            plan.figures.min_clearance_m,
            plan.figures.limit_violation
        );
    }
    Ok(t)
}

/// The paper's three Kalman filter experiments with every filter (`navband track
/// scenarios/kf-EXPERIMENT.toml --formulation FILTER --json`): RMSE per axis x / y.
fn kf_experiments() -> String {
    use crate::eval::filters::{builtin, run, FilterKind};
    use crate::track::Formulation;
    let mut t = String::from(
        "| experiment | filter | measurement RMSE [m] | position RMSE [m] | position / measurement | velocity RMSE [m/s] | acceleration RMSE [m/s²] | diverged at [s] |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    let pair = |v: [f64; 2], digits: usize| format!("{:.*} / {:.*}", digits, v[0], digits, v[1]);
    for e in builtin() {
        for (name, f) in [
            ("standard", FilterKind::Ca(Formulation::Standard)),
            ("augmented", FilterKind::Ca(Formulation::Augmented)),
            ("cv", FilterKind::Cv),
            ("augmented-printed", FilterKind::Ca(Formulation::AugmentedAsPrinted)),
        ] {
            let report = run(&e, f);
            let r = &report.rmse;
            let ratio = [r.pos[0] / r.measured_pos[0], r.pos[1] / r.measured_pos[1]];
            let diverged = report.diverged_at_s.map_or("-".to_string(), |s| format!("{s:.1}"));
            let _ = writeln!(
                t,
                "| {} | {name} | {} | {} | {} | {} | {} | {diverged} |",
                e.name.trim_start_matches("kf-"),
                pair(r.measured_pos, 3),
                pair(r.pos, 3),
                pair(ratio, 2),
                pair(r.vel, 3),
                pair(r.acc, 3)
            );
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_and_unclosed_blocks_are_errors() {
        let root = Path::new(".");
        assert!(refresh("a <!-- generated: nope -->\nx\n<!-- end generated -->", root)
            .unwrap_err()
            .to_string()
            .contains("nope"));
        assert!(refresh("a <!-- generated: density -->\nx\n", root)
            .unwrap_err()
            .to_string()
            .contains("not closed"));
        assert_eq!(refresh("no blocks\n", root).unwrap(), "no blocks\n");
    }
}
