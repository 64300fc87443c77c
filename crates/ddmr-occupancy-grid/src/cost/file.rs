//! Cost layers as map files: a `map_server` YAML with `mode: raw` and a PGM
//! whose pixels are the costs, and occupancy maps read into cost layers.

use std::path::{Path as FsPath, PathBuf};

use super::{Costmap, InflationConfig};
use crate::Point;
use crate::grid::OccupancyGrid;
use crate::mapfile::{
    MapError, MapMode, PgmImage, RosMapYaml, check_image, check_stem, for_each_cell, read_ros_map, write_file,
};

impl Costmap {
    /// The costs as an 8-bit PGM image (maxval 255), one cost per pixel,
    /// image row 0 the top row of the map (as `map_server` images are).
    pub fn to_pgm(&self) -> PgmImage {
        let (w, h) = (self.width, self.height);
        let mut pixels = Vec::with_capacity(w * h);
        for row in 0..h {
            let iy = h - 1 - row;
            pixels.extend(self.costs[iy * w..(iy + 1) * w].iter().map(|&c| u16::from(c)));
        }
        PgmImage {
            width: w,
            height: h,
            maxval: 255,
            pixels,
        }
    }

    /// The map YAML naming `image_name`, with `mode: raw` (the pixel values
    /// are the cell values, as `map_server` defines the mode), the
    /// resolution and the origin, and the PGM bytes (binary P5 when
    /// `binary`, else ASCII P2). [`Costmap::from_bytes`] reads them back to
    /// this costmap.
    ///
    /// # Errors
    /// As [`RosMapYaml::to_yaml`] (an empty image name).
    pub fn to_ros_map_bytes(&self, image_name: &str, binary: bool) -> Result<(String, Vec<u8>), MapError> {
        let mut meta = RosMapYaml::new(image_name, self.resolution, self.origin);
        meta.mode = MapMode::Raw;
        Ok((meta.to_yaml()?, self.to_pgm().encode(binary)))
    }

    /// Writes `<dir>/<stem>.yaml` and `<dir>/<stem>.pgm` (binary P5, `mode:
    /// raw`), which [`Costmap::load`] reads back to this costmap; returns
    /// the YAML's path.
    ///
    /// # Errors
    /// [`MapError::ImageName`] before writing anything when `stem` is not a
    /// plain file name, and [`MapError::Io`] naming the file that could not
    /// be written.
    pub fn save(&self, dir: impl AsRef<FsPath>, stem: &str) -> Result<PathBuf, MapError> {
        check_stem(stem)?;
        let dir = dir.as_ref();
        let image_name = format!("{stem}.pgm");
        let (yaml, pgm) = self.to_ros_map_bytes(&image_name, true)?;
        write_file(dir.join(&image_name), &pgm)?;
        write_file(dir.join(format!("{stem}.yaml")), yaml.as_bytes())
    }

    /// A costmap from a decoded cost image and its metadata: `mode: raw`,
    /// not negated, maxval at most 255; each pixel is a cost.
    ///
    /// # Errors
    /// [`MapError::Metadata`] for another mode (with the hint to use
    /// [`Costmap::from_ros_map`]), a negated image or a maxval above 255,
    /// and [`MapError::Grid`] for a bad geometry.
    pub fn from_cost_image(image: &PgmImage, meta: &RosMapYaml) -> Result<Self, MapError> {
        if meta.mode != MapMode::Raw {
            return Err(MapError::Metadata {
                what: format!(
                    "a cost layer file has mode raw, this one has mode {}; inflate an occupancy map with Costmap::from_ros_map or Costmap::load_inflated",
                    meta.mode.as_str()
                ),
            });
        }
        if meta.negate {
            return Err(MapError::Metadata {
                what: "a cost layer file is not negated (negate: 0): its pixels are the costs".into(),
            });
        }
        if image.maxval > 255 {
            return Err(MapError::Metadata {
                what: format!(
                    "a cost layer image has maxval 255 at most (one byte per cost), this one {}",
                    image.maxval
                ),
            });
        }
        check_image(image, meta)?;
        let (w, h) = (image.width, image.height);
        let mut costs = vec![0u8; w * h];
        for row in 0..h {
            let iy = h - 1 - row;
            for (c, &v) in costs[iy * w..(iy + 1) * w]
                .iter_mut()
                .zip(&image.pixels[row * w..(row + 1) * w])
            {
                // maxval <= 255 and every pixel <= maxval (PgmImage::parse checks it).
                *c = u8::try_from(v).unwrap_or(u8::MAX);
            }
        }
        let origin = Point::new(meta.origin[0], meta.origin[1]);
        Ok(Self::with_geometry(w, h, meta.resolution, origin, costs))
    }

