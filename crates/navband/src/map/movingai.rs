//! MovingAI grid benchmark files (Sturtevant 2012): `.map` grids and `.map.scen` query lists.
//!
//! In `.map`, `@ T O W` are blocked and `. G S` free; the first row of the file is y = 0 in the
//! benchmark's coordinates (y grows downwards). [`MovingAiMap::to_occupancy`] flips the rows so
//! that the occupancy grid has the map_server convention (y up), with 1 m cells at origin 0.

use super::{GridInfo, MapError, OccupancyGrid};
use crate::geom::Vec2;
use std::path::{Path, PathBuf};

/// A MovingAI map: passability per cell, row 0 first as in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingAiMap {
    /// Cells along x.
    pub width: usize,
    /// Cells along y.
    pub height: usize,
    /// `passable[y * width + x]`, y counted from the file's first row.
    pub passable: Vec<bool>,
}

/// One benchmark query of a `.scen` file.
#[derive(Debug, Clone, PartialEq)]
pub struct Query {
    /// Bucket number (difficulty class).
    pub bucket: u32,
    /// The map named by the query, resolved beside the `.scen` file by file name.
    pub map: PathBuf,
    /// Start cell (x, y), benchmark coordinates.
    pub start: (usize, usize),
    /// Goal cell (x, y), benchmark coordinates.
    pub goal: (usize, usize),
    /// Published optimal octile length (cells).
    pub optimal: f64,
}

fn err(path: &Path, line: usize, msg: impl Into<String>) -> MapError {
    MapError::MovingAi {
        path: path.to_path_buf(),
        line,
        msg: msg.into(),
    }
}

fn read(path: &Path) -> Result<String, MapError> {
    crate::fsio::read_text_bounded(path).map_err(|source| MapError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Parses a `.map` file's text; `path` names it in errors.
pub fn parse_map(path: &Path, text: &str) -> Result<MovingAiMap, MapError> {
    let mut lines = text.lines().enumerate();
    let (mut width, mut height) = (None, None);
    loop {
        let Some((n, line)) = lines.next() else {
            return Err(err(path, text.lines().count(), "file ends before the `map` line"));
        };
        let mut parts = line.split_whitespace();
        match (parts.next(), parts.next()) {
            (Some("type"), _) => {}
            (Some("height"), Some(v)) => {
                height = Some(
                    v.parse::<usize>()
                        .map_err(|_| err(path, n + 1, "height: expected a whole number"))?,
                )
            }
            (Some("width"), Some(v)) => {
                width = Some(
                    v.parse::<usize>()
                        .map_err(|_| err(path, n + 1, "width: expected a whole number"))?,
                )
            }
            (Some("map"), None) => break,
            (None, _) => {}
            _ => return Err(err(path, n + 1, format!("unexpected header line `{line}`"))),
        }
    }
    let width = width.ok_or_else(|| err(path, 1, "missing `width` header"))?;
    let height = height.ok_or_else(|| err(path, 1, "missing `height` header"))?;
    if width == 0 || height == 0 {
        return Err(err(path, 1, "width and height must be positive"));
    }
    // The header cannot promise more cells than the file holds: no allocation beyond its size.
    let cells = width.checked_mul(height).filter(|&c| c <= text.len()).ok_or_else(|| {
        err(
            path,
            1,
            format!(
                "width {width} x height {height}: more cells than the file's {} bytes can hold",
                text.len()
            ),
        )
    })?;
    let mut passable = Vec::with_capacity(cells);
    for y in 0..height {
        let Some((n, row)) = lines.next() else {
            return Err(err(
                path,
                text.lines().count(),
                format!("expected {height} rows, found {y}"),
            ));
        };
        let row = row.trim_end_matches('\r');
        if row.len() < width {
            return Err(err(
                path,
                n + 1,
                format!("row has {} cells, expected {width}", row.len()),
            ));
        }
        for (x, ch) in row.bytes().take(width).enumerate() {
            passable.push(match ch {
                b'.' | b'G' | b'S' => true,
                b'@' | b'T' | b'O' | b'W' => false,
                c => return Err(err(path, n + 1, format!("cell {x}: unknown terrain `{}`", c as char))),
            });
        }
    }
    Ok(MovingAiMap {
        width,
        height,
        passable,
    })
}

/// Loads a `.map` file.
pub fn load_map(path: &Path) -> Result<MovingAiMap, MapError> {
    parse_map(path, &read(path)?)
}

/// Parses a `.scen` file's text; map names resolve by file name beside `path`.
pub fn parse_scen(path: &Path, text: &str) -> Result<Vec<Query>, MapError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.is_empty() || f[0] == "version" {
            continue;
        }
        if f.len() != 9 {
            return Err(err(path, n + 1, format!("expected 9 fields, found {}", f.len())));
        }
        let num = |i: usize, what: &str| -> Result<usize, MapError> {
            f[i].parse().map_err(|_| {
                err(
                    path,
                    n + 1,
                    format!("{what}: expected a whole number, found `{}`", f[i]),
                )
            })
        };
        let optimal: f64 = f[8]
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| {
                err(
                    path,
                    n + 1,
                    format!("optimal length: expected a number, found `{}`", f[8]),
                )
            })?;
        let name = Path::new(f[1]).file_name().map(PathBuf::from).unwrap_or_default();
        let (w, h) = (num(2, "map width")?, num(3, "map height")?);
        let start = (num(4, "start x")?, num(5, "start y")?);
        let goal = (num(6, "goal x")?, num(7, "goal y")?);
        for (what, (x, y)) in [("start", start), ("goal", goal)] {
            if x >= w || y >= h {
                return Err(err(
                    path,
                    n + 1,
                    format!("{what} ({x}, {y}) lies outside the {w} x {h} map the line declares"),
                ));
            }
        }
        out.push(Query {
            bucket: num(0, "bucket")? as u32,
            map: dir.join(name),
            start,
            goal,
            optimal,
        });
    }
    Ok(out)
}

