//! The ROS 2 messages the node speaks, defined once with their ROS 2 names and field order
//! (common_interfaces, Jazzy; costmap_converter_msgs). Serialised as CDR by the field order
//! here, so the order is the wire format: never reorder a field.

use serde::de::{SeqAccess, Visitor};
use serde::ser::SerializeTuple;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A ROS 2 message type: its package and name (`geometry_msgs`, `Twist`).
pub trait RosMessage {
    /// The package, e.g. `geometry_msgs`.
    const PACKAGE: &'static str;
    /// The type's name, e.g. `Twist`.
    const NAME: &'static str;
}

macro_rules! ros_message {
    ($t:ty, $pkg:literal, $name:literal) => {
        impl RosMessage for $t {
            const PACKAGE: &'static str = $pkg;
            const NAME: &'static str = $name;
        }
    };
}

/// builtin_interfaces/Time: seconds and nanoseconds since the epoch of the clock.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, below 1e9.
    pub nanosec: u32,
}

impl Time {
    /// The time `s` (s) since the clock's epoch.
    pub fn from_secs(s: f64) -> Self {
        let s = if s.is_finite() { s.max(0.0) } else { 0.0 };
        let sec = s.floor();
        let nanosec = (((s - sec) * 1e9).round() as u32).min(999_999_999);
        Self {
            sec: sec.min(i32::MAX as f64) as i32,
            nanosec,
        }
    }

    /// In seconds.
    pub fn secs(&self) -> f64 {
        f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
    }
}

/// builtin_interfaces/Duration.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Duration {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, below 1e9.
    pub nanosec: u32,
}

/// std_msgs/Header.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Header {
    /// Acquisition time.
    pub stamp: Time,
    /// Frame the data is in.
    pub frame_id: String,
}

/// std_msgs/String.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StringMsg {
    /// The text.
    pub data: String,
}
ros_message!(StringMsg, "std_msgs", "String");

/// std_msgs/ColorRGBA (0..1 each).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ColorRgba {
    /// Red.
    pub r: f32,
    /// Green.
    pub g: f32,
    /// Blue.
    pub b: f32,
    /// Opacity.
    pub a: f32,
}

/// geometry_msgs/Vector3.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// geometry_msgs/Point (m).
pub type Point = Vector3;

/// geometry_msgs/Point32 (m).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Point32 {
    /// x.
    pub x: f32,
    /// y.
    pub y: f32,
    /// z.
    pub z: f32,
}

/// geometry_msgs/Quaternion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Self {
        Self::from_yaw(0.0)
    }
}

impl Quaternion {
    /// A rotation by `yaw` (rad) about z.
    pub fn from_yaw(yaw: f64) -> Self {
        let (s, c) = (0.5 * yaw).sin_cos();
        Self {
            x: 0.0,
            y: 0.0,
            z: s,
            w: c,
        }
    }

    /// The rotation's yaw about z (rad), or None when the quaternion is not finite or is zero.
    pub fn yaw(&self) -> Option<f64> {
        let Self { x, y, z, w } = *self;
        let n = x * x + y * y + z * z + w * w;
        if !(n.is_finite() && n > 1e-12) {
            return None;
        }
        Some((2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z)))
    }
}

/// geometry_msgs/Pose.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Position (m).
    pub position: Point,
    /// Orientation.
    pub orientation: Quaternion,
}

/// geometry_msgs/PoseStamped.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Stamp and frame.
    pub header: Header,
    /// The pose.
    pub pose: Pose,
}
ros_message!(PoseStamped, "geometry_msgs", "PoseStamped");

/// nav2_msgs/SpeedLimit: a speed limit in percent of the robot's top speed or in m/s; 0 lifts it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SpeedLimit {
    /// Stamp and frame.
    pub header: Header,
    /// Whether `speed_limit` is a percentage of the top speed (else m/s).
    pub percentage: bool,
    /// The limit: percent or m/s; 0.0 means no limit.
    pub speed_limit: f64,
}
ros_message!(SpeedLimit, "nav2_msgs", "SpeedLimit");

