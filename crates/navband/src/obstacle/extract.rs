//! Obstacles from a costmap, as costmap_converter's DBSCAN + convex hull plugin does: lethal
//! cells clustered by DBSCAN (`cluster_max_distance`, `cluster_min_pts`, `cluster_max_pts`),
//! each cluster as a convex-hull polygon and as a centroid with a radius. A cluster larger than
//! `cluster_max_pts` is map structure (a wall), kept as a polygon and not handed to a tracker.

use crate::geom::Vec2;
use crate::map::{cost, Costmap};
use serde::{Deserialize, Serialize};

/// Clustering parameters, with costmap_converter's names and defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExtractParams {
    /// DBSCAN neighbourhood radius (m).
    pub cluster_max_distance: f64,
    /// Points (cells, itself included) within the radius that make a core point.
    pub cluster_min_pts: usize,
    /// Clusters with more cells than this are map structure.
    pub cluster_max_pts: usize,
}

impl Default for ExtractParams {
    fn default() -> Self {
        Self {
            cluster_max_distance: 0.4,
            cluster_min_pts: 2,
            cluster_max_pts: 30,
        }
    }
}

/// One cluster of lethal cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Cluster {
    /// Number of cells.
    pub cells: usize,
    /// Mean of the cell centres (m).
    pub centroid: Vec2,
    /// Distance from the centroid to the farthest cell centre plus half a cell (m).
    pub radius: f64,
    /// Convex hull of the cell corners, counter-clockwise (m).
    pub hull: Vec<Vec2>,
    /// More than `cluster_max_pts` cells: map structure, not an obstacle candidate.
    pub structure: bool,
}

/// DBSCAN over the costmap's lethal cells (neighbours within `cluster_max_distance`, Euclidean
/// between cell centres); noise cells are dropped. Clusters come in row-major order of their
/// first cell, so the result is deterministic.
pub fn extract(cm: &Costmap, p: &ExtractParams) -> Vec<Cluster> {
    let info = cm.info;
    let (w, h) = (info.width, info.height);
    let res = info.resolution;
    let r = (p.cluster_max_distance / res).floor() as isize;
    let r2 = (p.cluster_max_distance / res).powi(2);
    let lethal = |x: isize, y: isize| {
        x >= 0 && y >= 0 && (x as usize) < w && (y as usize) < h && cm.cost[y as usize * w + x as usize] == cost::LETHAL
    };
    let neighbours = |x: isize, y: isize, out: &mut Vec<(isize, isize)>| {
        out.clear();
        for dy in -r..=r {
            for dx in -r..=r {
                if ((dx * dx + dy * dy) as f64) <= r2 && lethal(x + dx, y + dy) {
                    out.push((x + dx, y + dy));
                }
            }
        }
    };
    let mut label = vec![u32::MAX; w * h];
    const NOISE: u32 = u32::MAX - 1;
    let mut clusters: Vec<Vec<(isize, isize)>> = Vec::new();
    let (mut nb, mut nb2) = (Vec::new(), Vec::new());
    for y in 0..h as isize {
        for x in 0..w as isize {
            let i = y as usize * w + x as usize;
            if !lethal(x, y) || label[i] != u32::MAX {
                continue;
            }
            neighbours(x, y, &mut nb);
            if nb.len() < p.cluster_min_pts {
                label[i] = NOISE;
                continue;
            }
            let id = clusters.len() as u32;
            let mut members = Vec::new();
            label[i] = id;
            let mut queue: Vec<(isize, isize)> = nb.clone();
            members.push((x, y));
            while let Some((qx, qy)) = queue.pop() {
                let qi = qy as usize * w + qx as usize;
                if label[qi] == NOISE {
                    label[qi] = id;
                    members.push((qx, qy));
                }
                if label[qi] != u32::MAX {
                    continue;
                }
                label[qi] = id;
                members.push((qx, qy));
                neighbours(qx, qy, &mut nb2);
                if nb2.len() >= p.cluster_min_pts {
                    queue.extend(
                        nb2.iter()
                            .copied()
                            .filter(|&(a, b)| label[b as usize * w + a as usize] >= NOISE),
                    );
                }
            }
            clusters.push(members);
        }
    }
    clusters
        .into_iter()
        .map(|m| {
            let centres: Vec<Vec2> = m
                .iter()
                .map(|&(x, y)| info.cell_center(x as usize, y as usize))
                .collect();
            let n = centres.len() as f64;
            let c = centres.iter().fold(Vec2::default(), |a, &b| a + b) * (1.0 / n);
            let radius = centres.iter().map(|p| p.dist(c)).fold(0.0, f64::max) + 0.5 * res;
            let corners: Vec<Vec2> = m
                .iter()
                .flat_map(|&(x, y)| {
                    [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
                        .map(|(ox, oy)| info.map_f_to_world(x as f64 + ox, y as f64 + oy))
                })
                .collect();
            let pts = crate::geom::convex_hull(&corners);
            Cluster {
                cells: m.len(),
                centroid: c,
                radius,
                hull: pts,
                structure: m.len() > p.cluster_max_pts,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::GridInfo;

    fn map(cells: &[(usize, usize)]) -> Costmap {
        let info = GridInfo {
            width: 40,
            height: 30,
            resolution: 0.1,
            origin: Vec2::new(0.0, 0.0),
            origin_yaw: 0.0,
        };
        let mut cm = Costmap::free(info);
        for &(x, y) in cells {
            cm.cost[y * 40 + x] = cost::LETHAL;
        }
        cm
    }

    #[test]
    fn separates_blobs_walls_and_noise() {
        let mut cells = Vec::new();
        for y in 5..8 {
            for x in 5..8 {
                cells.push((x, y)); // a 3x3 blob
            }
        }
        for x in 0..40 {
            cells.push((x, 25)); // a wall of 40 cells
        }
        cells.push((30, 10)); // a lone cell: noise with cluster_min_pts 2
        cells.push((20, 12));
        cells.push((22, 12)); // two cells 0.2 m apart: one cluster
        let cs = extract(&map(&cells), &ExtractParams::default());
        assert_eq!(cs.len(), 3, "{cs:?}");
        let blob = &cs[0];
        assert_eq!(blob.cells, 9);
        assert!((blob.centroid.x - 0.65).abs() < 1e-9 && (blob.centroid.y - 0.65).abs() < 1e-9);
        assert_eq!(blob.hull.len(), 4);
        assert!(!blob.structure);
        let pair = cs.iter().find(|c| c.cells == 2).unwrap();
        assert!((pair.centroid.x - 2.15).abs() < 1e-9);
        assert!(cs.iter().any(|c| c.structure && c.cells == 40));
    }
}
