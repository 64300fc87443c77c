//! The ROS `map_server` YAML metadata.

use std::borrow::Cow;
use std::fmt::Write as _;

use ddmr_kinematics::validate;
use saphyr::{MarkedYaml, Scalar, ScalarStyle, YamlData, YamlLoader};
use saphyr_parser::{Event, Parser, ScanError, SpannedEventReceiver as _};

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
    /// Pixel values are the cell values themselves (`map_server`'s `raw`
    /// mode: "value = value"). This crate writes its cost layers this way,
    /// one Nav2 cost (0 to 255) per pixel, and reads them back with
    /// [`Costmap::load`](crate::Costmap::load); a binary grid refuses it.
    Raw,
}

impl MapMode {
    /// The YAML spelling: `"trinary"`, `"scale"` or `"raw"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Trinary => "trinary",
            Self::Scale => "scale",
            Self::Raw => "raw",
        }
    }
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

    /// Parses a ROS map YAML (the saphyr crate parses it now): any valid
    /// YAML 1.2 mapping, block or flow style, with comments, quoted
    /// strings and a leading byte-order mark. Numbers may be integers or
    /// floats, plain or quoted (as `map_server`'s yaml-cpp reads them);
    /// `origin` is a list of three numbers, flow (`[x, y, yaw]`) or block
    /// (one `- v` line each); `negate` is 0 / 1 or true / false. Unknown keys
    /// are ignored. `negate`, `occupied_thresh` and `free_thresh` default to
    /// 0, 0.65 and 0.196.
    ///
    /// Anchors and aliases are refused, so a small file cannot expand into a
    /// huge tree (a "billion laughs"); so is nesting deeper than a map YAML
    /// needs. [`OccupancyGrid::load_ros_map`](crate::OccupancyGrid::load_ros_map)
    /// also caps the file's size.
    ///
    /// # Errors
    /// [`MapError::Yaml`] for a syntax error, duplicate key, anchor, alias or
    /// a document that is not a mapping (with its line),
    /// [`MapError::YamlValue`] for a value of the wrong type or range (naming
    /// the key), [`MapError::MissingKey`] for a missing required key, and the
    /// errors of the metadata checks.
    pub fn parse(text: &str) -> Result<Self, MapError> {
        // A leading UTF-8 byte-order mark (as some editors write) is not content.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let root = load(text)?;
        let empty = saphyr::AnnotatedMapping::new();
        let map = match root.as_ref().map(|r| (r, &untag(r).data)) {
            None => &empty,
            Some((_, YamlData::Mapping(m))) => m,
            // An empty file or one of only comments: report the missing keys.
            Some((_, YamlData::BadValue)) => &empty,
            Some((_, YamlData::Representation(v, ScalarStyle::Plain, None))) if v.is_empty() => &empty,
            Some((root, _)) => {
                return Err(MapError::Yaml {
                    line: root.span.start.line(),
                    what: format!(
                        "the map YAML must be a mapping of keys such as `image: map.pgm`, found {}",
                        describe(root)
                    ),
                });
            }
        };
        let mut image = None;
        let mut resolution = None;
        let mut origin = None;
        let mut negate = None;
        let mut occupied = None;
        let mut free = None;
        let mut mode = None;
        let mut seen: Vec<&str> = Vec::new();
        for (k, v) in map {
            let line = k.span.start.line();
            // Keys that are not scalars (lists, mappings) are unknown keys.
            let Some((key, _)) = text_of(k) else { continue };
            // `image` and `"image"` are one key to YAML's reader but not to saphyr's duplicate check.
            if seen.contains(&key) {
                return Err(MapError::Yaml {
                    line,
                    what: format!("key `{}` appears twice; keep one", truncate(key)),
                });
            }
            seen.push(key);
            match key {
                "image" => {
                    let name = text_of(v).ok_or_else(|| MapError::YamlValue {
                        line: v.span.start.line(),
                        key: "image",
                        expected: "the image file name, such as map.pgm",
                        found: describe(v),
                    })?;
                    image = Some(name.0.to_string());
                }
                "resolution" => {
                    resolution = Some(number("resolution", v, "a number of metres per pixel, such as 0.05")?)
                }
                "origin" => origin = Some(triple(v)?),
                "negate" => {
                    let bad = || MapError::YamlValue {
                        line: v.span.start.line(),
                        key: "negate",
                        expected: "0 or 1 (or false or true)",
                        found: describe(v),
                    };
                    negate = Some(match text_of(v).ok_or_else(bad)?.0 {
                        "0" | "false" | "False" | "FALSE" => false,
                        "1" | "true" | "True" | "TRUE" => true,
                        _ => return Err(bad()),
                    });
                }
                "occupied_thresh" | "free_thresh" => {
                    let key = if key == "free_thresh" {
                        "free_thresh"
                    } else {
                        "occupied_thresh"
                    };
                    let p = number(key, v, "a probability in [0, 1]")?;
                    if !(0.0..=1.0).contains(&p) {
                        return Err(MapError::YamlValue {
                            line: v.span.start.line(),
                            key,
                            expected: "a probability in [0, 1]",
                            found: p.to_string(),
                        });
                    }
                    if key == "free_thresh" {
                        free = Some(p);
                    } else {
                        occupied = Some(p);
                    }
                }
                "mode" => {
                    let bad = || MapError::YamlValue {
                        line: v.span.start.line(),
                        key: "mode",
                        expected: "trinary, scale or raw",
                        found: describe(v),
                    };
                    mode = Some(match text_of(v).ok_or_else(bad)?.0 {
                        "trinary" => MapMode::Trinary,
                        "scale" => MapMode::Scale,
                        "raw" => MapMode::Raw,
                        _ => return Err(bad()),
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
        // Still hand-written (no YAML emitter needed): plain or double-quoted
        // scalars and a flow list are valid YAML, which the saphyr reader in
        // `parse` reads back (the `yaml_writer_output_reads_back` proptest).
        if self.image.is_empty() {
            return Err(MapError::ImageName {
                name: String::new(),
                what: "the image name is empty; name the PGM file",
            });
        }
        self.check()?;
        let mut s = String::new();
        let _ = writeln!(s, "image: {}", quote_if_needed(&self.image));
        if self.mode != MapMode::Trinary {
            let _ = writeln!(s, "mode: {}", self.mode.as_str());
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

/// `v` as a YAML scalar: plain when that reads back as itself (and as a
/// string, not a number, boolean or null, to any YAML reader), else
/// double-quoted with every special or invisible character escaped.
fn quote_if_needed(v: &str) -> String {
    let special = |c: char| {
        c.is_control()
            || matches!(
                c,
                ':' | '#' | '\'' | '"' | '\\' | '\u{2028}' | '\u{2029}' | '\u{feff}' | '\u{fffe}' | '\u{ffff}'
            )
    };
    let plain = !v.is_empty()
        && matches!(Scalar::parse_from_cow(Cow::Borrowed(v)), Scalar::String(_))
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

/// How deep lists and mappings may nest: a map YAML needs two levels (the
/// mapping and `origin`'s list); a few more leave room for unknown keys.
const MAX_DEPTH: usize = 16;

/// A syntax error from the YAML parser or loader in `text`, at its line,
/// with a hint for the common mistakes.
fn syntax_error(text: &str, e: &ScanError) -> MapError {
    let (line, info) = (e.marker().line(), e.info());
    if info.contains("expect ':'") {
        // The scanner notices a key without a colon only on a later line:
        // name the last line with content before it.
        let key_line = text
            .lines()
            .take(line.saturating_sub(1))
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
            .last();
        if let Some((i, l)) = key_line {
            return MapError::Yaml {
                line: i + 1,
                what: format!(
                    "expected `key: value`, found `{}`; put `: ` after the key",
                    truncate(l.trim())
                ),
            };
        }
    }
    let hint = if info.contains("mapping values are not allowed") {
        "; keys start in the first column, and a value holding `: ` must be quoted"
    } else {
        ""
    };
    MapError::Yaml {
        line,
        what: format!("{info} (column {}){hint}", e.marker().col() + 1),
    }
}

/// The one document of `text` (`None` when there is none), as saphyr's loader builds it from
/// saphyr-parser's events. Anchors, aliases, nesting past [`MAX_DEPTH`] and
/// a second document are refused before the loader sees them, so nothing
/// is ever expanded and the tree stays shallow (its drop cannot overflow
/// the stack).
fn load(text: &str) -> Result<Option<MarkedYaml<'_>>, MapError> {
    let mut parser = Parser::new_from_str(text);
    let mut loader = YamlLoader::<MarkedYaml<'_>>::default();
    // Keep scalars as written (with their quoting style): each key decides its type.
    loader.early_parse(false);
    let mut depth = 0_usize;
    let mut documents = 0_usize;
    while let Some(next) = parser.next_event() {
        let (event, span) = next.map_err(|e| syntax_error(text, &e))?;
        let refuse = |what: &str| {
            Err(MapError::Yaml {
                line: span.start.line(),
                what: what.into(),
            })
        };
        match &event {
            Event::Alias(_) => {
                return refuse("aliases (`*name`) are not accepted in a map YAML; write the value out");
            }
            Event::Scalar(_, _, anchor, _) | Event::SequenceStart(anchor, _) | Event::MappingStart(anchor, _)
                if *anchor != 0 =>
            {
                return refuse("anchors (`&name`) are not accepted in a map YAML; remove the anchor");
            }
            Event::SequenceStart(..) | Event::MappingStart(..) => {
                depth += 1;
                if depth > MAX_DEPTH {
                    return refuse("lists and mappings nest too deep for a map YAML");
                }
            }
            Event::SequenceEnd | Event::MappingEnd => depth = depth.saturating_sub(1),
            Event::DocumentStart(_) => {
                documents += 1;
                if documents > 1 {
                    return refuse("a second YAML document (after `---`); a map YAML is one document");
                }
            }
            _ => {}
        }
        loader.on_event(event, span);
        if let Some(e) = loader.error() {
            let mut err = syntax_error(text, e);
            if e.info() == "duplicated key in mapping" {
                err = MapError::Yaml {
                    line: e.marker().line(),
                    what: "a key appears twice; keep one".into(),
                };
            }
            return Err(err);
        }
    }
    Ok(loader.into_documents().into_iter().next())
}

/// The node under any tags (`!tag value`).
fn untag<'a, 'i>(mut node: &'a MarkedYaml<'i>) -> &'a MarkedYaml<'i> {
    while let YamlData::Tagged(_, inner) = &node.data {
        node = inner;
    }
    node
}

/// A scalar node's text as written (quotes removed, escapes decoded) and
/// its style; `None` for a list or mapping.
fn text_of<'a>(node: &'a MarkedYaml<'_>) -> Option<(&'a str, ScalarStyle)> {
    match &untag(node).data {
        YamlData::Representation(v, style, _) => Some((v.as_ref(), *style)),
        _ => None,
    }
}

/// What a node is, for an error message.
fn describe(node: &MarkedYaml<'_>) -> String {
    match &untag(node).data {
        YamlData::Representation(v, ScalarStyle::Plain, _) if v.is_empty() => "nothing".into(),
        YamlData::Representation(v, ScalarStyle::Plain, _) => format!("`{}`", truncate(v)),
        YamlData::Representation(v, _, _) => format!("the quoted string {:?}", truncate(v)),
        YamlData::Sequence(items) => format!("a list of {} items", items.len()),
        YamlData::Mapping(_) => "a mapping".into(),
        _ => "a value that is not a scalar".into(),
    }
}

/// A finite number: an integer or float, plain or quoted (yaml-cpp, which
/// `map_server` uses, reads `"0.05"` as 0.05 too), in Rust's syntax or the
/// YAML core schema's (`0x10`, `+1`, `.5`).
fn number(key: &'static str, node: &MarkedYaml<'_>, expected: &'static str) -> Result<f64, MapError> {
    let bad = || MapError::YamlValue {
        line: node.span.start.line(),
        key,
        expected,
        found: describe(node),
    };
    let text = text_of(node).ok_or_else(bad)?.0.trim();
    let value = text
        .parse::<f64>()
        .ok()
        .or_else(|| match Scalar::parse_from_cow(Cow::Borrowed(text)) {
            Scalar::Integer(i) => Some(i as f64),
            Scalar::FloatingPoint(f) => Some(f.into_inner()),
            _ => None,
        });
    match value {
        Some(x) if x.is_finite() => Ok(x),
        _ => Err(bad()),
    }
}

/// `origin`: a list (flow or block) of three numbers.
fn triple(node: &MarkedYaml<'_>) -> Result<[f64; 3], MapError> {
    const EXPECTED: &str = "a list of three numbers [x, y, yaw]";
    let items = match &untag(node).data {
        YamlData::Sequence(items) if items.len() == 3 => items,
        _ => {
            return Err(MapError::YamlValue {
                line: node.span.start.line(),
                key: "origin",
                expected: EXPECTED,
                found: describe(node),
            });
        }
    };
    let mut out = [0.0; 3];
    for (o, item) in out.iter_mut().zip(items) {
        *o = number("origin", item, EXPECTED)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests;
