//! The node's parameters, read from ROS parameter YAML files in either layout a user already has:
//! Nav2's (`controller_server: ros__parameters:` with the teb plugin's namespace named in
//! `controller_plugins`, `planner_server:` likewise for the global planner, `navband_ros2:` for
//! this node) or teb_local_planner's ROS 1 file (`TebLocalPlannerROS:` or the teb names at the top
//! level). Files apply in order, later over earlier. A teb or navband name misspelt is an error
//! naming the closest one; keys of other Nav2 servers are reported as not used.

use navband::global::GlobalPlannerParams;
use navband::map::CostmapParams;
use navband::nav::NavParams;
use navband::teb::TebParams;
use navband::track::scan::ScanParams;
use navband::vehicle::Footprint;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

/// Where the node takes its obstacles from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ObstacleSource {
    /// costmap_converter_msgs/ObstacleArrayMsg with velocities on `obstacles_topic`.
    #[default]
    Obstacles,
    /// sensor_msgs/LaserScan on `scan_topic`, through navband's extraction and tracker.
    Scan,
    /// A local costmap (nav_msgs/OccupancyGrid) on `costmap_topic`, through the same.
    Costmap,
    /// None: the map's walls only.
    None,
}

/// The node's own parameters (`navband_ros2: ros__parameters:`). Units: s, m, rad, Hz.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NodeParams {
    /// Control rate: a /cmd_vel every 1/controller_frequency (Hz) (Nav2's name).
    pub controller_frequency: f64,
    /// Odometry in (nav_msgs/Odometry) (Nav2's name).
    pub odom_topic: String,
    /// The map (nav_msgs/OccupancyGrid, transient-local as map_server publishes it); empty: no
    /// map, the robot plans among the obstacles only.
    pub map_topic: String,
    /// Goals (geometry_msgs/PoseStamped), as rviz's "2D Goal Pose" sends them.
    pub goal_topic: String,
    /// Speed limits in (nav2_msgs/SpeedLimit, as Nav2's speed filter publishes them; Nav2's
    /// name); empty: none.
    pub speed_limit_topic: String,
    /// Velocity commands out.
    pub cmd_vel_topic: String,
    /// Publish geometry_msgs/TwistStamped rather than Twist on cmd_vel_topic (Nav2's name).
    pub enable_stamped_cmd_vel: bool,
    /// Where obstacles come from.
    pub obstacle_source: ObstacleSource,
    /// Obstacles with velocities in (costmap_converter_msgs/ObstacleArrayMsg).
    pub obstacles_topic: String,
    /// Laser scans in (sensor_msgs/LaserScan).
    pub scan_topic: String,
    /// A local costmap in (nav_msgs/OccupancyGrid).
    pub costmap_topic: String,
    /// The global path out (nav_msgs/Path).
    pub plan_topic: String,
    /// The selected band out (nav_msgs/Path, each pose stamped with its time on the band).
    pub local_plan_topic: String,
    /// Every candidate band out (visualization_msgs/MarkerArray).
    pub candidates_topic: String,
    /// Obstacles as the planner predicts them out (visualization_msgs/MarkerArray).
    pub predicted_obstacles_topic: String,
    /// The navigator's mode and reasons out (std_msgs/String, one JSON object).
    pub status_topic: String,
    /// Odometry older than this stops the robot (s).
    pub odom_timeout: f64,
    /// Obstacles (or scans, or the local costmap) older than this stop the robot (s).
    pub obstacles_timeout: f64,
    /// The frame of the map and of every output (costmap_2d's name).
    pub global_frame: String,
    /// The odometry frame.
    pub odom_frame: String,
    /// The robot's frame (costmap_2d's name).
    pub robot_base_frame: String,
    /// The static transform map -> odom: x (m), y (m), yaw (rad).
    pub map_to_odom: [f64; 3],
    /// The static transform base -> laser: x (m), y (m), yaw (rad).
    pub base_to_laser: [f64; 3],
    /// The navigator's settings (navband's names).
    pub navigator: NavParams,
    /// How /map becomes walls (costmap_2d's names).
    pub costmap: CostmapParams,
    /// Scan perception.
    pub scan: ScanParams,
}

