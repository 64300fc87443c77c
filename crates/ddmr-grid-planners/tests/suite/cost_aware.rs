//! Cost-aware grid A* and Theta*: grid A*'s cost equals a brute-force
//! Dijkstra on the cost-weighted graph, the cost-aware paths keep more
//! clearance than the cost-blind ones where the cheap route is longer,
//! Theta*'s sight lines pay for the costs they cross, no penalty leaves the
//! paths unchanged, and both conform to the planner suite with costs on.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use ddmr_grid_planners::{GridAStar, GridSearchConfig, ThetaStar};
use ddmr_kinematics::validate::ParamError;
use ddmr_occupancy_grid::{
    Costmap, InflationConfig, OccupancyGrid, Path, PlanError, PlanRequest, Planner, Point, Pose2, World,
};
use proptest::prelude::*;

/// Within Nav2's suggested range for Smac (1.7 to 6).
const PENALTY: f64 = 5.0;

fn costly() -> GridSearchConfig {
    GridSearchConfig::default().with_cost_penalty(PENALTY).expect("valid")
}

/// A 6 m x 6 m map at 0.1 m: a wall across the middle (x in [2.9, 3.1])
/// with a narrow gap at y in [1.0, 1.4] and a wide one at y in [2.6, 6.0],
/// robot radius 0.1 m, costs inflated to 1 m with a slow decay (2 per
/// metre), so the narrow gap is costly all through.
fn two_gaps() -> World {
    let mut grid = OccupancyGrid::new(60, 60, 0.1, Point::origin()).expect("valid");
    grid.fill_rect(Point::new(2.9, 0.0), Point::new(3.1, 1.0), true)
        .expect("inside");
    grid.fill_rect(Point::new(2.9, 1.4), Point::new(3.1, 2.6), true)
        .expect("inside");
    let inflation = InflationConfig::new(0.1, 1.0, 2.0).expect("valid");
    World::new(grid, 0.1).expect("valid").with_inflation(&inflation)
}

fn request(world: &World, s: Point, g: Point) -> PlanRequest<'_> {
    PlanRequest::new(world, Pose2::new(s.x, s.y, 0.0), Pose2::new(g.x, g.y, 0.0))
}

/// Smallest static clearance along the path, sampled every centimetre.
fn clearance(world: &World, path: &Path) -> f64 {
    let resampled = path.resample(0.01).expect("a valid spacing");
    resampled
        .poses()
        .iter()
        .map(|p| world.distance_field().clearance(p.position()))
        .fold(f64::INFINITY, f64::min)
}

/// The cost of a path in the cost-weighted graph, each segment split into
/// unit steps (grid A*'s vertices are cell centres joined by axis or
/// diagonal runs): a step costs its length times `1 + p (c_a + c_b) / (2 *
/// 252)`, half of it in each cell.
fn graph_cost(world: &World, path: &Path) -> f64 {
    let costs = world.costmap();
    let res = world.grid().resolution();
    let mut total = 0.0;
    for w in path.poses().windows(2) {
        let (a, b) = (w[0].position(), w[1].position());
        let d = b - a;
        let steps = (d.x.abs().max(d.y.abs()) / res).round() as usize;
        for k in 0..steps {
            let p = a + d * (k as f64 / steps as f64);
            let q = a + d * ((k + 1) as f64 / steps as f64);
            let (ca, cb) = (f64::from(costs.cost_at(p)), f64::from(costs.cost_at(q)));
            total += (q - p).norm() * (1.0 + PENALTY * (ca + cb) / (2.0 * 252.0));
        }
    }
    total
}

