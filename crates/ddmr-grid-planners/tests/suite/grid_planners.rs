//! Grid A* and Theta*: grid A*'s length equals a brute-force Dijkstra on
//! small random grids, Theta* is never longer and every one of its
//! segments is free, both conform to the planner suite, and moving
//! obstacles are avoided at the arrival times.

use std::collections::BinaryHeap;

use ddmr_grid_planners::{GridAStar, GridSearchConfig, ThetaStar};
use ddmr_occupancy_grid::{
    MovingObstacle, ObstacleShape, OccupancyGrid, PlanError, PlanRequest, Planner, Point, Pose2, StopReason, World,
};
use proptest::prelude::*;

/// A world of `w` x `h` cells at `res`, occupied where the random bits say.
fn world(w: usize, h: usize, res: f64, bits: &[bool], radius_cells: f64) -> World {
    let grid = OccupancyGrid::from_fn(w, h, res, Point::new(-1.0, 2.0), |ix, iy| {
        bits[(iy * w + ix) % bits.len()]
    })
    .expect("a valid grid");
    World::new(grid, radius_cells * res).expect("a valid radius")
}

/// The point at fractions `(u, v)` of the map.
fn at(world: &World, (u, v): (f64, f64)) -> Point {
    let (lo, hi) = world.bounds();
    Point::new(lo.x + (hi.x - lo.x) * u, lo.y + (hi.y - lo.y) * v)
}

#[derive(PartialEq)]
struct Item(f64, usize);

impl Eq for Item {}

