//! Expansions that fill a potential field from the start (the paper's Algorithm 1): A* with a
//! Euclidean heuristic and Dijkstra, over the 4-connected grid, with the potential of each
//! cell given by a [`PotentialCalculator`].
//!
//! Costs are summed in `f32`, so no sum wraps (global_planner sums in a byte). A cell is closed
//! when it leaves the queue; until then a lower potential found through another neighbour
//! replaces the pending one (stale queue entries are skipped). The queue is a bucket queue over
//! whole potential units (1/neutral_cost of a cell), last in first out within a bucket — the
//! same threshold idea as navfn's priority buffers: O(1) per push and pop, and ties go to the
//! most recent, deepest cell.

use super::bucket::BucketQueue;
use super::potential::{PotentialCalculator, POT_HIGH};

/// Which search fills the potential.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Expansion {
    /// A*: ordered by potential + neutral_cost · Euclidean distance to the goal (cells).
    AStar,
    /// Dijkstra: ordered by potential alone.
    Dijkstra,
}

/// Buffers of one grid size, reused across plans: nothing is allocated per call once warm.
///
/// During an expansion a closed cell's potential is stored negated (its sign bit is the closed
/// flag, so the hot loop touches one array, not two), and the map's border cells hold
/// `-POT_HIGH`: closed from the start, never entered. The expansion ends by restoring every
/// value to its magnitude, so readers of [`Workspace::potential`] see plain potentials.
#[derive(Debug, Default)]
pub struct Workspace {
    /// Potential of each cell, [`POT_HIGH`] where not reached.
    pub potential: Vec<f32>,
    touched: Vec<u32>,
    queue: BucketQueue,
    width: usize,
    height: usize,
}

/// What an expansion did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExpandStats {
    /// Whether the goal was closed.
    pub reached: bool,
    /// Cells taken from the queue and expanded.
    pub expanded: usize,
}

impl Workspace {
    /// Prepares the buffers for a `width` x `height` grid: allocates on a size change, otherwise
    /// resets only the cells the previous call touched.
    pub fn reset(&mut self, width: usize, height: usize) {
        let n = width * height;
        if self.width != width || self.height != height || self.potential.len() != n {
            self.potential = vec![POT_HIGH; n];
            self.width = width;
            self.height = height;
        } else {
            for &i in &self.touched {
                self.potential[i as usize] = POT_HIGH;
            }
        }
        self.touched.clear();
        self.queue.clear();
    }

    fn set_border(&mut self, v: f32) {
        let (w, h) = (self.width, self.height);
        let p = &mut self.potential;
        for x in 0..w {
            p[x] = v;
            p[(h - 1) * w + x] = v;
        }
        for y in 0..h {
            p[y * w] = v;
            p[y * w + w - 1] = v;
        }
    }

    /// Fills the potential from `start` until `goal` is closed (or, with `goal = None` or an
    /// unreachable goal, the whole reachable region). `step_cost[c]` is the cost of entering a
    /// cell of cost byte `c`, infinite where it may not be entered; the start is always entered.
    /// Cells on the map's border are never entered (global_planner's `outline_map`), so the
    /// inner loop needs no bounds checks; a start on the border is the caller's to reject.
    #[allow(clippy::too_many_arguments)]
    pub fn expand(
        &mut self,
        step_cost: &[f32; 256],
        costs: &[u8],
        start: usize,
        goal: Option<usize>,
        expansion: Expansion,
        calc: PotentialCalculator,
        neutral_cost: f32,
    ) -> ExpandStats {
        use PotentialCalculator::{Quadratic, Simple};
        let hweight = match (expansion, goal) {
            (Expansion::AStar, Some(_)) => neutral_cost,
            _ => 0.0,
        };
        self.set_border(-POT_HIGH);
        // Monomorphised per calculator so the inner loop has no dispatch.
        let stats = match calc {
            Quadratic => self.expand_with::<true>(step_cost, costs, start, goal, hweight),
            Simple => self.expand_with::<false>(step_cost, costs, start, goal, hweight),
        };
        for &i in &self.touched {
            let p = &mut self.potential[i as usize];
            *p = p.abs();
        }
        self.set_border(POT_HIGH);
        stats
    }

    fn expand_with<const QUAD: bool>(
        &mut self,
        step_cost: &[f32; 256],
        costs: &[u8],
        start: usize,
        goal: Option<usize>,
        hweight: f32,
    ) -> ExpandStats {
        let (w, h) = (self.width, self.height);
        debug_assert_eq!(costs.len(), w * h);
        debug_assert!({
            let (x, y) = (start % w, start / w);
            x > 0 && y > 0 && x + 1 < w && y + 1 < h
        });
        let (gx, gy) = goal.map_or((0.0, 0.0), |g| ((g % w) as f32, (g / w) as f32));
        let heuristic = |x: f32, y: f32| -> f32 {
            let (dx, dy) = (x - gx, y - gy);
            hweight * (dx * dx + dy * dy).sqrt()
        };
        self.potential[start] = 0.0;
        self.touched.push(start as u32);
        self.queue
            .push(heuristic((start % w) as f32, (start / w) as f32), start as u32);
        let mut expanded = 0usize;
        while let Some(i) = self.queue.pop() {
            let i = i as usize;
            let prev = self.potential[i];
            if prev.is_sign_negative() {
                continue;
            }
            self.potential[i] = -prev;
            expanded += 1;
            if Some(i) == goal {
                return ExpandStats {
                    reached: true,
                    expanded,
                };
            }
            let (x, y) = ((i % w) as f32, (i / w) as f32);
            // Border cells are closed, so every entered cell has all four neighbours.
            let hs = Relax::<QUAD> {
                step_cost,
                costs,
                w,
                prev,
                hweight,
                goal: (gx, gy),
            };
            hs.relax(self, i - 1, x - 1.0, y);
            hs.relax(self, i + 1, x + 1.0, y);
            hs.relax(self, i - w, x, y - 1.0);
            hs.relax(self, i + w, x, y + 1.0);
        }
        ExpandStats {
            reached: false,
            expanded,
        }
    }