/// The cheapest cost from cell `s` to cell `g` over the 8-connected free
/// cells of the inflated grid (no corner cutting), with the step weights
/// of [`graph_cost`]; `None` when unreachable.
fn dijkstra_cost(world: &World, s: (usize, usize), g: (usize, usize)) -> Option<f64> {
    let grid = world.inflated_grid();
    let costs = world.costmap();
    let (w, h, res) = (grid.width() as i64, grid.height() as i64, grid.resolution());
    let free = |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h && !grid.is_occupied_cell(x as usize, y as usize);
    let cost = |x: i64, y: i64| f64::from(costs.cell_cost(x as usize, y as usize).expect("inside"));
    let index = |x: i64, y: i64| (y * w + x) as usize;
    let mut best = vec![f64::INFINITY; (w * h) as usize];
    let mut queue = BinaryHeap::new();
    let (sx, sy) = (s.0 as i64, s.1 as i64);
    best[index(sx, sy)] = 0.0;
    queue.push(Reverse((0u64, index(sx, sy))));
    while let Some(Reverse((bits, i))) = queue.pop() {
        let d = f64::from_bits(bits);
        if d > best[i] {
            continue;
        }
        let (x, y) = (i as i64 % w, i as i64 / w);
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
            let (nx, ny) = (x + dx, y + dy);
            if !free(nx, ny) || (dx != 0 && dy != 0 && !(free(x + dx, y) && free(x, y + dy))) {
                continue;
            }
            let len = res
                * if dx != 0 && dy != 0 {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                };
            let nd = d + len * (1.0 + PENALTY * (cost(x, y) + cost(nx, ny)) / (2.0 * 252.0));
            let j = index(nx, ny);
            if nd < best[j] {
                best[j] = nd;
                // Non-negative floats order as their bits.
                queue.push(Reverse((nd.to_bits(), j)));
            }
        }
    }
    let d = best[index(g.0 as i64, g.1 as i64)];
    d.is_finite().then_some(d)
}

#[test]
fn cost_aware_paths_take_the_wide_gap_and_keep_clearance() {
    let world = two_gaps();
    let (s, g) = (Point::new(1.05, 1.15), Point::new(4.95, 1.15));
    for (name, blind, aware) in [
        (
            "grid A*",
            GridAStar::new(GridSearchConfig::default()).plan(&request(&world, s, g)),
            GridAStar::new(costly()).plan(&request(&world, s, g)),
        ),
        (
            "Theta*",
            ThetaStar::new(GridSearchConfig::default()).plan(&request(&world, s, g)),
            ThetaStar::new(costly()).plan(&request(&world, s, g)),
        ),
    ] {
        let (blind, aware) = (blind.expect("a path").path, aware.expect("a path").path);
        // The narrow gap's centre line is 0.2 m from both walls; the wide
        // gap leaves 0.7 m and more.
        assert!(
            clearance(&world, &blind) < 0.25,
            "{name}: {}",
            clearance(&world, &blind)
        );
        assert!(
            clearance(&world, &aware) > 0.35,
            "{name}: {}",
            clearance(&world, &aware)
        );
        assert!(aware.length() > blind.length() + 1.0, "{name}");
        assert!(aware.poses().iter().any(|p| p.y > 2.6), "{name}: through the wide gap");
        assert!(world.path_is_free(&aware, 0.01), "{name}");
    }
}

#[test]
fn grid_astar_cost_equals_a_brute_force_dijkstra_on_the_two_gaps() {
    let world = two_gaps();
    let grid = world.grid();
    for (s, g) in [((10, 11), (49, 11)), ((5, 35), (55, 2)), ((28, 30), (32, 12))] {
        let centre = |c: (usize, usize)| grid.cell_center(c.0, c.1).expect("inside");
        let plan = GridAStar::new(costly())
            .plan(&request(&world, centre(s), centre(g)))
            .expect("a path");
        let best = dijkstra_cost(&world, s, g).expect("reachable");
        let got = graph_cost(&world, &plan.path);
        assert!((got - best).abs() <= 1e-6 * best, "{s:?} -> {g:?}: {got} vs {best}");
    }
}