impl PartialOrd for Item {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Item {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

/// Dijkstra over the free cells of the inflated grid, 8-connected, a
/// diagonal step only with both cells beside it free, plus the straight
/// stubs from the start and to the goal inside their cells, and the two
/// stubs' lengths; `None` when the goal's cell is unreachable.
fn dijkstra_length(world: &World, start: Point, goal: Point) -> Option<(f64, f64)> {
    let g = world.inflated_grid();
    let (w, h, res) = (g.width(), g.height(), g.resolution());
    let free = |x: i64, y: i64| {
        x >= 0 && y >= 0 && (x as usize) < w && (y as usize) < h && !g.is_occupied_cell(x as usize, y as usize)
    };
    let (sx, sy) = g.world_to_cell(start)?;
    let (gx, gy) = g.world_to_cell(goal)?;
    if (sx, sy) == (gx, gy) {
        return Some(((goal - start).norm(), 0.0));
    }
    let mut dist = vec![f64::INFINITY; w * h];
    let mut heap = BinaryHeap::new();
    dist[sy * w + sx] = 0.0;
    heap.push(Item(0.0, sy * w + sx));
    while let Some(Item(d, i)) = heap.pop() {
        if d > dist[i] {
            continue;
        }
        let (x, y) = ((i % w) as i64, (i / w) as i64);
        for dx in -1..=1i64 {
            for dy in -1..=1i64 {
                if (dx, dy) == (0, 0) || !free(x + dx, y + dy) {
                    continue;
                }
                if dx != 0 && dy != 0 && !(free(x + dx, y) && free(x, y + dy)) {
                    continue;
                }
                let step = if dx != 0 && dy != 0 {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                } * res;
                let j = (y + dy) as usize * w + (x + dx) as usize;
                if d + step < dist[j] {
                    dist[j] = d + step;
                    heap.push(Item(d + step, j));
                }
            }
        }
    }
    let d = dist[gy * w + gx];
    let centre = |ix: usize, iy: usize| g.cell_center(ix, iy).expect("inside");
    let stubs = (centre(sx, sy) - start).norm() + (goal - centre(gx, gy)).norm();
    d.is_finite().then_some((d + stubs, stubs))
}

/// Every segment of the path is free: its states every 1/64 of a cell (the
/// finest validation distance the world takes) all lie in free cells of
/// the inflated grid. (Cell traversals may also count a segment through a
/// blocked cell's corner point as blocked; rounding decides that case
/// either way, and no state on the segment is in the blocked cell.)
fn every_segment_free(world: &World, path: &ddmr_occupancy_grid::Path) -> bool {
    let fine = world.grid().resolution() / 64.0;
    path.poses()
        .windows(2)
        .all(|w| world.segment_is_free_at(w[0].position(), 0.0, w[1].position(), 0.0, fine))
}

fn free_pair(world: &World, a: (f64, f64), b: (f64, f64)) -> Option<(Point, Point)> {
    let (s, g) = (at(world, a), at(world, b));
    (world.is_free_static(s) && world.is_free_static(g)).then_some((s, g))
}

fn config() -> GridSearchConfig {
    GridSearchConfig::default()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1024))]

    /// On the static map grid A* finds the shortest 8-connected path: the
    /// graph's length exactly when start and goal are cell centres, and
    /// otherwise at most that and at least that less twice the stubs (the
    /// cut centres of the start and goal cells).
    #[test]
    fn grid_astar_length_equals_dijkstra(
        w in 4usize..28,
        h in 4usize..28,
        res in prop_oneof![Just(0.05), Just(0.1), Just(0.5), Just(1.0)],
        bits in prop::collection::vec(prop::bool::weighted(0.25), 1..400),
        radius_cells in prop_oneof![Just(0.0), Just(0.5), Just(1.0), Just(1.5)],
        a in (0.0f64..1.0, 0.0f64..1.0),
        b in (0.0f64..1.0, 0.0f64..1.0),
        centres in prop::bool::ANY,
    ) {
        let world = world(w, h, res, &bits, radius_cells);
        let Some((mut s, mut g)) = free_pair(&world, a, b) else { return Ok(()) };
        if centres {
            let grid = world.inflated_grid();
            let snap = |p: Point| grid.world_to_cell(p).and_then(|(i, j)| grid.cell_center(i, j));
            (s, g) = (snap(s).expect("inside"), snap(g).expect("inside"));
        }
        let request = PlanRequest::new(&world, Pose2::new(s.x, s.y, 0.3), Pose2::new(g.x, g.y, -1.0));
        let want = dijkstra_length(&world, s, g);
        let got = GridAStar::new(config()).plan(&request);
        match (want, got) {
            (Some((len, stubs)), Ok(plan)) => {
                let got = plan.path.length();
                let eps = 1e-9 * len.max(1.0);
                if centres {
                    prop_assert!((got - len).abs() <= eps, "A* {got} vs Dijkstra {len}");
                } else {
                    prop_assert!(got <= len + eps && got >= len - 2.0 * stubs - eps, "A* {got} vs Dijkstra {len}, stubs {stubs}");
                }
                prop_assert_eq!(plan.raw_length, plan.path.length());
                prop_assert!(every_segment_free(&world, &plan.path));
                prop_assert_eq!(plan.path.first().position(), s);
                prop_assert_eq!(plan.path.last().position(), g);
            }
            (None, Err(PlanError::NoPathFound { reason: StopReason::Exhausted, .. })) => {}
            (want, got) => prop_assert!(false, "Dijkstra {want:?}, A* {:?}", got.map(|p| p.path.length())),
        }
    }

    /// The same on maps of random rectangles (walls whose ends make grid
    /// A*'s jump points), between cell centres: the length is the graph's.
    #[test]
    fn grid_astar_length_equals_dijkstra_among_rectangles(
        w in 8usize..48,
        h in 8usize..48,
        rects in prop::collection::vec((0.0f64..1.0, 0.0f64..1.0, 0.0f64..0.5, 0.0f64..0.5), 0..14),
        radius_cells in prop_oneof![Just(0.0), Just(1.0)],
        a in (0.0f64..1.0, 0.0f64..1.0),
        b in (0.0f64..1.0, 0.0f64..1.0),
    ) {
        let mut grid = OccupancyGrid::new(w, h, 0.1, Point::origin()).expect("a valid grid");
        let (mw, mh) = (w as f64 * 0.1, h as f64 * 0.1);
        for (x, y, rw, rh) in rects {
            let lo = Point::new(x * mw, y * mh);
            grid.fill_rect(lo, Point::new(lo.x + rw * mw * 0.5, lo.y + rh * mh), true).expect("inside");
        }
        let world = World::new(grid, radius_cells * 0.1).expect("a valid radius");
        let Some((s, g)) = free_pair(&world, a, b) else { return Ok(()) };
        let inflated = world.inflated_grid();
        let snap = |p: Point| inflated.world_to_cell(p).and_then(|(i, j)| inflated.cell_center(i, j));
        let (s, g) = (snap(s).expect("inside"), snap(g).expect("inside"));
        let request = PlanRequest::new(&world, Pose2::new(s.x, s.y, 0.0), Pose2::new(g.x, g.y, 0.0));
        match (dijkstra_length(&world, s, g), GridAStar::new(config()).plan(&request)) {
            (Some((len, _)), Ok(plan)) => {
                let got = plan.path.length();
                prop_assert!((got - len).abs() <= 1e-9 * len.max(1.0), "A* {got} vs Dijkstra {len}");
                prop_assert!(every_segment_free(&world, &plan.path));
            }
            (None, Err(PlanError::NoPathFound { reason: StopReason::Exhausted, .. })) => {}
            (want, got) => prop_assert!(false, "Dijkstra {want:?}, A* {:?}", got.map(|p| p.path.length())),
        }
    }

    /// Theta* solves what grid A* solves, never longer, every segment free.
    #[test]
    fn theta_star_is_never_longer_than_grid_astar(
        w in 4usize..40,
        h in 4usize..40,
        res in prop_oneof![Just(0.05), Just(0.1), Just(1.0)],
        bits in prop::collection::vec(prop::bool::weighted(0.2), 1..600),
        radius_cells in prop_oneof![Just(0.0), Just(1.0), Just(2.0)],
        a in (0.0f64..1.0, 0.0f64..1.0),
        b in (0.0f64..1.0, 0.0f64..1.0),
    ) {
        let world = world(w, h, res, &bits, radius_cells);
        let Some((s, g)) = free_pair(&world, a, b) else { return Ok(()) };
        let request = PlanRequest::new(&world, Pose2::new(s.x, s.y, 0.0), Pose2::new(g.x, g.y, 0.0));
        let grid = GridAStar::new(config()).plan(&request);
        let theta = ThetaStar::new(config()).plan(&request);
        match (grid, theta) {
            (Ok(grid), Ok(theta)) => {
                let (lg, lt) = (grid.path.length(), theta.path.length());
                prop_assert!(lt <= lg * (1.0 + 1e-12), "Theta* {lt} > grid A* {lg}");
                prop_assert!(lt >= (g - s).norm() * (1.0 - 1e-12));
                prop_assert!(every_segment_free(&world, &theta.path));
                prop_assert!(world.path_is_free(&theta.path, 0.01));
                prop_assert_eq!(theta.path.last().position(), g);
                // Arrival times are the path lengths at unit speed.
                let arcs = theta.path.arc_lengths();
                for (t, s) in theta.path.times().iter().zip(arcs) {
                    prop_assert!((t - s).abs() <= 1e-9 * s.max(1.0));
                }
            }
            (Err(PlanError::NoPathFound { .. }), Err(PlanError::NoPathFound { .. })) => {}
            (grid, theta) => prop_assert!(false, "grid A* {:?}, Theta* {:?}", grid.map(|p| p.path.length()), theta.map(|p| p.path.length())),
        }
    }
}

