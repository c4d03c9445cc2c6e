//! Exact shortest paths on an 8-connected grid: straight moves cost 1, diagonal moves sqrt(2),
//! and a diagonal move needs both side cells free (no corner cutting) — the MovingAI benchmark's
//! rules. A* with the octile heuristic (consistent) on fixed-point costs, ties broken towards larger g.
//!
//! The grid is stored with a one-cell blocked border so the inner loop has no bounds checks, and
//! the search buffers are stamped per call, so nothing is cleared or allocated between queries.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

const SQRT2: f64 = std::f64::consts::SQRT_2;

/// A passability grid prepared for octile search.
#[derive(Debug, Clone)]
pub struct OctileGrid {
    width: usize,
    height: usize,
    pw: usize,
    free: Vec<bool>,
}

impl OctileGrid {
    /// Builds the grid from `passable[y * width + x]`.
    pub fn new(width: usize, height: usize, passable: &[bool]) -> Self {
        assert_eq!(passable.len(), width * height, "passability mask has the wrong size");
        let pw = width + 2;
        let mut free = vec![false; pw * (height + 2)];
        for y in 0..height {
            free[(y + 1) * pw + 1..(y + 1) * pw + 1 + width].copy_from_slice(&passable[y * width..(y + 1) * width]);
        }
        Self {
            width,
            height,
            pw,
            free,
        }
    }
    /// Whether cell (x, y) is inside and passable.
    pub fn is_free(&self, x: usize, y: usize) -> bool {
        x < self.width && y < self.height && self.free[(y + 1) * self.pw + x + 1]
    }
    /// The padded passability array and its row stride.
    pub(super) fn raw(&self) -> (&[bool], usize) {
        (&self.free, self.pw)
    }
    /// Grid width (cells).
    pub fn width(&self) -> usize {
        self.width
    }
    /// Grid height (cells).
    pub fn height(&self) -> usize {
        self.height
    }
}

/// A shortest path found by [`OctileAStar`].
#[derive(Debug, Clone, PartialEq)]
pub struct OctilePath {
    /// Length (cells): straight moves + sqrt(2) · diagonal moves.
    pub length: f64,
    /// Cells from start to goal.
    pub cells: Vec<(usize, usize)>,
    /// Nodes expanded.
    pub expanded: usize,
}

/// Fixed-point unit of the search's costs: a straight move costs `UNIT`, a diagonal `DIAG`
/// (sqrt(2) to 3e-10 relative). Integer costs make equal-cost paths tie exactly, so the
/// larger-g tie-break works and open areas are not flooded; lengths are reported exactly from
/// the move counts.
pub(super) const UNIT: u64 = 1_000_000_000;
pub(super) const DIAG: u64 = 1_414_213_562;

#[derive(Debug, Clone, Copy, Default)]
struct Node {
    g: u64,
    parent: u32,
    /// `2 * epoch` while open, `2 * epoch + 1` once closed; anything else is unseen this call.
    stamp: u32,
}

/// Reusable octile A* search buffers.
#[derive(Debug, Default)]
pub struct OctileAStar {
    nodes: Vec<Node>,
    epoch: u32,
    heap: BinaryHeap<Reverse<(u64, u64, u32)>>,
}