#[test]
fn theta_star_sight_lines_pay_for_the_costs_they_cross() {
    // An open map with a costly (but free) band, x in [2.4, 3.6] and
    // y below 2.5, across the straight line from the start to the goal: a
    // cost-blind Theta* crosses it in one sight line, a cost-aware one goes
    // over its top (about 1.1 m longer, where crossing would cost 1.2 m x
    // 250 x 5 / 252, about 6 m).
    let grid = OccupancyGrid::new(60, 40, 0.1, Point::origin()).expect("valid");
    let mut costs = vec![0u8; 60 * 40];
    for iy in 0..25 {
        for ix in 24..36 {
            costs[iy * 60 + ix] = 250;
        }
    }
    let costmap = Costmap::from_costs(60, 40, 0.1, Point::origin(), costs).expect("valid");
    let world = World::new(grid, 0.1)
        .expect("valid")
        .with_costmap(costmap)
        .expect("same geometry");
    let (s, g) = (Point::new(0.55, 1.05), Point::new(5.45, 1.05));
    let blind = ThetaStar::new(GridSearchConfig::default())
        .plan(&request(&world, s, g))
        .expect("a path")
        .path;
    let aware = ThetaStar::new(costly())
        .plan(&request(&world, s, g))
        .expect("a path")
        .path;
    let charged = |path: &Path| {
        path.poses()
            .windows(2)
            .map(|w| world.costmap().cost_along(w[0].position(), w[1].position()))
            .sum::<f64>()
    };
    assert_eq!(blind.poses().len(), 2, "cost-blind: one straight sight line");
    // The band is 1.2 m wide at cost 250: crossing it costs 300 m x cost.
    assert!((charged(&blind) - 300.0).abs() < 1e-6, "{}", charged(&blind));
    assert!(charged(&aware) < 3.0, "cost-aware: round the band, {}", charged(&aware));
    assert!(aware.poses().iter().any(|p| p.y >= 2.5));
}

#[test]
fn no_penalty_leaves_paths_unchanged_and_reads_no_costs() {
    // A world with a cost layer and one without plan the same paths
    // without a penalty: the layer is not read.
    let world = two_gaps();
    let bare = World::new(world.grid().clone(), 0.1).expect("valid");
    let zero = GridSearchConfig::default().with_cost_penalty(0.0).expect("valid");
    assert_eq!(zero, GridSearchConfig::default());
    let (s, g) = (Point::new(1.05, 1.15), Point::new(4.95, 3.15));
    for planner in [
        &mut GridAStar::new(zero) as &mut dyn Planner,
        &mut ThetaStar::new(zero) as &mut dyn Planner,
    ] {
        let a = planner.plan(&request(&world, s, g)).expect("a path").path;
        let b = planner.plan(&request(&bare, s, g)).expect("a path").path;
        assert_eq!(a, b, "{}", planner.name());
    }
}

#[test]
fn a_bad_cost_penalty_is_named() {
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let err = GridSearchConfig::default()
            .with_cost_penalty(bad)
            .expect_err("rejected");
        let PlanError::Param(ParamError { name, value, .. }) = &err else {
            panic!("{err:?}");
        };
        assert_eq!(*name, "cost_penalty");
        assert!(value.to_bits() == bad.to_bits());
        assert!(err.to_string().contains("cost_penalty"), "{err}");
    }
}

#[test]
fn a_costmap_of_another_geometry_is_refused() {
    let world = two_gaps();
    let other = Costmap::from_costs(60, 41, 0.1, Point::origin(), vec![0; 60 * 41]).expect("valid");
    let err = world.clone().with_costmap(other).expect_err("refused");
    assert!(err.to_string().contains("size"), "{err}");
    let other = Costmap::from_costs(60, 40, 0.1, Point::new(0.5, 0.0), vec![0; 60 * 40]).expect("valid");
    assert!(world.with_costmap(other).is_err());
}

