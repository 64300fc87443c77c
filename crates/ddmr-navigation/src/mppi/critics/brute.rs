//! The batch critics' shortcuts against brute force: the moving-obstacle
//! critic's bins and the path critics' furthest nearest point give the
//! same bits as testing every state against everything.

use super::*;
use ddmr_kinematics::DiffDrive;
use ddmr_occupancy_grid::{DistanceField, ObstacleShape, OccupancyGrid};

/// `batch` rollouts of `steps` steps of 0.1 s from (0, 0) under varied
/// twists (a fixed integer sequence: no generator).
fn spread(batch: usize, steps: usize) -> RolloutStates {
    let n = batch * steps;
    let v: Vec<f64> = (0..n).map(|j| -0.3 + 2.0 * ((j * 7919) % 101) as f64 / 101.0).collect();
    let w: Vec<f64> = (0..n)
        .map(|j| -2.0 + 4.0 * ((j * 104_729) % 97) as f64 / 97.0)
        .collect();
    let mut s = RolloutStates::new(batch, steps).unwrap();
    s.simulate(&DiffDrive::default(), &Pose2::new(0.0, 0.0, 0.3), 0.1, &v, &w)
        .unwrap();
    s
}

/// A straight 5 m plan along +x from the origin and a one-point window
/// at its start.
struct Line {
    path: TrackedPath,
    window: [Point; 1],
}

fn line() -> Line {
    let path = TrackedPath::new(
        ddmr_occupancy_grid::Path::from_points(&[Point::new(0.0, 0.0), Point::new(5.0, 0.0)], 0.0, 1.0).unwrap(),
        1.0,
    )
    .unwrap();
    Line {
        path,
        window: [Point::new(0.0, 0.0)],
    }
}

/// What the map and moving-obstacle critics see of `states` (0.1 s steps
/// from `t`, robot radius `r`; no twists, along `line`).
#[allow(clippy::too_many_arguments)]
fn data<'a>(
    states: &'a RolloutStates,
    line: &'a Line,
    t: f64,
    r: f64,
    map_cells: &'a [u32],
    map: Option<&'a World>,
    obstacles: &'a [MovingObstacle],
) -> CriticData<'a> {
    CriticData {
        states,
        v: &[],
        omega: &[],
        model_dt: 0.1,
        t,
        pose: Pose2::new(0.0, 0.0, 0.3),
        path: &line.path,
        progress: 0.0,
        path_window: &line.window,
        window_arcs: &[0.0],
        aim_limit: line.path.length(),
        furthest: 0,
        map_cells,
        map,
        obstacles,
        goal: Point::new(5.0, 0.0),
        goal_heading: 0.0,
        robot_radius: r,
        wheels: None,
    }
}

/// The moving-obstacle cost of every state against every obstacle, in
/// the critic's order (per step, per obstacle).
fn brute_moving(s: &RolloutStates, obstacles: &[MovingObstacle], t0: f64, r: f64, margin: f64) -> Vec<f64> {
    let (batch, dt, weight, collision) = (s.batch(), 0.1, 7.0, 1e3);
    let mut costs = vec![0.0; batch];
    let mut hit = vec![false; batch];
    for step in 0..s.steps() {
        let t = t0 + (step + 1) as f64 * dt;
        for o in obstacles {
            for i in 0..batch {
                let at = step * batch + i;
                if hit[i] {
                    continue;
                }
                let gap = o.distance_at(Point::new(s.x()[at], s.y()[at]), t) - r;
                if gap <= 0.0 {
                    hit[i] = true;
                    costs[i] += collision;
                } else if gap < margin {
                    costs[i] += weight * dt * (margin - gap) / margin;
                }
            }
        }
    }
    costs
}

#[test]
fn moving_obstacle_bins_match_brute_force() {
    let states = spread(61, 25);
    let path = line();
    // Discs and a rectangle crossing the rollouts' fan at several speeds,
    // one fixed among them, some far away.
    let mut obstacles = Vec::new();
    for k in 0..6 {
        let a = f64::from(k) * 0.7;
        let from = Point::new(2.5 * libm::cos(a) + 0.5, 2.5 * libm::sin(a));
        let to = Point::new(-from.x + 1.0, -from.y + 3.0);
        let shape = if k % 4 == 3 {
            ObstacleShape::rectangle(0.2, 0.1).unwrap()
        } else {
            ObstacleShape::disc(0.05 + 0.02 * f64::from(k)).unwrap()
        };
        obstacles.push(MovingObstacle::new(shape, from, to, 0.3 + 0.2 * f64::from(k)).unwrap());
    }
    obstacles.push(MovingObstacle::fixed(ObstacleShape::disc(0.3).unwrap(), Point::new(1.5, 1.2)).unwrap());
    obstacles.push(MovingObstacle::fixed(ObstacleShape::disc(0.3).unwrap(), Point::new(40.0, 40.0)).unwrap());
    let (r, margin) = (0.1, 0.3);
    let data = data(&states, &path, 0.5, r, &[], None, &obstacles);
    let mut costs = vec![0.0; states.batch()];
    MovingObstaclesCritic::new(7.0, margin, 1e3).score(&data, &mut costs);
    let brute = brute_moving(&states, &obstacles, 0.5, r, margin);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&costs), bits(&brute));
    // The case is not trivial: some rollouts hit, some only pass near.
    let hits = brute.iter().filter(|&&c| c >= 1e3).count();
    let near = brute.iter().filter(|&&c| c > 0.0 && c < 1e3).count();
    assert!(hits > 0 && near > 0, "{hits} {near} {brute:?}");
}

