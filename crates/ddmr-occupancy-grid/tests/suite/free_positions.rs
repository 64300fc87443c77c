//! `World::nearest_free` against a brute-force scan of every cell, and
//! `World::sample_free`: free points, deterministic per seed, `None` when
//! nothing is free.

use crate::strategies;

use ddmr_occupancy_grid::{MovingObstacle, ObstacleShape, OccupancyGrid, Point, World};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use strategies::small_grid;

/// The answer by definition: `p` when free, else the free centre nearest
/// to `p`, the first in row-major order among equals.
fn brute_nearest_free(world: &World, p: Point) -> Option<Point> {
    if world.is_free_static(p) {
        return Some(p);
    }
    let g = world.inflated_grid();
    let mut best: Option<(f64, Point)> = None;
    for iy in 0..g.height() {
        for ix in 0..g.width() {
            if g.is_occupied_cell(ix, iy) {
                continue;
            }
            let c = g.cell_center(ix, iy).expect("inside");
            let d2 = (c - p).norm_squared();
            if best.is_none_or(|(b, _)| d2 < b) {
                best = Some((d2, c));
            }
        }
    }
    best.map(|(_, c)| c)
}

/// A point in or around the grid's box (up to half its size beyond each edge).
fn near(grid: &OccupancyGrid, u: f64, v: f64) -> Point {
    let (lo, hi) = grid.bounds();
    Point::new(
        lo.x + (hi.x - lo.x) * (2.0 * u - 0.5),
        lo.y + (hi.y - lo.y) * (2.0 * v - 0.5),
    )
}

/// A grid of 1 to 16 x 1 to 16 cells, most of them occupied, so the
/// nearest free cell is often several rings away.
fn dense_grid() -> impl Strategy<Value = OccupancyGrid> {
    (1usize..16, 1usize..16, 0.1f64..2.0, 0.6f64..0.99).prop_flat_map(|(w, h, res, density)| {
        proptest::collection::vec(proptest::bool::weighted(density), w * h).prop_map(move |cells| {
            let mut g = OccupancyGrid::new(w, h, res, Point::new(-1.0, 2.0)).expect("valid");
            for (i, occupied) in cells.into_iter().enumerate() {
                g.set_cell(i % w, i / w, occupied).expect("inside");
            }
            g
        })
    })
}

proptest! {
    // Cheap cases, and the early stop of the ring search is only wrong on
    // rare layouts (a far free cell nearer than the only free corner of a
    // closer ring): many cases.
    #![proptest_config(ProptestConfig::with_cases(8192))]

    #[test]
    fn nearest_free_agrees_with_a_brute_force_scan_on_dense_grids(
        grid in dense_grid(),
        u in 0.0f64..1.0,
        v in 0.0f64..1.0,
    ) {
        let p = near(&grid, u, v);
        let world = World::new(grid, 0.0).expect("valid radius");
        prop_assert_eq!(world.nearest_free(p), brute_nearest_free(&world, p));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn nearest_free_agrees_with_a_brute_force_scan(
        grid in small_grid(),
        radius in prop_oneof![Just(0.0), 0.0f64..1.5],
        u in 0.0f64..1.0,
        v in 0.0f64..1.0,
    ) {
        let p = near(&grid, u, v);
        let world = World::new(grid, radius).expect("valid radius");
        let got = world.nearest_free(p);
        prop_assert_eq!(got, brute_nearest_free(&world, p));
        if let Some(q) = got {
            prop_assert!(world.is_free_static(q));
        } else {
            prop_assert_eq!(world.inflated_grid().count_occupied(), world.grid().width() * world.grid().height());
        }
    }

    #[test]
    fn sample_free_is_free_and_deterministic_per_seed(grid in small_grid(), radius in 0.0f64..0.5, seed in any::<u64>(), t in 0.0f64..10.0) {
        let world = World::new(grid, radius).expect("valid radius");
        let a = world.sample_free(&mut ChaCha8Rng::seed_from_u64(seed), t);
        let b = world.sample_free(&mut ChaCha8Rng::seed_from_u64(seed), t);
        prop_assert_eq!(a, b);
        match a {
            Some(p) => prop_assert!(world.is_free_at(p, t) && world.contains(p)),
            // 10,000 draws miss only when almost nothing is free.
            None => prop_assert!(world.inflated_grid().count_occupied() * 1000 >= 999 * world.grid().width() * world.grid().height()),
        }
    }
}

#[test]
fn nearest_free_is_none_for_a_full_map_or_a_non_finite_point() {
    let mut grid = OccupancyGrid::new(4, 3, 0.5, Point::origin()).expect("valid");
    for iy in 0..3 {
        for ix in 0..4 {
            grid.set_cell(ix, iy, true).expect("inside");
        }
    }
    let world = World::new(grid, 0.0).expect("valid");
    assert_eq!(world.nearest_free(Point::new(1.0, 1.0)), None);
    assert_eq!(
        World::new(OccupancyGrid::new(4, 3, 0.5, Point::origin()).expect("valid"), 0.0)
            .expect("valid")
            .nearest_free(Point::new(f64::NAN, 1.0)),
        None
    );
    assert_eq!(world.sample_free(&mut ChaCha8Rng::seed_from_u64(1), 0.0), None);
}

#[test]
fn nearest_free_pulls_a_point_off_the_map_onto_the_nearest_free_cell() {
    let world = World::new(OccupancyGrid::new(10, 10, 1.0, Point::origin()).expect("valid"), 0.0).expect("valid");
    assert_eq!(world.nearest_free(Point::new(-3.0, 4.2)), Some(Point::new(0.5, 4.5)));
    assert_eq!(world.nearest_free(Point::new(12.0, 15.0)), Some(Point::new(9.5, 9.5)));
}

#[test]
fn sample_free_avoids_moving_obstacles_and_depends_on_the_seed() {
    // A 2 m disc parked over the left half of a 4 m x 1 m map.
    let disc = MovingObstacle::new(
        ObstacleShape::disc(2.0).expect("valid"),
        Point::new(1.0, 0.5),
        Point::new(1.0, 0.6),
        0.0,
    )
    .expect("valid");
    let world = World::new(OccupancyGrid::new(40, 10, 0.1, Point::origin()).expect("valid"), 0.0)
        .expect("valid")
        .with_obstacle(disc);
    let points: Vec<Point> = (0..20)
        .map(|seed| {
            world
                .sample_free(&mut ChaCha8Rng::seed_from_u64(seed), 0.0)
                .expect("half the map is free")
        })
        .collect();
    for p in &points {
        assert!(
            world.is_free_at(*p, 0.0) && (p - Point::new(1.0, 0.5)).norm() > 2.0,
            "{p}"
        );
    }
    assert!(points.windows(2).any(|w| w[0] != w[1]), "seeds give different points");
}
