//! [`Path::to_csv`] and [`Path::from_csv`]: a path as CSV text, one row per
//! pose.

use std::fmt::Write as _;

use crate::{Direction, KinematicsError, Path, Pose2};

/// The header line [`Path::to_csv`] writes and [`Path::from_csv`] expects.
pub const PATH_CSV_HEADER: &str = "t,x,y,theta,direction";

/// The columns of a path CSV row, in order.
const COLUMNS: [&str; 5] = ["t", "x", "y", "theta", "direction"];

/// Why [`Path::from_csv`] rejected its input. Lines are numbered from 1
/// (the header is line 1).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PathCsvError {
    /// The first non-blank line is not the expected header.
    #[error("path CSV line {line}: header is {found:?}; expected {PATH_CSV_HEADER:?} (write it with Path::to_csv)")]
    Header {
        /// Line number of the header.
        line: usize,
        /// The header found (empty for an empty input).
        found: String,
    },
    /// A row has the wrong number of fields.
    #[error("path CSV line {line}: {got} fields, expected 5 ({PATH_CSV_HEADER}); separate fields with commas")]
    FieldCount {
        /// Line number.
        line: usize,
        /// The number of fields found.
        got: usize,
    },
    /// A numeric field does not parse as an `f64`.
    #[error("path CSV line {line}, column {column}: {text:?} is not a number; write a decimal such as 1.25")]
    Number {
        /// Line number.
        line: usize,
        /// `"t"`, `"x"`, `"y"` or `"theta"`.
        column: &'static str,
        /// The field's text.
        text: String,
    },
    /// A direction field is neither `forward` nor `reverse` (or is empty on
    /// a row that starts a segment).
    #[error(
        "path CSV line {line}, column direction: {text:?} is not a direction; write forward or reverse (empty only on the last row)"
    )]
    Direction {
        /// Line number.
        line: usize,
        /// The field's text.
        text: String,
    },
    /// The rows parse but do not form a valid [`Path`] (no rows, times
    /// decreasing, non-finite values). `line` is the row of the offending
    /// pose when the error names one.
    #[error("path CSV{}: {source}", .line.map(|l| format!(" line {l}")).unwrap_or_default())]
    Path {
        /// Line number of the offending row, when known.
        line: Option<usize>,
        /// The path constructor's error.
        source: KinematicsError,
    },
}

fn parse_direction(text: &str) -> Option<Direction> {
    if text.eq_ignore_ascii_case("forward") {
        Some(Direction::Forward)
    } else if text.eq_ignore_ascii_case("reverse") {
        Some(Direction::Reverse)
    } else {
        None
    }
}

impl Path {
    /// The path as CSV: the header [`PATH_CSV_HEADER`]
    /// (`t,x,y,theta,direction`), then one row per pose with its arrival
    /// time, position, heading and the direction of the segment leaving it
    /// (`forward` or `reverse`; empty on the last row). Numbers are written
    /// in Rust's shortest round-trip form, so [`Path::from_csv`] gives back
    /// an equal path.
    ///
    /// ```
    /// use ddmr::kinematics::{Path, Point};
    /// # fn main() -> Result<(), Box<dyn std::error::Error>> {
    /// let path = Path::from_points(&[Point::new(0.0, 0.0), Point::new(2.0, 0.0)], 0.0, 0.5)?;
    /// let csv = path.to_csv();
    /// assert_eq!(csv, "t,x,y,theta,direction\n0,0,0,0,forward\n4,2,0,0,\n");
    /// assert_eq!(Path::from_csv(&csv)?, path);
    /// # Ok(()) }
    /// ```
    pub fn to_csv(&self) -> String {
        let mut s = String::with_capacity(32 * (self.len() + 1));
        s.push_str(PATH_CSV_HEADER);
        s.push('\n');
        for (i, (p, t)) in self.poses().iter().zip(self.times()).enumerate() {
            let d = self.directions().get(i).map(ToString::to_string).unwrap_or_default();
            // Writing to a String cannot fail.
            let _ = writeln!(s, "{t},{},{},{},{d}", p.x, p.y, p.theta);
        }
        s
    }

    /// Reads a path written by [`Path::to_csv`]: the header
    /// `t,x,y,theta,direction`, then one row per pose. Blank lines,
    /// surrounding spaces and `\r\n` line ends are accepted; the last row's
    /// direction may be empty (it is ignored if given).
    ///
    /// # Errors
    /// [`PathCsvError`] naming the line (and column) of the first problem,
    /// or wrapping the [`Path::new`] error for rows that do not form a path.
    pub fn from_csv(text: &str) -> Result<Path, PathCsvError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty());
        let (header_line, header) = lines.next().unwrap_or((1, ""));
        let fields: Vec<&str> = header.split(',').map(str::trim).collect();
        if fields != COLUMNS {
            return Err(PathCsvError::Header {
                line: header_line,
                found: header.to_owned(),
            });
        }
        let mut poses = Vec::new();
        let mut times = Vec::new();
        let mut directions = Vec::new();
        let mut row_lines = Vec::new();
        // The direction field of the previous row: it becomes a segment's
        // direction once a further row follows.
        let mut pending: Option<(usize, String)> = None;
        for (line, row) in lines {
            let fields: Vec<&str> = row.split(',').map(str::trim).collect();
            if fields.len() != COLUMNS.len() {
                return Err(PathCsvError::FieldCount {
                    line,
                    got: fields.len(),
                });
            }
            let mut nums = [0.0; 4];
            for (k, num) in nums.iter_mut().enumerate() {
                *num = fields[k].parse().map_err(|_| PathCsvError::Number {
                    line,
                    column: COLUMNS[k],
                    text: fields[k].to_owned(),
                })?;
            }
            let text = fields[4];
            if !text.is_empty() && parse_direction(text).is_none() {
                return Err(PathCsvError::Direction {
                    line,
                    text: text.to_owned(),
                });
            }
            if let Some((prev_line, prev)) = pending.take() {
                let d = parse_direction(&prev).ok_or(PathCsvError::Direction {
                    line: prev_line,
                    text: prev,
                })?;
                directions.push(d);
            }
            pending = Some((line, text.to_owned()));
            let [t, x, y, theta] = nums;
            times.push(t);
            poses.push(Pose2 { x, y, theta });
            row_lines.push(line);
        }
        Path::new(poses, directions, times).map_err(|source| {
            let index = match &source {
                KinematicsError::NonFinitePose { index, .. } | KinematicsError::TimesDecrease { index, .. } => {
                    Some(*index)
                }
                _ => None,
            };
            PathCsvError::Path {
                line: index.and_then(|i| row_lines.get(i).copied()),
                source,
            }
        })
    }
}
