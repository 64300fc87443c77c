//! Property tests of the cost layer against an independent brute force,
//! and its map files on disk.

use crate::strategies;

use ddmr_occupancy_grid::{
    Costmap, INSCRIBED_INFLATED_OBSTACLE, InflationConfig, LETHAL_OBSTACLE, MapError, NO_INFORMATION, OccupancyGrid,
    Point, UnknownCells, World,
};
use proptest::prelude::*;
use strategies::{brute_distance, small_grid};

/// A valid configuration: inscribed radius 0 to 1 m, inflation radius that
/// plus 0 to 3 m, factor 0.1 to 30 per metre.
fn config() -> impl Strategy<Value = InflationConfig> {
    (0.0f64..1.0, 0.0f64..3.0, 0.1f64..30.0)
        .prop_map(|(inscribed, extra, k)| InflationConfig::new(inscribed, inscribed + extra, k).expect("valid"))
}

/// Nav2's formula, written out from the distance in metres.
fn formula(d: f64, c: &InflationConfig) -> u8 {
    let touches = |d: f64, r: f64| d <= r * (1.0 + 1e-9);
    if d == 0.0 {
        LETHAL_OBSTACLE
    } else if touches(d, c.inscribed_radius()) {
        INSCRIBED_INFLATED_OBSTACLE
    } else if touches(d, c.inflation_radius()) {
        (252.0 * libm::exp(-c.cost_scaling_factor() * (d - c.inscribed_radius()))).floor() as u8
    } else {
        0
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// The cost never rises with the distance, and stays within Nav2's scale.
    #[test]
    fn cost_is_monotone_non_increasing(c in config(), a in 0.0f64..5.0, b in 0.0f64..5.0) {
        let (near, far) = if a <= b { (a, b) } else { (b, a) };
        prop_assert!(c.cost(near) >= c.cost(far), "{} < {} at {near} < {far}", c.cost(near), c.cost(far));
        prop_assert!(c.cost(far) <= LETHAL_OBSTACLE);
        prop_assert!(near == 0.0 || c.cost(near) <= INSCRIBED_INFLATED_OBSTACLE);
        prop_assert_eq!(c.cost(near), formula(near, &c));
    }

    /// Every cell's cost is the formula of its brute-force distance to the
    /// nearest occupied cell.
    #[test]
    fn costs_match_a_brute_force_distance(grid in small_grid(), c in config()) {
        let costs = Costmap::new(&grid, &c);
        for iy in 0..grid.height() {
            for ix in 0..grid.width() {
                let d = brute_distance(&grid, ix, iy);
                prop_assert_eq!(costs.cell_cost(ix, iy), Some(formula(d, &c)), "cell ({}, {}), d = {}", ix, iy, d);
            }
        }
    }

    /// With an unknown mask: Lethal is the grid with the unknown cells
    /// occupied; Free ignores the mask; NoInformation keeps 255 on unknown
    /// cells below the inscribed cost and is the Free layer elsewhere.
    #[test]
    fn unknown_policies_match_their_definitions(
        grid in small_grid(),
        mask_bits in proptest::collection::vec(proptest::bool::weighted(0.2), 24 * 24),
        c in config(),
    ) {
        let (w, h) = (grid.width(), grid.height());
        let unknown = OccupancyGrid::from_fn(w, h, grid.resolution(), grid.origin(), |ix, iy| mask_bits[iy * 24 + ix]).unwrap();
        let free = Costmap::new(&grid, &c);
        let with = |policy| Costmap::with_unknown(&grid, &unknown, &c.with_unknown(policy)).unwrap();
        prop_assert_eq!(&with(UnknownCells::Free), &free);
        let both = OccupancyGrid::from_fn(w, h, grid.resolution(), grid.origin(), |ix, iy| {
            grid.is_occupied_cell(ix, iy) || unknown.is_occupied_cell(ix, iy)
        }).unwrap();
        prop_assert_eq!(&with(UnknownCells::Lethal), &Costmap::new(&both, &c));
        let info = with(UnknownCells::NoInformation);
        for iy in 0..h {
            for ix in 0..w {
                let base = free.cell_cost(ix, iy).unwrap();
                let want = if unknown.is_occupied_cell(ix, iy) && !grid.is_occupied_cell(ix, iy) && base < INSCRIBED_INFLATED_OBSTACLE {
                    NO_INFORMATION
                } else {
                    base
                };
                prop_assert_eq!(info.cell_cost(ix, iy), Some(want));
            }
        }
    }

    /// Cost layers survive their map files, binary and ASCII.
    #[test]
    fn cost_files_round_trip(grid in small_grid(), c in config(), binary in any::<bool>()) {
        let costs = Costmap::new(&grid, &c);
        let (yaml, pgm) = costs.to_ros_map_bytes("costs.pgm", binary).unwrap();
        prop_assert_eq!(Costmap::from_bytes(&yaml, &pgm).unwrap(), costs);
    }
}

#[test]
fn a_world_gives_its_cost_layer_without_a_second_distance_transform() {
    let mut grid = OccupancyGrid::new(60, 40, 0.05, Point::new(-1.5, -1.0)).unwrap();
    grid.fill_rect(Point::new(0.0, -1.0), Point::new(0.1, 0.5), true)
        .unwrap();
    let world = World::new(grid.clone(), 0.2).unwrap();
    let config = InflationConfig::default().with_inscribed_radius(0.2).unwrap();
    let costs = Costmap::from_distance_field(world.distance_field(), &config);
    assert_eq!(costs, Costmap::new(&grid, &config));
    // The inscribed cells are exactly the world's inflated grid.
    assert_eq!(&costs.threshold(INSCRIBED_INFLATED_OBSTACLE), world.inflated_grid());
}

#[test]
fn cost_layers_are_saved_and_loaded_from_disk() {
    let dir = std::env::temp_dir().join(format!("ddmr-costmap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // The turtlebot3 map in tests/data, with its unknown cells kept unknown.
    let map = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/turtlebot3_world/map.yaml");
    let config = InflationConfig::default().with_unknown(UnknownCells::NoInformation);
    let costs = Costmap::load_inflated(map, &config).unwrap();
    let h = costs.histogram();
    assert!(h[usize::from(LETHAL_OBSTACLE)] > 0 && h[usize::from(NO_INFORMATION)] > 0 && h[0] > 0);
    assert!(
        h[1..253].iter().sum::<usize>() > 0,
        "a decay between the walls and free space"
    );
    // The lethal cells are the occupied cells of the binary reader.
    let grid = OccupancyGrid::load_ros_map(
        map,
        ddmr_occupancy_grid::RosMapOptions::new().with_unknown_is_occupied(false),
    )
    .unwrap();
    assert_eq!(
        costs.threshold(LETHAL_OBSTACLE).count_occupied(),
        grid.count_occupied() + h[255]
    );
    let yaml = costs.save(&dir, "costs").unwrap();
    assert_eq!(Costmap::load(&yaml).unwrap(), costs);
    // A cost file is not an occupancy map, and an occupancy map is not a cost file.
    assert!(matches!(
        OccupancyGrid::load_ros_map(&yaml, ddmr_occupancy_grid::RosMapOptions::default()),
        Err(MapError::Metadata { .. })
    ));
    assert!(matches!(Costmap::load(map), Err(MapError::Metadata { .. })));
    assert!(matches!(costs.save(&dir, "../x"), Err(MapError::ImageName { .. })));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The cost along a segment by fine sampling: midpoints of `n` equal
/// pieces, each weighted by its length (cells off the map are lethal).
fn sampled_cost(costs: &Costmap, a: Point, b: Point, n: u32) -> f64 {
    let len = (b - a).norm();
    (0..n)
        .map(|i| {
            let t = (f64::from(i) + 0.5) / f64::from(n);
            f64::from(costs.cost_at(a + (b - a) * t)) * len / f64::from(n)
        })
        .sum()
}

#[test]
fn far_off_map_segments_end_at_once_and_count_their_outside_as_lethal() {
    let costs = Costmap::from_costs(3, 1, 1.0, Point::origin(), vec![0, 100, 10]).unwrap();
    let lethal = 254.0;
    // 2e15 m of which 3 m on the map (costing 0 + 100 + 10).
    let c = costs.cost_along(Point::new(-1e15, 0.5), Point::new(1e15, 0.5));
    let expected = lethal * (2e15 - 3.0) + 110.0;
    assert!(((c - expected) / expected).abs() < 1e-12, "{c} vs {expected}");
    for far in [1e19, 1e300] {
        let c = costs.cost_along(Point::new(-far, 0.5), Point::new(far, 0.5));
        assert!(c.is_finite() && c > 0.0, "{c}");
    }
    let (a, b) = (Point::new(1e300, 0.5), Point::new(1e300 + 1e285, 0.5));
    let c = costs.cost_along(a, b);
    let expected = lethal * (b.x - a.x);
    assert!((c - expected).abs() <= 1e-12 * expected, "{c} vs {expected}");
    assert_eq!(
        costs.cost_along(Point::new(-f64::MAX, 0.5), Point::new(f64::MAX, 0.5)),
        f64::INFINITY
    );
}

proptest! {
    /// Segments with ends off the map agree with fine sampling.
    #[test]
    fn clipped_segments_match_fine_sampling(
        ax in -3.0f64..7.0, ay in -3.0f64..6.0, bx in -3.0f64..7.0, by in -3.0f64..6.0,
        seed in 0u64..1000,
    ) {
        let costs_vec: Vec<u8> = (0..12u64).map(|i| ((seed * 31 + i * 17) % 253) as u8).collect();
        let costs = Costmap::from_costs(4, 3, 1.0, Point::origin(), costs_vec).unwrap();
        let (a, b) = (Point::new(ax, ay), Point::new(bx, by));
        let exact = costs.cost_along(a, b);
        let sampled = sampled_cost(&costs, a, b, 20_000);
        // Each sample misplaces at most a cell boundary's worth per crossing.
        let tolerance = 254.0 * (b - a).norm() * 40.0 / 20_000.0 + 1e-9;
        prop_assert!((exact - sampled).abs() <= tolerance, "{exact} vs {sampled}");
    }
}

/// A cost layer's lethal cells are obstacles even where the occupancy grid
/// has them free, for every planner; its unknown cells stay free.
#[test]
fn lethal_cells_of_a_given_cost_layer_are_obstacles() {
    let grid = OccupancyGrid::new(10, 10, 1.0, Point::origin()).unwrap();
    let mut costs = vec![0u8; 100];
    costs[5 * 10 + 5] = LETHAL_OBSTACLE;
    costs[2 * 10 + 7] = NO_INFORMATION;
    let layer = Costmap::from_costs(10, 10, 1.0, Point::origin(), costs).unwrap();
    let world = World::new(grid, 0.2).unwrap().with_costmap(layer.clone()).unwrap();
    assert!(world.grid().is_occupied_cell(5, 5));
    assert!(!world.is_free_at(Point::new(5.5, 5.5), 0.0));
    assert!(!world.is_free_at(Point::new(5.1, 5.9), 0.0), "anywhere in the cell");
    assert!(world.is_free_at(Point::new(7.5, 2.5), 0.0), "unknown cells stay free");
    assert_eq!(world.costmap(), &layer);
    assert!(!world.segment_is_free_at(Point::new(0.5, 5.5), 0.0, Point::new(9.5, 5.5), 9.0, 0.05));
}
