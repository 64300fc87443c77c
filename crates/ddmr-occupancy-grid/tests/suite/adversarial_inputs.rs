//! Footprints, inflation settings and cost layers from adversarial numbers
//! (NaN, infinities, zero, subnormals, huge values, degenerate polygons):
//! every constructor returns a typed error or a value whose promised
//! quantities are finite, and the queries on it return without panicking.

use ddmr_kinematics::Pose2;
use ddmr_occupancy_grid::{
    Costmap, Footprint, InflationConfig, Interpolation, Keyframe, LinearMotion, Motion, MotionPolicy, MovingObstacle,
    ObstacleShape, OccupancyGrid, Point, Track, TrackEnd, World,
};
use proptest::prelude::*;

#[path = "../../../../tests/support/adversarial_floats.rs"]
mod adversarial_floats;

/// The shared adversarial values, with ordinary ones in `-1e3..1e3`.
fn nasty() -> impl Strategy<Value = f64> {
    adversarial_floats::nasty(-1e3..1e3)
}

fn nasty_point() -> impl Strategy<Value = Point> {
    (nasty(), nasty()).prop_map(|(x, y)| Point::new(x, y))
}

/// Polygons of 0 to 6 vertices: adversarial ones, and near-degenerate
/// ones (a triangle squashed by a factor down to subnormal).
fn polygon() -> impl Strategy<Value = Vec<Point>> {
    prop_oneof![
        prop::collection::vec(nasty_point(), 0..6),
        (nasty(), nasty()).prop_map(|(s, k)| vec![Point::new(0.0, 0.0), Point::new(s, 0.0), Point::new(s, s * k)]),
        prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0).prop_map(|(x, y)| Point::new(x, y)), 3..6),
    ]
}

fn footprint() -> impl Strategy<Value = Result<Footprint, ddmr_occupancy_grid::GridError>> {
    prop_oneof![
        nasty().prop_map(Footprint::disc),
        (nasty(), nasty()).prop_map(|(l, w)| Footprint::rectangle(l, w)),
        polygon().prop_map(|v| Footprint::polygon(&v)),
    ]
}

