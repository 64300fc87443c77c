//! What the tests of the safe intervals share: a world with every kind of
//! obstacle, and every step of a timeline as a block's record.

use ddmr_occupancy_grid::{
    Interpolation, Keyframe, MotionPolicy, MovingObstacle, ObstacleShape, OccupancyGrid, Point, Track, TrackEnd, World,
};

use super::{Step, Timeline};

/// A 6 m x 6 m map at 0.1 m with a ping-pong and a looping disc, a
/// turned rectangle, a growing disc and a pentagon on a jumping
/// Catmull-Rom track.
pub(super) fn world() -> World {
    let grid = OccupancyGrid::new(60, 60, 0.1, Point::origin()).expect("valid grid");
    let disc = ObstacleShape::disc(0.4).expect("valid radius");
    let line = |a: (f64, f64), b: (f64, f64), v: f64| {
        MovingObstacle::new(disc.clone(), Point::new(a.0, a.1), Point::new(b.0, b.1), v).expect("valid motion")
    };
    let keyframes = [(0.0, 1.0, 5.0), (2.0, 4.0, 4.0), (5.0, 5.0, 1.0)]
        .map(|(t, x, y)| Keyframe { t, x, y })
        .to_vec();
    let track = Track::new(keyframes, Interpolation::CatmullRom, TrackEnd::Jump)
        .and_then(|t| t.with_time_offset(0.3))
        .expect("valid track");
    let pentagon = ObstacleShape::regular_polygon(5, 0.35).expect("valid polygon");
    World::new(grid, 0.2)
        .expect("valid radius")
        .with_obstacle(line((0.5, 0.5), (5.5, 4.0), 0.9).with_policy(MotionPolicy::PingPong))
        .with_obstacle(line((5.0, 0.5), (1.0, 5.5), 1.7).with_policy(MotionPolicy::Loop))
        .with_obstacle(
            MovingObstacle::new(
                ObstacleShape::rectangle(0.7, 0.3).expect("valid"),
                Point::new(3.0, 0.5),
                Point::new(3.0, 5.5),
                0.6,
            )
            .and_then(|o| o.with_orientation(0.4))
            .expect("valid motion")
            .with_policy(MotionPolicy::Loop),
        )
        .with_obstacle(
            line((0.5, 3.0), (5.5, 3.0), 0.5)
                .with_growth(0.05, 1.0)
                .expect("valid growth"),
        )
        .with_obstacle(MovingObstacle::with_motion(pentagon, track))
}

/// Every step of every track of `timeline`, as a block's record for the
/// cells' `reach`.
pub(super) fn all_steps(timeline: &Timeline<'_>, reach: f64) -> Vec<Step> {
    let mut all = Vec::new();
    for (k, track) in timeline.tracks.iter().enumerate() {
        for j in 0..timeline.n {
            let (x, y, r) = (track.xs[j], track.ys[j], track.rs[j]);
            let whole = track.disc && !track.restarts[j];
            all.push(Step {
                x,
                y,
                lim2: (r + reach) * (r + reach),
                meta: ((k as u32) << 2) | (u32::from(track.restarts[j]) << 1) | u32::from(whole),
                j: j as u32,
            });
        }
    }
    all
}
