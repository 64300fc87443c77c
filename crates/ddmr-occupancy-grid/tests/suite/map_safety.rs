//! Map-file safety: every name the writer writes reads back, a FIFO does
//! not block the loader, an image outside the map's folder is refused, and
//! a byte-order mark is stripped.

use std::path::PathBuf;

use ddmr_occupancy_grid::{MapError, OccupancyGrid, Point, RosMapOptions, RosMapYaml};
use proptest::prelude::*;

/// A fresh, empty scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("occupancy-grid-rel-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn small_grid() -> OccupancyGrid {
    let mut g = OccupancyGrid::new(4, 3, 0.5, Point::new(-1.0, 2.0)).unwrap();
    g.set_cell(1, 2, true).unwrap();
    g
}

#[test]
fn image_names_with_quotes_hashes_and_newlines_round_trip_or_are_rejected() {
    for name in [
        "a\" #b.pgm",
        "it's #1.pgm",
        "x\ny.pgm",
        "back\\slash\\\".pgm",
        " lead.pgm",
        "tab\there.pgm",
        "- dash.pgm",
        "[x].pgm",
        "é\u{2028}ü.pgm",
    ] {
        let meta = RosMapYaml::new(name, 0.05, Point::new(1.0, -2.0));
        let text = meta.to_yaml().unwrap();
        assert_eq!(RosMapYaml::parse(&text).unwrap(), meta, "name {name:?}, YAML {text:?}");
    }
    assert!(RosMapYaml::new("", 0.05, Point::origin()).to_yaml().is_err());
}

#[test]
fn saved_maps_load_back_or_are_refused_before_writing() {
    let dir = scratch("save");
    let g = small_grid();
    for stem in ["x\ny", "q\"#r", "it's"] {
        let yaml = g.save_ros_map(&dir, stem).unwrap();
        assert_eq!(
            OccupancyGrid::load_ros_map(&yaml, RosMapOptions::default()).unwrap(),
            g,
            "{stem:?}"
        );
    }
    for stem in ["", "a/b", "..", ".", "sub/../../up"] {
        let e = g.save_ros_map(&dir, stem).unwrap_err();
        assert!(matches!(e, MapError::ImageName { .. }), "{stem:?}: {e}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Whatever the writer accepts, the reader reads back identically.
    #[test]
    fn yaml_writer_output_reads_back(name in any::<String>(), res in 1e-3f64..10.0, ox in -1e3f64..1e3, oy in -1e3f64..1e3, negate in any::<bool>()) {
        let mut meta = RosMapYaml::new(name, res, Point::new(ox, oy));
        meta.negate = negate;
        if let Ok(text) = meta.to_yaml() {
            prop_assert_eq!(RosMapYaml::parse(&text).unwrap(), meta);
        }
    }
}

#[cfg(unix)]
#[test]
fn a_fifo_image_is_refused_without_blocking() {
    let dir = scratch("fifo");
    let fifo = dir.join("map.pgm");
    let status = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(status.success());
    std::fs::write(
        dir.join("m.yaml"),
        "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n",
    )
    .unwrap();
    let e = OccupancyGrid::load_ros_map(dir.join("m.yaml"), RosMapOptions::default()).unwrap_err();
    assert!(
        matches!(&e, MapError::NotAFile { path } if path.ends_with("map.pgm")),
        "{e}"
    );
    // The YAML itself is checked the same way.
    let e = OccupancyGrid::load_ros_map(&fifo, RosMapOptions::default()).unwrap_err();
    assert!(matches!(e, MapError::NotAFile { .. }), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn images_outside_the_yaml_folder_are_refused_by_default() {
    let dir = scratch("escape");
    let inner = dir.join("maps");
    std::fs::create_dir_all(&inner).unwrap();
    let (yaml, pgm) = small_grid().to_ros_map_bytes("x.pgm", true).unwrap();
    std::fs::write(dir.join("outside.pgm"), &pgm).unwrap();
    std::fs::write(inner.join("inside.pgm"), &pgm).unwrap();
    let yaml_out = yaml.replace("image: x.pgm", "image: ../outside.pgm");
    std::fs::write(inner.join("out.yaml"), &yaml_out).unwrap();
    let e = OccupancyGrid::load_ros_map(inner.join("out.yaml"), RosMapOptions::default()).unwrap_err();
    assert!(matches!(e, MapError::ImageOutsideMapDir { .. }), "{e}");
    assert!(e.to_string().contains("with_allow_image_outside_dir"), "{e}");
    let abs = yaml.replace("image: x.pgm", "image: /etc/passwd");
    std::fs::write(inner.join("abs.yaml"), &abs).unwrap();
    let e = OccupancyGrid::load_ros_map(inner.join("abs.yaml"), RosMapOptions::default()).unwrap_err();
    assert!(matches!(e, MapError::ImageOutsideMapDir { .. }), "{e}");
    // Allowed on request.
    let opts = RosMapOptions::default().with_allow_image_outside_dir(true);
    assert_eq!(
        OccupancyGrid::load_ros_map(inner.join("out.yaml"), opts).unwrap(),
        small_grid()
    );
    // Inside the folder, through `..` that comes back in, is fine.
    let back_in = yaml.replace("image: x.pgm", "image: ../maps/inside.pgm");
    std::fs::write(inner.join("in.yaml"), &back_in).unwrap();
    assert_eq!(
        OccupancyGrid::load_ros_map(inner.join("in.yaml"), RosMapOptions::default()).unwrap(),
        small_grid()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_leading_byte_order_mark_is_ignored() {
    let text = "\u{feff}image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n";
    assert_eq!(RosMapYaml::parse(text).unwrap().image, "m.pgm");
    let dir = scratch("bom");
    let (yaml, pgm) = small_grid().to_ros_map_bytes("m.pgm", false).unwrap();
    std::fs::write(dir.join("m.pgm"), &pgm).unwrap();
    std::fs::write(dir.join("m.yaml"), format!("\u{feff}{yaml}")).unwrap();
    assert_eq!(
        OccupancyGrid::load_ros_map(dir.join("m.yaml"), RosMapOptions::default()).unwrap(),
        small_grid()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
