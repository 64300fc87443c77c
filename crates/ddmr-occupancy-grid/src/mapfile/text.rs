//! The plain-text map format for tests.

use super::MapError;
use crate::Point;
use crate::grid::{MAX_CELLS, OccupancyGrid};

impl OccupancyGrid {
    /// Parses a text map: one line per row, the first line the top row
    /// (largest y), `.` free and `#` occupied. Trailing blank lines and
    /// `\r` line ends are accepted; every row must have the same length.
    ///
    /// # Errors
    /// [`MapError::Text`] with the line and column of a bad character or a
    /// row of the wrong length, [`MapError::Grid`] for a bad geometry or
    /// an empty map.
    pub fn from_text(text: &str, resolution: f64, origin: Point) -> Result<Self, MapError> {
        let mut rows: Vec<&str> = text.lines().map(|l| l.strip_suffix('\r').unwrap_or(l)).collect();
        while rows.last().is_some_and(|r| r.trim().is_empty()) {
            rows.pop();
        }
        let height = rows.len();
        let width = rows.first().map_or(0, |r| r.chars().count());
        let mut cells = Vec::with_capacity(width.saturating_mul(height).min(MAX_CELLS));
        for (i, row) in rows.iter().enumerate() {
            let mut n = 0;
            for (j, c) in row.chars().enumerate() {
                n += 1;
                if j >= width {
                    break;
                }
                cells.push(match c {
                    '.' => false,
                    '#' => true,
                    other => {
                        return Err(MapError::Text {
                            line: i + 1,
                            column: j + 1,
                            what: format!("unexpected character {other:?}; use '.' for free and '#' for occupied"),
                        });
                    }
                });
            }
            if n != width {
                return Err(MapError::Text {
                    line: i + 1,
                    column: n.min(width) + 1,
                    what: format!(
                        "row has {n} cells but the first row has {width}; every row must have the same length"
                    ),
                });
            }
        }
        // Text rows go top to bottom; the grid's row 0 is the bottom.
        let mut g = OccupancyGrid::new(width, height, resolution, origin)?;
        for (k, &c) in cells.iter().enumerate() {
            if c {
                g.set_cell(k % width, height - 1 - k / width, true)?;
            }
        }
        Ok(g)
    }

    /// The grid as a text map (see [`OccupancyGrid::from_text`]), one
    /// `\n`-terminated line per row, top row first.
    pub fn to_text(&self) -> String {
        let (w, h) = (self.width(), self.height());
        let mut s = String::with_capacity((w + 1) * h);
        for row in 0..h {
            let iy = h - 1 - row;
            for ix in 0..w {
                s.push(if self.is_occupied_cell(ix, iy) { '#' } else { '.' });
            }
            s.push('\n');
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::GridError;

    #[test]
    fn text_errors_say_where() {
        let e = OccupancyGrid::from_text("..#\n.x.\n", 1.0, Point::origin()).unwrap_err();
        assert!(matches!(e, MapError::Text { line: 2, column: 2, .. }), "{e}");
        let e = OccupancyGrid::from_text("..#\n..\n", 1.0, Point::origin()).unwrap_err();
        assert!(matches!(e, MapError::Text { line: 2, column: 3, .. }), "{e}");
        let e = OccupancyGrid::from_text("..#\n....\n", 1.0, Point::origin()).unwrap_err();
        assert!(matches!(e, MapError::Text { line: 2, .. }), "{e}");
        let e = OccupancyGrid::from_text("\n\n", 1.0, Point::origin()).unwrap_err();
        assert!(matches!(e, MapError::Grid(GridError::EmptyGrid { .. })));
        let g = OccupancyGrid::from_text("#..\r\n...\r\n\r\n", 1.0, Point::origin()).unwrap();
        assert!(g.is_occupied_cell(0, 1) && g.count_occupied() == 1);
    }
}
