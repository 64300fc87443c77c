//! Property tests of the static grid: conversions, the distance transform,
//! inflation and the segment checks, each against a brute-force oracle.

use crate::strategies;

use ddmr_occupancy_grid::{OccupancyGrid, Point};
use proptest::prelude::*;
use strategies::{at, brute_distance, fraction_pair, grid_coords, segment_meets_occupied, small_grid};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// world -> cell -> world lands within half a cell (plus rounding) of
    /// the point, and points outside the map have no cell.
    #[test]
    fn world_cell_world_round_trip(grid in small_grid(), f in fraction_pair(-0.2, 1.2)) {
        let p = at(&grid, f);
        let inside = (0.0..1.0).contains(&f.0) && (0.0..1.0).contains(&f.1);
        match grid.world_to_cell(p) {
            Some((ix, iy)) => {
                let c = grid.cell_center(ix, iy).unwrap();
                let tol = 0.5 * grid.resolution() * (1.0 + 1e-9) + 1e-12;
                prop_assert!((p.x - c.x).abs() <= tol && (p.y - c.y).abs() <= tol, "{p} vs centre {c}");
                prop_assert_eq!(grid.is_free(p), !grid.is_occupied_cell(ix, iy));
            }
            None => {
                // Only points outside (or within rounding of the far edges) have no cell.
                prop_assert!(!inside || f.0 > 1.0 - 1e-9 || f.1 > 1.0 - 1e-9, "inside point {p} has no cell");
                prop_assert!(!grid.is_free(p));
            }
        }
    }

    /// Every cell centre maps back to its own cell.
    #[test]
    fn cell_centre_maps_to_its_cell(grid in small_grid()) {
        for iy in 0..grid.height() {
            for ix in 0..grid.width() {
                let c = grid.cell_center(ix, iy).unwrap();
                prop_assert_eq!(grid.world_to_cell(c), Some((ix, iy)));
            }
        }
        prop_assert_eq!(grid.cell_center(grid.width(), 0), None);
    }

    /// The Felzenszwalb-Huttenlocher transform equals the brute-force minimum.
    #[test]
    fn distance_transform_matches_brute_force(grid in small_grid()) {
        let field = grid.distance_field();
        for iy in 0..grid.height() {
            for ix in 0..grid.width() {
                let want = brute_distance(&grid, ix, iy);
                let got = field.cell_distance(ix, iy).unwrap();
                if want.is_infinite() {
                    prop_assert!(got.is_infinite());
                } else {
                    prop_assert!((got - want).abs() <= 1e-12 * (1.0 + want), "({ix}, {iy}): {got} vs {want}");
                }
            }
        }
    }

    /// Inflation by r marks exactly the cells whose centre is within r of an
    /// occupied cell's centre (touching included, up to the documented
    /// relative rounding tolerance).
    #[test]
    fn inflation_marks_exactly_the_cells_within_r(grid in small_grid(), k in 0.0f64..4.0) {
        let r = k * grid.resolution();
        let inflated = grid.inflate(r).unwrap();
        for iy in 0..grid.height() {
            for ix in 0..grid.width() {
                let within = brute_distance(&grid, ix, iy) <= r * (1.0 + ddmr_occupancy_grid::TOUCH_TOLERANCE);
                prop_assert_eq!(inflated.is_occupied_cell(ix, iy), within, "cell ({}, {}), r = {}", ix, iy, r);
            }
        }
    }

    /// The Amanatides-Woo check agrees with an exact segment/square
    /// intersection test: a segment that crosses the interior of an occupied
    /// cell is blocked, one that stays clear of every occupied cell is free.
    #[test]
    fn exact_segment_agrees_with_brute_force(
        grid in small_grid(), fa in fraction_pair(0.0, 1.0), fb in fraction_pair(0.0, 1.0)
    ) {
        let (a, b) = (at(&grid, fa), at(&grid, fb));
        prop_assume!(grid.contains(a) && grid.contains(b));
        let (ga, gb) = (grid_coords(&grid, a), grid_coords(&grid, b));
        let free = grid.segment_is_free_exact(a, b);
        if segment_meets_occupied(&grid, ga, gb, -1e-7) {
            prop_assert!(!free, "segment {a} -> {b} crosses an occupied cell but was reported free");
        }
        if !segment_meets_occupied(&grid, ga, gb, 1e-7) {
            prop_assert!(free, "segment {a} -> {b} misses every occupied cell but was reported blocked");
        }
    }

    /// A free exact check implies that dense sampling and the MATLAB-style
    /// sampled check at any spacing find nothing either.
    #[test]
    fn exact_free_implies_sampled_free(
        grid in small_grid(), fa in fraction_pair(0.0, 1.0), fb in fraction_pair(0.0, 1.0), vd in 0.01f64..3.0
    ) {
        let (a, b) = (at(&grid, fa), at(&grid, fb));
        prop_assume!(grid.contains(a) && grid.contains(b));
        if grid.segment_is_free_exact(a, b) {
            prop_assert!(grid.segment_is_free(a, b, vd * grid.resolution()));
            for i in 0..=500 {
                let p = a + (b - a) * (f64::from(i) / 500.0);
                prop_assert!(grid.is_free(p), "sample {p} is occupied");
            }
        }
    }

    /// The sampled check equals MATLAB's definition evaluated by hand: the
    /// states a + (b - a) i / n, n = ceil(|b - a| / vd), all free.
    #[test]
    fn sampled_check_is_matlab_sampling(
        grid in small_grid(), fa in fraction_pair(-0.05, 1.05), fb in fraction_pair(-0.05, 1.05), k in 0.05f64..3.0
    ) {
        let (a, b) = (at(&grid, fa), at(&grid, fb));
        let vd = k * grid.resolution();
        let n = ((b - a).norm() / vd).ceil().max(1.0) as usize;
        let want = (0..=n).all(|i| grid.is_free(a + (b - a) * (i as f64 / n as f64)));
        prop_assert_eq!(grid.segment_is_free(a, b, vd), want);
    }

    /// The sampled check visits both ends: an occupied end always blocks.
    #[test]
    fn sampled_check_includes_both_ends(
        grid in small_grid(), fa in fraction_pair(0.0, 1.0), fb in fraction_pair(0.0, 1.0), vd in 0.01f64..50.0
    ) {
        let (a, b) = (at(&grid, fa), at(&grid, fb));
        prop_assume!(grid.contains(a) && grid.contains(b));
        if !grid.is_free(a) || !grid.is_free(b) {
            prop_assert!(!grid.segment_is_free(a, b, vd));
            prop_assert!(!grid.segment_is_free_exact(a, b));
        }
    }
}

#[test]
fn segment_leaving_the_map_is_blocked() {
    let g = OccupancyGrid::new(10, 10, 1.0, Point::origin()).unwrap();
    assert!(g.segment_is_free_exact(Point::new(0.5, 0.5), Point::new(9.5, 9.5)));
    assert!(!g.segment_is_free_exact(Point::new(0.5, 0.5), Point::new(10.5, 9.5)));
    assert!(!g.segment_is_free(Point::new(0.5, 0.5), Point::new(10.5, 9.5), 0.1));
    assert!(!g.segment_is_free_exact(Point::new(f64::NAN, 0.5), Point::new(1.5, 1.5)));
    assert!(!g.segment_is_free(Point::new(0.5, 0.5), Point::new(f64::INFINITY, 1.5), 0.1));
}

#[test]
fn distance_field_memory_and_grid_memory() {
    // 1000 x 1000 cells: 125 000 bytes of bits, 1/8 byte per cell.
    let g = OccupancyGrid::new(1000, 1000, 0.1, Point::origin()).unwrap();
    assert_eq!(g.storage_bytes(), 125_000);
}
