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
pub(crate) use ros::{check_image, check_stem, for_each_cell, read_ros_map, write_file};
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
    /// The YAML could not be parsed (a syntax error, a duplicate key, an
    /// anchor or alias, too deep nesting), or is not a mapping.
    #[error("map YAML, line {line}: {what}")]
    Yaml {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        what: String,
    },
    /// A YAML key whose value has the wrong type (a string where a number
    /// belongs, a list of two where three belong) or lies outside its range.
    #[error("map YAML, line {line}: `{key}` must be {expected}, found {found}")]
    YamlValue {
        /// 1-based line number of the value.
        line: usize,
        /// The key, e.g. `"resolution"`.
        key: &'static str,
        /// What the key takes, e.g. `"a number of metres per pixel, such as 0.05"`.
        expected: &'static str,
        /// What the file has instead.
        found: String,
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
    /// An image name or file stem the writer refuses, so that it never
    /// writes a map its reader would reject or a file outside the folder.
    #[error("cannot write a map with image name {name:?}: {what}")]
    ImageName {
        /// The refused name or stem.
        name: String,
        /// Why it is refused and what to pass instead.
        what: &'static str,
    },
    /// A map file (the YAML or its image) that is not a regular file: a
    /// FIFO, device or directory, which could block or never end.
    #[error("{path} is not a regular file (a directory, FIFO or device); a map's YAML and image must be regular files")]
    NotAFile {
        /// The file.
        path: PathBuf,
    },
    /// A map file larger than the reader accepts.
    #[error(
        "{path} has {bytes} bytes, more than the {max} a map file of at most MAX_CELLS cells may have; the file is probably not a map"
    )]
    FileTooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        bytes: u64,
        /// The limit for this kind of file.
        max: u64,
    },
    /// The YAML names an image outside its own folder, which the loader
    /// refuses unless [`RosMapOptions::with_allow_image_outside_dir`] is set.
    #[error(
        "the map YAML names image {image}, outside the YAML's folder {dir}; move the image next to the YAML, or load with RosMapOptions::with_allow_image_outside_dir(true) if the path is trusted"
    )]
    ImageOutsideMapDir {
        /// The image path as the YAML names it, joined to the YAML's folder.
        image: PathBuf,
        /// The YAML's folder, canonicalised.
        dir: PathBuf,
    },
    /// The map's geometry is not a valid grid.
    #[error("map geometry: {0}")]
    Grid(#[from] GridError),
}
