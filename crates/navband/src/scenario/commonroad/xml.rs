//! The CommonRoad XML reader (formats 2018b and 2020a) on roxmltree: every number checked
//! finite where it is read, every error naming the file, the line and the element. What it
//! reads past is listed in [`CrScenario::ignored`], never dropped silently.

use super::{
    CrObstacle, CrScenario, CrShape, CrState, GoalPosition, GoalState, InitialState, Interval, Lanelet,
    PlanningProblem, Role,
};
use crate::geom::Vec2;
use roxmltree::Node;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Largest coordinate or length (m).
const MAX_COORD_M: f64 = 1e7;

/// Why a scenario file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum CrError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What failed.
        source: std::io::Error,
    },
    /// Not well-formed XML.
    #[error("{path}:{line}:{col}: not well-formed XML: {msg}")]
    Xml {
        /// The file.
        path: PathBuf,
        /// Line (1-based).
        line: u32,
        /// Column (1-based).
        col: u32,
        /// The parser's message.
        msg: String,
    },
    /// An element that is missing, malformed or not supported.
    #[error("{path}:{line}: <{element}>: {expected}")]
    Element {
        /// The file.
        path: PathBuf,
        /// Line of the element (1-based).
        line: u32,
        /// The element's name.
        element: String,
        /// What was expected.
        expected: String,
    },
}

/// Reads a scenario file (a regular file of at most [`crate::limits::Limit::TextBytes`]).
pub fn read(path: &Path) -> Result<CrScenario, CrError> {
    let io = |source| CrError::Io {
        path: path.to_path_buf(),
        source,
    };
    let bytes = crate::fsio::read_bounded(path, crate::limits::Limit::TextBytes).map_err(io)?;
    let text = String::from_utf8(bytes).map_err(|e| {
        io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        ))
    })?;
    parse(path, &text)
}

/// Parses the text of a scenario file (`path` names it in errors).
pub fn parse(path: &Path, text: &str) -> Result<CrScenario, CrError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| {
        let p = e.pos();
        CrError::Xml {
            path: path.to_path_buf(),
            line: p.row,
            col: p.col,
            msg: e.to_string(),
        }
    })?;
    Reader { path, doc: &doc }.scenario()
}

struct Reader<'a, 'i> {
    path: &'a Path,
    doc: &'a roxmltree::Document<'i>,
}

type R<T> = Result<T, CrError>;