/// Loads a `.scen` file.
pub fn load_scen(path: &Path) -> Result<Vec<Query>, MapError> {
    parse_scen(path, &read(path)?)
}

impl MovingAiMap {
    /// True when benchmark cell (x, y) is inside and passable.
    pub fn is_passable(&self, x: usize, y: usize) -> bool {
        x < self.width && y < self.height && self.passable[y * self.width + x]
    }
    /// The map as an occupancy grid (100 blocked, 0 free), rows flipped to y-up, 1 m cells.
    pub fn to_occupancy(&self) -> OccupancyGrid {
        let (w, h) = (self.width, self.height);
        let mut data = vec![0i8; w * h];
        for y in 0..h {
            for x in 0..w {
                data[(h - 1 - y) * w + x] = if self.passable[y * w + x] { 0 } else { 100 };
            }
        }
        OccupancyGrid {
            info: GridInfo {
                width: w,
                height: h,
                resolution: 1.0,
                origin: Vec2::new(0.0, 0.0),
                origin_yaw: 0.0,
            },
            data,
        }
    }
    /// World point (m) of the centre of benchmark cell (x, y) in [`Self::to_occupancy`]'s frame.
    pub fn cell_to_world(&self, x: usize, y: usize) -> Vec2 {
        Vec2::new(x as f64 + 0.5, (self.height - 1 - y) as f64 + 0.5)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_map_and_flips_rows() {
        let p = Path::new("t.map");
        let m = parse_map(p, "type octile\nheight 2\nwidth 3\nmap\n.@.\nT..\n").unwrap();
        assert!(m.is_passable(0, 0) && !m.is_passable(1, 0) && !m.is_passable(0, 1));
        let g = m.to_occupancy();
        assert_eq!(g.get(1, 1), 100);
        assert_eq!(g.get(0, 0), 100);
        assert_eq!(g.get(1, 0), 0);
    }

    #[test]
    fn an_absurd_header_is_refused_before_any_allocation() {
        let p = Path::new("t.map");
        for header in [
            "height 4\nwidth 100000000000\n",
            "height 18446744073709551615\nwidth 2\n",
        ] {
            let e = parse_map(p, &format!("type octile\n{header}map\n....\n")).unwrap_err();
            assert!(e.to_string().contains("more cells than the file"), "{e}");
        }
    }

    #[test]
    fn bad_map_and_scen_lines_name_the_line() {
        let p = Path::new("t.map");
        let e = parse_map(p, "type octile\nheight 2\nwidth 3\nmap\n.@.\nTx.\n").unwrap_err();
        assert!(e.to_string().contains("t.map:6"), "{e}");
        let e = parse_scen(Path::new("t.scen"), "version 1\n0\tt.map\t3\t2\t0\t0\t2\n").unwrap_err();
        assert!(e.to_string().contains("t.scen:2"), "{e}");
    }

    #[test]
    fn scen_resolves_map_beside_file() {
        let q = parse_scen(
            Path::new("/d/x.map.scen"),
            "version 1\n1\tmaps/dao/x.map\t3\t2\t0\t0\t2\t1\t2.41421356\n",
        )
        .unwrap();
        assert_eq!(q[0].map, PathBuf::from("/d/x.map"));
        assert_eq!(q[0].goal, (2, 1));
    }
}
