//! Map files: round trips, a real ROS map, and fuzzing the readers.

use crate::strategies;

use std::path::PathBuf;

use ddmr_occupancy_grid::{MapError, OccupancyGrid, PgmImage, Point, RosMapOptions, RosMapYaml, World};
use proptest::prelude::*;
use strategies::small_grid;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Grid -> PGM (P5 and P2) + YAML -> grid is the identity, geometry included.
    #[test]
    fn ros_map_round_trip(grid in small_grid(), binary in any::<bool>()) {
        let (yaml, pgm) = grid.to_ros_map_bytes("map.pgm", binary).unwrap();
        prop_assert_eq!(&pgm[..2], if binary { b"P5" } else { b"P2" });
        let back = OccupancyGrid::from_ros_map_bytes(&yaml, &pgm, RosMapOptions::default()).unwrap();
        prop_assert_eq!(back, grid);
    }

    /// Grid -> text -> grid is the identity.
    #[test]
    fn text_round_trip(grid in small_grid()) {
        let text = grid.to_text();
        let back = OccupancyGrid::from_text(&text, grid.resolution(), grid.origin()).unwrap();
        prop_assert_eq!(back, grid);
    }

    /// PGM images with any maxval (8- and 16-bit samples) survive encoding.
    #[test]
    fn pgm_round_trip(w in 1usize..20, h in 1usize..20, maxval in 1u16..=65535, seed in any::<u64>(), binary in any::<bool>()) {
        let mut x = seed;
        let pixels = (0..w * h).map(|_| {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((x >> 33) % (u64::from(maxval) + 1)) as u16
        }).collect();
        let img = PgmImage { width: w, height: h, maxval, pixels };
        prop_assert_eq!(PgmImage::parse(&img.encode(binary)).unwrap(), img);
    }

    /// Random bytes never make a reader panic.
    #[test]
    fn readers_never_panic_on_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let _ = PgmImage::parse(&bytes);
        let text = String::from_utf8_lossy(&bytes);
        let _ = RosMapYaml::parse(&text);
        let _ = OccupancyGrid::from_text(&text, 0.1, Point::origin());
        let _ = OccupancyGrid::from_ros_map_bytes(&text, &bytes, RosMapOptions::default());
    }

    /// Random bytes behind a valid-looking header never make the PGM reader
    /// panic, and whatever it accepts is consistent.
    #[test]
    fn pgm_reader_never_panics_on_plausible_headers(
        magic in prop_oneof![Just("P5"), Just("P2")],
        w in 0usize..70000, h in 0usize..70000, maxval in 0u32..70000,
        body in proptest::collection::vec(any::<u8>(), 0..400),
    ) {
        let mut bytes = format!("{magic}\n# c\n{w} {h}\n{maxval}\n").into_bytes();
        bytes.extend(body);
        if let Ok(img) = PgmImage::parse(&bytes) {
            prop_assert_eq!(img.pixels.len(), img.width * img.height);
            prop_assert!(img.pixels.iter().all(|&v| v <= img.maxval));
        }
    }

    /// Truncating or corrupting one byte of a valid map file never panics,
    /// and a truncation that cuts into the image data is rejected.
    #[test]
    fn corrupted_map_files_never_panic(grid in small_grid(), cut in 0.0f64..1.0, pos in 0.0f64..1.0, byte in any::<u8>(), binary in any::<bool>()) {
        let (yaml, pgm) = grid.to_ros_map_bytes("map.pgm", binary).unwrap();
        let keep = (pgm.len() as f64 * cut) as usize;
        let mut corrupted = pgm.clone();
        let i = ((pgm.len() - 1) as f64 * pos) as usize;
        corrupted[i] = byte;
        let _ = OccupancyGrid::from_ros_map_bytes(&yaml, &corrupted, RosMapOptions::default());
        let _ = OccupancyGrid::from_ros_map_bytes(&yaml, &corrupted[..keep], RosMapOptions::default());
        // The intact file cut short. P5 has no trailing bytes, so any cut
        // loses pixels and must be rejected. P2 is text: a cut that removes a
        // whole value must be rejected, while one that only removes the final
        // newline or the last digits of the last value leaves a well-formed
        // image of the same size, which the reader may accept.
        let r = OccupancyGrid::from_ros_map_bytes(&yaml, &pgm[..keep], RosMapOptions::default());
        let tokens = |b: &[u8]| b.split(|c| c.is_ascii_whitespace()).filter(|t| !t.is_empty()).count();
        if binary || tokens(&pgm[..keep]) < tokens(&pgm) {
            prop_assert!(r.is_err(), "a truncated image was accepted");
        } else if let Ok(g) = r {
            prop_assert_eq!((g.width(), g.height()), (grid.width(), grid.height()));
        }
        let mut y = yaml.into_bytes();
        let j = ((y.len() - 1) as f64 * pos) as usize;
        y[j] = byte;
        let _ = RosMapYaml::parse(&String::from_utf8_lossy(&y));
    }
}