#[test]
fn the_default_cost_layer_follows_the_footprint() {
    let grid = OccupancyGrid::new(40, 40, 0.05, Point::origin()).expect("valid");
    let world = World::new(grid, 0.3).expect("valid");
    assert!(!world.has_costmap());
    let inflation = world.default_inflation();
    assert_eq!(inflation.inscribed_radius(), 0.3);
    assert_eq!(inflation.inflation_radius(), 0.55);
    assert_eq!(inflation.cost_scaling_factor(), 10.0);
    let wider = world.clone().with_robot_radius(0.7).expect("valid");
    assert_eq!(wider.default_inflation().inflation_radius(), 0.7);
    assert_eq!(
        world.costmap(),
        &Costmap::from_distance_field(world.distance_field(), &inflation)
    );
}

#[test]
fn cost_aware_grid_planners_conform() {
    use ddmr_occupancy_grid::testing::{ConformanceOptions, conformance};
    let config = costly().with_validation_distance(0.02).expect("valid");
    let options = ConformanceOptions::default().with_min_solved(8);
    let report = conformance(|_| GridAStar::new(config), &options).unwrap_or_else(|e| panic!("grid A*: {e:?}"));
    assert_eq!(report.planner, "grid A*");
    let report = conformance(|_| ThetaStar::new(config), &options).unwrap_or_else(|e| panic!("Theta*: {e:?}"));
    assert_eq!(report.planner, "Theta*");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The cost along a segment equals a fine Riemann sum of the cell
    /// costs along it (piecewise constant, so the sum converges; 20,000
    /// samples bound the error by a few cells' worth of 1/20,000 of it).
    #[test]
    fn cost_along_matches_a_riemann_sum(
        seed in proptest::collection::vec(any::<u8>(), 12 * 9),
        ax in -0.5f64..6.5, ay in -0.5f64..5.0, bx in -0.5f64..6.5, by in -0.5f64..5.0,
    ) {
        let costmap = Costmap::from_costs(12, 9, 0.5, Point::new(0.0, 0.25), seed).expect("valid");
        let (a, b) = (Point::new(ax, ay), Point::new(bx, by));
        let n = 20_000u32;
        let len = (b - a).norm();
        let sum: f64 = (0..n)
            .map(|k| f64::from(costmap.cost_at(a + (b - a) * ((f64::from(k) + 0.5) / f64::from(n)))))
            .sum::<f64>() * len / f64::from(n);
        let exact = costmap.cost_along(a, b);
        let crossings = (len / 0.5 + 2.0) * 2.0;
        prop_assert!((exact - sum).abs() <= 254.0 * len * crossings / f64::from(n) + 1e-9, "{exact} vs {sum}");
    }
}

/// The derived cost layer of a large map is made within the plan's
/// wall-time limit: a limit that passes first stops the plan there, keeps
/// nothing half-made, and a later call derives the whole layer.
#[test]
fn the_derived_cost_layer_is_made_within_the_time_limit() {
    use std::time::{Duration, Instant};
    let world = World::new(OccupancyGrid::new(1024, 1024, 0.05, Point::origin()).unwrap(), 0.2).unwrap();
    assert!(
        world.costmap_within(Some(Instant::now())).is_none(),
        "a passed deadline derives nothing"
    );
    let request = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(50.0, 50.0, 0.0))
        .with_max_wall_time(Duration::from_nanos(1));
    for mut planner in [
        Box::new(GridAStar::new(costly())) as Box<dyn Planner>,
        Box::new(ThetaStar::new(costly())),
    ] {
        match planner.plan(&request) {
            Err(PlanError::NoPathFound { reason, .. }) => {
                assert_eq!(reason, ddmr_occupancy_grid::StopReason::TimeLimit);
            }
            other => panic!("expected the time limit, got {other:?}"),
        }
    }
    let layer = world.costmap_within(None).expect("no deadline").clone();
    assert_eq!(&layer, world.costmap());
    assert_eq!(
        &layer,
        &Costmap::from_distance_field(world.distance_field(), &world.default_inflation())
    );
}
