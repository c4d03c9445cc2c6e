//! Jump point search (Harabor and Grastien, 2011) for the octile grid without corner cutting:
//! A* over jump points only, with the same costs, heuristic and tie-break as [`OctileAStar`],
//! so its lengths are the same optima; it expands far fewer nodes on open and room-like maps.
//!
//! Rules for the no-corner-cutting model: a diagonal move needs both side cells free; moving
//! straight, a cell is a jump point when a side cell is free but the side cell behind it is
//! blocked (a forced neighbour); moving diagonally, a cell is a jump point when a straight jump
//! along either component finds one. The goal is always a jump point.
//!
//! [`OctileAStar`]: super::OctileAStar

use super::octile::{OctileGrid, OctilePath, DIAG, UNIT};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

#[derive(Debug, Clone, Copy, Default)]
struct Node {
    g: u64,
    parent: u32,
    stamp: u32,
}

/// Reusable jump point search buffers.
#[derive(Debug, Default)]
pub struct OctileJps {
    nodes: Vec<Node>,
    epoch: u32,
    heap: BinaryHeap<Reverse<(u64, u64, u32)>>,
}

struct Grid<'a> {
    free: &'a [bool],
    pw: isize,
    goal: isize,
}

impl Grid<'_> {
    #[inline(always)]
    fn free(&self, i: isize) -> bool {
        self.free[i as usize]
    }

    /// Straight jump from `i` along `d` (±1 or ±pw): the next jump point, or None at a wall.
    fn jump_straight(&self, mut i: isize, d: isize) -> Option<isize> {
        // The two side offsets perpendicular to d.
        let side = if d == 1 || d == -1 { self.pw } else { 1 };
        loop {
            i += d;
            if !self.free(i) {
                return None;
            }
            if i == self.goal {
                return Some(i);
            }
            let forced =
                (self.free(i + side) && !self.free(i + side - d)) || (self.free(i - side) && !self.free(i - side - d));
            if forced {
                return Some(i);
            }
        }
    }

    /// Diagonal jump from `i` along `dx + dy` (dx = ±1, dy = ±pw).
    fn jump_diag(&self, mut i: isize, dx: isize, dy: isize) -> Option<isize> {
        loop {
            i += dx + dy;
            if !self.free(i) {
                return None;
            }
            if i == self.goal || self.jump_straight(i, dx).is_some() || self.jump_straight(i, dy).is_some() {
                return Some(i);
            }
            if !(self.free(i + dx) && self.free(i + dy)) {
                return None;
            }
        }
    }
}

