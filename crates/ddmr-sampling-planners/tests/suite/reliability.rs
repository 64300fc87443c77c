//! Inputs that could hang or overflow a segment check: each is answered at once.

use ddmr_occupancy_grid::{MovingObstacle, ObstacleShape, OccupancyGrid, Point, World};
use ddmr_sampling_planners::SegmentValidator;

/// A 10 m x 10 m world with one moving disc.
fn world() -> World {
    let grid = OccupancyGrid::new(100, 100, 0.1, Point::origin()).expect("valid grid");
    let disc = ObstacleShape::disc(0.5).expect("positive radius");
    let mover = MovingObstacle::new(disc, Point::new(5.0, 2.0), Point::new(5.0, 8.0), 1.0).expect("finite motion");
    World::new(grid, 0.2).expect("valid radius").with_obstacles([mover])
}

/// A segment far longer than any map, whose step count would saturate to
/// `usize::MAX` (and a skip index over it wrap): it is answered "not free",
/// as the world answers it.
#[test]
fn absurdly_long_segment_is_not_free() {
    let w = world();
    let v = SegmentValidator::new(&w);
    let (a, b) = (Point::new(0.0, 5.0), Point::new(1e30, 5.0));
    for vd in [0.01, 1e-300, f64::NAN] {
        // At t = 3 s the disc is at (5, 5), on the segment.
        for (t_a, t_b) in [(3.0, 3.0), (0.0, 1.0), (0.0, 1e30)] {
            assert!(!v.is_free_moving(a, t_a, b, t_b, vd));
            assert!(!v.is_free_at(a, t_a, b, t_b, vd));
            assert!(!w.segment_is_free_at(a, t_a, b, t_b, vd));
        }
        assert!(!v.is_free_static(a, b, vd));
    }
    // Far outside the map on both ends, and through it.
    let (c, d) = (Point::new(-1e30, 5.0), Point::new(1e30, 5.0));
    assert!(!v.is_free_moving(c, 3.0, d, 3.0, 0.01));
    assert!(!v.is_free_static(c, d, 0.01));
}

/// Segments inside the map keep their answers.
#[test]
fn ordinary_segments_unchanged() {
    let w = world();
    let v = SegmentValidator::new(&w);
    let (a, b) = (Point::new(1.0, 9.5), Point::new(9.0, 9.5));
    assert!(v.is_free_moving(a, 0.0, b, 1.0, 0.01));
    let (c, d) = (Point::new(1.0, 2.0), Point::new(9.0, 2.0));
    assert_eq!(
        v.is_free_moving(c, 0.0, d, 1.0, 0.01),
        w.segment_is_free_at(c, 0.0, d, 1.0, 0.01)
    );
    assert!(!v.is_free_moving(c, 0.0, d, 1.0, 0.01));
}
