//! The ROS `map_server` YAML metadata.

use std::fmt::Write as _;

use ddmr_kinematics::validate;

use super::MapError;
use crate::Point;
use crate::error::GridError;

/// How a pixel value is turned into occupancy (the YAML's `mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MapMode {
    /// Occupied / free / unknown by the thresholds (the ROS default).
    #[default]
    Trinary,
    /// The same thresholds, with intermediate values meaning probabilities;
    /// for a binary grid this reads exactly as `Trinary`.
    Scale,
}

/// The contents of a ROS `map_server` YAML file.
#[derive(Debug, Clone, PartialEq)]
pub struct RosMapYaml {
    /// Image file name, relative to the YAML file's directory unless absolute.
    pub image: String,
    /// Metres per pixel.
    pub resolution: f64,
    /// World pose `[x, y, yaw]` of the lower-left pixel. The yaw is kept
    /// but not applied: this crate's grids are axis-aligned (most of the
    /// ROS navigation stack ignores it too).
    pub origin: [f64; 3],
    /// Whether white means occupied.
    pub negate: bool,
    /// Occupancy probability above which a pixel is occupied.
    pub occupied_thresh: f64,
    /// Occupancy probability below which a pixel is free.
    pub free_thresh: f64,
    /// Interpretation mode.
    pub mode: MapMode,
}

impl RosMapYaml {
    /// Metadata for `image` with the thresholds ROS's `map_saver` writes
    /// (0.65 and 0.196), not negated.
    pub fn new(image: impl Into<String>, resolution: f64, origin: Point) -> Self {
        Self {
            image: image.into(),
            resolution,
            origin: [origin.x, origin.y, 0.0],
            negate: false,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode: MapMode::Trinary,
        }
    }