impl Default for NodeParams {
    fn default() -> Self {
        Self {
            controller_frequency: 20.0,
            odom_topic: "/odom".into(),
            map_topic: "/map".into(),
            goal_topic: "/goal_pose".into(),
            speed_limit_topic: "/speed_limit".into(),
            cmd_vel_topic: "/cmd_vel".into(),
            enable_stamped_cmd_vel: false,
            obstacle_source: ObstacleSource::Obstacles,
            obstacles_topic: "/obstacles".into(),
            scan_topic: "/scan".into(),
            costmap_topic: "/local_costmap/costmap".into(),
            plan_topic: "/plan".into(),
            local_plan_topic: "/local_plan".into(),
            candidates_topic: "/navband/candidates".into(),
            predicted_obstacles_topic: "/navband/predicted_obstacles".into(),
            status_topic: "/navband/status".into(),
            odom_timeout: 0.5,
            obstacles_timeout: 1.0,
            global_frame: "map".into(),
            odom_frame: "odom".into(),
            robot_base_frame: "base_link".into(),
            map_to_odom: [0.0; 3],
            base_to_laser: [0.0; 3],
            navigator: NavParams::default(),
            costmap: CostmapParams::default(),
            scan: ScanParams::default(),
        }
    }
}

/// Everything the node is configured with.
#[derive(Debug, Clone)]
pub struct Config {
    /// The node's own.
    pub node: NodeParams,
    /// teb's.
    pub teb: TebParams,
    /// The footprint (teb's footprint_model; a point without one).
    pub footprint: Footprint,
    /// Keys read and not used, with the file they came from (`file: key`).
    pub not_used: Vec<String>,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            node: NodeParams::default(),
            teb: TebParams::default(),
            footprint: Footprint::Point,
            not_used: Vec::new(),
        }
    }
}

/// A parameter file that cannot be used: the file, the key and what was expected.
#[derive(Debug, thiserror::Error)]
pub enum ParamError {
    /// Unreadable or malformed YAML.
    #[error("{file}: {msg}")]
    Yaml {
        /// The file.
        file: String,
        /// What is wrong.
        msg: String,
    },
    /// A teb parameter problem.
    #[error(transparent)]
    Teb(#[from] navband::teb::TebParamError),
    /// A node parameter problem.
    #[error("{file}: parameter `{key}`: {msg}")]
    Node {
        /// The file.
        file: String,
        /// The key (dotted for nested ones).
        key: String,
        /// What was expected.
        msg: String,
    },
}

/// The section's `ros__parameters`, or the section itself when it has none.
fn ros_parameters(v: &Value) -> Option<&Map<String, Value>> {
    let inner = v.get("ros__parameters").unwrap_or(v);
    inner.as_object()
}

/// The names of the plugin namespaces a Nav2 server lists (`controller_plugins: [FollowPath]`),
/// or the Nav2 default name.
fn plugin_names(server: &Map<String, Value>, list_key: &str, default: &str) -> Vec<String> {
    match server.get(list_key).and_then(Value::as_array) {
        Some(a) => a.iter().filter_map(|v| v.as_str().map(str::to_string)).collect(),
        None => vec![default.to_string()],
    }
}

impl Config {
    /// Applies one parameter file's `text` (named `file` in errors) over `self`.
    pub fn apply_yaml(&mut self, file: &str, text: &str) -> Result<(), ParamError> {
        let doc: Value = serde_saphyr::from_str(text).map_err(|e| ParamError::Yaml {
            file: file.into(),
            msg: e.to_string(),
        })?;
        let Some(top) = doc.as_object() else {
            return Err(ParamError::Yaml {
                file: file.into(),
                msg: "expected a mapping of sections or parameter names to values".into(),
            });
        };
        let nav2 = ["controller_server", "planner_server", "navband_ros2"]
            .iter()
            .any(|k| top.contains_key(*k));
        if !nav2 {
            // teb's ROS 1 layout.
            let map = TebParams::yaml_entries(file, text)?;
            return self.apply_teb(file, map, "");
        }
        for (section, v) in top {
            let Some(params) = ros_parameters(v) else {
                self.not_used.push(format!("{file}: {section}"));
                continue;
            };
            match section.as_str() {
                "controller_server" => self.apply_controller_server(file, params)?,
                "planner_server" => self.apply_planner_server(file, params)?,
                "navband_ros2" => self.apply_node(file, params, "navband_ros2.ros__parameters.")?,
                other => self.not_used.push(format!("{file}: {other}")),
            }
        }
        Ok(())
    }

