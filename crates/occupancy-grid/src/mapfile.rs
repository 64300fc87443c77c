//! Map files: the ROS `map_server` format (a PGM image, binary P5 or ASCII
//! P2, plus a YAML file) and a plain-text format for tests.
//!
//! The ROS format is described on the `map_server` page of the ROS wiki: the
//! YAML keys `image`, `resolution`, `origin: [x, y, yaw]`, `negate`,
//! `occupied_thresh` and `free_thresh`; a pixel of value `v` (of `maxval`)
//! has occupancy probability `p = (maxval - v) / maxval` (or `v / maxval`
//! when `negate` is set); `p > occupied_thresh` is occupied, `p <
//! free_thresh` free, anything between unknown. Image row 0 is the top of
//! the map (largest y); the origin is the world pose of the lower-left pixel.
//!
//! Every reader returns a [`MapError`] that says what is wrong and where
//! (byte offset, or line and column) instead of panicking, on any input.

use std::path::PathBuf;

use crate::error::GridError;

mod pgm;
mod ros;
mod text;
mod yaml;

pub use pgm::PgmImage;
pub use ros::RosMapOptions;
pub use yaml::{MapMode, RosMapYaml};

/// Why a map file could not be read or written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MapError {
    /// Reading or writing a file failed.
    #[error("cannot {action} {path}: {message}")]
    Io {
        /// `"read"` or `"write"`.
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// A PGM image is malformed.
    #[error("PGM image, byte {offset}: {what}")]
    Pgm {
        /// Byte offset of the problem in the file.
        offset: usize,
        /// What is wrong.
        what: String,
    },
    /// A PGM image ends before all its pixels.
    #[error("PGM image is truncated: {width} x {height} pixels need {expected} bytes of pixel data, found {found}")]
    PgmTruncated {
        /// Image width.
        width: usize,
        /// Image height.
        height: usize,
        /// Bytes (P5) or values (P2) the header promises.
        expected: usize,
        /// Bytes or values present.
        found: usize,
    },
    /// A PGM image with more pixels than a grid may have.
    #[error("PGM image of {width} x {height} pixels exceeds the {max}-cell limit; the header is probably corrupt")]
    PgmTooLarge {
        /// Image width from the header.
        width: usize,
        /// Image height from the header.
        height: usize,
        /// [`MAX_CELLS`](crate::MAX_CELLS).
        max: usize,
    },
    /// A YAML line could not be parsed.
    #[error("map YAML, line {line}: {what}")]
    Yaml {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        what: String,
    },
    /// Map metadata (from YAML or built in code) that is inconsistent.
    #[error("map metadata: {what}")]
    Metadata {
        /// What is wrong.
        what: String,
    },
    /// A required YAML key is absent.
    #[error("map YAML has no `{key}` key; a ROS map YAML needs image, resolution and origin")]
    MissingKey {
        /// The missing key.
        key: &'static str,
    },
    /// A text map is malformed.
    #[error("text map, line {line}, column {column}: {what}")]
    Text {
        /// 1-based line number.
        line: usize,
        /// 1-based column (character) number.
        column: usize,
        /// What is wrong.
        what: String,
    },
    /// The map's geometry is not a valid grid.
    #[error("map geometry: {0}")]
    Grid(#[from] GridError),
}
