//! A PGM (P2 plain and P5 binary) reader that accepts any maxval (1..=65535) and `#` comments,
//! and reports the byte offset of a malformed or truncated file. Written here rather than taken
//! from `image` so that the error names the offending header field and offset.

/// A greyscale image normalised to [0, 1], rows stored top row first as in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct GrayImage {
    /// Pixels along x.
    pub width: usize,
    /// Pixels along y.
    pub height: usize,
    /// Row-major intensities in [0, 1], top row first.
    pub gray: Vec<f64>,
    /// Opacity in [0, 1] per pixel (1 for PGM).
    pub alpha: Vec<f64>,
}

/// Why bytes are not a PGM this reader accepts, with the byte offset where it can be known.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PgmError {
    /// The magic number is neither P2 nor P5.
    #[error("not a PGM file: expected magic number P2 or P5 at byte 0")]
    NotPgm,
    /// The file ends where a header field or pixel should be.
    #[error("truncated PGM: file ends where the {what} should be (byte {at})")]
    EndsAt {
        /// The field.
        what: String,
        /// Byte offset.
        at: usize,
    },
    /// A header field or plain pixel is not a decimal number.
    #[error("bad PGM {what} at byte {at}: expected a decimal number")]
    NotANumber {
        /// The field.
        what: String,
        /// Byte offset.
        at: usize,
    },
    /// A number does not fit 32 bits.
    #[error("bad PGM {what} at byte {at}: number too large")]
    NumberTooLarge {
        /// The field.
        what: String,
        /// Byte offset.
        at: usize,
    },
    /// Width or height is zero.
    #[error("bad PGM size {width}x{height}: both must be positive")]
    EmptySize {
        /// Width (pixels).
        width: usize,
        /// Height (pixels).
        height: usize,
    },
    /// maxval outside 1..=65535.
    #[error("bad PGM maxval {0}: expected 1..=65535")]
    Maxval(u32),
    /// More than [`crate::limits::Limit::MapCells`] pixels.
    #[error("PGM size {width}x{height} is above the limit ({})", crate::limits::Limit::MapCells.hint())]
    TooLarge {
        /// Width (pixels).
        width: usize,
        /// Height (pixels).
        height: usize,
    },
    /// The binary raster is shorter than the header says.
    #[error("truncated PGM: raster needs {need} bytes from byte {start}, file has {have}")]
    Truncated {
        /// Bytes the raster needs.
        need: usize,
        /// Where it starts.
        start: usize,
        /// Bytes the file has from there.
        have: usize,
    },
    /// A pixel above maxval.
    #[error("PGM pixel {pixel} has value {value} above maxval {maxval}{}", byte.map_or(String::new(), |b| format!(" (byte {b})")))]
    AboveMaxval {
        /// Pixel index.
        pixel: usize,
        /// Its value.
        value: u32,
        /// The header's maxval.
        maxval: u32,
        /// Its byte offset (binary files).
        byte: Option<usize>,
    },
}

struct Cursor<'a> {
    b: &'a [u8],
    pos: usize,
}

impl Cursor<'_> {
    fn skip_ws_and_comments(&mut self) {
        while self.pos < self.b.len() {
            match self.b[self.pos] {
                b'#' => {
                    while self.pos < self.b.len() && self.b[self.pos] != b'\n' {
                        self.pos += 1;
                    }
                }
                c if c.is_ascii_whitespace() => self.pos += 1,
                _ => break,
            }
        }
    }
    fn number(&mut self, what: &str) -> Result<u32, PgmError> {
        self.skip_ws_and_comments();
        let start = self.pos;
        while self.pos < self.b.len() && self.b[self.pos].is_ascii_digit() {
            self.pos += 1;
        }
        if start == self.pos {
            let (what, at) = (what.to_string(), start);
            return Err(if self.pos >= self.b.len() {
                PgmError::EndsAt { what, at }
            } else {
                PgmError::NotANumber { what, at }
            });
        }
        std::str::from_utf8(&self.b[start..self.pos])
            .ok()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| PgmError::NumberTooLarge {
                what: what.to_string(),
                at: start,
            })
    }
}

