//! ROS map_server maps: the YAML description and its image, with map_server's semantics.
//!
//! For each pixel, `c` is the mean of the colour channels scaled to [0, 255] (any PGM maxval or PNG
//! bit depth); with `negate` it becomes `255 - c`. In `raw` mode the cell is `c` as a byte
//! (255 reads as -1, unknown). Otherwise `occ = (255 - c) / 255`: `occ > occupied_thresh` is 100,
//! `occ < free_thresh` is 0, anything between is -1 in `trinary` mode (and for a pixel that is not
//! fully opaque), and `1 + 98 (occ - free_thresh) / (occupied_thresh - free_thresh)`, truncated,
//! in `scale` mode. The image's top row is the largest y.

use super::{parse_pgm, GrayImage, GridInfo, MapError, OccupancyGrid};
use crate::geom::Vec2;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// How image intensities become occupancy values (map_server's `mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapMode {
    /// Occupied / free / unknown.
    Trinary,
    /// Occupied / free, graded in between.
    Scale,
    /// The byte value as is.
    Raw,
}

/// The keys of a map_server YAML file, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct RosMapMeta {
    /// The image file, resolved against the YAML's folder.
    pub image: PathBuf,
    /// Cell side (m).
    pub resolution: f64,
    /// Pose of the lower-left pixel: x (m), y (m), yaw (rad).
    pub origin: [f64; 3],
    /// Whether white means occupied.
    pub negate: bool,
    /// Occupancy probability above which a cell is occupied, in [0, 1].
    pub occupied_thresh: f64,
    /// Occupancy probability below which a cell is free, in [0, 1].
    pub free_thresh: f64,
    /// Interpretation mode.
    pub mode: MapMode,
}

impl RosMapMeta {
    /// The description used for a bare image: 1 m cells, origin 0, trinary, thresholds 0.65/0.196.
    pub fn image_default(image: &Path) -> Self {
        Self {
            image: image.to_path_buf(),
            resolution: 1.0,
            origin: [0.0; 3],
            negate: false,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode: MapMode::Trinary,
        }
    }
}

#[derive(Deserialize)]
#[serde(untagged)]
enum IntOrBool {
    Int(i64),
    Bool(bool),
}

#[derive(Deserialize)]
struct RawMeta {
    image: Option<String>,
    resolution: Option<f64>,
    origin: Option<Vec<f64>>,
    negate: Option<IntOrBool>,
    occupied_thresh: Option<f64>,
    free_thresh: Option<f64>,
    mode: Option<String>,
}

fn field_err(path: &Path, field: &str, expected: &str, found: impl ToString) -> MapError {
    MapError::Field {
        path: path.to_path_buf(),
        field: field.into(),
        expected: expected.into(),
        found: found.to_string(),
    }
}

fn required<T>(path: &Path, v: Option<T>, field: &str, expected: &str) -> Result<T, MapError> {
    v.ok_or_else(|| field_err(path, field, expected, "nothing (the key is missing)"))
}

/// Parses and validates a map_server YAML document; `path` names it in errors and anchors `image`.
pub fn parse_ros_yaml(path: &Path, text: &str) -> Result<RosMapMeta, MapError> {
    let raw: RawMeta = serde_saphyr::from_str(text).map_err(|e| MapError::Yaml {
        path: path.to_path_buf(),
        msg: e.to_string(),
    })?;
    let image = required(path, raw.image, "image", "the image file name")?;
    let resolution = required(path, raw.resolution, "resolution", "a positive number [m]")?;
    if !(resolution.is_finite() && resolution > 0.0) {
        return Err(field_err(
            path,
            "resolution",
            "a positive finite number [m]",
            resolution,
        ));
    }
    let origin = required(path, raw.origin, "origin", "[x, y, yaw]")?;
    if origin.len() != 3 || origin.iter().any(|v| !v.is_finite()) {
        return Err(field_err(
            path,
            "origin",
            "three finite numbers [x, y, yaw]",
            format!("{origin:?}"),
        ));
    }
    let negate = match required(path, raw.negate, "negate", "0 or 1")? {
        IntOrBool::Int(0) | IntOrBool::Bool(false) => false,
        IntOrBool::Int(1) | IntOrBool::Bool(true) => true,
        IntOrBool::Int(n) => return Err(field_err(path, "negate", "0 or 1", n)),
    };
    let occupied_thresh = required(path, raw.occupied_thresh, "occupied_thresh", "a number in [0, 1]")?;
    let free_thresh = required(path, raw.free_thresh, "free_thresh", "a number in [0, 1]")?;
    for (name, v) in [("occupied_thresh", occupied_thresh), ("free_thresh", free_thresh)] {
        if !(0.0..=1.0).contains(&v) {
            return Err(field_err(path, name, "a number in [0, 1]", v));
        }
    }
    if free_thresh > occupied_thresh {
        return Err(field_err(
            path,
            "free_thresh",
            &format!("at most occupied_thresh ({occupied_thresh})"),
            free_thresh,
        ));
    }
    let mode = match raw.mode.as_deref() {
        None | Some("trinary") => MapMode::Trinary,
        Some("scale") => MapMode::Scale,
        Some("raw") => MapMode::Raw,
        Some(m) => return Err(field_err(path, "mode", "trinary, scale or raw", m)),
    };
    let image_path = Path::new(&image);
    let image = if image_path.is_absolute() {
        image_path.to_path_buf()
    } else {
        path.parent().unwrap_or(Path::new(".")).join(image_path)
    };
    Ok(RosMapMeta {
        image,
        resolution,
        origin: [origin[0], origin[1], origin[2]],
        negate,
        occupied_thresh,
        free_thresh,
        mode,
    })
}