    /// Whether cell `i` was reached by the last expansion (after an exhaustive search: closed).
    pub fn is_closed(&self, i: usize) -> bool {
        self.potential[i] < POT_HIGH
    }
}

/// The loop-invariant inputs of one relaxation step.
struct Relax<'a, const QUAD: bool> {
    step_cost: &'a [f32; 256],
    costs: &'a [u8],
    w: usize,
    prev: f32,
    hweight: f32,
    goal: (f32, f32),
}

impl<const QUAD: bool> Relax<'_, QUAD> {
    /// Lowers the potential of neighbour `n` at (nx, ny) if the calculator finds a lower one.
    #[inline(always)]
    fn relax(&self, ws: &mut Workspace, n: usize, nx: f32, ny: f32) {
        let old = ws.potential[n];
        if old.is_sign_negative() {
            return;
        }
        let hf = self.step_cost[self.costs[n] as usize];
        if hf >= f32::INFINITY {
            return;
        }
        let p = if QUAD {
            PotentialCalculator::Quadratic
        } else {
            PotentialCalculator::Simple
        }
        .potential(&ws.potential, self.w, n, hf, self.prev);
        if p < old {
            if old >= POT_HIGH {
                ws.touched.push(n as u32);
            }
            ws.potential[n] = p;
            let (dx, dy) = (nx - self.goal.0, ny - self.goal.1);
            ws.queue.push(p + self.hweight * (dx * dx + dy * dy).sqrt(), n as u32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lut() -> [f32; 256] {
        let mut t = [50.0f32; 256];
        t[254] = f32::INFINITY;
        t
    }

    #[test]
    fn dijkstra_simple_equals_manhattan_in_free_space() {
        let (w, h) = (12, 9);
        let costs = vec![0u8; w * h];
        let mut ws = Workspace::default();
        ws.reset(w, h);
        let s = ws.expand(
            &lut(),
            &costs,
            w + 1,
            None,
            Expansion::Dijkstra,
            PotentialCalculator::Simple,
            50.0,
        );
        assert!(!s.reached);
        assert_eq!(s.expanded, (w - 2) * (h - 2));
        for y in 1..h - 1 {
            for x in 1..w - 1 {
                assert_eq!(ws.potential[y * w + x], 50.0 * (x + y - 2) as f32);
            }
        }
        // The outlined border is never entered.
        assert!((0..w).all(|x| ws.potential[x] == POT_HIGH && !ws.is_closed(x)));
    }

    #[test]
    fn astar_and_dijkstra_agree_on_goal_potential_with_simple_costs() {
        let (w, h) = (30, 20);
        let mut costs = vec![0u8; w * h];
        for y in 2..18 {
            costs[y * w + 15] = 254;
        }
        let (start, goal) = (5 * w + 2, 10 * w + 27);
        let mut ws = Workspace::default();
        ws.reset(w, h);
        let d = ws.expand(
            &lut(),
            &costs,
            start,
            Some(goal),
            Expansion::Dijkstra,
            PotentialCalculator::Simple,
            50.0,
        );
        let pd = ws.potential[goal];
        ws.reset(w, h);
        let a = ws.expand(
            &lut(),
            &costs,
            start,
            Some(goal),
            Expansion::AStar,
            PotentialCalculator::Simple,
            50.0,
        );
        assert!(d.reached && a.reached);
        assert_eq!(ws.potential[goal], pd);
        assert!(a.expanded < d.expanded);
        ws.reset(w, h);
        assert!(ws.potential.iter().all(|&p| p == POT_HIGH));
    }

    #[test]
    fn walled_goal_is_not_reached() {
        let (w, h) = (7, 7);
        let mut costs = vec![0u8; w * h];
        // A ring of lethal cells around (3, 3).
        for (x, y) in [(2, 2), (3, 2), (4, 2), (2, 3), (4, 3), (2, 4), (3, 4), (4, 4)] {
            costs[y * w + x] = 254;
        }
        let mut ws = Workspace::default();
        ws.reset(w, h);
        let s = ws.expand(
            &lut(),
            &costs,
            w + 1,
            Some(3 * w + 3),
            Expansion::AStar,
            PotentialCalculator::Quadratic,
            50.0,
        );
        assert!(!s.reached);
        assert_eq!(ws.potential[3 * w + 3], POT_HIGH);
        assert_eq!(s.expanded, 5 * 5 - 9);
    }
}