/// Parses a P2 or P5 PGM file's bytes.
pub fn parse_pgm(bytes: &[u8]) -> Result<GrayImage, PgmError> {
    if bytes.len() < 2 || bytes[0] != b'P' || !(bytes[1] == b'2' || bytes[1] == b'5') {
        return Err(PgmError::NotPgm);
    }
    let binary = bytes[1] == b'5';
    let mut c = Cursor { b: bytes, pos: 2 };
    let width = c.number("width")? as usize;
    let height = c.number("height")? as usize;
    let maxval = c.number("maxval")?;
    if width == 0 || height == 0 {
        return Err(PgmError::EmptySize { width, height });
    }
    if !(1..=65535).contains(&maxval) {
        return Err(PgmError::Maxval(maxval));
    }
    let n = width
        .checked_mul(height)
        .filter(|&n| n <= crate::limits::Limit::MapCells.get_usize())
        .ok_or(PgmError::TooLarge { width, height })?;
    let scale = 1.0 / maxval as f64;
    let mut gray = Vec::with_capacity(n);
    if binary {
        // Exactly one whitespace byte separates maxval from the raster.
        let start = c.pos + 1;
        let bpp = if maxval < 256 { 1 } else { 2 };
        let need = n * bpp;
        if bytes.len() < start + need {
            return Err(PgmError::Truncated {
                need,
                start,
                have: bytes.len().saturating_sub(start),
            });
        }
        let raster = &bytes[start..start + need];
        for i in 0..n {
            let v = if bpp == 1 {
                raster[i] as u32
            } else {
                (raster[2 * i] as u32) << 8 | raster[2 * i + 1] as u32
            };
            if v > maxval {
                return Err(PgmError::AboveMaxval {
                    pixel: i,
                    value: v,
                    maxval,
                    byte: Some(start + i * bpp),
                });
            }
            gray.push(v as f64 * scale);
        }
    } else {
        for i in 0..n {
            let v = c.number(&format!("pixel {i}"))?;
            if v > maxval {
                return Err(PgmError::AboveMaxval {
                    pixel: i,
                    value: v,
                    maxval,
                    byte: None,
                });
            }
            gray.push(v as f64 * scale);
        }
    }
    Ok(GrayImage {
        width,
        height,
        gray,
        alpha: vec![1.0; n],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_pgm_with_comments_and_odd_maxval() {
        let img = parse_pgm(b"P2\n# c1\n3 # c2\n1\n# c3\n4\n0 2 4\n").unwrap();
        assert_eq!((img.width, img.height), (3, 1));
        assert_eq!(img.gray, vec![0.0, 0.5, 1.0]);
    }

    #[test]
    fn binary_pgm_16_bit() {
        let mut b = b"P5 2 1 65535\n".to_vec();
        b.extend_from_slice(&[0xff, 0xff, 0x00, 0x00]);
        let img = parse_pgm(&b).unwrap();
        assert_eq!(img.gray, vec![1.0, 0.0]);
    }

    #[test]
    fn truncated_and_malformed_files_are_errors() {
        assert!(parse_pgm(b"P5 4 4 255\n\x00\x00")
            .unwrap_err()
            .to_string()
            .contains("truncated"));
        assert!(parse_pgm(b"P2 2 2").unwrap_err().to_string().contains("maxval"));
        assert!(parse_pgm(b"P6 1 1 255\n\x00")
            .unwrap_err()
            .to_string()
            .contains("P2 or P5"));
        assert!(parse_pgm(b"P2 1 1 3\n9\n")
            .unwrap_err()
            .to_string()
            .contains("above maxval"));
        assert!(parse_pgm(b"P2 0 1 3\n").unwrap_err().to_string().contains("positive"));
    }
}
