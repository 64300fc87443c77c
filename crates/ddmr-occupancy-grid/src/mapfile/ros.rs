//! The conversion between a grid and a ROS map (a PGM image plus its YAML
//! metadata).

use std::path::{Path as FsPath, PathBuf};

use super::{MapError, MapMode, PgmImage, RosMapYaml};
use crate::Point;
use crate::error::GridError;
use crate::grid::OccupancyGrid;

/// Options for turning a ROS map into a binary grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RosMapOptions {
    /// Whether unknown pixels (between the thresholds) become occupied
    /// (default `true`: a planner must not drive into unexplored space).
    pub unknown_is_occupied: bool,
    /// Whether [`OccupancyGrid::load_ros_map`] may read an image outside
    /// the YAML's folder (an absolute path, `..`, or a symbolic link that
    /// leads out); default `false`, so a map file cannot make the loader
    /// read arbitrary files.
    pub allow_image_outside_dir: bool,
}

impl Default for RosMapOptions {
    fn default() -> Self {
        Self {
            unknown_is_occupied: true,
            allow_image_outside_dir: false,
        }
    }
}

impl RosMapOptions {
    /// Unknown pixels occupied, images only from the YAML's folder.
    pub fn new() -> Self {
        Self::default()
    }

    /// With unknown pixels treated as `occupied` or free.
    #[must_use]
    pub fn with_unknown_is_occupied(mut self, occupied: bool) -> Self {
        self.unknown_is_occupied = occupied;
        self
    }

    /// With images outside the YAML's folder allowed (`true`) or refused
    /// with [`MapError::ImageOutsideMapDir`] (`false`, the default). Allow
    /// them only for map files you trust.
    #[must_use]
    pub fn with_allow_image_outside_dir(mut self, allow: bool) -> Self {
        self.allow_image_outside_dir = allow;
        self
    }
}

/// The largest map YAML [`OccupancyGrid::load_ros_map`] reads, bytes.
const MAX_YAML_BYTES: u64 = 1 << 20;

/// The largest PGM image it reads: [`MAX_CELLS`](crate::MAX_CELLS) pixels
/// of up to eight bytes each (an ASCII `65535` and its separators), plus
/// room for the header and comments.
const MAX_PGM_BYTES: u64 = 8 * crate::MAX_CELLS as u64 + (1 << 20);

