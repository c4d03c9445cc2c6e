//! Potential calculators: how the potential of a cell follows from its neighbours and its cost.

/// Potential of a cell not reached by the expansion.
pub const POT_HIGH: f32 = 1.0e10;

/// How a cell's potential is computed from its neighbours (global_planner's `use_quadratic`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PotentialCalculator {
    /// The expanding neighbour's potential plus the cell's step cost.
    Simple,
    /// global_planner's quadratic interpolation of the two lowest orthogonal neighbours,
    /// an approximation of the Eikonal equation that makes the field close to Euclidean.
    Quadratic,
}

impl PotentialCalculator {
    /// Potential of cell `n` with step cost `hf`, reached from a neighbour of potential `prev`;
    /// `pot` holds the current potentials of a grid `width` cells wide, and `n` is not on its
    /// border (the expansion outlines the map, so all four neighbours exist). Neighbour values
    /// are read by magnitude: the expansion marks closed cells by negating them.
    #[inline(always)]
    pub fn potential(self, pot: &[f32], width: usize, n: usize, hf: f32, prev: f32) -> f32 {
        match self {
            Self::Simple => prev + hf,
            Self::Quadratic => {
                // One bounds check for the 3-row window instead of four.
                let win = &pot[n - width..=n + width];
                // Closed neighbours are stored negated during an expansion.
                let (d, l, r, u) = (
                    win[0].abs(),
                    win[width - 1].abs(),
                    win[width + 1].abs(),
                    win[2 * width].abs(),
                );
                // Plain comparisons: potentials are never NaN, and f32::min's NaN handling costs.
                quadratic(if l < r { l } else { r }, if u < d { u } else { d }, hf)
            }
        }
    }
}

/// The quadratic update from the lowest horizontal (`tc`) and vertical (`ta`) neighbours.
#[inline(always)]
fn quadratic(tc: f32, ta: f32, hf: f32) -> f32 {
    let (lo, dc) = if tc < ta { (tc, ta - tc) } else { (ta, tc - ta) };
    if dc >= hf {
        lo + hf
    } else {
        let d = dc / hf;
        let v = -0.2301 * d * d + 0.5307 * d + 0.7040;
        lo + hf * v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratic_is_simple_with_one_neighbour_and_eikonal_with_two() {
        assert_eq!(quadratic(10.0, POT_HIGH, 50.0), 60.0);
        // Below one step apart, the update approximates the two-neighbour Eikonal solution
        // (u − ta)² + (u − tc)² = hf² — the front of a distance field — to half a per cent of a
        // step, and it grows with the gap between the neighbours.
        let hf = 50.0f32;
        let mut last = 0.0;
        for i in 0..100 {
            let dc = hf * i as f32 / 100.0;
            let (ta, tc) = (10.0, 10.0 + dc);
            let exact = 0.5 * (ta + tc) + 0.5 * (2.0 * hf * hf - dc * dc).sqrt();
            let u = quadratic(tc, ta, hf);
            assert!((u - exact).abs() <= 0.005 * hf, "gap {dc}: {u} vs Eikonal {exact}");
            assert!(u >= last && u > tc, "gap {dc}: {u}");
            last = u;
        }
    }
}
