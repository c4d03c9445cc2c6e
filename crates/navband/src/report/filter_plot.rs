//! Plots of a Kalman filter experiment (the paper's Fig. 3 d-f).

use super::timeseries::{grid_svg, Series, TimePanel};
use crate::eval::filters::{RunReport, Sample};

/// The paper's Fig. 3 d-f for a run: truth, measurement and estimate of position, velocity and
/// acceleration over time, x in the left column and y in the right.
pub fn figure(name: &str, filter: &str, r: &RunReport) -> String {
    let t: Vec<f64> = r.series.iter().map(|s| s.t).collect();
    let col = |f: &dyn Fn(&Sample) -> f64| r.series.iter().map(f).collect::<Vec<f64>>();
    let mut panels = Vec::new();
    for (q, unit, k) in [
        ("position", "m", 0usize),
        ("velocity", "m/s", 2),
        ("acceleration", "m/s²", 4),
    ] {
        for axis in 0..2 {
            let i = k + axis;
            let mut series = Vec::new();
            if k == 0 {
                series.push(Series {
                    label: "measured",
                    color: "#9e9e9e",
                    values: col(&|s| s.measured[axis]),
                    dots: true,
                });
            }
            series.push(Series {
                label: "truth",
                color: "#222222",
                values: col(&|s| s.truth[i]),
                dots: false,
            });
            series.push(Series {
                label: "estimate",
                color: "#d7191c",
                values: col(&|s| s.estimate[i]),
                dots: false,
            });
            let rm = [r.rmse.pos, r.rmse.vel, r.rmse.acc][k / 2][axis];
            panels.push(TimePanel {
                limits: Vec::new(),
                title: format!("{} {q} [{unit}], RMSE {rm:.3}", ["x", "y"][axis]),
                series,
            });
        }
    }
    grid_svg(&format!("{name}: {filter} Kalman filter"), &t, &panels, 2)
}
