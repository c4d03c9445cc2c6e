//! The built-in parking lot of the paper's Fig. 1: a walled 40 m x 30 m lot at 0.1 m per cell
//! with an entrance in the west wall, a single row of perpendicular stalls along the south and
//! north walls, a double row in the middle, 6 m aisles between them and lanes at both ends.
//! Cars are 1.9 m x 4.5 m in 2.5 m stalls; a few stalls are empty. The lot is generated here
//! and also shipped as `scenarios/maps/parking.{yaml,pgm}` (a test keeps the two identical).

use crate::geom::Pose2;
use crate::geom::Vec2;
use crate::map::{CostmapParams, GridInfo, OccupancyGrid};

/// Cell side (m).
pub const RESOLUTION: f64 = 0.1;
/// Lot width (m).
pub const WIDTH_M: f64 = 40.0;
/// Lot height (m).
pub const HEIGHT_M: f64 = 30.0;
/// The default start: just inside the entrance, facing east (m, rad).
pub const START: Pose2 = Pose2::new(2.0, 8.0, 0.0);
/// The default goal: nose-in in an empty stall of the north half of the double row (m, rad).
pub const GOAL: Pose2 = Pose2::new(24.25, 17.6, -std::f64::consts::FRAC_PI_2);

const WALL: f64 = 0.3;
const STALL_W: f64 = 2.5;
const CAR_W: f64 = 1.9;
const CAR_L: f64 = 4.5;
const ROW_X0: f64 = 8.0;
const STALLS: usize = 10;
/// Rows of stalls: (lower y, upper y) (m) and which stalls are empty.
const ROWS: [(f64, f64, &[usize]); 4] = [
    (WALL, 5.0, &[3]),
    (11.0, 15.5, &[7]),
    (15.5, 20.0, &[6]),
    (25.2, HEIGHT_M - WALL, &[1, 8]),
];
/// The entrance gap in the west wall (lower y, upper y) (m).
const ENTRANCE: (f64, f64) = (5.5, 10.5);

/// Costmap parameters for a car-sized robot (inscribed radius 0.9 m).
pub fn costmap_params() -> CostmapParams {
    CostmapParams {
        robot_radius: 0.9,
        inflation_radius: 2.0,
        cost_scaling_factor: 2.5,
        ..CostmapParams::default()
    }
}

fn occupied(x: f64, y: f64) -> bool {
    let wall = !(WALL..=WIDTH_M - WALL).contains(&x) || !(WALL..=HEIGHT_M - WALL).contains(&y);
    if wall {
        return !(x < WALL && y > ENTRANCE.0 && y < ENTRANCE.1);
    }
    for &(y0, y1, empty) in &ROWS {
        if y < y0 || y > y1 {
            continue;
        }
        // Cars leave a 0.25 m gap on the aisle side of the row.
        let (cy0, cy1) = if (y1 - y0 - CAR_L).abs() < 1e-9 || y1 - y0 < CAR_L {
            (y0, y1)
        } else if y0 <= WALL {
            (y1 - 0.25 - CAR_L, y1 - 0.25)
        } else {
            (y0 + 0.25, y0 + 0.25 + CAR_L)
        };
        if y < cy0 || y > cy1 {
            continue;
        }
        for k in 0..STALLS {
            if empty.contains(&k) {
                continue;
            }
            let sx = ROW_X0 + k as f64 * STALL_W + 0.5 * (STALL_W - CAR_W);
            if x >= sx && x <= sx + CAR_W {
                return true;
            }
        }
    }
    false
}

/// The lot as an occupancy grid (100 occupied, 0 free).
pub fn occupancy() -> OccupancyGrid {
    let (w, h) = (
        (WIDTH_M / RESOLUTION).round() as usize,
        (HEIGHT_M / RESOLUTION).round() as usize,
    );
    let mut data = vec![0i8; w * h];
    for y in 0..h {
        for x in 0..w {
            let (cx, cy) = ((x as f64 + 0.5) * RESOLUTION, (y as f64 + 0.5) * RESOLUTION);
            if occupied(cx, cy) {
                data[y * w + x] = 100;
            }
        }
    }
    OccupancyGrid {
        info: GridInfo {
            width: w,
            height: h,
            resolution: RESOLUTION,
            origin: Vec2::new(0.0, 0.0),
            origin_yaw: 0.0,
        },
        data,
    }
}

/// The lot as a binary PGM in map_server's colours (0 occupied, 254 free), top row first.
pub fn pgm_bytes() -> Vec<u8> {
    let g = occupancy();
    let (w, h) = (g.info.width, g.info.height);
    let mut out = format!("P5\n# navband parking lot (paper Fig. 1)\n{w} {h}\n255\n").into_bytes();
    for row in (0..h).rev() {
        out.extend(
            g.data[row * w..(row + 1) * w]
                .iter()
                .map(|&v| if v == 100 { 0u8 } else { 254u8 }),
        );
    }
    out
}

/// The map_server YAML that accompanies [`pgm_bytes`] as `parking.pgm`.
pub fn yaml_text() -> String {
    format!(
        "# navband parking lot (paper Fig. 1): 40 m x 30 m, entrance in the west wall.\n\
         image: parking.pgm\nresolution: {RESOLUTION}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n\
         occupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{parse_pgm, Costmap};

    #[test]
    fn start_and_goal_are_free_and_pgm_round_trips() {
        let g = occupancy();
        let cm = Costmap::from_occupancy(&g, &costmap_params());
        for p in [START, GOAL] {
            let (x, y) = g.info.world_to_cell(p.pos()).unwrap();
            assert!(cm.get(x, y) < 253, "{p:?} has cost {}", cm.get(x, y));
        }
        let img = parse_pgm(&pgm_bytes()).unwrap();
        assert_eq!((img.width, img.height), (400, 300));
    }
}