    /// Parses the YAML's flat `key: value` lines. Comments (`#`) and blank
    /// lines are skipped; values may be plain or quoted scalars or a
    /// `[a, b, c]` flow list; unknown keys are ignored. `negate`,
    /// `occupied_thresh` and `free_thresh` default to 0, 0.65 and 0.196.
    ///
    /// # Errors
    /// [`MapError::Yaml`] for a malformed line, duplicate key or bad value
    /// (with its line), [`MapError::MissingKey`] for a missing required key.
    pub fn parse(text: &str) -> Result<Self, MapError> {
        let mut image = None;
        let mut resolution = None;
        let mut origin = None;
        let mut negate = None;
        let mut occupied = None;
        let mut free = None;
        let mut mode = None;
        let mut seen: Vec<String> = Vec::new();
        let bad = |line: usize, what: String| MapError::Yaml { line, what };
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let content = strip_comment(raw).trim_end();
            if content.trim().is_empty() || content.trim() == "---" {
                continue;
            }
            if content.starts_with(char::is_whitespace) {
                return Err(bad(
                    line,
                    "nested (indented) values are not part of a ROS map YAML".into(),
                ));
            }
            let Some((key, value)) = content.split_once(':') else {
                return Err(bad(
                    line,
                    format!("expected `key: value`, found `{}`", truncate(content)),
                ));
            };
            let key = key.trim();
            let value = value.trim();
            if seen.iter().any(|k| k == key) {
                return Err(bad(line, format!("key `{key}` appears twice")));
            }
            seen.push(key.to_string());
            match key {
                "image" => image = Some(unquote(value).map_err(|w| bad(line, w))?),
                "resolution" => resolution = Some(number(value).map_err(|w| bad(line, format!("resolution: {w}")))?),
                "origin" => origin = Some(triple(value).map_err(|w| bad(line, format!("origin: {w}")))?),
                "negate" => {
                    negate = Some(match unquote(value).map_err(|w| bad(line, w))?.as_str() {
                        "0" | "false" | "False" | "FALSE" => false,
                        "1" | "true" | "True" | "TRUE" => true,
                        other => return Err(bad(line, format!("negate must be 0 or 1, found `{}`", truncate(other)))),
                    });
                }
                "occupied_thresh" | "free_thresh" => {
                    let v = number(value).map_err(|w| bad(line, format!("{key}: {w}")))?;
                    if !(0.0..=1.0).contains(&v) {
                        return Err(bad(line, format!("{key} = {v} must be a probability in [0, 1]")));
                    }
                    if key == "free_thresh" {
                        free = Some(v);
                    } else {
                        occupied = Some(v);
                    }
                }
                "mode" => {
                    mode = Some(match unquote(value).map_err(|w| bad(line, w))?.as_str() {
                        "trinary" => MapMode::Trinary,
                        "scale" => MapMode::Scale,
                        other => {
                            return Err(bad(
                                line,
                                format!("mode `{}` is not supported; use trinary or scale", truncate(other)),
                            ));
                        }
                    });
                }
                _ => {}
            }
        }
        let image = image.ok_or(MapError::MissingKey { key: "image" })?;
        if image.is_empty() {
            return Err(MapError::Metadata {
                what: "image is empty; name the PGM file".into(),
            });
        }
        let meta = Self {
            image,
            resolution: resolution.ok_or(MapError::MissingKey { key: "resolution" })?,
            origin: origin.ok_or(MapError::MissingKey { key: "origin" })?,
            negate: negate.unwrap_or(false),
            occupied_thresh: occupied.unwrap_or(0.65),
            free_thresh: free.unwrap_or(0.196),
            mode: mode.unwrap_or_default(),
        };
        meta.check()?;
        Ok(meta)
    }

    pub(super) fn check(&self) -> Result<(), MapError> {
        validate::positive(
            "resolution",
            self.resolution,
            "the YAML's resolution is metres per pixel, e.g. 0.05",
        )
        .map_err(GridError::from)?;
        for (name, v) in [
            ("origin x", self.origin[0]),
            ("origin y", self.origin[1]),
            ("origin yaw", self.origin[2]),
        ] {
            validate::finite(name, v).map_err(GridError::from)?;
        }
        for (name, v) in [
            ("occupied_thresh", self.occupied_thresh),
            ("free_thresh", self.free_thresh),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return Err(MapError::Metadata {
                    what: format!("{name} = {v} must be a probability in [0, 1]"),
                });
            }
        }
        if self.free_thresh > self.occupied_thresh {
            return Err(MapError::Metadata {
                what: format!(
                    "free_thresh {} is above occupied_thresh {}; free_thresh must not exceed occupied_thresh",
                    self.free_thresh, self.occupied_thresh
                ),
            });
        }
        Ok(())
    }

    /// The YAML text, in the layout ROS's `map_saver` writes.
    pub fn to_yaml(&self) -> String {
        let mut s = String::new();
        let image = if self.image.contains([':', '#', '\'', '"']) || self.image.trim() != self.image {
            format!("\"{}\"", self.image.replace('\\', "\\\\").replace('"', "\\\""))
        } else {
            self.image.clone()
        };
        let _ = writeln!(s, "image: {image}");
        if self.mode != MapMode::Trinary {
            let _ = writeln!(s, "mode: scale");
        }
        let _ = writeln!(s, "resolution: {}", self.resolution);
        let _ = writeln!(
            s,
            "origin: [{}, {}, {}]",
            self.origin[0], self.origin[1], self.origin[2]
        );
        let _ = writeln!(s, "negate: {}", u8::from(self.negate));
        let _ = writeln!(s, "occupied_thresh: {}", self.occupied_thresh);
        let _ = writeln!(s, "free_thresh: {}", self.free_thresh);
        s
    }
}

/// Keeps error messages short when a line is garbage.
fn truncate(s: &str) -> String {
    let mut out: String = s.chars().take(40).collect();
    if s.chars().count() > 40 {
        out.push_str("...");
    }
    out
}

/// Drops a `#` comment that is not inside quotes.
fn strip_comment(line: &str) -> &str {
    let mut quote = None;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (None, '\'' | '"') => quote = Some(c),
            (Some(q), _) if c == q => quote = None,
            (None, '#') if i == 0 || line[..i].ends_with(char::is_whitespace) => return &line[..i],
            _ => {}
        }
    }
    line
}

