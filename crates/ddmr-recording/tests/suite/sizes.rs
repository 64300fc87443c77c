//! Records whose recording would be far larger than its inputs: a long
//! run (the `/trajectory` messages each repeat the trajectory so far) and
//! many obstacles over many frames. Each is written within bounded time
//! and size, or refused with a typed error, before anything large is
//! allocated.

use crate::common;

use std::time::{Duration, Instant};

use ddmr::kinematics::{Pose2, Twist};
use ddmr::navigation::TrajectorySample;
use ddmr::occupancy_grid::{MovingObstacle, ObstacleShape, Point};
use ddmr::recording::{Recording, RecordingError};

/// The shared run's record stretched to `seconds` of trajectory sampled
/// every `dt` (a slow drive along the map's middle row).
fn long_record(seconds: f64, dt: f64) -> ddmr::navigation::NavigationRecord {
    let mut rec = common::run().record;
    let n = (seconds / dt) as usize;
    rec.trajectory = (0..=n)
        .map(|k| {
            let t = k as f64 * dt;
            TrajectorySample {
                t,
                pose: Pose2::new(2.0 + 16.0 * t / seconds, 5.0, 0.0),
                twist: Twist::new(16.0 / seconds, 0.0),
                clearance: 1.0,
            }
        })
        .collect();
    rec
}

#[test]
fn a_long_run_is_written_in_bounded_size() {
    let run = common::run();
    // 9,999 s at 0.01 s: about the longest run MAX_FRAMES allows at 20 Hz.
    let rec = long_record(9_999.0, 0.01);
    let clock = Instant::now();
    let bytes = Recording::new(&run.world, &rec).unwrap().mcap_bytes().unwrap();
    let took = clock.elapsed();
    eprintln!("9,999 s run: {} bytes in {took:?}", bytes.len());
    assert!(bytes.len() < 256 << 20, "{} bytes", bytes.len());
    assert!(took < Duration::from_secs(120), "{took:?}");
}

#[test]
fn many_obstacles_over_many_frames_are_refused() {
    let run = common::run();
    let disc = ObstacleShape::disc(0.1).unwrap();
    let world = run.world.clone().with_obstacles(
        (0..20_000).map(|i| MovingObstacle::fixed(disc.clone(), Point::new(f64::from(i % 200) * 0.1, 9.5)).unwrap()),
    );
    // 1,000 s at 20 Hz: 20,001 frames of 20,000 obstacles each.
    let rec = long_record(1_000.0, 1.0);
    let recording = Recording::new(&world, &rec).unwrap();
    let clock = Instant::now();
    for result in [
        recording.html().map(|s| s.len()),
        recording.mcap_bytes().map(|b| b.len()),
    ] {
        assert!(
            matches!(result, Err(RecordingError::TooLarge { .. })),
            "{:?}",
            result.map_err(|e| e.to_string())
        );
    }
    assert!(clock.elapsed() < Duration::from_secs(5), "{:?}", clock.elapsed());
}
