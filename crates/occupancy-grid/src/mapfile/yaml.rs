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

    /// Parses the YAML's flat `key: value` lines. A leading byte-order mark,
    /// comments (`#`) and blank lines are skipped; values may be plain,
    /// single-quoted (`''` for a quote) or double-quoted scalars (with the
    /// escapes `\\ \" \/ \0 \t \n \r \xXX \uXXXX \UXXXXXXXX`) or a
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
        // A leading UTF-8 byte-order mark (as some editors write) is not content.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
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

    /// The YAML text, in the layout ROS's `map_saver` writes; an image
    /// name that is not a plain YAML scalar is double-quoted with escapes,
    /// so [`RosMapYaml::parse`] reads back exactly this metadata.
    ///
    /// # Errors
    /// [`MapError::ImageName`] for an empty image name, and the errors of
    /// the metadata checks (resolution, origin, thresholds) that the reader
    /// would report.
    pub fn to_yaml(&self) -> Result<String, MapError> {
        if self.image.is_empty() {
            return Err(MapError::ImageName {
                name: String::new(),
                what: "the image name is empty; name the PGM file",
            });
        }
        self.check()?;
        let mut s = String::new();
        let _ = writeln!(s, "image: {}", scalar(&self.image));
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
        Ok(s)
    }
}

/// `v` as a YAML scalar: plain when that reads back as itself, else
/// double-quoted with every special or invisible character escaped.
fn scalar(v: &str) -> String {
    let special =
        |c: char| c.is_control() || matches!(c, ':' | '#' | '\'' | '"' | '\\' | '\u{2028}' | '\u{2029}' | '\u{feff}');
    let plain = !v.is_empty()
        && v.trim() == v
        && !v.contains(special)
        && !v.starts_with([
            '-', '?', ',', '[', ']', '{', '}', '&', '*', '!', '|', '>', '%', '@', '`',
        ]);
    if plain {
        return v.to_string();
    }
    let mut out = String::with_capacity(v.len() + 2);
    out.push('"');
    for c in v.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '"' => out.push_str("\\\""),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if special(c) && c != ':' && c != '#' && c != '\'' => {
                let _ = write!(out, "\\u{:04X}", u32::from(c));
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Keeps error messages short when a line is garbage.
fn truncate(s: &str) -> String {
    let mut out: String = s.chars().take(40).collect();
    if s.chars().count() > 40 {
        out.push_str("...");
    }
    out
}

/// Drops a `#` comment that is not inside quotes (a double-quoted string
/// may contain `\"`; a single-quoted one `''`, which closes and reopens).
fn strip_comment(line: &str) -> &str {
    let mut quote = None;
    let mut escaped = false;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (Some('"'), _) if escaped => escaped = false,
            (Some('"'), '\\') => escaped = true,
            (None, '\'' | '"') => quote = Some(c),
            (Some(q), _) if c == q => quote = None,
            (None, '#') if i == 0 || line[..i].ends_with(char::is_whitespace) => return &line[..i],
            _ => {}
        }
    }
    line
}

/// A scalar's value: plain text trimmed, or a quoted string decoded.
fn unquote(v: &str) -> Result<String, String> {
    let v = v.trim();
    let unterminated = || format!("unterminated quoted string `{}`", truncate(v));
    let mut chars = v.char_indices();
    let Some((_, q @ ('"' | '\''))) = chars.next() else {
        return Ok(v.to_string());
    };
    let mut out = String::new();
    loop {
        let Some((i, c)) = chars.next() else {
            return Err(unterminated());
        };
        if c == q {
            if q == '\'' && v[i + 1..].starts_with('\'') {
                chars.next();
                out.push('\'');
                continue;
            }
            if !v[i + 1..].is_empty() {
                return Err(format!("unexpected text after the closing quote in `{}`", truncate(v)));
            }
            return Ok(out);
        }
        if q == '"' && c == '\\' {
            let Some((_, e)) = chars.next() else {
                return Err(unterminated());
            };
            let digits = match e {
                'x' => 2,
                'u' => 4,
                'U' => 8,
                _ => 0,
            };
            if digits == 0 {
                out.push(match e {
                    '\\' => '\\',
                    '"' => '"',
                    '/' => '/',
                    ' ' => ' ',
                    '0' => '\0',
                    't' => '\t',
                    'n' => '\n',
                    'r' => '\r',
                    other => return Err(format!("unknown escape `\\{other}` in `{}`", truncate(v))),
                });
                continue;
            }
            let hex: String = chars.by_ref().take(digits).map(|(_, h)| h).collect();
            let code = (hex.len() == digits && hex.chars().all(|h| h.is_ascii_hexdigit()))
                .then(|| u32::from_str_radix(&hex, 16).ok())
                .flatten()
                .and_then(char::from_u32)
                .ok_or_else(|| format!("bad escape `\\{e}{}` in `{}`", truncate(&hex), truncate(v)))?;
            out.push(code);
            continue;
        }
        out.push(c);
    }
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
        assert_eq!(RosMapYaml::parse(&m.to_yaml().unwrap()).unwrap(), m);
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
        // Quoted scalars: escapes, doubled single quotes, and their errors.
        assert_eq!(unquote(r#""a\"b\\c\n\u00e9\x41 # x""#).unwrap(), "a\"b\\c\né\u{41} # x");
        assert_eq!(unquote("'it''s'").unwrap(), "it's");
        assert_eq!(strip_comment(r#"image: "a\" #b" # c"#), r#"image: "a\" #b" "#);
        for bad in [r#""a\q""#, r#""a\uD800""#, r#""a\u12""#, r#""a" b"#, "'a", r#""a\""#] {
            assert!(unquote(bad).is_err(), "{bad}");
        }
    }
}