fn unquote(v: &str) -> Result<String, String> {
    let v = v.trim();
    for q in ['"', '\''] {
        if let Some(rest) = v.strip_prefix(q) {
            let Some(inner) = rest.strip_suffix(q) else {
                return Err(format!("unterminated quoted string `{}`", truncate(v)));
            };
            return Ok(if q == '"' {
                inner.replace("\\\"", "\"").replace("\\\\", "\\")
            } else {
                inner.replace("''", "'")
            });
        }
    }
    Ok(v.to_string())
}

fn number(v: &str) -> Result<f64, String> {
    let s = unquote(v)?;
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(x) => Err(format!("expected a finite number, found {x}")),
        Err(_) => Err(format!("expected a number, found `{}`", truncate(&s))),
    }
}

fn triple(v: &str) -> Result<[f64; 3], String> {
    let inner = v
        .strip_prefix('[')
        .and_then(|r| r.strip_suffix(']'))
        .ok_or_else(|| format!("expected a list `[x, y, yaw]`, found `{}`", truncate(v)))?;
    let parts: Vec<&str> = inner.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!("expected three numbers [x, y, yaw], found {}", parts.len()));
    }
    let mut out = [0.0; 3];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = number(p)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ddmr_kinematics::validate::{Expected, ParamError};

    #[test]
    fn yaml_parse_and_errors() {
        let y =
            "image: \"my map.pgm\"  # comment\nresolution: 0.05\norigin: [-10.0, -10, 0.0]\nnegate: 0\nmode: trinary\n";
        let m = RosMapYaml::parse(y).unwrap();
        assert_eq!(m.image, "my map.pgm");
        assert_eq!(m.origin, [-10.0, -10.0, 0.0]);
        assert_eq!(RosMapYaml::parse(&m.to_yaml()).unwrap(), m);
        let e = RosMapYaml::parse("image: a.pgm\nresolution: abc\norigin: [0,0,0]\n").unwrap_err();
        assert!(matches!(e, MapError::Yaml { line: 2, .. }), "{e}");
        let e = RosMapYaml::parse("image: a.pgm\norigin: [0,0,0]\n").unwrap_err();
        assert_eq!(e, MapError::MissingKey { key: "resolution" });
        let e = RosMapYaml::parse("image: a.pgm\nimage: b.pgm\n").unwrap_err();
        assert!(matches!(e, MapError::Yaml { line: 2, .. }));
        let e = RosMapYaml::parse("image: a.pgm\nresolution: -1\norigin: [0,0,0]\n").unwrap_err();
        assert!(matches!(
            e,
            MapError::Grid(GridError::Param(ParamError {
                expected: Expected::Positive,
                ..
            }))
        ));
        let e = RosMapYaml::parse("image: a.pgm\nresolution: 1\norigin: [0,0]\n").unwrap_err();
        assert!(matches!(e, MapError::Yaml { line: 3, .. }));
        let e = RosMapYaml::parse("image: a.pgm\nresolution: 1\norigin: [0,0,0]\nfree_thresh: 0.9\n").unwrap_err();
        assert!(matches!(e, MapError::Metadata { .. }));
        let e = RosMapYaml::parse("image: a.pgm\nresolution: 1\norigin: [0,0,0]\nfree_thresh: 1.5\n").unwrap_err();
        assert!(matches!(e, MapError::Yaml { line: 4, .. }));
        let e = RosMapYaml::parse("image: ''\nresolution: 1\norigin: [0,0,0]\n").unwrap_err();
        assert!(matches!(e, MapError::Metadata { .. }));
        let e = RosMapYaml::parse("image: a.pgm\nresolution: 1\norigin: [0,0,0]\nmode: raw\n").unwrap_err();
        assert!(matches!(e, MapError::Yaml { line: 4, .. }));
    }
}
