//! Tracebacks: from the goal down the potential to the start (the paper's Algorithm 2).
//!
//! Points are in continuous cell coordinates: (i, j) is the centre of cell (i, j).
//! - [`gradient_path`]: half-cell steps along the bilinearly interpolated normalised negative
//!   gradient; a step to the lowest of the 8 neighbours instead at the border of the reached
//!   region (`POT_HIGH`, the paper's lines 4-5; see [`GradientFallback`] for the two rules),
//!   where the interpolated gradient vanishes (a saddle midway between two cells of a narrow passage),
//!   and where four gradient steps in a row have not lowered the potential of the current cell
//!   (an oscillation or a loop). A lowest-neighbour step strictly lowers the potential, so the
//!   walk always ends; it fails only where no neighbour is lower.
//! - [`grid_path`]: the lowest-neighbour walk over cell centres (the paper's "normal A*").
//!
//! Neither caps the path length below `4 ×` the number of cells, which no simple path reaches.

use super::potential::POT_HIGH;

/// When the gradient traceback takes a lowest-neighbour step instead of a gradient step (besides
/// a vanishing gradient and a stall, which always do).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GradientFallback {
    /// Whenever any of the 3x3 cells around the current cell is unreached (global_planner's rule):
    /// the path snaps to cell centres along every wall and near the goal.
    Neighbourhood,
    /// Only when the gradient step would land in an unreached cell; next to walls and unexpanded
    /// cells the gradient uses one-sided differences, as it does everywhere else.
    #[default]
    Landing,
}

/// Why a traceback failed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TracebackError {
    /// The goal was not reached by the expansion.
    #[error("the goal has no potential (not reached by the expansion)")]
    GoalUnreached,
    /// No neighbour has a lower potential.
    #[error("the traceback is stuck at cell ({0}, {1}): no neighbour has a lower potential")]
    Stuck(usize, usize),
    /// The walk did not reach the start within 4 × cells steps.
    #[error("the traceback did not reach the start within {0} steps")]
    TooLong(usize),
}

struct Field<'a> {
    pot: &'a [f32],
    w: usize,
    h: usize,
}

impl Field<'_> {
    #[inline]
    fn at(&self, x: isize, y: isize) -> f32 {
        if x < 0 || y < 0 || x >= self.w as isize || y >= self.h as isize {
            POT_HIGH
        } else {
            self.pot[y as usize * self.w + x as usize]
        }
    }

    /// The lowest of the 8 neighbours of (x, y) with a potential below the cell's own.
    fn lowest_neighbour(&self, x: isize, y: isize) -> Option<(isize, isize)> {
        let mut best = (self.at(x, y), None);
        for dy in -1..=1 {
            for dx in -1..=1 {
                if dx == 0 && dy == 0 {
                    continue;
                }
                let p = self.at(x + dx, y + dy);
                if p < best.0 {
                    best = (p, Some((x + dx, y + dy)));
                }
            }
        }
        best.1
    }

    /// Normalised negative gradient at cell (x, y) by central differences over reached neighbours;
    /// an unreached cell points towards a reached neighbour.
    fn grad(&self, x: isize, y: isize) -> (f64, f64) {
        let c = self.at(x, y);
        let (l, r, d, u) = (
            self.at(x - 1, y),
            self.at(x + 1, y),
            self.at(x, y - 1),
            self.at(x, y + 1),
        );
        let (mut gx, mut gy) = (0.0f64, 0.0f64);
        if c >= POT_HIGH {
            if l < POT_HIGH {
                gx = -1.0;
            } else if r < POT_HIGH {
                gx = 1.0;
            }
            if d < POT_HIGH {
                gy = -1.0;
            } else if u < POT_HIGH {
                gy = 1.0;
            }
        } else {
            if l < POT_HIGH {
                gx += (l - c) as f64;
            }
            if r < POT_HIGH {
                gx += (c - r) as f64;
            }
            if d < POT_HIGH {
                gy += (d - c) as f64;
            }
            if u < POT_HIGH {
                gy += (c - u) as f64;
            }
        }
        let n = gx.hypot(gy);
        if n > 0.0 {
            (gx / n, gy / n)
        } else {
            (0.0, 0.0)
        }
    }

    fn any_unreached_around(&self, x: isize, y: isize) -> bool {
        (-1..=1).any(|dy| (-1..=1).any(|dx| self.at(x + dx, y + dy) >= POT_HIGH))
    }
}