/// Loads a map_server YAML file and its image.
pub fn load_ros_map(path: &Path) -> Result<(OccupancyGrid, RosMapMeta), MapError> {
    let text = crate::fsio::read_text_bounded(path).map_err(|source| MapError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let meta = parse_ros_yaml(path, &text)?;
    let grid = load_image_map(&meta.image, &meta)?;
    Ok((grid, meta))
}

fn read_image(path: &Path) -> Result<GrayImage, MapError> {
    let bytes = crate::fsio::read_bounded(path, crate::limits::Limit::BinaryBytes).map_err(|source| MapError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    decode_image(path, &bytes)
}

/// Decodes a map image held in memory (PGM, PNG or any format the image crate reads), its size
/// checked against [`crate::limits::Limit::MapCells`] from the header before decoding; `path`
/// only names it in errors.
pub fn decode_image(path: &Path, bytes: &[u8]) -> Result<GrayImage, MapError> {
    let img_err = |msg: String| MapError::Image {
        path: path.to_path_buf(),
        msg,
    };
    if bytes.starts_with(b"P2") || bytes.starts_with(b"P5") {
        return parse_pgm(bytes).map_err(|e| img_err(e.to_string()));
    }
    // The header's size is checked before decoding: a small compressed file can decode to
    // gigabytes.
    let reader = || {
        image::ImageReader::new(std::io::Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| img_err(e.to_string()))
    };
    let (w, h) = reader()?.into_dimensions().map_err(|e| img_err(e.to_string()))?;
    let max_cells = crate::limits::Limit::MapCells;
    if (w as u64) * (h as u64) > max_cells.get() {
        return Err(img_err(format!(
            "image size {w}x{h} is above the limit ({})",
            max_cells.hint()
        )));
    }
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(w);
    limits.max_image_height = Some(h);
    limits.max_alloc = Some(max_cells.get().saturating_mul(16));
    let mut decoder = reader()?;
    decoder.limits(limits);
    let img = decoder.decode().map_err(|e| img_err(e.to_string()))?;
    Ok(gray_alpha(&img))
}

/// Intensity (the mean of the channels) and alpha of every pixel, each in [0, 1]. The 8-bit
/// formats maps come in are read pixel by pixel through tables of what the float conversion makes
/// of each value (so both paths give the same grid bit for bit); others go through a float RGBA
/// copy (16 bytes a pixel: 1 GB at the map-cells limit, which the 8-bit path does not need).
fn gray_alpha(img: &image::DynamicImage) -> GrayImage {
    use image::DynamicImage as D;
    let (width, height) = (img.width() as usize, img.height() as usize);
    let n = width * height;
    // Channel value -> what the float path makes of it, from a 256 x 1 image of each value.
    let table = |probe: image::DynamicImage, channel: usize| -> Vec<f64> {
        probe.to_rgba32f().pixels().map(|p| p.0[channel] as f64).collect()
    };
    let ramp: Vec<u8> = (0..=255).collect();
    let luma = || D::ImageLuma8(image::GrayImage::from_raw(256, 1, ramp.clone()).expect("256 pixels"));
    let rgb = || {
        let px: Vec<u8> = ramp.iter().flat_map(|&v| [v, v, v, v]).collect();
        D::ImageRgba8(image::RgbaImage::from_raw(256, 1, px).expect("256 pixels"))
    };
    let (gray, alpha): (Vec<f64>, Vec<f64>) = match img {
        D::ImageLuma8(b) => {
            let l = table(luma(), 0);
            // The float path averages r = g = b = l as (l + l + l) / 3, which is not always l
            // itself; 3 l rounds as l + l + l does (l + l is exact), so 3 l / 3 is that average
            // bit for bit.
            (
                b.pixels().map(|p| 3.0 * l[p.0[0] as usize] / 3.0).collect(),
                vec![1.0; n],
            )
        }
        D::ImageLumaA8(b) => {
            let la = |f: fn(u8) -> [u8; 2]| {
                let px: Vec<u8> = ramp.iter().flat_map(|&v| f(v)).collect();
                D::ImageLumaA8(image::GrayAlphaImage::from_raw(256, 1, px).expect("256 pixels"))
            };
            let (l, a) = (table(la(|v| [v, 255]), 0), table(la(|v| [0, v]), 3));
            b.pixels()
                .map(|p| (3.0 * l[p.0[0] as usize] / 3.0, a[p.0[1] as usize]))
                .unzip()
        }
        D::ImageRgb8(b) => {
            let c = table(rgb(), 0);
            let g = |p: &image::Rgb<u8>| (c[p.0[0] as usize] + c[p.0[1] as usize] + c[p.0[2] as usize]) / 3.0;
            (b.pixels().map(g).collect(), vec![1.0; n])
        }
        D::ImageRgba8(b) => {
            let (c, a) = (table(rgb(), 0), table(rgb(), 3));
            b.pixels()
                .map(|p| {
                    let g = (c[p.0[0] as usize] + c[p.0[1] as usize] + c[p.0[2] as usize]) / 3.0;
                    (g, a[p.0[3] as usize])
                })
                .unzip()
        }
        _ => gray_alpha_float(img),
    };
    GrayImage {
        width,
        height,
        gray,
        alpha,
    }
}

/// [`gray_alpha`]'s channels through a float RGBA copy of `img` (any format).
fn gray_alpha_float(img: &image::DynamicImage) -> (Vec<f64>, Vec<f64>) {
    let has_alpha = img.color().has_alpha();
    img.to_rgba32f()
        .pixels()
        .map(|p| {
            let [r, g, b, a] = p.0;
            (
                (r as f64 + g as f64 + b as f64) / 3.0,
                if has_alpha { a as f64 } else { 1.0 },
            )
        })
        .unzip()
}

/// Reads the image named by `meta` and converts it with map_server's rules.
pub fn load_image_map(path: &Path, meta: &RosMapMeta) -> Result<OccupancyGrid, MapError> {
    let img = read_image(path)?;
    Ok(image_to_grid(&img, meta))
}

/// Converts a decoded image to an occupancy grid with map_server's rules (see the module doc).
pub fn image_to_grid(img: &GrayImage, meta: &RosMapMeta) -> OccupancyGrid {
    let (w, h) = (img.width, img.height);
    let mut data = vec![0i8; w * h];
    for j in 0..h {
        let row = h - 1 - j;
        for i in 0..w {
            let k = j * w + i;
            let mut c = img.gray[k] * 255.0;
            if meta.negate {
                c = 255.0 - c;
            }
            let value: i8 = if meta.mode == MapMode::Raw {
                c.round().clamp(0.0, 255.0) as u8 as i8
            } else {
                let occ = (255.0 - c) / 255.0;
                if occ > meta.occupied_thresh {
                    100
                } else if occ < meta.free_thresh {
                    0
                } else if meta.mode == MapMode::Trinary || img.alpha[k] < 1.0 {
                    -1
                } else {
                    let ratio = (occ - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
                    (1.0 + 98.0 * ratio) as i8
                }
            };
            data[row * w + i] = value;
        }
    }
    OccupancyGrid {
        info: GridInfo {
            width: w,
            height: h,
            resolution: meta.resolution,
            origin: Vec2::new(meta.origin[0], meta.origin[1]),
            origin_yaw: meta.origin[2],
        },
        data,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eight_bit_images_read_pixel_by_pixel_give_the_float_conversion_bit_for_bit() {
        let v: Vec<u8> = (0..=255u8).collect();
        let shuffled: Vec<u8> = v.iter().map(|&x| x.wrapping_mul(97).wrapping_add(31)).collect();
        let rgb: Vec<u8> = (0..256).flat_map(|i| [v[i], shuffled[i], v[255 - i]]).collect();
        let rgba: Vec<u8> = (0..256)
            .flat_map(|i| [v[i], shuffled[i], v[255 - i], shuffled[255 - i]])
            .collect();
        let la: Vec<u8> = (0..256).flat_map(|i| [v[i], shuffled[i]]).collect();
        let images = [
            image::DynamicImage::ImageLuma8(image::GrayImage::from_raw(16, 16, v.clone()).unwrap()),
            image::DynamicImage::ImageLumaA8(image::GrayAlphaImage::from_raw(16, 16, la).unwrap()),
            image::DynamicImage::ImageRgb8(image::RgbImage::from_raw(16, 16, rgb).unwrap()),
            image::DynamicImage::ImageRgba8(image::RgbaImage::from_raw(16, 16, rgba).unwrap()),
        ];
        for img in &images {
            let fast = gray_alpha(img);
            let (gray, alpha) = gray_alpha_float(img);
            assert_eq!((fast.width, fast.height), (16, 16));
            let bad = fast
                .gray
                .iter()
                .zip(&gray)
                .position(|(a, b)| a.to_bits() != b.to_bits());
            assert!(
                bad.is_none(),
                "{:?} at {bad:?}: {:?} vs {:?}",
                img.color(),
                bad.map(|k| fast.gray[k]),
                bad.map(|k| gray[k])
            );
            assert!(
                fast.alpha.iter().zip(&alpha).all(|(a, b)| a.to_bits() == b.to_bits()),
                "{:?}",
                img.color()
            );
        }
    }
}
