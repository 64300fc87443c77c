//! The scenario format and the generator: round trips, the recipe's
//! numbers, and bad input.

use ddmr_occupancy_grid::{OccupancyGrid, Point};
use ddmr_scenarios::{Difficulty, DynaBarn, Scenario, ScenarioError, ScenarioFile};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn generated(d: Difficulty, seed: u64) -> ScenarioFile {
    DynaBarn::new()
        .generate(d, &mut ChaCha8Rng::seed_from_u64(seed))
        .unwrap()
}

#[test]
fn the_generator_follows_the_recipe() {
    for d in Difficulty::ALL {
        let (lo, hi) = d.obstacle_counts();
        let (slow, fast) = d.speeds();
        for seed in 0..5 {
            let file = generated(d, seed);
            assert!((lo..=hi).contains(&file.obstacles.len()));
            let s = file.build(None).unwrap();
            assert_eq!(s.start().position(), Point::new(11.0, 0.0));
            assert_eq!(s.goal().position_at(50.0), Point::new(-9.0, 0.0));
            assert_eq!(s.goal().tolerance(), 1.0);
            assert_eq!(s.time_limit(), 100.0);
            let w = s.world();
            // Walls on three sides, the fourth open; the start on the map.
            assert!(!w.is_free_static(Point::new(-10.1, 0.0)));
            assert!(!w.is_free_static(Point::new(0.0, 10.1)));
            assert!(!w.is_free_static(Point::new(0.0, -10.1)));
            assert!(w.is_free_static(Point::new(10.1, 0.0)) && w.is_free_static(Point::new(11.0, 0.0)));
            for o in w.obstacles() {
                let track = o.motion().as_track().expect("a keyframe track");
                let k = track.keyframes();
                // At the first keyframe when the robot starts; closed loop.
                assert_eq!(o.position_at(0.0), Point::new(k[0].x, k[0].y));
                assert_eq!((k[0].x, k[0].y), (k[k.len() - 1].x, k[k.len() - 1].y));
                // Mean speed along each segment in the difficulty's range:
                // arc length measured independently (a fine polyline).
                for pair in k.windows(2) {
                    let n = 1000;
                    let dt = (pair[1].t - pair[0].t) / f64::from(n);
                    let mut length = 0.0;
                    for j in 0..n {
                        let t = pair[0].t + dt * f64::from(j);
                        length += (track.position_at(t + dt) - track.position_at(t)).norm();
                    }
                    let mean = length / (pair[1].t - pair[0].t);
                    if length > 0.1 {
                        assert!(mean > slow * 0.99 && mean < fast * 1.01, "{d:?} {mean}");
                    }
                }
            }
        }
    }
}