/// Gradient-descent traceback from `goal` (continuous cell coordinates) to the `start` cell.
/// Returns the points from goal to start, both included.
pub fn gradient_path(
    pot: &[f32],
    width: usize,
    height: usize,
    start: (usize, usize),
    goal: (f64, f64),
    step: f64,
    rule: GradientFallback,
) -> Result<Vec<(f64, f64)>, TracebackError> {
    let f = Field {
        pot,
        w: width,
        h: height,
    };
    let (mut cx, mut cy) = (goal.0.round() as isize, goal.1.round() as isize);
    let (mut dx, mut dy) = (goal.0 - cx as f64, goal.1 - cy as f64);
    if f.at(cx, cy) >= POT_HIGH {
        return Err(TracebackError::GoalUnreached);
    }
    let (sx, sy) = (start.0 as f64, start.1 as f64);
    let limit = 4 * width * height;
    let mut path: Vec<(f64, f64)> = Vec::new();
    // The lowest cell potential met so far, where, and how long the path was then.
    let mut best = (f.at(cx, cy), cx, cy, 0usize);
    let mut stall = 0;
    for _ in 0..limit {
        let (nx, ny) = (cx as f64 + dx, cy as f64 + dy);
        if (nx - sx).abs() < 0.5 && (ny - sy).abs() < 0.5 {
            path.push((sx, sy));
            return Ok(path);
        }
        path.push((nx, ny));
        let here = f.at(cx, cy);
        if here < best.0 {
            best = (here, cx, cy, path.len());
            stall = 0;
        } else {
            stall += 1;
        }
        let k = path.len();
        let oscillating = (k > 2 && path[k - 1] == path[k - 3]) || stall > 4;
        let fallback = match rule {
            GradientFallback::Neighbourhood => f.any_unreached_around(cx, cy),
            GradientFallback::Landing => false,
        };
        let grad = if oscillating || fallback {
            None
        } else {
            interpolated_gradient(&f, cx, cy, dx, dy)
                // A step must land in a reached cell, never in an obstacle or unexplored cell.
                .filter(|&(gx, gy)| {
                    f.at(
                        (cx as f64 + dx + gx * step).round() as isize,
                        (cy as f64 + dy + gy * step).round() as isize,
                    ) < POT_HIGH
                })
        };
        let Some((gx, gy)) = grad else {
            // Step down from the best cell so far, dropping any wander above it: each such step
            // lowers the best potential, so the walk terminates.
            if here > best.0 {
                path.truncate(best.3);
                (cx, cy) = (best.1, best.2);
            }
            let (bx, by) = f
                .lowest_neighbour(cx, cy)
                .ok_or(TracebackError::Stuck(cx as usize, cy as usize))?;
            cx = bx;
            cy = by;
            dx = 0.0;
            dy = 0.0;
            stall = 0;
            continue;
        };
        dx += gx * step;
        dy += gy * step;
        // Keep the offset within the current cell's neighbourhood.
        while dx > 0.5 {
            cx += 1;
            dx -= 1.0;
        }
        while dx < -0.5 {
            cx -= 1;
            dx += 1.0;
        }
        while dy > 0.5 {
            cy += 1;
            dy -= 1.0;
        }
        while dy < -0.5 {
            cy -= 1;
            dy += 1.0;
        }
    }
    Err(TracebackError::TooLong(limit))
}

