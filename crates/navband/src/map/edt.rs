//! Exact Euclidean distance transform (Felzenszwalb and Huttenlocher, 2012): two passes of the
//! 1-D lower-envelope-of-parabolas transform, O(cells).

/// Squared Euclidean distance (cells²) from each cell centre to the nearest source cell centre;
/// `f64::INFINITY` everywhere when there is no source. `sources` is row-major `width` x `height`.
pub fn squared_edt(width: usize, height: usize, sources: &[bool]) -> Vec<f64> {
    assert_eq!(sources.len(), width * height, "source mask has the wrong size");
    let mut d: Vec<f64> = sources.iter().map(|&s| if s { 0.0 } else { f64::INFINITY }).collect();
    // Along the columns the function is 0 at a source and ∞ elsewhere, so its transform is the
    // square of the distance (cells) to the column's nearest source: a sweep up and one down,
    // row by row, instead of the envelope of parabolas (the same values, exactly).
    for y in 1..height {
        for x in 0..width {
            let i = y * width + x;
            d[i] = d[i].min(d[i - width] + 1.0);
        }
    }
    for y in (0..height.saturating_sub(1)).rev() {
        for x in 0..width {
            let i = y * width + x;
            d[i] = d[i].min(d[i + width] + 1.0);
        }
    }
    d.iter_mut().for_each(|v| *v *= *v);
    let n = width.max(height);
    let mut f = vec![0.0; n];
    let mut v = vec![0usize; n];
    let mut z = vec![0.0; n + 1];
    for y in 0..height {
        let row = &mut d[y * width..(y + 1) * width];
        f[..width].copy_from_slice(row);
        transform_1d(&f[..width], row, &mut v, &mut z);
    }
    d
}

/// 1-D squared distance transform of the sampled function `f` into `out`.
fn transform_1d(f: &[f64], out: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    // Parabolas rooted at infinite samples never enter the envelope.
    let mut k: isize = -1;
    for q in 0..n {
        if f[q].is_infinite() {
            continue;
        }
        loop {
            if k < 0 {
                k = 0;
                v[0] = q;
                z[0] = f64::NEG_INFINITY;
                z[1] = f64::INFINITY;
                break;
            }
            let p = v[k as usize];
            let s = ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64));
            if s <= z[k as usize] {
                k -= 1;
                continue;
            }
            k += 1;
            v[k as usize] = q;
            z[k as usize] = s;
            z[k as usize + 1] = f64::INFINITY;
            break;
        }
    }
    if k < 0 {
        out.iter_mut().for_each(|o| *o = f64::INFINITY);
        return;
    }
    let mut j = 0usize;
    for (q, o) in out.iter_mut().enumerate() {
        while z[j + 1] < q as f64 {
            j += 1;
        }
        let p = v[j];
        let dq = q as f64 - p as f64;
        *o = dq * dq + f[p];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn matches_brute_force_on_random_masks() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for &(w, h, p) in &[
            (17usize, 13usize, 0.05),
            (30, 4, 0.2),
            (9, 25, 0.01),
            (5, 5, 0.0),
            (1, 12, 0.2),
            (12, 1, 0.2),
            (40, 30, 0.9),
        ] {
            let mask: Vec<bool> = (0..w * h).map(|_| rng.random_bool(p)).collect();
            let d = squared_edt(w, h, &mask);
            for y in 0..h {
                for x in 0..w {
                    let mut best = f64::INFINITY;
                    for sy in 0..h {
                        for sx in 0..w {
                            if mask[sy * w + sx] {
                                let dx = x as f64 - sx as f64;
                                let dy = y as f64 - sy as f64;
                                best = best.min(dx * dx + dy * dy);
                            }
                        }
                    }
                    assert_eq!(d[y * w + x], best, "cell ({x},{y}) of {w}x{h}");
                }
            }
        }
    }
}