#[test]
fn same_seed_same_file_and_files_round_trip() {
    let a = generated(Difficulty::Medium, 42).to_json().unwrap();
    let b = generated(Difficulty::Medium, 42).to_json().unwrap();
    assert_eq!(a, b);
    assert_ne!(a, generated(Difficulty::Medium, 43).to_json().unwrap());
    let s = Scenario::from_json(&a, None).unwrap();
    let original = generated(Difficulty::Medium, 42).build(None).unwrap();
    for (x, y) in s.world().obstacles().iter().zip(original.world().obstacles()) {
        for t in [0.0, 3.3, 17.0, 99.9] {
            assert_eq!(x.position_at(t), y.position_at(t));
        }
    }
    // Write, read back from disk.
    let dir = std::env::temp_dir().join(format!("ddmr-scenarios-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("w.json");
    std::fs::write(&path, &a).unwrap();
    assert_eq!(
        Scenario::load(&path).unwrap().world().obstacles().len(),
        s.world().obstacles().len()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_ros_map_is_read_relative_to_the_file() {
    let dir = std::env::temp_dir().join(format!("ddmr-scenarios-map-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut grid = OccupancyGrid::new(40, 20, 0.1, Point::origin()).unwrap();
    grid.fill_rect(Point::new(2.0, 0.0), Point::new(2.2, 1.0), true)
        .unwrap();
    grid.save_ros_map(&dir, "room").unwrap();
    let json = r#"{"map": "room.yaml", "robot_radius": 0.1, "start": [0.5, 1.5, 0],
        "goal": {"at": [3.5, 1.5], "tolerance": 0.3}, "time_limit": 30}"#;
    std::fs::write(dir.join("s.json"), json).unwrap();
    let s = Scenario::load(dir.join("s.json")).unwrap();
    assert!(!s.world().is_free_static(Point::new(2.1, 0.5)));
    assert!(s.world().is_free_static(Point::new(2.1, 1.5)));
    let _ = std::fs::remove_dir_all(&dir);
}

fn error(json: &str) -> String {
    match Scenario::from_json(json, None) {
        Ok(_) => panic!("accepted: {json}"),
        Err(e) => e.to_string(),
    }
}

const GOOD: &str = r#"{"arena": {"origin": [0, 0], "size": [10, 10], "resolution": 0.1},
  "robot_radius": 0.2, "start": [1, 1, 0], "goal": {"at": [9, 9], "tolerance": 0.5}, "time_limit": 60,
  "obstacles": [{"shape": {"Disc": {"radius": 0.5}}, "track": {"keyframes": [[0, 5, 5], [2, 6, 5], [4, 5, 5]], "end": "closed"}}]}"#;

#[test]
fn bad_files_are_typed_errors_naming_the_value() {
    assert!(Scenario::from_json(GOOD, None).is_ok());
    let cases: &[(&str, &str, &str)] = &[
        (
            "\"time_limit\": 60",
            "\"time_limit\": 60, \"colour\": 1",
            "unknown field `colour`",
        ),
        (
            "\"resolution\": 0.1}",
            "\"resolution\": 0.1, \"speed\": 2}",
            "unknown field `speed`",
        ),
        ("[2, 6, 5]", "[0, 6, 5]", "increase strictly"),
        ("[2, 6, 5]", "[2, 6, 1e999]", "line"),
        (
            "[[0, 5, 5], [2, 6, 5], [4, 5, 5]], \"end\": \"closed\"",
            "[[0, 5, 5]], \"end\": \"jump\"",
            "looping track",
        ),
        (
            "[4, 5, 5]], \"end\": \"closed\"",
            "[4, 5, 6]], \"end\": \"closed\"",
            "closed track",
        ),
        ("\"time_limit\": 60", "\"time_limit\": -1", "time_limit"),
        ("\"time_limit\": 60", "\"time_limit\": 1e9", "time_limit"),
        ("\"size\": [10, 10]", "\"size\": [1e9, 10]", "arena.size"),
        ("\"size\": [10, 10]", "\"size\": [0, 10]", "arena.size"),
        ("\"start\": [1, 1, 0]", "\"start\": [100, 1, 0]", "start"),
        (
            "{\"at\": [9, 9], \"tolerance\": 0.5}",
            "{\"tolerance\": 0.5}",
            "exactly one",
        ),
        ("\"robot_radius\": 0.2", "\"robot_radius\": -0.2", "robot"),
        ("\"arena\"", "\"map\": \"x.yaml\", \"arena\"", "exactly one"),
    ];
    for (from, to, expect) in cases {
        assert!(GOOD.contains(from), "{from}");
        let e = error(&GOOD.replacen(from, to, 1));
        assert!(e.contains(expect), "{to}: {e}");
    }
    assert!(matches!(
        Scenario::load("/nonexistent/ddmr.json"),
        Err(ScenarioError::Io { action: "read", .. })
    ));
    assert!(DynaBarn::new().with_resolution(0.0).is_err());
    assert!(DynaBarn::new().with_resolution(f64::NAN).is_err());
    assert!(DynaBarn::new().with_robot_radius(-1.0).is_err());
    assert!(DynaBarn::new().with_waypoints(1, 3).is_err());
    assert!(DynaBarn::new().with_waypoints(5, 3).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Any edit of a valid file is read or rejected, never a panic.
    #[test]
    fn mangled_files_never_panic(at in 0usize..400, byte in any::<u8>(), cut in any::<bool>()) {
        let mut bytes = GOOD.as_bytes().to_vec();
        let at = at % bytes.len();
        if cut { bytes.truncate(at); } else { bytes[at] = byte; }
        if let Ok(text) = String::from_utf8(bytes) {
            let _ = Scenario::from_json(&text, None);
        }
    }
}

/// `GOOD` with its arena replaced and `walls` added.
fn with_walls(arena: &str, walls: &str) -> String {
    GOOD.replacen(
        "{\"origin\": [0, 0], \"size\": [10, 10], \"resolution\": 0.1}",
        &format!("{arena}, \"walls\": [{walls}]"),
        1,
    )
}

/// Files that ask for much work or memory from few bytes: deep nesting,
/// long arrays, huge numbers, many walls over a large arena. Each is
/// read or refused with a typed error, quickly.
#[test]
fn heavy_files_are_refused_or_read_quickly() {
    use std::time::{Duration, Instant};
    let deep = format!("{}1{}", "[".repeat(100_000), "]".repeat(100_000));
    let keys: String = (0..(1 << 20) + 1).map(|k| format!("[{k}, 5, 5],")).collect();
    let many_keys = GOOD.replacen(
        "[[0, 5, 5], [2, 6, 5], [4, 5, 5]], \"end\": \"closed\"",
        &format!("[{}]", keys.trim_end_matches(',')),
        1,
    );
    let obstacle = "{\"shape\": {\"Disc\": {\"radius\": 0.5}}, \"motion\": {\"start\": [1e300, 1e300], \"target\": [-1e300, -1e300], \"speed\": 1e300}}";
    let far = GOOD.replacen("\"obstacles\": [", &format!("\"obstacles\": [{obstacle}, "), 1);
    let big = "{\"origin\": [0, 0], \"size\": [16384, 16384], \"resolution\": 1}";
    let wall = "{\"min\": [-1e300, -1e300], \"max\": [1e300, 1e300]}";
    let walls = vec![wall; 10_000].join(",");
    let start_free = "{\"min\": [0, 0], \"max\": [0, 0]}";
    let cases = [
        (
            "deep nesting in a field",
            GOOD.replacen("\"time_limit\": 60", &format!("\"time_limit\": {deep}"), 1),
        ),
        (
            "deep nesting in an unknown field",
            GOOD.replacen("\"time_limit\": 60", &format!("\"time_limit\": 60, \"x\": {deep}"), 1),
        ),
        ("more keyframes than a track takes", many_keys),
        ("an obstacle far away at a huge speed", far),
        (
            "a number beyond f64",
            GOOD.replacen("\"time_limit\": 60", "\"time_limit\": 1e400", 1),
        ),
        ("the largest arena", with_walls(big, start_free)),
        ("ten thousand walls over every cell", with_walls(big, &walls)),
    ];
    for (name, json) in cases {
        let clock = Instant::now();
        let result = Scenario::from_json(&json, None);
        let took = clock.elapsed();
        assert!(took < Duration::from_secs(10), "{name}: {took:?}");
        if name.starts_with("ten thousand walls") {
            let e = result.map(|_| ()).unwrap_err();
            assert!(matches!(e, ScenarioError::Param(ref p) if p.name == "walls"), "{e}");
        }
    }
}

/// Walls within the cap are all drawn, whatever their count and overlap;
/// one cell past it is refused by name before any is drawn.
#[test]
fn the_walls_cap_counts_every_wall() {
    use ddmr_scenarios::MAX_WALL_CELLS;
    // A 16,384 x 16,384 arena at 1 m: exactly MAX_WALL_CELLS cells.
    let big = "{\"origin\": [0, 0], \"size\": [16384, 16384], \"resolution\": 1}";
    assert_eq!(16_384 * 16_384, MAX_WALL_CELLS);
    let whole = "{\"min\": [-1, -1], \"max\": [20000, 20000]}";
    let one = "{\"min\": [100.5, 100.5], \"max\": [100.5, 100.5]}";
    let e = Scenario::from_json(&with_walls(big, &format!("{whole}, {one}")), None)
        .map(|_| ())
        .unwrap_err();
    assert!(e.to_string().contains("walls"), "{e}");
    // Overlapping small walls are each drawn.
    let small = "{\"origin\": [0, 0], \"size\": [10, 10], \"resolution\": 0.1}";
    let walls = "{\"min\": [3, 3], \"max\": [4, 4]}, {\"min\": [3.5, 3.5], \"max\": [5, 5]}";
    let s = Scenario::from_json(&with_walls(small, walls), None).unwrap();
    for (x, y, occupied) in [
        (3.05, 3.05, true),
        (4.95, 4.95, true),
        (3.05, 4.95, false),
        (2.0, 2.0, false),
    ] {
        assert_eq!(!s.world().grid().is_free(Point::new(x, y)), occupied, "({x}, {y})");
    }
}
