//! Rasters of costmaps and potential fields for inspection, as PGM or PNG bytes.

use super::{cost, Costmap};

/// An 8-bit RGB raster, top row first.
#[derive(Debug, Clone, PartialEq)]
pub struct Rgb {
    /// Pixels along x.
    pub width: usize,
    /// Pixels along y.
    pub height: usize,
    /// `3 * width * height` bytes.
    pub data: Vec<u8>,
}

/// The costmap as a binary PGM (P5): each cell's cost byte, top row first.
pub fn costmap_pgm(cm: &Costmap) -> Vec<u8> {
    let (w, h) = (cm.info.width, cm.info.height);
    let mut out = format!(
        "P5\n# navband costmap, resolution {} m\n{w} {h}\n255\n",
        cm.info.resolution
    )
    .into_bytes();
    for row in (0..h).rev() {
        out.extend_from_slice(&cm.cost[row * w..(row + 1) * w]);
    }
    out
}

/// Display colour of a cost: white free, blue-grey inflation, dark for inscribed and lethal,
/// mid-grey for unknown.
pub fn cost_color(c: u8) -> [u8; 3] {
    match c {
        cost::NO_INFORMATION => [150, 150, 160],
        cost::LETHAL => [20, 20, 20],
        cost::INSCRIBED => [80, 80, 100],
        c => {
            let t = c as f64 / 252.0;
            let l = |a: f64, b: f64| (a + (b - a) * t) as u8;
            [l(255.0, 140.0), l(255.0, 160.0), l(255.0, 200.0)]
        }
    }
}

/// The costmap in display colours.
pub fn costmap_rgb(cm: &Costmap) -> Rgb {
    let (w, h) = (cm.info.width, cm.info.height);
    let mut data = Vec::with_capacity(3 * w * h);
    for row in (0..h).rev() {
        for &c in &cm.cost[row * w..(row + 1) * w] {
            data.extend_from_slice(&cost_color(c));
        }
    }
    Rgb {
        width: w,
        height: h,
        data,
    }
}

/// A heat-map colour (dark blue, cyan, yellow, red) for `t` in [0, 1].
pub fn heat(t: f64) -> [u8; 3] {
    let stops: [(f64, [f64; 3]); 4] = [
        (0.0, [40.0, 30.0, 140.0]),
        (0.35, [30.0, 170.0, 200.0]),
        (0.7, [250.0, 220.0, 60.0]),
        (1.0, [210.0, 40.0, 30.0]),
    ];
    let t = t.clamp(0.0, 1.0);
    for w in stops.windows(2) {
        let ((t0, c0), (t1, c1)) = (w[0], w[1]);
        if t <= t1 {
            let f = (t - t0) / (t1 - t0);
            return [0, 1, 2].map(|k| (c0[k] + (c1[k] - c0[k]) * f) as u8);
        }
    }
    [210, 40, 30]
}

/// The costmap with the potential of every reached cell (`< pot_high`) drawn as a heat map,
/// blended 70/30 over the cost colour.
pub fn potential_rgb(cm: &Costmap, potential: &[f32], pot_high: f32) -> Rgb {
    let mut img = costmap_rgb(cm);
    let max = potential
        .iter()
        .copied()
        .filter(|&p| p < pot_high)
        .fold(0.0f32, f32::max)
        .max(1e-6);
    let (w, h) = (cm.info.width, cm.info.height);
    for row in 0..h {
        for x in 0..w {
            let p = potential[row * w + x];
            if p < pot_high {
                let k = 3 * ((h - 1 - row) * w + x);
                let c = heat((p / max) as f64);
                for (d, &cj) in img.data[k..k + 3].iter_mut().zip(&c) {
                    *d = (0.7 * cj as f64 + 0.3 * *d as f64) as u8;
                }
            }
        }
    }
    img
}

/// Encodes a raster as PNG bytes.
pub fn png(img: &Rgb) -> Vec<u8> {
    let mut out = Vec::new();
    let enc = image::codecs::png::PngEncoder::new(&mut out);
    // Writing into a Vec cannot fail for a raster whose size matches its data.
    if let Err(e) = image::ImageEncoder::write_image(
        enc,
        &img.data,
        img.width as u32,
        img.height as u32,
        image::ExtendedColorType::Rgb8,
    ) {
        debug_assert!(false, "PNG encoding failed: {e}");
    }
    out
}