#[test]
fn theta_star_goes_straight_where_it_can() {
    let grid = OccupancyGrid::new(200, 100, 0.05, Point::origin()).unwrap();
    let world = World::new(grid, 0.3).unwrap();
    let request = PlanRequest::new(&world, Pose2::new(0.51, 0.73, 0.0), Pose2::new(9.37, 4.12, 0.0));
    let plan = ThetaStar::new(config()).plan(&request).unwrap();
    assert_eq!(plan.path.len(), 2);
    let straight = (Point::new(9.37, 4.12) - Point::new(0.51, 0.73)).norm();
    assert!((plan.path.length() - straight).abs() < 1e-12);
    // Grid A* merges its straight runs: no pose lies inside a straight run.
    let grid_plan = GridAStar::new(config()).plan(&request).unwrap();
    for w in grid_plan.path.poses().windows(3) {
        let (u, v) = (w[1].position() - w[0].position(), w[2].position() - w[1].position());
        assert!(u.x * v.y - u.y * v.x != 0.0 || u.dot(&v) <= 0.0, "{w:?}");
    }
    assert!(grid_plan.path.length() > straight);
}

#[test]
fn limits_and_statistics() {
    let mut grid = OccupancyGrid::new(100, 100, 0.1, Point::origin()).unwrap();
    grid.fill_rect(Point::new(4.0, 0.0), Point::new(5.0, 9.0), true)
        .unwrap();
    let world = World::new(grid, 0.2).unwrap();
    let request = PlanRequest::new(&world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(9.0, 1.0, 0.0));
    for mut p in [
        Box::new(GridAStar::new(config())) as Box<dyn Planner>,
        Box::new(ThetaStar::new(config())),
    ] {
        let full = p.plan(&request).unwrap();
        // Grid A*'s jump points: the start, the wall's top corners, the goal.
        assert!(full.stats.iterations >= 3);
        assert!(full.stats.nodes >= full.stats.iterations);
        assert!(full.stats.tree_edges.is_empty());
        let limit = full.stats.iterations - 1;
        match p.plan(&request.clone().with_max_iterations(limit)) {
            Err(PlanError::NoPathFound {
                reason: StopReason::IterationLimit { limit: l },
                stats,
            }) if l == limit => {
                assert_eq!(stats.iterations, limit);
            }
            other => panic!("{}: {other:?}", p.name()),
        }
    }
    let recorded = ThetaStar::new(config().with_record_tree(true)).plan(&request).unwrap();
    assert_eq!(recorded.stats.tree_edges.len(), recorded.stats.nodes - 1);
    let recorded = GridAStar::new(config().with_record_tree(true)).plan(&request).unwrap();
    assert_eq!(recorded.stats.tree_edges.len(), recorded.stats.nodes - 1);
}