/// geometry_msgs/Twist: linear (m/s) and angular (rad/s) velocity.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Twist {
    /// Linear velocity (m/s).
    pub linear: Vector3,
    /// Angular velocity (rad/s).
    pub angular: Vector3,
}
ros_message!(Twist, "geometry_msgs", "Twist");

/// geometry_msgs/TwistStamped.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TwistStamped {
    /// Stamp and frame.
    pub header: Header,
    /// The twist.
    pub twist: Twist,
}
ros_message!(TwistStamped, "geometry_msgs", "TwistStamped");

/// A row-major 6x6 covariance (`float64[36]`: a fixed array, no length on the wire).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Covariance(pub [f64; 36]);

impl Default for Covariance {
    fn default() -> Self {
        Self([0.0; 36])
    }
}

impl Serialize for Covariance {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut t = s.serialize_tuple(36)?;
        for v in &self.0 {
            t.serialize_element(v)?;
        }
        t.end()
    }
}

impl<'de> Deserialize<'de> for Covariance {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Covariance;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("36 float64")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Covariance, A::Error> {
                let mut c = [0.0; 36];
                for (i, v) in c.iter_mut().enumerate() {
                    *v = seq
                        .next_element()?
                        .ok_or_else(|| serde::de::Error::invalid_length(i, &self))?;
                }
                Ok(Covariance(c))
            }
        }
        d.deserialize_tuple(36, V)
    }
}

/// geometry_msgs/PoseWithCovariance.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    /// The pose.
    pub pose: Pose,
    /// Its covariance.
    pub covariance: Covariance,
}

/// geometry_msgs/TwistWithCovariance.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    /// The twist.
    pub twist: Twist,
    /// Its covariance.
    pub covariance: Covariance,
}

/// nav_msgs/Odometry: pose in `header.frame_id` (odom), twist in `child_frame_id` (base_link).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Odometry {
    /// Stamp and the pose's frame.
    pub header: Header,
    /// The twist's frame.
    pub child_frame_id: String,
    /// Pose (m, quaternion).
    pub pose: PoseWithCovariance,
    /// Twist (m/s, rad/s).
    pub twist: TwistWithCovariance,
}
ros_message!(Odometry, "nav_msgs", "Odometry");

/// nav_msgs/MapMetaData.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MapMetaData {
    /// When the map was loaded.
    pub map_load_time: Time,
    /// Cell side (m).
    pub resolution: f32,
    /// Cells along x.
    pub width: u32,
    /// Cells along y.
    pub height: u32,
    /// Pose of cell (0, 0)'s lower-left corner.
    pub origin: Pose,
}

/// nav_msgs/OccupancyGrid: row-major, row 0 at the origin; -1 unknown, 0..100 occupancy.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct OccupancyGrid {
    /// Stamp and frame.
    pub header: Header,
    /// Geometry.
    pub info: MapMetaData,
    /// Cells.
    pub data: Vec<i8>,
}
ros_message!(OccupancyGrid, "nav_msgs", "OccupancyGrid");

/// nav_msgs/Path.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Path {
    /// Stamp and frame.
    pub header: Header,
    /// The poses.
    pub poses: Vec<PoseStamped>,
}
ros_message!(Path, "nav_msgs", "Path");

/// sensor_msgs/LaserScan (angles rad, ranges m).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LaserScan {
    /// Stamp and the laser's frame.
    pub header: Header,
    /// First ray's angle (rad).
    pub angle_min: f32,
    /// Last ray's angle (rad).
    pub angle_max: f32,
    /// Between rays (rad).
    pub angle_increment: f32,
    /// Between measurements (s).
    pub time_increment: f32,
    /// Between scans (s).
    pub scan_time: f32,
    /// Shortest valid range (m).
    pub range_min: f32,
    /// Longest valid range (m).
    pub range_max: f32,
    /// Ranges (m).
    pub ranges: Vec<f32>,
    /// Intensities (device units).
    pub intensities: Vec<f32>,
}
ros_message!(LaserScan, "sensor_msgs", "LaserScan");

/// sensor_msgs/CompressedImage (a Marker's texture; always empty here).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CompressedImage {
    /// Stamp and frame.
    pub header: Header,
    /// Format.
    pub format: String,
    /// Bytes.
    pub data: Vec<u8>,
}