impl OctileJps {
    /// Shortest path from `start` to `goal` (cells), or None when either is blocked or no path exists.
    pub fn search(&mut self, grid: &OctileGrid, start: (usize, usize), goal: (usize, usize)) -> Option<OctilePath> {
        if !grid.is_free(start.0, start.1) || !grid.is_free(goal.0, goal.1) {
            return None;
        }
        let (free, pwu) = grid.raw();
        let n = free.len();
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
        let pw = pwu as isize;
        let idx = |(x, y): (usize, usize)| ((y + 1) * pwu + x + 1) as isize;
        let (s, t) = (idx(start), idx(goal));
        let g = Grid { free, pw, goal: t };
        let (tx, ty) = (t as usize % pwu, t as usize / pwu);
        let h = |i: isize| -> u64 {
            let i = i as usize;
            let dx = (i % pwu).abs_diff(tx) as u64;
            let dy = (i / pwu).abs_diff(ty) as u64;
            dx.max(dy) * UNIT + dx.min(dy) * (DIAG - UNIT)
        };
        self.heap.clear();
        self.nodes[s as usize] = Node {
            g: 0,
            parent: s as u32,
            stamp: open,
        };
        self.heap.push(Reverse((h(s), !0u64, s as u32)));
        let mut expanded = 0;
        let mut dirs: Vec<(isize, isize)> = Vec::with_capacity(8);
        while let Some(Reverse((_, _, iu))) = self.heap.pop() {
            let i = iu as isize;
            if self.nodes[i as usize].stamp == closed {
                continue;
            }
            self.nodes[i as usize].stamp = closed;
            expanded += 1;
            if i == t {
                return Some(self.reconstruct(pwu, s as usize, t as usize, expanded));
            }
            let gi = self.nodes[i as usize].g;
            let p = self.nodes[i as usize].parent as isize;
            prune(&g, i, p, &mut dirs);
            for &(dx, dy) in &dirs {
                let found = if dx != 0 && dy != 0 {
                    g.jump_diag(i, dx, dy)
                } else {
                    g.jump_straight(i, dx + dy)
                };
                let Some(j) = found else { continue };
                let (jx, jy) = (j as usize % pwu, j as usize / pwu);
                let (ix, iy) = (i as usize % pwu, i as usize / pwu);
                let (ax, ay) = (jx.abs_diff(ix) as u64, jy.abs_diff(iy) as u64);
                let gj = gi + ax.max(ay) * if dx != 0 && dy != 0 { DIAG } else { UNIT };
                let nj = &mut self.nodes[j as usize];
                if nj.stamp == closed {
                    continue;
                }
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

    fn reconstruct(&self, pw: usize, s: usize, t: usize, expanded: usize) -> OctilePath {
        let mut cells = Vec::new();
        let (mut straight, mut diag) = (0u64, 0u64);
        let mut i = t;
        cells.push((i % pw - 1, i / pw - 1));
        while i != s {
            let p = self.nodes[i].parent as usize;
            let (ix, iy) = ((i % pw) as isize, (i / pw) as isize);
            let (px, py) = ((p % pw) as isize, (p / pw) as isize);
            let (sx, sy) = ((px - ix).signum(), (py - iy).signum());
            let steps = (px - ix).abs().max((py - iy).abs());
            if sx != 0 && sy != 0 {
                diag += steps as u64;
            } else {
                straight += steps as u64;
            }
            for k in 1..=steps {
                cells.push(((ix + sx * k - 1) as usize, (iy + sy * k - 1) as usize));
            }
            i = p;
        }
        cells.reverse();
        OctilePath {
            length: straight as f64 + std::f64::consts::SQRT_2 * diag as f64,
            cells,
            expanded,
        }
    }
}

/// The directions worth jumping in from `i`, reached from jump point `p` (`p == i` at the start):
/// (dx, dy) with dx in {-1, 0, 1} and dy in {-pw, 0, pw}.
fn prune(g: &Grid, i: isize, p: isize, dirs: &mut Vec<(isize, isize)>) {
    dirs.clear();
    let pw = g.pw;
    let f = |o: isize| g.free(i + o);
    if p == i {
        for dy in [-pw, 0, pw] {
            for dx in [-1, 0, 1] {
                if (dx, dy) == (0, 0) || !f(dx + dy) {
                    continue;
                }
                if dx != 0 && dy != 0 && !(f(dx) && f(dy)) {
                    continue;
                }
                dirs.push((dx, dy));
            }
        }
        return;
    }
    let (ix, iy) = (i % pw, i / pw);
    let (px, py) = (p % pw, p / pw);
    let dx = (ix - px).signum();
    let dy = (iy - py).signum() * pw;
    if dx != 0 && dy != 0 {
        if f(dy) {
            dirs.push((0, dy));
        }
        if f(dx) {
            dirs.push((dx, 0));
        }
        if f(dx) && f(dy) && f(dx + dy) {
            dirs.push((dx, dy));
        }
    } else {
        // Straight along d; the sides are perpendicular.
        let d = dx + dy;
        let side = if dx != 0 { pw } else { 1 };
        let next = f(d);
        let (a, b) = (f(side), f(-side));
        let split = |s: isize| if dx != 0 { (dx, s) } else { (s, dy) };
        if next {
            dirs.push(if dx != 0 { (dx, 0) } else { (0, dy) });
            if a && f(d + side) {
                dirs.push(split(side));
            }
            if b && f(d - side) {
                dirs.push(split(-side));
            }
        }
        if a {
            dirs.push(if dx != 0 { (0, side) } else { (side, 0) });
        }
        if b {
            dirs.push(if dx != 0 { (0, -side) } else { (-side, 0) });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::OctileAStar;
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn same_lengths_as_plain_astar_on_random_grids() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
        let (mut a, mut j) = (OctileAStar::default(), OctileJps::default());
        for &(w, h, p) in &[(40usize, 30usize, 0.2), (64, 64, 0.35), (25, 50, 0.05), (10, 10, 0.0)] {
            let passable: Vec<bool> = (0..w * h).map(|_| !rng.random_bool(p)).collect();
            let grid = OctileGrid::new(w, h, &passable);
            for _ in 0..300 {
                let s = (rng.random_range(0..w), rng.random_range(0..h));
                let t = (rng.random_range(0..w), rng.random_range(0..h));
                let ra = a.search(&grid, s, t);
                let rj = j.search(&grid, s, t);
                match (ra, rj) {
                    (Some(x), Some(y)) => {
                        assert!(
                            (x.length - y.length).abs() < 1e-9,
                            "{s:?}->{t:?}: {} vs {}",
                            x.length,
                            y.length
                        );
                        assert_eq!(y.cells.first(), Some(&s));
                        assert_eq!(y.cells.last(), Some(&t));
                        for c in y.cells.windows(2) {
                            let (dx, dy) = (c[1].0.abs_diff(c[0].0), c[1].1.abs_diff(c[0].1));
                            assert!(dx <= 1 && dy <= 1 && dx + dy > 0);
                            assert!(grid.is_free(c[1].0, c[1].1));
                            if dx == 1 && dy == 1 {
                                assert!(
                                    grid.is_free(c[1].0, c[0].1) && grid.is_free(c[0].0, c[1].1),
                                    "corner cut"
                                );
                            }
                        }
                    }
                    (None, None) => {}
                    (x, y) => panic!(
                        "{s:?}->{t:?}: astar {:?} jps {:?}",
                        x.map(|p| p.length),
                        y.map(|p| p.length)
                    ),
                }
            }
        }
    }
}