    /// teb's flat names (and its footprint_model) over the planner and the footprint.
    fn apply_teb(&mut self, file: &str, map: Map<String, Value>, prefix: &str) -> Result<(), ParamError> {
        let mut map = map;
        // Nav2 names the plugin's class beside its parameters.
        map.remove("plugin");
        if let Some(fp) = TebParams::footprint_model(file, &map)? {
            self.footprint = fp;
        }
        let ignored = self.teb.merge_map(file, map)?;
        self.not_used.extend(
            ignored
                .into_iter()
                .map(|k| format!("{file}: {prefix}{k} (teb name navband does not use)")),
        );
        Ok(())
    }

    fn apply_controller_server(&mut self, file: &str, server: &Map<String, Value>) -> Result<(), ParamError> {
        let plugins = plugin_names(server, "controller_plugins", "FollowPath");
        for (k, v) in server {
            let key = format!("controller_server.ros__parameters.{k}");
            match k.as_str() {
                "controller_frequency" | "odom_topic" | "enable_stamped_cmd_vel" => {
                    let mut one = Map::new();
                    one.insert(k.clone(), v.clone());
                    self.apply_node(file, &one, "controller_server.ros__parameters.")?;
                }
                _ if plugins.first() == Some(k) => {
                    let Some(map) = v.as_object() else {
                        return Err(ParamError::Node {
                            file: file.into(),
                            key,
                            msg: "expected the teb plugin's parameters as a mapping".into(),
                        });
                    };
                    self.apply_teb(file, map.clone(), &format!("{key}."))?;
                }
                _ => self.not_used.push(format!("{file}: {key}")),
            }
        }
        Ok(())
    }

    fn apply_planner_server(&mut self, file: &str, server: &Map<String, Value>) -> Result<(), ParamError> {
        let plugins = plugin_names(server, "planner_plugins", "GridBased");
        for (k, v) in server {
            let key = format!("planner_server.ros__parameters.{k}");
            let Some(map) = v.as_object().filter(|_| plugins.first() == Some(k)) else {
                self.not_used.push(format!("{file}: {key}"));
                continue;
            };
            let mut map = map.clone();
            map.remove("plugin");
            // The global planner's names over the current ones; unknown names are errors.
            let mut merged = serde_json::to_value(&self.node.navigator.global).unwrap_or(Value::Null);
            if let Some(o) = merged.as_object_mut() {
                o.extend(map);
            }
            let g: GlobalPlannerParams = serde_json::from_value(merged).map_err(|e| ParamError::Node {
                file: file.into(),
                key: key.clone(),
                msg: format!("{e} (global_planner's names)"),
            })?;
            g.validate().map_err(|e| ParamError::Node {
                file: file.into(),
                key: key.clone(),
                msg: e.to_string(),
            })?;
            self.node.navigator.global = g;
        }
        Ok(())
    }

    /// Node names over the node's parameters; `prefix` is the key's path in the file.
    fn apply_node(&mut self, file: &str, params: &Map<String, Value>, prefix: &str) -> Result<(), ParamError> {
        let mut merged = serde_json::to_value(&self.node).unwrap_or(Value::Null);
        for (k, v) in params {
            let Some(slot) = merged.get_mut(k.as_str()) else {
                let known: Vec<String> = merged
                    .as_object()
                    .map(|o| o.keys().cloned().collect())
                    .unwrap_or_default();
                let hint = navband::teb::ros_names::suggestion(k, known.iter().map(String::as_str))
                    .map(|h| format!(" (did you mean `{h}`?)"))
                    .unwrap_or_default();
                return Err(ParamError::Node {
                    file: file.into(),
                    key: format!("{prefix}{k}"),
                    msg: format!("not a navband_ros2 parameter{hint}"),
                });
            };
            match (slot.as_object_mut(), v.as_object()) {
                // Nested groups (navigator, costmap, scan) take a subset of their names.
                (Some(inner), Some(given)) => inner.extend(given.clone()),
                _ => *slot = v.clone(),
            }
        }
        let node: NodeParams = serde_json::from_value(merged).map_err(|e| ParamError::Node {
            file: file.into(),
            key: format!("{prefix}{}", first_key(params)),
            msg: e.to_string(),
        })?;
        node.check().map_err(|(key, msg)| ParamError::Node {
            file: file.into(),
            key: format!("{prefix}{key}"),
            msg,
        })?;
        self.node = node;
        Ok(())
    }

