//! The error of every recording writer.

use std::path::PathBuf;

/// Why a recording could not be made or written.
///
/// A writer that fails leaves no file at the destination: it writes a
/// temporary file beside it and renames it only when it is complete.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RecordingError {
    /// The record holds no trajectory sample, so there is nothing to show.
    #[error("the navigation record has no trajectory samples: record a run that took at least its start state")]
    NoSamples,
    /// A value that must be finite is not.
    #[error("{what} is {value}, not finite: a recording needs finite times and poses")]
    NotFinite {
        /// What the value is.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A time before zero: MCAP stamps are unsigned nanoseconds.
    #[error("{what} is {value} s, before 0: MCAP stamps are nanoseconds since 0, start the run's clock at 0 or later")]
    NegativeTime {
        /// What the time is.
        what: &'static str,
        /// The time, seconds.
        value: f64,
    },
    /// A setting out of its range.
    #[error("{name} = {value} is out of range: {expected}")]
    Setting {
        /// The setting's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// The recording would exceed a size cap.
    #[error(
        "the recording would hold {count} {what}, more than the cap of {cap}: lower the frame rate or record a shorter run"
    )]
    TooLarge {
        /// What is counted.
        what: &'static str,
        /// How many there would be.
        count: usize,
        /// The cap.
        cap: usize,
    },
    /// A file could not be written (or renamed into place).
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The MCAP writer failed.
    #[error("the MCAP writer failed: {0}")]
    Mcap(String),
}
