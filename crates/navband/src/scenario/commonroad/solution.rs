//! The CommonRoad solution file (`CommonRoadSolution`): one KS trajectory per planning problem
//! (x, y of the vehicle's centre (m), steeringAngle (rad), velocity (m/s), orientation (rad),
//! time step), with the benchmark id `KS<type>:<cost>:<scenario>:2020a` (several problems:
//! `[KS2,KS2]:[WX1,WX1]:...`).

use std::fmt::Write;

/// One state of a solution trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KsSolutionState {
    /// Time step.
    pub time_step: i64,
    /// Centre x (m).
    pub x: f64,
    /// Centre y (m).
    pub y: f64,
    /// Steering angle (rad).
    pub steering_angle: f64,
    /// Speed (m/s).
    pub velocity: f64,
    /// Heading (rad).
    pub orientation: f64,
}

/// A planning problem's trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct ProblemSolution {
    /// The planning problem's id.
    pub problem_id: i64,
    /// The states, from the initial time step.
    pub states: Vec<KsSolutionState>,
}

/// The benchmark id of a solution for `scenario` by vehicle type `vehicle` under cost function
/// `cost` (e.g. `WX1`), for `problems` planning problems.
pub fn benchmark_id(scenario: &str, vehicle: u8, cost: &str, problems: usize) -> String {
    if problems <= 1 {
        format!("KS{vehicle}:{cost}:{scenario}:2020a")
    } else {
        let v = vec![format!("KS{vehicle}"); problems].join(",");
        let c = vec![cost.to_string(); problems].join(",");
        format!("[{v}]:[{c}]:{scenario}:2020a")
    }
}

/// The solution XML; numbers written in full precision (the checker's tolerances are 2 cm).
pub fn to_xml(benchmark_id: &str, solutions: &[ProblemSolution]) -> String {
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\" ?>\n");
    let _ = writeln!(s, "<CommonRoadSolution benchmark_id=\"{benchmark_id}\">");
    for p in solutions {
        let _ = writeln!(s, "  <ksTrajectory planningProblem=\"{}\">", p.problem_id);
        for k in &p.states {
            let _ = writeln!(
                s,
                "    <ksState><x>{}</x><y>{}</y><steeringAngle>{}</steeringAngle><velocity>{}</velocity><orientation>{}</orientation><time>{}</time></ksState>",
                k.x, k.y, k.steering_angle, k.velocity, k.orientation, k.time_step
            );
        }
        s.push_str("  </ksTrajectory>\n");
    }
    s.push_str("</CommonRoadSolution>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_benchmark_id_lists_one_vehicle_per_problem() {
        assert_eq!(benchmark_id("ZAM_Over-1_1", 2, "WX1", 1), "KS2:WX1:ZAM_Over-1_1:2020a");
        assert_eq!(
            benchmark_id("ZAM_Loading_Bay-1_1_T", 3, "WX1", 2),
            "[KS3,KS3]:[WX1,WX1]:ZAM_Loading_Bay-1_1_T:2020a"
        );
        let x = to_xml(
            "KS2:WX1:A-1_1:2020a",
            &[ProblemSolution {
                problem_id: 4,
                states: vec![KsSolutionState {
                    time_step: 0,
                    x: 1.5,
                    y: -2.0,
                    steering_angle: 0.0,
                    velocity: 3.0,
                    orientation: 0.25,
                }],
            }],
        );
        assert!(
            x.contains("<ksTrajectory planningProblem=\"4\">") && x.contains("<x>1.5</x><y>-2</y>"),
            "{x}"
        );
    }
}
