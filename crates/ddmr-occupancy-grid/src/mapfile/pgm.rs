//! PGM images (binary P5 and ASCII P2).

use std::fmt::Write as _;

use super::MapError;
use crate::grid::MAX_CELLS;

fn pgm_err(offset: usize, what: impl Into<String>) -> MapError {
    MapError::Pgm {
        offset,
        what: what.into(),
    }
}

/// A greyscale image as stored in a PGM file: row 0 is the top row.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PgmImage {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Largest pixel value (1 to 65535).
    pub maxval: u16,
    /// Row-major pixel values, `pixels[row * width + col]`, each `<= maxval`.
    pub pixels: Vec<u16>,
}

/// A cursor over a PGM header: whitespace- and comment-separated tokens.
struct Header<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl Header<'_> {
    fn skip_space_and_comments(&mut self) {
        while let Some(&b) = self.bytes.get(self.pos) {
            if b == b'#' {
                while let Some(&c) = self.bytes.get(self.pos) {
                    if c == b'\n' || c == b'\r' {
                        break;
                    }
                    self.pos += 1;
                }
            } else if b.is_ascii_whitespace() {
                self.pos += 1;
            } else {
                break;
            }
        }
    }

    /// Reads a decimal number no larger than `max`.
    fn number(&mut self, what: &str, max: u64) -> Result<u64, MapError> {
        self.skip_space_and_comments();
        let start = self.pos;
        let mut value: u64 = 0;
        while let Some(&b) = self.bytes.get(self.pos) {
            if !b.is_ascii_digit() {
                break;
            }
            value = value.saturating_mul(10).saturating_add(u64::from(b - b'0'));
            self.pos += 1;
        }
        if self.pos == start {
            return Err(match self.bytes.get(self.pos) {
                None => pgm_err(start, format!("file ends where the {what} was expected")),
                Some(&b) => pgm_err(
                    start,
                    format!("expected the {what} (a decimal number), found byte 0x{b:02x}"),
                ),
            });
        }
        if value > max {
            return Err(pgm_err(start, format!("{what} {value} is larger than {max}")));
        }
        Ok(value)
    }
}

impl PgmImage {
    /// Parses a binary (P5) or ASCII (P2) PGM image, with comments.
    ///
    /// # Errors
    /// [`MapError::Pgm`] for a malformed header or pixel value,
    /// [`MapError::PgmTruncated`] for missing pixels,
    /// [`MapError::PgmTooLarge`] for more than [`MAX_CELLS`] pixels.
    pub fn parse(bytes: &[u8]) -> Result<Self, MapError> {
        let binary = match bytes.get(..2) {
            Some(b"P5") => true,
            Some(b"P2") => false,
            _ => {
                return Err(pgm_err(
                    0,
                    "not a PGM image: the file must start with P5 (binary) or P2 (ASCII)",
                ));
            }
        };
        let mut h = Header { bytes, pos: 2 };
        if !bytes.get(2).is_some_and(|b| b.is_ascii_whitespace() || *b == b'#') {
            return Err(pgm_err(2, "expected whitespace after the magic number"));
        }
        let width = h.number("width", u64::from(u32::MAX))? as usize;
        let height = h.number("height", u64::from(u32::MAX))? as usize;
        let maxval = h.number("maxval", 65535)? as u16;
        if width == 0 || height == 0 {
            return Err(pgm_err(h.pos, format!("image size {width} x {height} has no pixels")));
        }
        if maxval == 0 {
            return Err(pgm_err(h.pos, "maxval must be at least 1"));
        }
        let n = width.checked_mul(height).filter(|&n| n <= MAX_CELLS);
        let Some(n) = n else {
            return Err(MapError::PgmTooLarge {
                width,
                height,
                max: MAX_CELLS,
            });
        };
        let mut pixels = Vec::new();
        if binary {
            // Exactly one whitespace byte separates maxval from the raster.
            match bytes.get(h.pos) {
                Some(b) if b.is_ascii_whitespace() => h.pos += 1,
                Some(&b) => {
                    return Err(pgm_err(
                        h.pos,
                        format!("expected one whitespace byte after maxval, found 0x{b:02x}"),
                    ));
                }
                None => {
                    return Err(MapError::PgmTruncated {
                        width,
                        height,
                        expected: n,
                        found: 0,
                    });
                }
            }
            let wide = maxval > 255;
            let need = if wide { n * 2 } else { n };
            let data = bytes.get(h.pos..).unwrap_or_default();
            if data.len() < need {
                return Err(MapError::PgmTruncated {
                    width,
                    height,
                    expected: need,
                    found: data.len(),
                });
            }
            pixels.reserve_exact(n);
            if wide {
                pixels.extend(data[..need].chunks_exact(2).map(|c| u16::from_be_bytes([c[0], c[1]])));
            } else {
                pixels.extend(data[..need].iter().map(|&b| u16::from(b)));
            }
            if let Some(i) = pixels.iter().position(|&v| v > maxval) {
                let offset = h.pos + if wide { 2 * i } else { i };
                return Err(pgm_err(
                    offset,
                    format!("pixel value {} is larger than maxval {maxval}", pixels[i]),
                ));
            }
        } else {
            pixels.reserve(n.min(bytes.len() / 2 + 1));
            for i in 0..n {
                h.skip_space_and_comments();
                if h.pos >= bytes.len() {
                    return Err(MapError::PgmTruncated {
                        width,
                        height,
                        expected: n,
                        found: i,
                    });
                }
                let at = h.pos;
                let v = h.number("pixel value", u64::from(maxval)).map_err(|e| {
                    if let MapError::Pgm { what, .. } = e {
                        pgm_err(at, what)
                    } else {
                        e
                    }
                })?;
                pixels.push(v as u16);
            }
        }
        Ok(Self {
            width,
            height,
            maxval,
            pixels,
        })
    }

    /// Encodes as binary P5 (`binary = true`) or ASCII P2.
    pub fn encode(&self, binary: bool) -> Vec<u8> {
        let mut out = format!(
            "{}\n# CREATOR: ddmr occupancy-grid\n{} {}\n{}\n",
            if binary { "P5" } else { "P2" },
            self.width,
            self.height,
            self.maxval
        )
        .into_bytes();
        if binary {
            if self.maxval > 255 {
                for &v in &self.pixels {
                    out.extend_from_slice(&v.to_be_bytes());
                }
            } else {
                // maxval <= 255 and every pixel <= maxval, so the cast keeps the value.
                out.extend(self.pixels.iter().map(|&v| v.min(255) as u8));
            }
        } else {
            let mut s = String::with_capacity(self.pixels.len() * 4);
            for row in self.pixels.chunks(self.width.max(1)) {
                for (i, v) in row.iter().enumerate() {
                    if i > 0 {
                        s.push(' ');
                    }
                    let _ = write!(s, "{v}");
                }
                s.push('\n');
            }
            out.extend_from_slice(s.as_bytes());
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_p2_with_comments() {
        let img = PgmImage::parse(b"P2\n# hi\n3 2 # size\n255\n0 254 205\n 254 0\n0").unwrap();
        assert_eq!((img.width, img.height, img.maxval), (3, 2, 255));
        assert_eq!(img.pixels, vec![0, 254, 205, 254, 0, 0]);
    }
}