#[test]
fn moving_obstacles_are_avoided_at_the_arrival_times() {
    // A disc moving down x = 5, at y = 3 at t = 4 s, when the straight line
    // at unit speed would be there too.
    let grid = OccupancyGrid::new(100, 60, 0.1, Point::origin()).unwrap();
    let disc = ObstacleShape::disc(0.8).unwrap();
    let mover = MovingObstacle::new(disc, Point::new(5.0, 6.0), Point::new(5.0, 0.0), 0.75).unwrap();
    let world = World::new(grid, 0.2).unwrap().with_obstacle(mover);
    let request = PlanRequest::new(&world, Pose2::new(1.0, 3.0, 0.0), Pose2::new(9.0, 3.0, 0.0));
    for mut p in [
        Box::new(GridAStar::new(config())) as Box<dyn Planner>,
        Box::new(ThetaStar::new(config())),
    ] {
        let plan = p.plan(&request).unwrap();
        assert!(world.path_is_free(&plan.path, 0.005), "{}", p.name());
        assert!(!world.segment_is_free_at(Point::new(1.0, 3.0), 0.0, Point::new(9.0, 3.0), 8.0, 0.01));
        assert!(plan.path.length() > 8.0 + 1e-6, "{}: {}", p.name(), plan.path.length());
    }
}

#[test]
fn start_and_goal_in_one_cell() {
    let grid = OccupancyGrid::new(10, 10, 1.0, Point::origin()).unwrap();
    let world = World::new(grid, 0.0).unwrap();
    let request = PlanRequest::new(&world, Pose2::new(3.2, 3.3, 0.0), Pose2::new(3.8, 3.9, 0.0));
    for mut p in [
        Box::new(GridAStar::new(config())) as Box<dyn Planner>,
        Box::new(ThetaStar::new(config())),
    ] {
        let plan = p.plan(&request).unwrap();
        assert_eq!(plan.path.len(), 2);
    }
}