/// The bilinearly interpolated gradient at offset (dx, dy) from cell (cx, cy), normalised, or
/// None where it vanishes.
fn interpolated_gradient(f: &Field, cx: isize, cy: isize, dx: f64, dy: f64) -> Option<(f64, f64)> {
    let (ox, oy) = (if dx < 0.0 { -1 } else { 0 }, if dy < 0.0 { -1 } else { 0 });
    let (fx, fy) = (dx - ox as f64, dy - oy as f64);
    let g00 = f.grad(cx + ox, cy + oy);
    let g10 = f.grad(cx + ox + 1, cy + oy);
    let g01 = f.grad(cx + ox, cy + oy + 1);
    let g11 = f.grad(cx + ox + 1, cy + oy + 1);
    let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
    let gx = lerp(lerp(g00.0, g10.0, fx), lerp(g01.0, g11.0, fx), fy);
    let gy = lerp(lerp(g00.1, g10.1, fx), lerp(g01.1, g11.1, fx), fy);
    let n = gx.hypot(gy);
    (n > 1e-9).then(|| (gx / n, gy / n))
}

/// Lowest-neighbour traceback over cell centres from `goal` to `start`, both included.
pub fn grid_path(
    pot: &[f32],
    width: usize,
    height: usize,
    start: (usize, usize),
    goal: (usize, usize),
) -> Result<Vec<(f64, f64)>, TracebackError> {
    let f = Field {
        pot,
        w: width,
        h: height,
    };
    let (mut x, mut y) = (goal.0 as isize, goal.1 as isize);
    if f.at(x, y) >= POT_HIGH {
        return Err(TracebackError::GoalUnreached);
    }
    let limit = 4 * width * height;
    let mut path = vec![(x as f64, y as f64)];
    while (x as usize, y as usize) != start {
        if path.len() > limit {
            return Err(TracebackError::TooLong(limit));
        }
        let (nx, ny) = f
            .lowest_neighbour(x, y)
            .ok_or(TracebackError::Stuck(x as usize, y as usize))?;
        x = nx;
        y = ny;
        path.push((x as f64, y as f64));
    }
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cone(w: usize, h: usize, s: (f64, f64)) -> Vec<f32> {
        (0..w * h)
            .map(|i| (((i % w) as f64 - s.0).hypot((i / w) as f64 - s.1) * 50.0) as f32)
            .collect()
    }

    #[test]
    fn gradient_descent_on_a_cone_is_a_straight_line() {
        let (w, h) = (40, 30);
        let pot = cone(w, h, (5.0, 5.0));
        let p = gradient_path(&pot, w, h, (5, 5), (33.0, 24.0), 0.5, GradientFallback::Neighbourhood).unwrap();
        assert_eq!(*p.last().unwrap(), (5.0, 5.0));
        // Every point lies close to the line from goal to start.
        let (ux, uy) = (28.0 / 28.0f64.hypot(19.0), 19.0 / 28.0f64.hypot(19.0));
        for &(x, y) in &p {
            let off = ((x - 5.0) * uy - (y - 5.0) * ux).abs();
            assert!(off < 0.6, "point ({x},{y}) is {off} cells off the line");
        }
        let len: f64 = p.windows(2).map(|s| (s[1].0 - s[0].0).hypot(s[1].1 - s[0].1)).sum();
        assert!(len < 28.0f64.hypot(19.0) * 1.02);
    }

    #[test]
    fn grid_path_descends_and_fails_cleanly() {
        let (w, h) = (10, 10);
        let pot = cone(w, h, (1.0, 1.0));
        let p = grid_path(&pot, w, h, (1, 1), (8, 8)).unwrap();
        assert_eq!(p.len(), 8);
        let flat = vec![1.0f32; w * h];
        assert_eq!(grid_path(&flat, w, h, (1, 1), (8, 8)), Err(TracebackError::Stuck(8, 8)));
        let high = vec![POT_HIGH; w * h];
        assert_eq!(
            gradient_path(&high, w, h, (1, 1), (8.0, 8.0), 0.5, GradientFallback::Landing),
            Err(TracebackError::GoalUnreached)
        );
    }
}