fn check_footprint(fp: &Footprint) -> Result<(), TestCaseError> {
    let (c, i) = (fp.circumscribed_radius(), fp.inscribed_radius());
    prop_assert!(c.is_finite() && c >= 0.0, "circumscribed radius {c} of {fp:?}");
    prop_assert!(
        i.is_finite() && i >= 0.0 && i <= c * (1.0 + 1e-12),
        "inscribed radius {i} of {fp:?}"
    );
    for p in fp.outline(16) {
        prop_assert!(p.x.is_finite() && p.y.is_finite(), "outline point {p:?} of {fp:?}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn footprints_are_refused_or_finite(fp in footprint(), padding in nasty(), q in nasty_point(), theta in nasty()) {
        let Ok(fp) = fp else { return Ok(()) };
        check_footprint(&fp)?;
        let _ = fp.contains_local(q);
        for p in fp.outline_at(q, theta, 8) {
            // A finite pose gives a finite outline.
            if q.x.is_finite() && q.y.is_finite() && theta.is_finite() && q.x.abs() < 1e300 && q.y.abs() < 1e300 {
                prop_assert!(p.x.is_finite() && p.y.is_finite(), "{p:?} at {q:?}, {theta}");
            }
        }
        if let Ok(padded) = fp.padded(padding) {
            check_footprint(&padded)?;
            prop_assert!(padded.circumscribed_radius() >= fp.circumscribed_radius() * (1.0 - 1e-12));
        }
    }

    #[test]
    fn inflation_settings_are_refused_or_give_costs(
        inscribed in nasty(), inflation in nasty(), scaling in nasty(), d in nasty(),
    ) {
        let Ok(config) = InflationConfig::new(inscribed, inflation, scaling) else { return Ok(()) };
        // Any distance, NaN included, has a cost (a byte: nothing to check
        // beyond its existence), and the cost does not grow with distance.
        let near = config.cost(0.0);
        let at = config.cost(d);
        if d >= 0.0 {
            prop_assert!(at <= near, "cost({d}) = {at} > cost(0) = {near}");
        }
        let _ = config.with_inscribed_radius(d).map(|c| c.cost(d));
        let _ = config.with_inflation_radius(d).map(|c| c.cost(d));
        let _ = config.with_cost_scaling_factor(d).map(|c| c.cost(d));
    }

    #[test]
    fn cost_layers_are_refused_or_answer_anywhere(
        w in 0usize..6, h in 0usize..6, resolution in nasty(), origin in nasty_point(),
        fill in any::<u8>(), a in nasty_point(), b in nasty_point(),
    ) {
        let Ok(costmap) = Costmap::from_costs(w, h, resolution, origin, vec![fill; w * h]) else { return Ok(()) };
        let _ = costmap.cost_at(a);
        let along = costmap.cost_along(a, b);
        prop_assert!(!along.is_nan() || a.x.is_nan() || a.y.is_nan() || b.x.is_nan() || b.y.is_nan(),
            "cost_along({a:?}, {b:?}) = NaN");
        let _ = costmap.threshold(fill);
        // The wrong number of bytes is an error, not a panic.
        prop_assert!(Costmap::from_costs(w, h, resolution, origin, vec![fill; w * h + 1]).is_err());
    }

    #[test]
    fn worlds_from_adversarial_footprints_answer_pose_checks(
        fp in footprint(), x in nasty(), y in nasty(), theta in nasty(), t in nasty(),
    ) {
        let Ok(fp) = fp else { return Ok(()) };
        // Keep the inflation of the static map small: a footprint whose
        // radius is huge covers the whole map in one step anyway.
        let grid = OccupancyGrid::new(8, 8, 0.5, Point::origin()).expect("valid grid");
        let world = World::from_footprint(grid, fp);
        let pose = Pose2::new(x, y, theta);
        let _ = world.is_pose_free_static(pose);
        let _ = world.is_pose_free_at(pose, t);
        let _ = world.is_free_at(Point::new(x, y), t);
    }
}

/// Keyframe lists from adversarial numbers: any length 0 to 5, times sorted
/// or not, duplicates, and times spaced by a subnormal.
fn keyframes() -> impl Strategy<Value = Vec<Keyframe>> {
    let key = || (nasty(), nasty(), nasty()).prop_map(|(t, x, y)| Keyframe::new(t, x, y));
    prop_oneof![
        prop::collection::vec(key(), 0..5),
        prop::collection::vec(key(), 0..5).prop_map(|mut v| {
            v.sort_by(|a, b| a.t.total_cmp(&b.t));
            v
        }),
        (nasty(), nasty(), nasty(), 1usize..4).prop_map(|(t, x, y, n)| {
            (0..n)
                .map(|k| Keyframe::new(t + k as f64 * 5e-324, x + k as f64, y))
                .collect()
        }),
        (nasty(), nasty(), 0usize..4)
            .prop_map(|(x, y, n)| { (0..n).map(|k| Keyframe::new(k as f64 * 1e-300, x, y)).collect() }),
    ]
}

fn shape() -> impl Strategy<Value = Result<ObstacleShape, ddmr_occupancy_grid::GridError>> {
    prop_oneof![
        nasty().prop_map(ObstacleShape::disc),
        (nasty(), nasty()).prop_map(|(w, h)| ObstacleShape::rectangle(w, h)),
    ]
}

fn end() -> impl Strategy<Value = TrackEnd> {
    prop_oneof![Just(TrackEnd::Stop), Just(TrackEnd::Jump), Just(TrackEnd::Closed)]
}

fn interpolation() -> impl Strategy<Value = Interpolation> {
    prop_oneof![Just(Interpolation::Linear), Just(Interpolation::CatmullRom)]
}

/// Every query of a motion at any time and place: no panic; finite where
/// the inputs are.
fn query_motion(m: &Motion, t: f64, u: f64, p: Point) -> Result<(), TestCaseError> {
    let q = m.position_at(t);
    prop_assert!(q.x.is_finite() && q.y.is_finite(), "position {q:?} at {t}");
    let v = m.velocity_at(t);
    prop_assert!(v.x.is_finite() && v.y.is_finite(), "velocity {v:?} at {t}");
    let _ = m.is_defined_at(t);
    let s = m.speed_bound(t, u);
    prop_assert!(
        s >= 0.0 && s <= m.max_speed(),
        "speed bound {s} over [{t}, {u}], max {}",
        m.max_speed()
    );
    let _ = m.jumps_between(t, u);
    let d = m.track_distance(p);
    prop_assert!(d.is_nan() || d >= 0.0, "track distance {d}");
    let _ = m.reach_circle(t, u);
    let _ = m.bounds();
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn tracks_are_refused_or_answer_anywhere(
        keys in keyframes(), interpolation in interpolation(), end in end(), offset in nasty(),
        t in nasty(), u in nasty(), p in nasty_point(),
    ) {
        let Ok(track) = Track::new(keys, interpolation, end) else { return Ok(()) };
        prop_assert!(track.max_speed().is_finite(), "max speed {}", track.max_speed());
        let track = track.clone().with_time_offset(offset).unwrap_or(track);
        let (lo, hi) = track.bounds();
        prop_assert!(lo.x <= hi.x && lo.y <= hi.y, "bounds {lo:?} {hi:?}");
        let _ = track.lap_time();
        query_motion(&Motion::from(track), t, u, p)?;
    }

    #[test]
    fn moving_obstacles_are_refused_or_answer_anywhere(
        shape in shape(), keys in keyframes(), end in end(), a in nasty_point(), b in nasty_point(),
        speed in nasty(), angle in nasty(), rate in nasty(), since in nasty(), until in nasty(),
        t in nasty(), u in nasty(), p in nasty_point(), radius in nasty(), theta in nasty(),
    ) {
        let Ok(shape) = shape else { return Ok(()) };
        let motion: Motion = match Track::new(keys, Interpolation::CatmullRom, end) {
            Ok(track) => track.into(),
            Err(_) => match LinearMotion::new(a, b, speed) {
                Ok(m) => m.with_policy(MotionPolicy::PingPong).into(),
                Err(_) => return Ok(()),
            },
        };
        query_motion(&motion, t, u, p)?;
        let mut o = MovingObstacle::with_motion(shape, motion);
        if let Ok(r) = o.clone().with_orientation(angle) { o = r }
        if let Ok(r) = o.clone().with_growth(rate, since) { o = r }
        if let Ok(r) = o.clone().with_growth_until(until) { o = r }
        let g = o.growth_at(t);
        prop_assert!(g >= 0.0, "growth {g} at {t}");
        let d = o.distance_at(p, t);
        prop_assert!(d.is_nan() || d >= 0.0, "distance {d}");
        let hit = o.collides_with_disc(p, radius, t);
        prop_assert_eq!(o.at(t).collides_with_disc(p, radius), hit, "ObstacleAt differs");
        let (d2, hit2) = o.distance_and_disc_hit(p, radius, t);
        prop_assert!(d2.to_bits() == d.to_bits() && hit2 == hit, "({d2}, {hit2}) vs ({d}, {hit})");
        let _ = o.contains_at(p, t);
        let _ = o.may_collide_along(p, t, Point::new(p.y, p.x), u, radius);
        let _ = o.aabb_at(t);
        let _ = o.speed_bound();
        if let Ok(fp) = Footprint::rectangle(0.5, 0.3) {
            let _ = o.collides_with_footprint(&fp, Pose2::new(p.x, p.y, theta), t);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// `rect_cells` counts what `fill_rect` sets, for any corners (far
    /// outside the map included), and refuses what it refuses.
    #[test]
    fn rect_cells_counts_what_fill_rect_sets(a in nasty_point(), b in nasty_point()) {
        let mut grid = OccupancyGrid::new(8, 6, 0.5, Point::new(-1.0, -1.0)).expect("valid grid");
        match (grid.rect_cells(a, b), grid.clone().fill_rect(a, b, true)) {
            (Ok(n), Ok(m)) => {
                prop_assert_eq!(n, m);
                grid.fill_rect(a, b, true).expect("valid corners");
                prop_assert_eq!(grid.count_occupied(), n);
            }
            (Err(_), Err(_)) => {}
            (n, m) => prop_assert!(false, "rect_cells {n:?}, fill_rect {m:?}"),
        }
    }
}