    /// Checks the whole configuration: teb's parameters against their domains and the node's.
    pub fn check(&self) -> Result<(), ParamError> {
        self.teb.validate("parameters")?;
        self.node.check().map_err(|(key, msg)| ParamError::Node {
            file: "parameters".into(),
            key: key.into(),
            msg,
        })
    }
}

fn first_key(m: &Map<String, Value>) -> String {
    if m.len() == 1 {
        m.keys().next().cloned().unwrap_or_default()
    } else {
        String::new()
    }
}

impl NodeParams {
    /// The first value outside its domain: (key, expected).
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if !(pos(self.controller_frequency) && self.controller_frequency <= 1000.0) {
            return Err((
                "controller_frequency",
                format!("above 0 and at most 1000 Hz, found {}", self.controller_frequency),
            ));
        }
        if !pos(self.odom_timeout) {
            return Err((
                "odom_timeout",
                format!("a finite time above 0 s, found {}", self.odom_timeout),
            ));
        }
        if !pos(self.obstacles_timeout) {
            return Err((
                "obstacles_timeout",
                format!("a finite time above 0 s, found {}", self.obstacles_timeout),
            ));
        }
        for (key, t) in [("map_to_odom", self.map_to_odom), ("base_to_laser", self.base_to_laser)] {
            if !t.iter().all(|v| v.is_finite()) {
                return Err((key, format!("[x (m), y (m), yaw (rad)], all finite, found {t:?}")));
            }
        }
        for (key, topic) in [
            ("odom_topic", &self.odom_topic),
            ("map_topic", &self.map_topic),
            ("goal_topic", &self.goal_topic),
            ("speed_limit_topic", &self.speed_limit_topic),
            ("cmd_vel_topic", &self.cmd_vel_topic),
            ("obstacles_topic", &self.obstacles_topic),
            ("scan_topic", &self.scan_topic),
            ("costmap_topic", &self.costmap_topic),
            ("plan_topic", &self.plan_topic),
            ("local_plan_topic", &self.local_plan_topic),
            ("candidates_topic", &self.candidates_topic),
            ("predicted_obstacles_topic", &self.predicted_obstacles_topic),
            ("status_topic", &self.status_topic),
        ] {
            // The map and the local costmap may be switched off with an empty name.
            let optional = matches!(key, "map_topic" | "costmap_topic" | "speed_limit_topic") && topic.is_empty();
            if !optional && crate::node::topic_name(topic).is_none() {
                return Err((
                    key,
                    format!("a ROS 2 topic name (letters, digits, _ and /), found `{topic}`"),
                ));
            }
        }
        self.navigator.validate().map_err(|e| ("navigator", e))?;
        if let Some((k, e)) = self.scan.invalid() {
            return Err(("scan", format!("{k}: expected {e}")));
        }
        self.costmap
            .validate(std::path::Path::new("costmap"))
            .map_err(|e| ("costmap", e.to_string()))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod shipped {
    use super::*;

    #[test]
    fn the_shipped_nav2_example_loads_as_documented() {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("config/nav2_params.yaml");
        let text = std::fs::read_to_string(&p).unwrap();
        let mut c = Config::default();
        c.apply_yaml("nav2_params.yaml", &text).unwrap();
        c.check().unwrap();
        assert_eq!(c.node.obstacle_source, ObstacleSource::Scan);
        assert_eq!(c.footprint, Footprint::Circular { radius: 0.22 });
        assert_eq!(c.teb.robot.max_vel_x, 0.26);
        assert_eq!(c.node.base_to_laser, [-0.064, 0.0, 0.0]);
        assert!(!c.node.navigator.global.use_dijkstra);
    }
}
