//! The conversion between a grid and a ROS map (a PGM image plus its YAML
//! metadata).

use std::path::{Path as FsPath, PathBuf};

use super::{MapError, PgmImage, RosMapYaml};
use crate::Point;
use crate::error::GridError;
use crate::grid::OccupancyGrid;

/// Options for turning a ROS map into a binary grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RosMapOptions {
    /// Whether unknown pixels (between the thresholds) become occupied
    /// (default `true`: a planner must not drive into unexplored space).
    pub unknown_is_occupied: bool,
}

impl Default for RosMapOptions {
    fn default() -> Self {
        Self {
            unknown_is_occupied: true,
        }
    }
}

impl RosMapOptions {
    /// Unknown pixels occupied.
    pub fn new() -> Self {
        Self::default()
    }

    /// With unknown pixels treated as `occupied` or free.
    #[must_use]
    pub fn with_unknown_is_occupied(mut self, occupied: bool) -> Self {
        self.unknown_is_occupied = occupied;
        self
    }
}

impl OccupancyGrid {
    /// A grid from a decoded PGM image and its YAML metadata.
    ///
    /// # Errors
    /// [`MapError::Grid`] when the resolution or origin is invalid.
    pub fn from_ros_map(image: &PgmImage, meta: &RosMapYaml, options: RosMapOptions) -> Result<Self, MapError> {
        meta.check()?;
        let origin = Point::new(meta.origin[0], meta.origin[1]);
        let mut g = OccupancyGrid::new(image.width, image.height, meta.resolution, origin)?;
        if image.pixels.len() != image.width * image.height {
            return Err(GridError::SizeMismatch {
                expected: image.width * image.height,
                got: image.pixels.len(),
            }
            .into());
        }
        let max = f64::from(image.maxval.max(1));
        for row in 0..image.height {
            let iy = image.height - 1 - row;
            for ix in 0..image.width {
                let v = f64::from(image.pixels[row * image.width + ix]);
                let p = if meta.negate { v / max } else { (max - v) / max };
                let occupied = if p > meta.occupied_thresh {
                    true
                } else if p < meta.free_thresh {
                    false
                } else {
                    options.unknown_is_occupied
                };
                if occupied {
                    g.set_cell(ix, iy, true)?;
                }
            }
        }
        Ok(g)
    }

    /// A grid from the bytes of a ROS map: YAML text and PGM image.
    ///
    /// # Errors
    /// Any [`MapError`] from parsing either file.
    pub fn from_ros_map_bytes(yaml: &str, pgm: &[u8], options: RosMapOptions) -> Result<Self, MapError> {
        let meta = RosMapYaml::parse(yaml)?;
        let image = PgmImage::parse(pgm)?;
        Self::from_ros_map(&image, &meta, options)
    }

    /// Loads a ROS map from its YAML file, reading the image it names
    /// (relative to the YAML's directory).
    ///
    /// # Errors
    /// [`MapError::Io`] naming the file that could not be read, and any
    /// parse error.
    pub fn load_ros_map(yaml_path: impl AsRef<FsPath>, options: RosMapOptions) -> Result<Self, MapError> {
        let yaml_path = yaml_path.as_ref();
        let read = |p: &FsPath| {
            std::fs::read(p).map_err(|e| MapError::Io {
                action: "read",
                path: p.to_path_buf(),
                message: e.to_string(),
            })
        };
        let text = read(yaml_path)?;
        let text = String::from_utf8(text).map_err(|e| MapError::Yaml {
            line: 1 + e.as_bytes()[..e.utf8_error().valid_up_to()]
                .iter()
                .filter(|&&b| b == b'\n')
                .count(),
            what: "the file is not valid UTF-8 text".into(),
        })?;
        let meta = RosMapYaml::parse(&text)?;
        let image_path = yaml_path.parent().unwrap_or(FsPath::new("")).join(&meta.image);
        let image = PgmImage::parse(&read(&image_path)?)?;
        Self::from_ros_map(&image, &meta, options)
    }

    /// The grid as a PGM image in `map_saver`'s values: 0 occupied, 254 free.
    pub fn to_pgm(&self) -> PgmImage {
        let (w, h) = (self.width(), self.height());
        let mut pixels = Vec::with_capacity(w * h);
        for row in 0..h {
            let iy = h - 1 - row;
            for ix in 0..w {
                pixels.push(if self.is_occupied_cell(ix, iy) { 0 } else { 254 });
            }
        }
        PgmImage {
            width: w,
            height: h,
            maxval: 255,
            pixels,
        }
    }

    /// The grid as ROS map files: YAML text naming `image_name`, and the
    /// PGM bytes (binary P5 when `binary`, else ASCII P2).
    pub fn to_ros_map_bytes(&self, image_name: &str, binary: bool) -> (String, Vec<u8>) {
        let meta = RosMapYaml::new(image_name, self.resolution(), self.origin());
        (meta.to_yaml(), self.to_pgm().encode(binary))
    }

    /// Writes `<dir>/<stem>.yaml` and `<dir>/<stem>.pgm` (binary P5).
    ///
    /// # Errors
    /// [`MapError::Io`] naming the file that could not be written.
    pub fn save_ros_map(&self, dir: impl AsRef<FsPath>, stem: &str) -> Result<PathBuf, MapError> {
        let dir = dir.as_ref();
        let image_name = format!("{stem}.pgm");
        let (yaml, pgm) = self.to_ros_map_bytes(&image_name, true);
        let write = |p: PathBuf, bytes: &[u8]| {
            std::fs::write(&p, bytes).map_err(|e| MapError::Io {
                action: "write",
                path: p.clone(),
                message: e.to_string(),
            })?;
            Ok::<PathBuf, MapError>(p)
        };
        write(dir.join(&image_name), &pgm)?;
        write(dir.join(format!("{stem}.yaml")), yaml.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trinary_thresholds_and_row_order() {
        // Top row: occupied, free, unknown; bottom row: free, occupied, free.
        let img = PgmImage {
            width: 3,
            height: 2,
            maxval: 255,
            pixels: vec![0, 254, 205, 254, 0, 254],
        };
        let meta = RosMapYaml::new("m.pgm", 0.5, Point::new(-1.0, -1.0));
        let g = OccupancyGrid::from_ros_map(&img, &meta, RosMapOptions::default()).unwrap();
        assert!(g.is_occupied_cell(0, 1) && !g.is_occupied_cell(1, 1) && g.is_occupied_cell(2, 1));
        assert!(!g.is_occupied_cell(0, 0) && g.is_occupied_cell(1, 0) && !g.is_occupied_cell(2, 0));
        let g = OccupancyGrid::from_ros_map(&img, &meta, RosMapOptions::new().with_unknown_is_occupied(false)).unwrap();
        assert!(!g.is_occupied_cell(2, 1));
        let mut neg = meta.clone();
        neg.negate = true;
        let g = OccupancyGrid::from_ros_map(&img, &neg, RosMapOptions::default()).unwrap();
        assert!(!g.is_occupied_cell(0, 1) && g.is_occupied_cell(1, 1));
    }
}