#[test]
fn furthest_nearest_matches_brute_force() {
    let states = spread(150, 9);
    // A window that bends back on itself, so nearest points jump.
    let window: Vec<Point> = (0..40)
        .map(|j| {
            let a = f64::from(j) * 0.2;
            Point::new(0.1 * f64::from(j) * libm::cos(a), 0.1 * f64::from(j) * libm::sin(a))
        })
        .collect();
    let last = (states.steps() - 1) * states.batch();
    let brute = (0..states.batch())
        .map(|i| {
            let (x, y) = (states.x()[last + i], states.y()[last + i]);
            let d2 = |p: &Point| (x - p.x) * (x - p.x) + (y - p.y) * (y - p.y);
            // The first of the equally near points.
            (0..window.len()).fold(0, |b, j| if d2(&window[j]) < d2(&window[b]) { j } else { b })
        })
        .max()
        .unwrap();
    assert_eq!(CriticData::furthest_nearest(&states, &window), brute);
    assert!(brute > 0);
    assert_eq!(CriticData::furthest_nearest(&states, &[]), 0);
}

#[test]
fn shared_map_cells_give_the_map_critics_own_lookups() {
    // Rollouts of which some leave a 2.5 x 2.5 m map with a few occupied cells.
    let states = spread(70, 30);
    let mut grid = OccupancyGrid::new(50, 50, 0.05, Point::new(-0.5, -1.25)).unwrap();
    for (ix, iy) in [(15, 15), (16, 15), (20, 5), (6, 22), (25, 25)] {
        grid.set_cell(ix, iy, true).unwrap();
    }
    let map = World::new(grid, 0.1).unwrap();
    let mut cells = Vec::new();
    CriticData::fill_map_cells(&states, Some(&map), &mut cells);
    assert_eq!(cells.len(), states.x().len());
    assert!(cells.contains(&u32::MAX), "some states leave the map");
    let path = line();
    let score = |cells: &[u32], critic: &dyn Critic| {
        let data = data(&states, &path, 0.0, 0.1, cells, Some(&map), &[]);
        let mut costs = vec![0.0; states.batch()];
        critic.score(&data, &mut costs);
        costs.iter().map(|c| c.to_bits()).collect::<Vec<_>>()
    };
    let obstacles = ObstaclesCritic::new(20.0, 0.3, 1e3);
    let cost = CostCritic::new(3.0, 1e3);
    assert_eq!(score(&cells, &obstacles), score(&[], &obstacles));
    assert_eq!(score(&cells, &cost), score(&[], &cost));
    // Some rollouts collide, some pass.
    let o = score(&[], &obstacles);
    let hits = o.iter().filter(|&&b| f64::from_bits(b) >= 1e3).count();
    assert!(hits > 0 && hits < o.len(), "{hits}");
    // The distance-field critic against its terms state by state, for
    // margins from none to beyond every state's clearance.
    for margin in [0.0, 0.05, 0.3, 5.0] {
        let critic = ObstaclesCritic::new(20.0, margin, 1e3);
        let field = map.distance_field();
        let (batch, r, k) = (states.batch(), 0.1, 20.0 * 0.1);
        let mut brute = vec![0.0; batch];
        for (i, c) in brute.iter_mut().enumerate() {
            for step in 0..states.steps() {
                let at = step * batch + i;
                let clearance = field.clearance(Point::new(states.x()[at], states.y()[at]));
                if DistanceField::touches(clearance, r) {
                    *c += 1e3;
                    break;
                }
                let gap = clearance - r;
                if gap < margin {
                    *c += k * (margin - gap) / margin;
                }
            }
        }
        let b: Vec<u64> = brute.iter().map(|c| c.to_bits()).collect();
        assert_eq!(score(&cells, &critic), b, "{margin}");
        assert_eq!(score(&[], &critic), b, "{margin}");
        if margin > 0.0 {
            assert!(brute.iter().any(|&c| c > 0.0 && c < 1e3), "{margin}");
        }
    }
    // Without a map no cells.
    CriticData::fill_map_cells(&states, None, &mut cells);
    assert!(cells.is_empty());
}