#[test]
fn turtlebot3_map_loads_as_map_server_reads_it() {
    let path = data("turtlebot3_world/map.yaml");
    let grid = OccupancyGrid::load_ros_map(&path, RosMapOptions::default()).unwrap();
    assert_eq!((grid.width(), grid.height()), (384, 384));
    assert_eq!(grid.resolution(), 0.05);
    assert_eq!(grid.origin(), Point::new(-10.0, -10.0));
    // Independent reading of the raster: the last 384 x 384 bytes of the P5 file.
    let raw = std::fs::read(data("turtlebot3_world/map.pgm")).unwrap();
    let pixels = &raw[raw.len() - 384 * 384..];
    let count = |v: u8| pixels.iter().filter(|&&p| p == v).count();
    let (occupied, free, unknown) = (count(0), count(254), count(205));
    assert_eq!(
        occupied + free + unknown,
        384 * 384,
        "only the three map_saver values occur"
    );
    assert_eq!(grid.count_occupied(), occupied + unknown);
    let lenient = OccupancyGrid::load_ros_map(&path, RosMapOptions::new().with_unknown_is_occupied(false)).unwrap();
    assert_eq!(lenient.count_occupied(), occupied);
    // Image row r is grid row 383 - r.
    for (k, &p) in pixels.iter().enumerate() {
        let (row, col) = (k / 384, k % 384);
        assert_eq!(lenient.is_occupied_cell(col, 383 - row), p == 0, "pixel ({row}, {col})");
    }
    // The TurtleBot3 world's default spawn point (-2, -0.5) is free for a
    // 0.1 m robot; the world origin lies in unknown space (a pillar's shadow).
    let world = World::new(grid, 0.1).unwrap();
    assert!(world.is_free_at(Point::new(-2.0, -0.5), 0.0));
    assert!(!world.is_free_at(Point::new(0.0, 0.0), 0.0));
    assert!(lenient.is_free(Point::new(0.0, 0.0)));
    let (lo, hi) = world.bounds();
    assert_eq!(lo, Point::new(-10.0, -10.0));
    assert!((hi - Point::new(9.2, 9.2)).norm() < 1e-12);
}

