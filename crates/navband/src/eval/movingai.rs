//! Runs MovingAI benchmark queries with the octile A* and scores them against the published optima.

use crate::global::{OctileAStar, OctileGrid, OctileJps, OctilePath};
use crate::map::movingai::{load_map, Query};
use crate::map::MapError;
use serde::Serialize;
use std::collections::HashMap;
use std::path::PathBuf;
use std::time::Instant;

/// Relative tolerance for optimality: |length - optimum| <= 1e-5 · max(1, optimum).
pub const OPTIMAL_RTOL: f64 = 1e-5;

/// Scores of a benchmark run.
#[derive(Debug, Clone, Serialize)]
pub struct MovingAiReport {
    /// Queries run.
    pub queries: usize,
    /// Queries for which a path was found.
    pub solved: usize,
    /// Queries whose length matches the optimum within [`OPTIMAL_RTOL`].
    pub optimal: usize,
    /// Largest |length - optimum| over solved queries (cells).
    pub max_abs_error: f64,
    /// Median time per query (µs).
    pub median_us: f64,
    /// Nodes expanded per second over all queries.
    pub expansions_per_s: f64,
    /// Indices (0-based, in the file) of queries that were unsolved or not optimal.
    pub failures: Vec<usize>,
}

/// Whether `length` is the published `optimal` within the tolerance.
pub fn is_optimal(length: f64, optimal: f64) -> bool {
    (length - optimal).abs() <= OPTIMAL_RTOL * optimal.max(1.0)
}

/// Which exact octile search runs the queries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OctileSearch {
    /// Plain A* over every cell.
    AStar,
    /// A* over jump points (same optima, fewer expansions).
    Jps,
}

/// Runs `queries` (maps loaded once each) with `search`. A query whose map cannot be read is an
/// error naming it.
pub fn evaluate(queries: &[Query], search: OctileSearch) -> Result<MovingAiReport, MapError> {
    evaluate_observed(queries, search, &mut || {})
}

/// [`evaluate`], calling `on_query` after each query (progress).
pub fn evaluate_observed(
    queries: &[Query],
    search: OctileSearch,
    on_query: &mut dyn FnMut(),
) -> Result<MovingAiReport, MapError> {
    let mut grids: HashMap<PathBuf, OctileGrid> = HashMap::new();
    for q in queries {
        if !grids.contains_key(&q.map) {
            let m = load_map(&q.map)?;
            grids.insert(q.map.clone(), OctileGrid::new(m.width, m.height, &m.passable));
        }
    }
    // A query outside its map is bad input, not an unsolved query.
    for (k, q) in queries.iter().enumerate() {
        let g = &grids[&q.map];
        for (what, (x, y)) in [("start", q.start), ("goal", q.goal)] {
            if x >= g.width() || y >= g.height() {
                return Err(MapError::Field {
                    path: q.map.clone(),
                    field: format!("query {k} {what}"),
                    expected: format!("a cell of the map's {} x {}", g.width(), g.height()),
                    found: format!("({x}, {y})"),
                });
            }
        }
    }
    let (mut astar, mut jps) = (OctileAStar::default(), OctileJps::default());
    let mut run = |g: &OctileGrid, s, t| -> Option<OctilePath> {
        match search {
            OctileSearch::AStar => astar.search(g, s, t),
            OctileSearch::Jps => jps.search(g, s, t),
        }
    };
    let mut times = Vec::with_capacity(queries.len());
    let (mut solved, mut optimal, mut max_err, mut expanded) = (0, 0, 0.0f64, 0usize);
    let mut failures = Vec::new();
    let mut total = 0.0;
    for (k, q) in queries.iter().enumerate() {
        let g = &grids[&q.map];
        let t0 = Instant::now();
        let r = run(g, q.start, q.goal);
        let dt = t0.elapsed().as_secs_f64();
        on_query();
        total += dt;
        times.push(dt * 1e6);
        match r {
            Some(p) => {
                solved += 1;
                expanded += p.expanded;
                max_err = max_err.max((p.length - q.optimal).abs());
                if is_optimal(p.length, q.optimal) {
                    optimal += 1;
                } else {
                    failures.push(k);
                }
            }
            None => failures.push(k),
        }
    }
    times.sort_by(f64::total_cmp);
    let median_us = if times.is_empty() { 0.0 } else { times[times.len() / 2] };
    Ok(MovingAiReport {
        queries: queries.len(),
        solved,
        optimal,
        max_abs_error: max_err,
        median_us,
        expansions_per_s: if total > 0.0 { expanded as f64 / total } else { 0.0 },
        failures,
    })
}