    /// A costmap from the bytes of a cost layer file: YAML text and PGM
    /// image, as [`Costmap::to_ros_map_bytes`] writes them.
    ///
    /// # Errors
    /// Any parse error, and those of [`Costmap::from_cost_image`].
    pub fn from_bytes(yaml: &str, pgm: &[u8]) -> Result<Self, MapError> {
        Self::from_cost_image(&PgmImage::parse(pgm)?, &RosMapYaml::parse(yaml)?)
    }

    /// Loads a cost layer file written by [`Costmap::save`] (or any `mode:
    /// raw` map of 8-bit costs), with the safety checks of
    /// [`OccupancyGrid::load_ros_map`]: regular files only, of bounded size,
    /// the image inside the YAML's folder.
    ///
    /// # Errors
    /// The I/O and parse errors of [`OccupancyGrid::load_ros_map`], and
    /// those of [`Costmap::from_cost_image`].
    pub fn load(yaml_path: impl AsRef<FsPath>) -> Result<Self, MapError> {
        let (meta, image) = read_ros_map(yaml_path.as_ref(), false)?;
        Self::from_cost_image(&image, &meta)
    }

    /// The cost layer of a trinary or scale ROS occupancy map: pixels above
    /// `occupied_thresh` are obstacles, below `free_thresh` free, the rest
    /// unknown, treated by `config`'s [`UnknownCells`](super::UnknownCells)
    /// policy.
    ///
    /// # Errors
    /// [`MapError::Metadata`] for a `mode: raw` file (a cost layer already:
    /// read it with [`Costmap::from_cost_image`]), and the metadata and
    /// geometry errors of [`OccupancyGrid::from_ros_map`].
    pub fn from_ros_map(image: &PgmImage, meta: &RosMapYaml, config: &InflationConfig) -> Result<Self, MapError> {
        if meta.mode == MapMode::Raw {
            return Err(MapError::Metadata {
                what: "mode raw is a cost layer already; read it with Costmap::from_cost_image or Costmap::load".into(),
            });
        }
        let mut grid = check_image(image, meta)?;
        let mut unknown = OccupancyGrid::blank(grid.width(), grid.height(), grid.resolution(), grid.origin());
        let w = image.width;
        for_each_cell(image, meta, |ix, iy, cell| match cell {
            Some(true) => grid.set_bit(iy * w + ix, true),
            Some(false) => {}
            None => unknown.set_bit(iy * w + ix, true),
        });
        Ok(super::inflation::inflate(&grid, &unknown, config))
    }

    /// Loads a trinary or scale ROS occupancy map (its YAML and the image it
    /// names, with the checks of [`OccupancyGrid::load_ros_map`]) and
    /// inflates it as [`Costmap::from_ros_map`] does.
    ///
    /// # Errors
    /// The I/O and parse errors of [`OccupancyGrid::load_ros_map`], and
    /// those of [`Costmap::from_ros_map`].
    pub fn load_inflated(yaml_path: impl AsRef<FsPath>, config: &InflationConfig) -> Result<Self, MapError> {
        let (meta, image) = read_ros_map(yaml_path.as_ref(), false)?;
        Self::from_ros_map(&image, &meta, config)
    }
}