/// The path-align score by a plain scan per rollout and measured state:
/// the nearest segment among `near - back ..= near + ahead` (the first of
/// equally near ones), its parameter clamped by branches.
fn scan_align(s: &RolloutStates, window: &[Point], stride: usize, weight: f64) -> Vec<f64> {
    let batch = s.batch();
    let measured: Vec<usize> = (stride - 1..s.steps()).step_by(stride).collect();
    let k = weight / measured.len() as f64;
    let last = window.len() - 2;
    let distance2 = |j: usize, x: f64, y: f64| {
        let (a, b) = (window[j], window[j + 1]);
        let (ex, ey) = (b.x - a.x, b.y - a.y);
        let len2 = ex * ex + ey * ey;
        let (px, py) = (x - a.x, y - a.y);
        let dot = px * ex + py * ey;
        let u = if len2 > 0.0 && dot > 0.0 {
            if dot >= len2 { 1.0 } else { dot / len2 }
        } else {
            0.0
        };
        let (dx, dy) = (px - u * ex, py - u * ey);
        dx * dx + dy * dy
    };
    let mut costs = vec![0.0; batch];
    for (i, cost) in costs.iter_mut().enumerate() {
        let mut near = 0_usize;
        for (n, &step) in measured.iter().enumerate() {
            let (back, ahead) = if n == 0 { (0, 8) } else { (2, 4) };
            let (x, y) = (s.x()[step * batch + i], s.y()[step * batch + i]);
            let mut best = (f64::INFINITY, near);
            for j in near.saturating_sub(back)..=(near + ahead).min(last) {
                let d2 = distance2(j, x, y);
                if d2 < best.0 {
                    best = (d2, j);
                }
            }
            near = best.1;
            *cost += k * best.0.sqrt();
        }
    }
    costs
}

#[test]
fn path_align_lanes_match_a_scan_per_rollout() {
    let path = line();
    for (batch, steps, points, stride) in [(61, 25, 40, 4), (8, 12, 2, 1), (3, 30, 64, 3), (100, 56, 17, 4)] {
        let states = spread(batch, steps);
        // A wiggly window with repeated points (segments of zero length)
        // that the rollouts' fan crosses.
        let window: Vec<Point> = (0..points)
            .map(|j| {
                let t = f64::from((j / 2 * 2) as u32) * 0.15;
                Point::new(t - 0.5, 0.6 * libm::sin(2.0 * t))
            })
            .collect();
        let arcs = vec![0.0; window.len()];
        let mut d = data(&states, &path, 0.0, 0.1, &[], None, &[]);
        d.path_window = &window;
        d.window_arcs = &arcs;
        let mut costs = vec![0.0; batch];
        PathAlignCritic::new(10.0, stride, 0.01).score(&d, &mut costs);
        let scan = scan_align(&states, &window, stride, 10.0);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&costs), bits(&scan), "{batch} x {steps}, {points} points");
        assert!(scan.iter().any(|&c| c > 0.0));
    }
}

#[test]
fn map_cells_in_lanes_are_the_scalar_cells() {
    // Points on and near every edge of a 7 x 5 map at (0.3, -0.2) with
    // 0.1 m cells, and points that are not numbers or far away.
    let (w, h, res, (ox, oy)) = (7_usize, 5_usize, 0.1, (0.3, -0.2));
    let mut coords = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, 1e300, -1e300];
    for k in -3..90 {
        let v = f64::from(k) * 0.01;
        coords.extend([v, v + 1e-12, v - 1e-12, ox + v, oy + v]);
    }
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for &x in &coords {
        for &y in &coords {
            xs.push(x);
            ys.push(y);
        }
    }
    let mut cells = vec![0; xs.len()];
    obstacles::map_cells(&xs, &ys, (ox, oy), 1.0 / res, (w, h), &mut cells);
    let (mut inside, mut outside) = (0, 0);
    for ((&x, &y), &c) in xs.iter().zip(&ys).zip(&cells) {
        let fx = (x - ox) * (1.0 / res);
        let fy = (y - oy) * (1.0 / res);
        let expected = if fx >= 0.0 && fy >= 0.0 && fx < w as f64 && fy < h as f64 {
            inside += 1;
            (fy as usize * w + fx as usize) as u32
        } else {
            outside += 1;
            u32::MAX
        };
        assert_eq!(c, expected, "({x}, {y})");
    }
    assert!(inside > 1000 && outside > 1000, "{inside} {outside}");
    // The largest index of a map just under u32::MAX cells.
    let (w, h) = (65_535_usize, 65_535_usize);
    obstacles::map_cells(&[65_534.5], &[65_534.5], (0.0, 0.0), 1.0, (w, h), &mut cells[..1]);
    assert_eq!(cells[0] as usize, 65_534 * w + 65_534);
}

#[test]
fn extent_in_lanes_is_the_least_and_greatest_number() {
    let value = |j: usize| ((j * 7919) % 1009) as f64 / 3.0 - 150.0;
    for n in [0, 1, 7, 8, 9, 31, 1000] {
        let mut v: Vec<f64> = (0..n).map(value).collect();
        for (k, special) in [f64::NAN, f64::INFINITY, f64::NAN].into_iter().enumerate() {
            if n > 3 * k + 2 {
                v[3 * k + 2] = special;
            }
        }
        let fold = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
        assert_eq!(obstacles::extent(&v), fold, "{n}");
    }
    assert_eq!(obstacles::extent(&[f64::NAN; 9]), (f64::INFINITY, f64::NEG_INFINITY));
}