#[test]
fn turtlebot3_map_saves_and_reloads() {
    let grid = OccupancyGrid::load_ros_map(data("turtlebot3_world/map.yaml"), RosMapOptions::default()).unwrap();
    let dir = std::env::temp_dir().join(format!("occupancy-grid-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let yaml = grid.save_ros_map(&dir, "tb3").unwrap();
    let back = OccupancyGrid::load_ros_map(&yaml, RosMapOptions::default()).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(back, grid);
}

#[test]
fn missing_files_name_the_path() {
    let e = OccupancyGrid::load_ros_map("/nonexistent/dir/map.yaml", RosMapOptions::default()).unwrap_err();
    assert!(
        matches!(&e, MapError::Io { action: "read", path, .. } if path.ends_with("map.yaml")),
        "{e}"
    );
    assert!(e.to_string().contains("/nonexistent/dir/map.yaml"));
    // A YAML naming a missing image reports the image's path.
    let dir = std::env::temp_dir().join(format!("occupancy-grid-missing-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("m.yaml"),
        "image: nope.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n",
    )
    .unwrap();
    let e = OccupancyGrid::load_ros_map(dir.join("m.yaml"), RosMapOptions::default()).unwrap_err();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        matches!(&e, MapError::Io { path, .. } if path.ends_with("nope.pgm")),
        "{e}"
    );
    let e = OccupancyGrid::new(2, 2, 1.0, Point::origin())
        .unwrap()
        .save_ros_map("/nonexistent/dir", "x")
        .unwrap_err();
    assert!(matches!(e, MapError::Io { action: "write", .. }));
}

/// `../shared/maps/nav2/` next to the repository (as CI lays it out), if present.
fn nav2_maps_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/maps/nav2");
    dir.is_dir().then_some(dir)
}

/// Every Nav2 map loads, its size is its PGM header's, and its YAML reads
/// the same when `origin` is rewritten as a block list.
#[test]
fn every_nav2_map_loads() {
    let Some(dir) = nav2_maps_dir() else {
        println!("note: no ../shared/maps/nav2 next to the repository; skipping the Nav2 maps");
        return;
    };
    let mut yamls: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    yamls.sort();
    assert!(!yamls.is_empty(), "no *.yaml in {}", dir.display());
    for path in &yamls {
        let text = std::fs::read_to_string(path).unwrap();
        let meta = RosMapYaml::parse(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let grid = OccupancyGrid::load_ros_map(path, RosMapOptions::default())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let image = PgmImage::parse(&std::fs::read(dir.join(&meta.image)).unwrap()).unwrap();
        assert_eq!(
            (grid.width(), grid.height()),
            (image.width, image.height),
            "{}",
            path.display()
        );
        assert_eq!(grid.resolution(), meta.resolution);
        assert_eq!(grid.origin(), Point::new(meta.origin[0], meta.origin[1]));
        let block: String = text
            .lines()
            .map(
                |l| match l.strip_prefix("origin: [").and_then(|r| r.strip_suffix(']')) {
                    Some(list) => {
                        let items: Vec<String> = list.split(',').map(|v| format!("  - {}", v.trim())).collect();
                        format!("origin:\n{}\n", items.join("\n"))
                    }
                    None => format!("{l}\n"),
                },
            )
            .collect();
        assert!(block.contains("origin:\n  - "), "{}", path.display());
        assert_eq!(RosMapYaml::parse(&block).unwrap(), meta, "{}", path.display());
    }
    println!("loaded {} Nav2 maps from {}", yamls.len(), dir.display());
}

/// A block-style YAML with comments, as a person might write by hand, loads
/// the TurtleBot3 image like the map_saver-style file does.
#[test]
fn block_style_yaml_loads_the_turtlebot3_map() {
    let dir = std::env::temp_dir().join(format!("ddmr-block-yaml-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(data("turtlebot3_world/map.pgm"), dir.join("map.pgm")).unwrap();
    let yaml = "# TurtleBot3 world, written by hand\nimage: 'map.pgm'\nresolution: 0.05\norigin:\n  - -10   # x\n  - -10   # y\n  - 0     # yaw\nnegate: false\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    std::fs::write(dir.join("map.yaml"), yaml).unwrap();
    let block = OccupancyGrid::load_ros_map(dir.join("map.yaml"), RosMapOptions::default()).unwrap();
    let flow = OccupancyGrid::load_ros_map(data("turtlebot3_world/map.yaml"), RosMapOptions::default()).unwrap();
    assert_eq!(block, flow);
    std::fs::remove_dir_all(&dir).unwrap();
}