/// An I/O error reading `path`.
fn read_error(path: &FsPath, e: &std::io::Error) -> MapError {
    MapError::Io {
        action: "read",
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// The bytes of `path`, which must be a regular file of at most `max`
/// bytes (checked before opening, so a FIFO never blocks, and again on the
/// open file).
fn read_regular(path: &FsPath, max: u64) -> Result<Vec<u8>, MapError> {
    use std::io::Read as _;
    let check = |meta: &std::fs::Metadata| {
        if !meta.is_file() {
            return Err(MapError::NotAFile {
                path: path.to_path_buf(),
            });
        }
        if meta.len() > max {
            return Err(MapError::FileTooLarge {
                path: path.to_path_buf(),
                bytes: meta.len(),
                max,
            });
        }
        Ok(())
    };
    check(&std::fs::metadata(path).map_err(|e| read_error(path, &e))?)?;
    let file = std::fs::File::open(path).map_err(|e| read_error(path, &e))?;
    check(&file.metadata().map_err(|e| read_error(path, &e))?)?;
    let mut bytes = Vec::new();
    file.take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| read_error(path, &e))?;
    if bytes.len() as u64 > max {
        return Err(MapError::FileTooLarge {
            path: path.to_path_buf(),
            bytes: bytes.len() as u64,
            max,
        });
    }
    Ok(bytes)
}

/// Checks that `stem` is a plain file name, so `<dir>/<stem>.yaml` and its
/// image land in `dir`.
pub(crate) fn check_stem(stem: &str) -> Result<(), MapError> {
    let what = if stem.is_empty() {
        "the file stem is empty; pass a name such as \"map\""
    } else if stem.contains(['/', '\\']) {
        "the file stem contains a path separator; pass a plain name and choose the folder with `dir`"
    } else if stem == "." || stem == ".." {
        "the file stem is `.` or `..`; pass a plain name such as \"map\""
    } else if stem.contains('\0') {
        "the file stem contains a NUL character, which no file name may hold"
    } else {
        return Ok(());
    };
    Err(MapError::ImageName {
        name: stem.to_string(),
        what,
    })
}

/// Reads a ROS map's YAML at `yaml_path` and the image it names (see
/// [`OccupancyGrid::load_ros_map`] for the checks).
pub(crate) fn read_ros_map(yaml_path: &FsPath, allow_outside: bool) -> Result<(RosMapYaml, PgmImage), MapError> {
    let text = read_regular(yaml_path, MAX_YAML_BYTES)?;
    let text = String::from_utf8(text).map_err(|e| MapError::Yaml {
        line: 1 + e.as_bytes()[..e.utf8_error().valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count(),
        what: "the file is not valid UTF-8 text".into(),
    })?;
    // The saphyr crate parses the YAML now (RosMapYaml::parse); the size cap above bounds its work.
    let meta = RosMapYaml::parse(&text)?;
    let dir = match yaml_path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => FsPath::new("."),
    };
    let image_path = dir.join(&meta.image);
    let image_path = if allow_outside {
        image_path
    } else {
        let canonical_dir = std::fs::canonicalize(dir).map_err(|e| read_error(dir, &e))?;
        let canonical = std::fs::canonicalize(&image_path).map_err(|e| read_error(&image_path, &e))?;
        if !canonical.starts_with(&canonical_dir) {
            return Err(MapError::ImageOutsideMapDir {
                image: image_path,
                dir: canonical_dir,
            });
        }
        canonical
    };
    let image = PgmImage::parse(&read_regular(&image_path, MAX_PGM_BYTES)?)?;
    Ok((meta, image))
}

/// An all-free grid with the map's geometry, after checking the metadata
/// and that the image holds one pixel per cell.
pub(crate) fn check_image(image: &PgmImage, meta: &RosMapYaml) -> Result<OccupancyGrid, MapError> {
    meta.check()?;
    let origin = Point::new(meta.origin[0], meta.origin[1]);
    let g = OccupancyGrid::new(image.width, image.height, meta.resolution, origin)?;
    if image.pixels.len() != image.width * image.height {
        return Err(GridError::SizeMismatch {
            expected: image.width * image.height,
            got: image.pixels.len(),
        }
        .into());
    }
    Ok(g)
}

/// Calls `f(ix, iy, cell)` for every pixel of a trinary or scale map (image
/// row 0 is the top row, `iy = height - 1`), with `cell` `Some(true)` for
/// occupied (`p > occupied_thresh`), `Some(false)` for free (`p <
/// free_thresh`) and `None` for unknown, `p` being the pixel's occupancy
/// probability. The image must hold one pixel per cell ([`check_image`]).
pub(crate) fn for_each_cell(image: &PgmImage, meta: &RosMapYaml, mut f: impl FnMut(usize, usize, Option<bool>)) {
    let max = f64::from(image.maxval.max(1));
    for row in 0..image.height {
        let iy = image.height - 1 - row;
        for ix in 0..image.width {
            let v = f64::from(image.pixels[row * image.width + ix]);
            let p = if meta.negate { v / max } else { (max - v) / max };
            let cell = if p > meta.occupied_thresh {
                Some(true)
            } else if p < meta.free_thresh {
                Some(false)
            } else {
                None
            };
            f(ix, iy, cell);
        }
    }
}

/// Writes `bytes` to `path`, naming the file in the error.
pub(crate) fn write_file(path: PathBuf, bytes: &[u8]) -> Result<PathBuf, MapError> {
    std::fs::write(&path, bytes).map_err(|e| MapError::Io {
        action: "write",
        path: path.clone(),
        message: e.to_string(),
    })?;
    Ok(path)
}

impl OccupancyGrid {
    /// A grid from a decoded PGM image and its YAML metadata.
    ///
    /// # Errors
    /// [`MapError::Grid`] when the resolution or origin is invalid.
    pub fn from_ros_map(image: &PgmImage, meta: &RosMapYaml, options: RosMapOptions) -> Result<Self, MapError> {
        if meta.mode == MapMode::Raw {
            return Err(MapError::Metadata {
                what: "mode raw holds cell values, not occupancy (this crate writes cost layers so); read it with Costmap::load, or give the map mode trinary".into(),
            });
        }
        let mut g = check_image(image, meta)?;
        for_each_cell(image, meta, |ix, iy, cell| {
            if cell.unwrap_or(options.unknown_is_occupied) {
                g.set_bit(iy * image.width + ix, true);
            }
        });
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
    /// (relative to the YAML's directory). Only regular files are read (a
    /// FIFO or device is refused before it is opened), and by default only
    /// an image inside the YAML's folder once both paths are canonicalised
    /// (see [`RosMapOptions::with_allow_image_outside_dir`]).
    ///
    /// # Errors
    /// [`MapError::Io`] naming the file that could not be read,
    /// [`MapError::NotAFile`], [`MapError::FileTooLarge`],
    /// [`MapError::ImageOutsideMapDir`], and any parse error.
    pub fn load_ros_map(yaml_path: impl AsRef<FsPath>, options: RosMapOptions) -> Result<Self, MapError> {
        let (meta, image) = read_ros_map(yaml_path.as_ref(), options.allow_image_outside_dir)?;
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
    /// PGM bytes (binary P5 when `binary`, else ASCII P2). The YAML reads
    /// back with [`RosMapYaml::parse`] to the same metadata.
    ///
    /// # Errors
    /// As [`RosMapYaml::to_yaml`] (an empty image name).
    pub fn to_ros_map_bytes(&self, image_name: &str, binary: bool) -> Result<(String, Vec<u8>), MapError> {
        let meta = RosMapYaml::new(image_name, self.resolution(), self.origin());
        Ok((meta.to_yaml()?, self.to_pgm().encode(binary)))
    }

    /// Writes `<dir>/<stem>.yaml` and `<dir>/<stem>.pgm` (binary P5), which
    /// [`OccupancyGrid::load_ros_map`] reads back to this grid.
    ///
    /// # Errors
    /// [`MapError::ImageName`] before writing anything when `stem` is not a
    /// plain file name (empty, `.`, `..`, or with a path separator or NUL),
    /// and [`MapError::Io`] naming the file that could not be written.
    pub fn save_ros_map(&self, dir: impl AsRef<FsPath>, stem: &str) -> Result<PathBuf, MapError> {
        check_stem(stem)?;
        let dir = dir.as_ref();
        let image_name = format!("{stem}.pgm");
        let (yaml, pgm) = self.to_ros_map_bytes(&image_name, true)?;
        write_file(dir.join(&image_name), &pgm)?;
        write_file(dir.join(format!("{stem}.yaml")), yaml.as_bytes())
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