impl<'i> Reader<'_, 'i> {
    fn err(&self, n: Node, expected: impl Into<String>) -> CrError {
        CrError::Element {
            path: self.path.to_path_buf(),
            line: self.doc.text_pos_at(n.range().start).row,
            element: n.tag_name().name().to_string(),
            expected: expected.into(),
        }
    }

    fn child<'a>(&self, n: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
        n.children().find(|c| c.is_element() && c.tag_name().name() == name)
    }

    fn need<'a>(&self, n: Node<'a, 'i>, name: &str) -> R<Node<'a, 'i>> {
        self.child(n, name)
            .ok_or_else(|| self.err(n, format!("a <{name}> element")))
    }

    fn elements<'a>(&self, n: Node<'a, 'i>, name: &'a str) -> impl Iterator<Item = Node<'a, 'i>> + 'a {
        n.children()
            .filter(move |c| c.is_element() && c.tag_name().name() == name)
    }

    /// The number in `n`'s text: finite and within ±1e7.
    fn num(&self, n: Node) -> R<f64> {
        let t = n.text().unwrap_or("").trim();
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() && v.abs() <= MAX_COORD_M => Ok(v),
            _ => Err(self.err(n, format!("a finite number within ±1e7, got {t:?}"))),
        }
    }

    fn num_of(&self, n: Node, name: &str) -> R<f64> {
        self.num(self.need(n, name)?)
    }

    fn int(&self, n: Node) -> R<i64> {
        let t = n.text().unwrap_or("").trim();
        t.parse::<i64>()
            .ok()
            .filter(|v| (0..=10_000_000).contains(v))
            .ok_or_else(|| self.err(n, format!("a time step, an integer in [0, 1e7], got {t:?}")))
    }

    fn id(&self, n: Node, attr: &str) -> R<i64> {
        n.attribute(attr)
            .and_then(|s| s.trim().parse::<i64>().ok())
            .ok_or_else(|| self.err(n, format!("an integer attribute {attr}=\"...\"")))
    }

    fn point(&self, n: Node) -> R<Vec2> {
        Ok(Vec2::new(self.num_of(n, "x")?, self.num_of(n, "y")?))
    }

    /// An `<exact>` value as an interval of width 0, or `<intervalStart>` / `<intervalEnd>`.
    fn interval(&self, n: Node) -> R<Interval<f64>> {
        if let Some(e) = self.child(n, "exact") {
            let v = self.num(e)?;
            return Ok(Interval { start: v, end: v });
        }
        let (s, e) = (self.num_of(n, "intervalStart")?, self.num_of(n, "intervalEnd")?);
        if s > e {
            return Err(self.err(n, format!("intervalStart <= intervalEnd, got {s} > {e}")));
        }
        Ok(Interval { start: s, end: e })
    }

    fn step_interval(&self, n: Node) -> R<Interval<i64>> {
        if let Some(e) = self.child(n, "exact") {
            let v = self.int(e)?;
            return Ok(Interval { start: v, end: v });
        }
        let (s, e) = (
            self.int(self.need(n, "intervalStart")?)?,
            self.int(self.need(n, "intervalEnd")?)?,
        );
        if s > e {
            return Err(self.err(n, format!("intervalStart <= intervalEnd, got {s} > {e}")));
        }
        Ok(Interval { start: s, end: e })
    }

    fn exact(&self, n: Node, name: &str) -> R<f64> {
        let e = self.need(n, name)?;
        self.num(self.need(e, "exact")?)
    }

    fn exact_or(&self, n: Node, name: &str, default: f64) -> R<f64> {
        match self.child(n, name) {
            Some(_) => self.exact(n, name),
            None => Ok(default),
        }
    }

    fn positive(&self, n: Node, name: &str) -> R<f64> {
        let e = self.need(n, name)?;
        let v = self.num(e)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(e, format!("a positive length (m), got {v}")))
        }
    }

    /// One shape element (rectangle, circle, polygon).
    fn shape(&self, n: Node) -> R<CrShape> {
        let center = |r: &Self| -> R<Vec2> {
            match r.child(n, "center") {
                Some(c) => r.point(c),
                None => Ok(Vec2::default()),
            }
        };
        match n.tag_name().name() {
            "rectangle" => Ok(CrShape::Rectangle {
                length: self.positive(n, "length")?,
                width: self.positive(n, "width")?,
                center: center(self)?,
                orientation: match self.child(n, "orientation") {
                    Some(o) => self.num(o)?,
                    None => 0.0,
                },
            }),
            "circle" => Ok(CrShape::Circle {
                radius: self.positive(n, "radius")?,
                center: center(self)?,
            }),
            "polygon" => Ok(CrShape::Polygon {
                vertices: self.points(n, 3, "a polygon of at least three <point>s")?,
            }),
            other => Err(self.err(n, format!("a rectangle, circle or polygon, not <{other}>"))),
        }
    }

    fn shapes(&self, n: Node) -> R<Vec<CrShape>> {
        n.children().filter(|c| c.is_element()).map(|c| self.shape(c)).collect()
    }

    /// The `<point>` children of `n`, at least `min` of them.
    fn points(&self, n: Node, min: usize, expected: &str) -> R<Vec<Vec2>> {
        let pts = self
            .elements(n, "point")
            .map(|p| self.point(p))
            .collect::<R<Vec<_>>>()?;
        if pts.len() < min {
            return Err(self.err(n, expected));
        }
        Ok(pts)
    }

    fn adjacent(&self, n: Node, name: &str) -> R<Option<(i64, bool)>> {
        let Some(a) = self.child(n, name) else {
            return Ok(None);
        };
        let id = self.id(a, "ref")?;
        let same = match a.attribute("drivingDir") {
            Some("same") | None => true,
            Some("opposite") => false,
            Some(d) => return Err(self.err(a, format!("drivingDir \"same\" or \"opposite\", got {d:?}"))),
        };
        Ok(Some((id, same)))
    }

    fn lanelet(&self, n: Node, ignored: &mut BTreeMap<String, usize>) -> R<Lanelet> {
        let refs = |name| -> R<Vec<i64>> { self.elements(n, name).map(|c| self.id(c, "ref")).collect() };
        for c in n.children().filter(|c| c.is_element()) {
            let t = c.tag_name().name();
            if matches!(
                t,
                "speedLimit" | "trafficSignRef" | "trafficLightRef" | "stopLine" | "userOneWay" | "userBidirectional"
            ) {
                *ignored.entry(format!("lanelet/{t}")).or_default() += 1;
            }
        }
        Ok(Lanelet {
            id: self.id(n, "id")?,
            left: self.points(self.need(n, "leftBound")?, 2, "a bound of at least two <point>s")?,
            right: self.points(self.need(n, "rightBound")?, 2, "a bound of at least two <point>s")?,
            successors: refs("successor")?,
            predecessors: refs("predecessor")?,
            adjacent_left: self.adjacent(n, "adjacentLeft")?,
            adjacent_right: self.adjacent(n, "adjacentRight")?,
        })
    }

    /// An obstacle's state: position a point or an uncertain region (its centre and half its
    /// extent), orientation exact or an interval.
    fn state(&self, n: Node) -> R<CrState> {
        let pos = self.need(n, "position")?;
        let o = self.interval(self.need(n, "orientation")?)?;
        let (position, position_spread, position_extent) = match self.child(pos, "point") {
            Some(p) => (self.point(p)?, 0.0, [0.0, 0.0]),
            None => {
                let shapes = self.shapes(pos)?;
                let Some(s) = shapes.first() else {
                    return Err(self.err(pos, "a <point> or a shape"));
                };
                let c = s.center();
                let spread = s.outline().iter().map(|v| v.dist(c)).fold(0.0, f64::max);
                // The region's extent along and across the orientation (a circle's: its diameter).
                let extent = match s {
                    CrShape::Circle { radius, .. } => [2.0 * radius, 2.0 * radius],
                    _ => {
                        let (sn, cs) = (-o.mid()).sin_cos();
                        let turned: Vec<Vec2> = s
                            .outline()
                            .iter()
                            .map(|v| Vec2::new(cs * v.x - sn * v.y, sn * v.x + cs * v.y))
                            .collect();
                        let span = |f: fn(&Vec2) -> f64| {
                            let (a, b) = turned
                                .iter()
                                .map(f)
                                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
                            b - a
                        };
                        [span(|v| v.x), span(|v| v.y)]
                    }
                };
                (c, spread, extent)
            }
        };
        let time = self.need(n, "time")?;
        let time_step = self.int(self.need(time, "exact")?)?;
        let velocity = match self.child(n, "velocity") {
            Some(v) => self.interval(v)?.mid(),
            None => 0.0,
        };
        Ok(CrState {
            time_step,
            position,
            position_spread,
            position_extent,
            orientation: o.mid(),
            orientation_spread: 0.5 * (o.end - o.start),
            velocity,
        })
    }

    fn obstacle(&self, n: Node, role: Option<Role>) -> R<CrObstacle> {
        let role = match role {
            Some(r) => r,
            None => match self.need(n, "role")?.text().map(str::trim) {
                Some("static") => Role::Static,
                Some("dynamic") => Role::Dynamic,
                other => return Err(self.err(n, format!("<role> static or dynamic, got {other:?}"))),
            },
        };
        let shape_el = self.need(n, "shape")?;
        let mut shapes = self.shapes(shape_el)?;
        if shapes.len() != 1 {
            return Err(self.err(
                shape_el,
                format!(
                    "one rectangle, circle or polygon (shape groups are not supported), got {}",
                    shapes.len()
                ),
            ));
        }
        let shape = shapes.remove(0);
        let mut states = vec![self.state(self.need(n, "initialState")?)?];
        if let Some(t) = self.child(n, "trajectory") {
            for s in self.elements(t, "state") {
                states.push(self.state(s)?);
            }
        }
        for bad in ["occupancySet", "signalSeries"] {
            if let Some(b) = self.child(n, bad) {
                return Err(self.err(b, "a trajectory prediction (set-based occupancies are not supported)"));
            }
        }
        if states.windows(2).any(|w| w[1].time_step <= w[0].time_step) {
            return Err(self.err(n, "states in increasing time steps"));
        }
        Ok(CrObstacle {
            id: self.id(n, "id")?,
            kind: self.need(n, "type")?.text().unwrap_or("unknown").trim().to_string(),
            role,
            shape,
            states,
        })
    }

    fn goal_state(&self, n: Node) -> R<GoalState> {
        let mut g = GoalState::default();
        if let Some(p) = self.child(n, "position") {
            let lanelets: Vec<i64> = self
                .elements(p, "lanelet")
                .map(|l| self.id(l, "ref"))
                .collect::<R<_>>()?;
            g.position = Some(if !lanelets.is_empty() {
                GoalPosition::Lanelets(lanelets)
            } else if let Some(pt) = self.child(p, "point") {
                let c = self.point(pt)?;
                GoalPosition::Shapes(vec![CrShape::Circle {
                    radius: 1e-3,
                    center: c,
                }])
            } else {
                let s = self.shapes(p)?;
                if s.is_empty() {
                    return Err(self.err(p, "a point, shapes or lanelet references"));
                }
                GoalPosition::Shapes(s)
            });
        }
        if let Some(o) = self.child(n, "orientation") {
            g.orientation = Some(self.interval(o)?);
        }
        if let Some(v) = self.child(n, "velocity") {
            g.velocity = Some(self.interval(v)?);
        }
        if let Some(t) = self.child(n, "time") {
            g.time_step = Some(self.step_interval(t)?);
        }
        Ok(g)
    }

    fn problem(&self, n: Node) -> R<PlanningProblem> {
        let i = self.need(n, "initialState")?;
        let pos = self.need(i, "position")?;
        let time = self.need(i, "time")?;
        let initial = InitialState {
            position: self.point(self.need(pos, "point")?)?,
            orientation: self.exact(i, "orientation")?,
            velocity: self.exact(i, "velocity")?,
            yaw_rate: self.exact_or(i, "yawRate", 0.0)?,
            slip_angle: self.exact_or(i, "slipAngle", 0.0)?,
            time_step: self.int(self.need(time, "exact")?)?,
        };
        let goals = self
            .elements(n, "goalState")
            .map(|g| self.goal_state(g))
            .collect::<R<Vec<_>>>()?;
        if goals.is_empty() {
            return Err(self.err(n, "at least one <goalState>"));
        }
        Ok(PlanningProblem {
            id: self.id(n, "id")?,
            initial,
            goals,
        })
    }

    fn scenario(&self) -> R<CrScenario> {
        let root = self.doc.root_element();
        if root.tag_name().name() != "commonRoad" {
            return Err(self.err(root, "the root element <commonRoad>"));
        }
        let version = root.attribute("commonRoadVersion").unwrap_or("").to_string();
        if !matches!(version.as_str(), "2018b" | "2020a") {
            return Err(self.err(
                root,
                format!("commonRoadVersion \"2018b\" or \"2020a\", got {version:?}"),
            ));
        }
        let dt = root
            .attribute("timeStepSize")
            .and_then(|s| s.trim().parse::<f64>().ok())
            .filter(|v| v.is_finite() && *v >= 1e-3 && *v <= 10.0)
            .ok_or_else(|| self.err(root, "timeStepSize in [0.001, 10] s"))?;
        let mut sc = CrScenario {
            benchmark_id: root.attribute("benchmarkID").unwrap_or("").to_string(),
            version,
            dt,
            lanelets: vec![],
            obstacles: vec![],
            problems: vec![],
            ignored: vec![],
        };
        let mut ignored = BTreeMap::new();
        for c in root.children().filter(|c| c.is_element()) {
            match c.tag_name().name() {
                "lanelet" => sc.lanelets.push(self.lanelet(c, &mut ignored)?),
                "obstacle" => sc.obstacles.push(self.obstacle(c, None)?),
                "staticObstacle" => sc.obstacles.push(self.obstacle(c, Some(Role::Static))?),
                "dynamicObstacle" => sc.obstacles.push(self.obstacle(c, Some(Role::Dynamic))?),
                "planningProblem" => sc.problems.push(self.problem(c)?),
                // Metadata: nothing a planner drives by.
                "location" | "scenarioTags" => {}
                other => *ignored.entry(other.to_string()).or_default() += 1,
            }
        }
        if sc.lanelets.is_empty() {
            return Err(self.err(root, "at least one <lanelet>"));
        }
        if sc.problems.is_empty() {
            return Err(self.err(root, "at least one <planningProblem>"));
        }
        sc.ignored = ignored.into_iter().collect();
        Ok(sc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINI: &str = r#"<?xml version="1.0"?>
<commonRoad timeStepSize="0.1" commonRoadVersion="2020a" benchmarkID="ZAM_Mini-1_1_T-1">
  <lanelet id="1">
    <leftBound><point><x>0</x><y>2</y></point><point><x>50</x><y>2</y></point></leftBound>
    <rightBound><point><x>0</x><y>-2</y></point><point><x>50</x><y>-2</y></point></rightBound>
    <speedLimit>30</speedLimit>
  </lanelet>
  <trafficSign id="9"/>
  <planningProblem id="7">
    <initialState>
      <position><point><x>5</x><y>0</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>10</exact></velocity>
    </initialState>
    <goalState>
      <position><rectangle><length>4</length><width>4</width><center><x>40</x><y>0</y></center></rectangle></position>
      <time><intervalStart>20</intervalStart><intervalEnd>40</intervalEnd></time>
    </goalState>
  </planningProblem>
</commonRoad>"#;

    #[test]
    fn a_small_file_reads_and_what_is_not_used_is_listed() {
        let sc = parse(Path::new("mini.xml"), MINI).unwrap();
        assert_eq!(sc.dt, 0.1);
        assert_eq!(sc.problems[0].initial.velocity, 10.0);
        assert_eq!(
            sc.ignored,
            vec![("lanelet/speedLimit".to_string(), 1), ("trafficSign".to_string(), 1)]
        );
        let g = &sc.problems[0].goals[0];
        assert!(matches!(g.position, Some(GoalPosition::Shapes(ref v)) if v[0].contains(Vec2::new(41.0, 1.0))));
        assert_eq!(g.time_step, Some(Interval { start: 20, end: 40 }));
    }

    #[test]
    fn bad_content_names_the_line_and_the_element() {
        let bad = MINI.replace("<x>50</x><y>2</y>", "<x>inf</x><y>2</y>");
        let e = parse(Path::new("mini.xml"), &bad).unwrap_err().to_string();
        assert!(e.starts_with("mini.xml:4: <x>: a finite number"), "{e}");
        let bad = MINI.replace("2020a", "2026b");
        let e = parse(Path::new("mini.xml"), &bad).unwrap_err().to_string();
        assert!(e.contains("<commonRoad>: commonRoadVersion"), "{e}");
        let bad = MINI.replace("</planningProblem>", "");
        let e = parse(Path::new("mini.xml"), &bad).unwrap_err().to_string();
        assert!(e.starts_with("mini.xml:") && e.contains("not well-formed"), "{e}");
        let bad = MINI.replace("<intervalStart>20", "<intervalStart>60");
        let e = parse(Path::new("mini.xml"), &bad).unwrap_err().to_string();
        assert!(e.contains("<time>: intervalStart <= intervalEnd"), "{e}");
    }
}