/// visualization_msgs/UVCoordinate.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct UvCoordinate {
    /// u.
    pub u: f32,
    /// v.
    pub v: f32,
}

/// visualization_msgs/MeshFile.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MeshFile {
    /// File name.
    pub filename: String,
    /// Bytes.
    pub data: Vec<u8>,
}

/// visualization_msgs/Marker (Jazzy).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Marker {
    /// Stamp and frame.
    pub header: Header,
    /// Namespace.
    pub ns: String,
    /// Id within the namespace.
    pub id: i32,
    /// Type (LINE_STRIP = 4, SPHERE_LIST = 7, CYLINDER = 3, ...).
    pub r#type: i32,
    /// ADD = 0, DELETE = 2, DELETEALL = 3.
    pub action: i32,
    /// Pose.
    pub pose: Pose,
    /// Scale (m).
    pub scale: Vector3,
    /// Colour.
    pub color: ColorRgba,
    /// How long it stays (0: until replaced).
    pub lifetime: Duration,
    /// Re-transformed every frame.
    pub frame_locked: bool,
    /// Points (m).
    pub points: Vec<Point>,
    /// Per-point colours.
    pub colors: Vec<ColorRgba>,
    /// Texture resource.
    pub texture_resource: String,
    /// Texture.
    pub texture: CompressedImage,
    /// Texture coordinates.
    pub uv_coordinates: Vec<UvCoordinate>,
    /// Text.
    pub text: String,
    /// Mesh resource.
    pub mesh_resource: String,
    /// Mesh file.
    pub mesh_file: MeshFile,
    /// Use the mesh's materials.
    pub mesh_use_embedded_materials: bool,
}

impl Marker {
    /// LINE_STRIP.
    pub const LINE_STRIP: i32 = 4;
    /// SPHERE_LIST.
    pub const SPHERE_LIST: i32 = 7;
    /// CYLINDER.
    pub const CYLINDER: i32 = 3;
    /// DELETEALL.
    pub const DELETEALL: i32 = 3;
}

/// visualization_msgs/MarkerArray.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MarkerArray {
    /// The markers.
    pub markers: Vec<Marker>,
}
ros_message!(MarkerArray, "visualization_msgs", "MarkerArray");

/// geometry_msgs/Polygon.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Polygon {
    /// Vertices (m).
    pub points: Vec<Point32>,
}

/// costmap_converter_msgs/ObstacleMsg: one point (radius > 0: a circle), a line (two points) or
/// a polygon, with its velocity in `velocities.twist.linear` (m/s).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ObstacleMsg {
    /// Stamp and frame.
    pub header: Header,
    /// Outline (m).
    pub polygon: Polygon,
    /// Radius of a point obstacle (m).
    pub radius: f64,
    /// Id (tracks keep it).
    pub id: i64,
    /// Orientation.
    pub orientation: Quaternion,
    /// Velocity (m/s, rad/s).
    pub velocities: TwistWithCovariance,
}

/// costmap_converter_msgs/ObstacleArrayMsg.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ObstacleArrayMsg {
    /// Stamp and frame.
    pub header: Header,
    /// The obstacles.
    pub obstacles: Vec<ObstacleMsg>,
}
ros_message!(ObstacleArrayMsg, "costmap_converter_msgs", "ObstacleArrayMsg");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_yaw_round_trips_and_rejects_zero() {
        for yaw in [-3.0, -1.0, 0.0, 0.5, 3.1] {
            let q = Quaternion::from_yaw(yaw);
            assert!((q.yaw().unwrap() - yaw).abs() < 1e-12);
        }
        assert!(Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 0.0
        }
        .yaw()
        .is_none());
        assert!(Quaternion {
            x: f64::NAN,
            y: 0.0,
            z: 0.0,
            w: 1.0
        }
        .yaw()
        .is_none());
    }

    #[test]
    fn time_splits_seconds() {
        let t = Time::from_secs(12.25);
        assert_eq!((t.sec, t.nanosec), (12, 250_000_000));
        assert_eq!(Time::from_secs(f64::NAN), Time::default());
        assert!((t.secs() - 12.25).abs() < 1e-12);
    }
}