impl OctileAStar {
    /// Shortest path from `start` to `goal` (cells), or None when either is blocked or no path exists.
    pub fn search(&mut self, grid: &OctileGrid, start: (usize, usize), goal: (usize, usize)) -> Option<OctilePath> {
        if !grid.is_free(start.0, start.1) || !grid.is_free(goal.0, goal.1) {
            return None;
        }
        let n = grid.free.len();
        if self.nodes.len() != n {
            self.nodes = vec![Node::default(); n];
            self.epoch = 0;
        }
        self.epoch += 1;
        if self.epoch >= u32::MAX / 2 {
            self.nodes.iter_mut().for_each(|v| v.stamp = 0);
            self.epoch = 1;
        }
        let (open, closed) = (2 * self.epoch, 2 * self.epoch + 1);
        let pw = grid.pw as isize;
        let idx = |(x, y): (usize, usize)| (y + 1) * grid.pw + x + 1;
        let (s, t) = (idx(start), idx(goal));
        let (tx, ty) = (t % grid.pw, t / grid.pw);
        let h = |i: usize| -> u64 {
            let dx = (i % grid.pw).abs_diff(tx) as u64;
            let dy = (i / grid.pw).abs_diff(ty) as u64;
            dx.max(dy) * UNIT + dx.min(dy) * (DIAG - UNIT)
        };
        self.heap.clear();
        self.nodes[s] = Node {
            g: 0,
            parent: s as u32,
            stamp: open,
        };
        self.heap.push(Reverse((h(s), !0u64, s as u32)));
        let free = &grid.free;
        let nodes = &mut self.nodes;
        let mut expanded = 0;
        while let Some(Reverse((_, _, i))) = self.heap.pop() {
            let i = i as usize;
            if nodes[i].stamp == closed {
                continue;
            }
            nodes[i].stamp = closed;
            expanded += 1;
            if i == t {
                return Some(reconstruct(nodes, grid.pw, s, t, expanded));
            }
            let gi = nodes[i].g;
            let (l, r, d, u) = (free[i - 1], free[i + 1], free[i - grid.pw], free[i + grid.pw]);
            let moves: [(isize, bool, u64); 8] = [
                (-1, l, UNIT),
                (1, r, UNIT),
                (-pw, d, UNIT),
                (pw, u, UNIT),
                (-pw - 1, d && l, DIAG),
                (-pw + 1, d && r, DIAG),
                (pw - 1, u && l, DIAG),
                (pw + 1, u && r, DIAG),
            ];
            for (off, ok, c) in moves {
                let j = (i as isize + off) as usize;
                if !ok || !free[j] {
                    continue;
                }
                let nj = &mut nodes[j];
                if nj.stamp == closed {
                    continue;
                }
                let gj = gi + c;
                if nj.stamp != open || gj < nj.g {
                    *nj = Node {
                        g: gj,
                        parent: i as u32,
                        stamp: open,
                    };
                    self.heap.push(Reverse((gj + h(j), !gj, j as u32)));
                }
            }
        }
        None
    }
}

fn reconstruct(nodes: &[Node], pw: usize, s: usize, t: usize, expanded: usize) -> OctilePath {
    let mut cells = Vec::new();
    let (mut straight, mut diag) = (0u32, 0u32);
    let mut i = t;
    loop {
        cells.push((i % pw - 1, i / pw - 1));
        if i == s {
            break;
        }
        let p = nodes[i].parent as usize;
        if (p % pw != i % pw) && (p / pw != i / pw) {
            diag += 1;
        } else {
            straight += 1;
        }
        i = p;
    }
    cells.reverse();
    OctilePath {
        length: straight as f64 + SQRT2 * diag as f64,
        cells,
        expanded,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_corner_cutting_and_exact_lengths() {
        // . # .
        // . . .   a diagonal from (0,0) to (1,1)... blocked corners force detours.
        let w = 3;
        let passable = vec![true, true, true, true, false, true, true, true, true];
        let g = OctileGrid::new(w, 3, &passable);
        let mut a = OctileAStar::default();
        let p = a.search(&g, (0, 0), (2, 2)).unwrap();
        // Around the centre block: two straight moves and one diagonal cannot cut (1,1)'s corners.
        assert!((p.length - 4.0).abs() < 1e-12, "{}", p.length);
        let p = a.search(&g, (0, 0), (2, 0)).unwrap();
        assert_eq!(p.length, 2.0);
        assert!(a.search(&g, (0, 0), (1, 1)).is_none());
        let open = OctileGrid::new(5, 5, &[true; 25]);
        let p = a.search(&open, (0, 0), (4, 3)).unwrap();
        assert!((p.length - (1.0 + 3.0 * SQRT2)).abs() < 1e-12);
        assert_eq!(p.cells.first(), Some(&(0, 0)));
        assert_eq!(p.cells.last(), Some(&(4, 3)));
    }
}
