//! Keyframe tracks and growing obstacles: closed forms, invariants against
//! dense sampling, and bad input.

use approx::assert_abs_diff_eq;
use ddmr_occupancy_grid::{
    Footprint, GridError, Interpolation, Keyframe, LinearMotion, Motion, MotionPolicy, MovingObstacle, ObstacleShape,
    Point, Pose2, Track, TrackEnd,
};
use proptest::prelude::*;

fn track(keys: &[(f64, f64, f64)], interpolation: Interpolation, end: TrackEnd) -> Track {
    Track::new(keys.iter().copied().map(Keyframe::from).collect(), interpolation, end).unwrap()
}

const SQUARE: [(f64, f64, f64); 4] = [(0.0, 0.0, 0.0), (1.0, 1.0, 0.0), (2.0, 1.0, 1.0), (3.0, 0.0, 1.0)];

#[test]
fn catmull_rom_closed_form() {
    let t = track(&SQUARE, Interpolation::CatmullRom, TrackEnd::Stop);
    // Segment 1 at s = 1/2: h00 = h01 = 1/2, h10 = 1/8, h11 = -1/8 with
    // tangents m1 = (p2 - p0) / 2 = (0.5, 0.5), m2 = (p3 - p1) / 2 = (-0.5, 0.5).
    let p = t.position_at(1.5);
    assert_abs_diff_eq!(p.x, 1.125, epsilon = 1e-12);
    assert_abs_diff_eq!(p.y, 0.5, epsilon = 1e-12);
    // At the keyframes the curve passes through them, with the tangents as velocities.
    for &(tk, x, y) in &SQUARE {
        let q = t.position_at(tk);
        assert_abs_diff_eq!(q.x, x, epsilon = 1e-12);
        assert_abs_diff_eq!(q.y, y, epsilon = 1e-12);
    }
    let v = t.velocity_at(1.0);
    assert_abs_diff_eq!(v.x, 0.5, epsilon = 1e-12);
    assert_abs_diff_eq!(v.y, 0.5, epsilon = 1e-12);
    // One-sided end tangent: (p1 - p0) / 2.
    let v0 = t.velocity_at(0.0);
    assert_abs_diff_eq!(v0.x, 0.5, epsilon = 1e-12);
    assert_abs_diff_eq!(v0.y, 0.0, epsilon = 1e-12);
    // Before the first keyframe and after the last (stop): still.
    assert_eq!(t.position_at(-5.0), Point::new(0.0, 0.0));
    assert_eq!(t.position_at(50.0), Point::new(0.0, 1.0));
    assert_eq!(t.velocity_at(50.0).norm(), 0.0);
    assert_eq!(t.velocity_at(-1.0).norm(), 0.0);
}

#[test]
fn linear_track_equals_linear_motion() {
    let line = LinearMotion::new(Point::new(1.0, 2.0), Point::new(7.0, -6.0), 2.0).unwrap();
    let t = track(
        &[(0.0, 1.0, 2.0), (5.0, 7.0, -6.0)],
        Interpolation::Linear,
        TrackEnd::Stop,
    );
    for k in 0..=70 {
        let time = f64::from(k) * 0.1 - 0.5;
        let (a, b) = (line.position_at(time), t.position_at(time));
        assert_abs_diff_eq!(a.x, b.x, epsilon = 1e-12);
        assert_abs_diff_eq!(a.y, b.y, epsilon = 1e-12);
        let (va, vb) = (line.velocity_at(time), t.velocity_at(time));
        if (time - 5.0).abs() > 1e-9 {
            assert_abs_diff_eq!(va.x, vb.x, epsilon = 1e-12);
        }
    }
    assert_eq!(t.max_speed(), 2.0);
    // The looping line is a jumping track.
    let l = line.with_policy(MotionPolicy::Loop);
    let j = track(
        &[(0.0, 1.0, 2.0), (5.0, 7.0, -6.0)],
        Interpolation::Linear,
        TrackEnd::Jump,
    );
    for time in [0.3, 4.9, 5.2, 12.5, 1234.5] {
        assert_abs_diff_eq!(l.position_at(time).x, j.position_at(time).x, epsilon = 1e-9);
    }
    assert!(j.jumps_between(4.0, 6.0) && !j.jumps_between(5.5, 9.5));
}

#[test]
fn closed_loops_wrap_without_a_jump_and_offsets_shift_time() {
    let mut keys = SQUARE.to_vec();
    keys.push((4.0, 0.0, 0.0));
    let t = track(&keys, Interpolation::CatmullRom, TrackEnd::Closed);
    assert!(!t.jumps_between(0.0, 100.0));
    // Continuous across the seam, with the wrapped tangent (p1 - p[n-2]) / 2.
    let (a, b) = (t.position_at(4.0 - 1e-9), t.position_at(4.0 + 1e-9));
    assert!((a - b).norm() < 1e-8);
    let v = t.velocity_at(4.0);
    assert_abs_diff_eq!(v.x, 0.5, epsilon = 1e-12);
    assert_abs_diff_eq!(v.y, -0.5, epsilon = 1e-12);
    assert_abs_diff_eq!(t.position_at(9.5).x, t.position_at(1.5).x, epsilon = 1e-12);
    let shifted = t.clone().with_time_offset(1.5).unwrap();
    assert_eq!(shifted.position_at(0.0), t.position_at(1.5));
    // Position at +inf on a loop is undefined: anywhere on the track.
    let o = MovingObstacle::with_motion(ObstacleShape::disc(0.5).unwrap(), t);
    assert!(o.collides_with_disc(Point::new(1.0, 0.5), 0.1, f64::INFINITY));
    assert!(!o.collides_with_disc(Point::new(10.0, 10.0), 0.1, f64::INFINITY));
}

#[test]
fn bad_tracks_are_typed_errors() {
    let k = |v: &[(f64, f64, f64)]| v.iter().copied().map(Keyframe::from).collect::<Vec<_>>();
    let err = |r: Result<Track, GridError>| match r {
        Err(GridError::InvalidTrack { index, value, .. }) => (index, value),
        other => panic!("{other:?}"),
    };
    let lin = Interpolation::Linear;
    assert_eq!(err(Track::new(vec![], lin, TrackEnd::Stop)).0, 0);
    assert_eq!(
        err(Track::new(k(&[(0.0, 0.0, 0.0), (0.0, 1.0, 0.0)]), lin, TrackEnd::Stop)),
        (1, 0.0)
    );
    assert_eq!(
        err(Track::new(k(&[(1.0, 0.0, 0.0), (0.5, 1.0, 0.0)]), lin, TrackEnd::Stop)),
        (1, 0.5)
    );
    assert_eq!(
        err(Track::new(
            k(&[(0.0, 0.0, 0.0), (1.0, f64::NAN, 0.0)]),
            lin,
            TrackEnd::Stop
        ))
        .0,
        1
    );
    assert_eq!(err(Track::new(k(&[(0.0, 3.0, 0.0)]), lin, TrackEnd::Jump)).0, 0);
    assert_eq!(
        err(Track::new(
            k(&[(0.0, 0.0, 0.0), (1.0, 1.0, 0.0)]),
            lin,
            TrackEnd::Closed
        ))
        .0,
        1
    );
    assert_eq!(
        err(Track::new(
            k(&[(0.0, 0.0, 0.0), (1e-320, 1.0, 0.0)]),
            lin,
            TrackEnd::Stop
        ))
        .0,
        1
    );
    assert_eq!(err(Track::new(k(&[(0.0, 1e300, 0.0)]), lin, TrackEnd::Stop)).0, 0);
    let ok = Track::new(k(&[(0.0, 0.0, 0.0)]), lin, TrackEnd::Stop).unwrap();
    assert!(!ok.is_moving());
    assert!(ok.clone().with_time_offset(f64::NAN).is_err());
    assert!(ok.with_time_offset(f64::INFINITY).is_err());
    let disc = MovingObstacle::fixed(ObstacleShape::disc(1.0).unwrap(), Point::origin()).unwrap();
    assert!(disc.clone().with_growth(-1.0, 0.0).is_err());
    assert!(disc.clone().with_growth(f64::NAN, 0.0).is_err());
    assert!(disc.with_growth(1.0, f64::INFINITY).is_err());
}

#[test]
fn growing_obstacles_dilate_every_query() {
    let o = MovingObstacle::new(
        ObstacleShape::disc(1.0).unwrap(),
        Point::new(0.0, 0.0),
        Point::new(10.0, 0.0),
        1.0,
    )
    .unwrap()
    .with_growth(0.5, 2.0)
    .unwrap();
    // At t = 4 the disc is at (4, 0) with radius 1 + 0.5 * 2 = 2.
    let p = Point::new(4.0, 3.0);
    assert_abs_diff_eq!(o.distance_at(p, 4.0), 1.0, epsilon = 1e-12);
    assert_abs_diff_eq!(o.distance_at(p, 1.0), 18f64.sqrt() - 1.0, epsilon = 1e-12); // no growth before `since`
    assert!(o.collides_with_disc(p, 1.0, 4.0) && !o.collides_with_disc(p, 0.99, 4.0));
    assert_eq!(o.distance_and_disc_hit(p, 1.0, 4.0), (o.distance_at(p, 4.0), true));
    assert!(o.contains_at(Point::new(4.0, 1.9), 4.0) && !o.contains_at(Point::new(4.0, 1.9), 2.0));
    let (lo, hi) = o.aabb_at(4.0);
    assert_abs_diff_eq!(lo.y, -2.0, epsilon = 1e-12);
    assert_abs_diff_eq!(hi.x, 6.0, epsilon = 1e-12);
    assert_abs_diff_eq!(o.speed_bound(), 1.5);
    // A fixed disc of radius 1 growing at 0.5 m/s from t = 0 against a
    // 0.8 x 0.4 m rectangle centred at (0, 2.5): heading 0, its nearest edge
    // is at y = 2.3 (touched at t = 2.6); heading pi/2, at y = 2.1 (t = 2.2).
    let fixed = MovingObstacle::fixed(ObstacleShape::disc(1.0).unwrap(), Point::origin())
        .unwrap()
        .with_growth(0.5, 0.0)
        .unwrap();
    let fp = Footprint::rectangle(0.8, 0.4).unwrap();
    assert!(!fixed.collides_with_footprint(&fp, Pose2::new(0.0, 2.5, 0.0), 2.55));
    assert!(fixed.collides_with_footprint(&fp, Pose2::new(0.0, 2.5, 0.0), 2.65));
    let up = core::f64::consts::FRAC_PI_2;
    assert!(!fixed.collides_with_footprint(&fp, Pose2::new(0.0, 2.5, up), 2.15));
    assert!(fixed.collides_with_footprint(&fp, Pose2::new(0.0, 2.5, up), 2.25));
    assert!(fixed.may_collide_along(Point::new(0.0, 2.5), 2.0, Point::new(0.0, 2.5), 2.7, 0.2));
    assert!(!fixed.may_collide_along(Point::new(0.0, 2.5), 2.0, Point::new(0.0, 2.5), 2.5, 0.2));
}

#[test]
fn growth_stops_at_its_end_time() {
    let o = MovingObstacle::fixed(ObstacleShape::disc(1.0).unwrap(), Point::origin())
        .unwrap()
        .with_growth(0.5, 2.0)
        .unwrap()
        .with_growth_until(4.0)
        .unwrap();
    assert_eq!(o.growth_until(), 4.0);
    // Radius 1 + 0.5 (min(t, 4) - 2): 1.5 at t = 3, 2 from t = 4 on.
    let p = Point::new(0.0, 3.0);
    assert_abs_diff_eq!(o.distance_at(p, 3.0), 1.5, epsilon = 1e-12);
    for t in [4.0, 5.0, 100.0, f64::INFINITY] {
        assert_abs_diff_eq!(o.growth_at(t), 1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(o.distance_at(p, t.min(1e9)), 1.0, epsilon = 1e-12);
    }
    assert!(o.collides_with_disc(p, 1.0, 50.0) && !o.collides_with_disc(p, 0.99, 50.0));
    // Before `since` nothing changes; an end before `since` means no growth.
    assert_eq!(o.growth_at(1.0), 0.0);
    let never = o.clone().with_growth_until(1.0).unwrap();
    assert_eq!(never.growth_at(10.0), 0.0);
    // NaN and minus infinity are refused, by name.
    for bad in [f64::NAN, f64::NEG_INFINITY] {
        match o.clone().with_growth_until(bad) {
            Err(GridError::Param(e)) => assert_eq!(e.name, "growth until"),
            other => panic!("{other:?}"),
        }
    }
    assert_eq!(
        o.with_growth_until(f64::INFINITY).unwrap().growth_at(f64::INFINITY),
        f64::INFINITY
    );
}

fn arb_track() -> impl Strategy<Value = Track> {
    (
        prop::collection::vec((0.2f64..3.0, -10.0f64..10.0, -10.0f64..10.0), 1..7),
        any::<bool>(),
        0u8..3,
        -5.0f64..5.0,
    )
        .prop_map(|(steps, linear, end, offset)| {
            let mut t = 0.0;
            let mut keys: Vec<Keyframe> = steps
                .iter()
                .map(|&(dt, x, y)| {
                    t += dt;
                    Keyframe::new(t, x, y)
                })
                .collect();
            let end = match end {
                0 => TrackEnd::Stop,
                1 => TrackEnd::Jump,
                _ => TrackEnd::Closed,
            };
            if end != TrackEnd::Stop {
                let first = keys[0];
                keys.push(Keyframe::new(t + 1.0, first.x, first.y));
            }
            let interpolation = if linear {
                Interpolation::Linear
            } else {
                Interpolation::CatmullRom
            };
            Track::new(keys, interpolation, end)
                .unwrap()
                .with_time_offset(offset)
                .unwrap()
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Velocity is the derivative of position; the speed bound of a window
    /// holds at every sampled time in it; positions stay in the bounds and
    /// no nearer than the track distance; continuous motions do not jump.
    #[test]
    fn tracks_keep_their_bounds(track in arb_track(), lo in -10.0f64..40.0, len in 0.0f64..8.0) {
        let hi = lo + len;
        let bound = track.speed_bound(lo, hi);
        let (blo, bhi) = track.bounds();
        let probe = Point::new(3.0, -2.0);
        let gap = track.track_distance(probe);
        let jumps = track.jumps_between(lo, hi);
        let motion: Motion = track.clone().into();
        let n = 400;
        let mut prev = track.position_at(lo);
        for k in 0..=n {
            let t = lo + len * f64::from(k) / f64::from(n);
            let p = track.position_at(t);
            prop_assert!(track.velocity_at(t).norm() <= bound * (1.0 + 1e-9) + 1e-12);
            prop_assert!(p.x >= blo.x - 1e-9 && p.x <= bhi.x + 1e-9 && p.y >= blo.y - 1e-9 && p.y <= bhi.y + 1e-9);
            prop_assert!((p - probe).norm() >= gap - 1e-9);
            if !jumps {
                let step = (p - prev).norm();
                prop_assert!(step <= bound * len / f64::from(n) * (1.0 + 1e-9) + 1e-9, "{step}");
            }
            prev = p;
            prop_assert_eq!(motion.position_at(t), p);
        }
        let (c, r) = motion.reach_circle(lo, len);
        for k in 0..=50 {
            let t = lo + len * f64::from(k) / 50.0;
            prop_assert!((track.position_at(t) - c).norm() <= r + 1e-9);
        }
        // Central differences away from keyframes match the velocity.
        let t = lo + 0.5 * len;
        let h = 1e-6;
        let local = t + track.time_offset();
        let near_key = track.keyframes().iter().any(|k| {
            let lap = track.lap_time();
            let d = if track.end() == TrackEnd::Stop || lap == 0.0 { (local - k.t).abs() } else {
                let m = (local - k.t).rem_euclid(lap);
                m.min(lap - m)
            };
            d < 1e-3
        });
        if !near_key {
            let fd = (track.position_at(t + h) - track.position_at(t - h)) / (2.0 * h);
            prop_assert!((fd - track.velocity_at(t)).norm() <= 1e-4 * (1.0 + bound), "{fd:?} {:?}", track.velocity_at(t));
        }
    }

    /// The swept test never clears a disc that a dense check finds in collision.
    #[test]
    fn may_collide_along_is_conservative(
        track in arb_track(),
        a in (-10.0f64..10.0, -10.0f64..10.0),
        b in (-10.0f64..10.0, -10.0f64..10.0),
        t0 in 0.0f64..20.0,
        dt in 0.0f64..2.0,
        growth in 0.0f64..0.5,
        until in prop::option::of(0.0f64..25.0),
    ) {
        let o = MovingObstacle::with_motion(ObstacleShape::disc(0.5).unwrap(), track).with_growth(growth, 1.0).unwrap();
        let o = match until {
            Some(until) => o.with_growth_until(until).unwrap(),
            None => o,
        };
        let (a, b) = (Point::new(a.0, a.1), Point::new(b.0, b.1));
        if !o.may_collide_along(a, t0, b, t0 + dt, 0.3) {
            for k in 0..=200 {
                let u = f64::from(k) / 200.0;
                let p = a + (b - a) * u;
                prop_assert!(!o.collides_with_disc(p, 0.3, t0 + dt * u));
            }
        }
    }

    /// The obstacle frozen at a time answers as the obstacle at that time,
    /// bit for bit, at defined and undefined times, for a disc and a box.
    #[test]
    fn obstacle_at_a_time_answers_as_the_obstacle(
        track in arb_track(),
        boxed in any::<bool>(),
        offset in (-2.0f64..2.0, -2.0f64..2.0),
        radius in 0.0f64..1.0,
        t in prop_oneof![4 => -5.0f64..40.0, 1 => Just(f64::INFINITY), 1 => Just(f64::NAN), 1 => Just(f64::NEG_INFINITY)],
        growth in prop_oneof![Just(0.0), 0.0f64..0.5],
    ) {
        let shape = if boxed {
            ObstacleShape::rectangle(1.2, 0.6).unwrap()
        } else {
            ObstacleShape::disc(0.5).unwrap()
        };
        let o = MovingObstacle::with_motion(shape, track).with_orientation(0.4).unwrap().with_growth(growth, 1.0).unwrap();
        let at = o.at(t);
        // Near the obstacle, so that both answers occur.
        let c = o.position_at(if t.is_finite() { t } else { 0.0 });
        let p = Point::new(c.x + offset.0, c.y + offset.1);
        prop_assert_eq!(at.collides_with_disc(p, radius), o.collides_with_disc(p, radius, t));
        prop_assert_eq!(at.position().x.to_bits(), o.position_at(t).x.to_bits());
        prop_assert_eq!(at.position().y.to_bits(), o.position_at(t).y.to_bits());
        prop_assert_eq!(at.growth().to_bits(), o.growth_at(t).to_bits());
        prop_assert_eq!(at.time().to_bits(), t.to_bits());
    }
}

#[cfg(feature = "serde")]
#[test]
fn tracks_round_trip_through_json() {
    let mut keys = SQUARE.to_vec();
    keys.push((4.0, 0.0, 0.0));
    let t = track(&keys, Interpolation::CatmullRom, TrackEnd::Closed)
        .with_time_offset(0.25)
        .unwrap();
    let o = MovingObstacle::with_motion(ObstacleShape::disc(0.5).unwrap(), t)
        .with_growth(0.1, 2.0)
        .unwrap();
    let json = serde_json::to_string(&o).unwrap();
    assert!(json.contains("\"keyframes\":[[0.0,0.0,0.0],[1.0,1.0,0.0]"), "{json}");
    let back: MovingObstacle = serde_json::from_str(&json).unwrap();
    assert_eq!(back.position_at(1.7), o.position_at(1.7));
    assert_eq!(back.growth(), (0.1, 2.0));
    assert_eq!(back.growth_until(), f64::INFINITY);
    assert!(!json.contains("growth_until"), "{json}");
    let stopped = o.clone().with_growth_until(6.5).unwrap();
    let json = serde_json::to_string(&stopped).unwrap();
    assert!(json.contains("\"growth_until\":6.5"), "{json}");
    let back: MovingObstacle = serde_json::from_str(&json).unwrap();
    assert_eq!(back.growth_until(), 6.5);
    assert_eq!(back.growth_at(9.0), stopped.growth_at(9.0));
    // Unknown fields, both motions, or non-increasing times are rejected with the reason.
    let bad = json.replace("\"angle\"", "\"angel\"");
    assert!(serde_json::from_str::<MovingObstacle>(&bad).is_err());
    let two = r#"{"shape":{"Disc":{"radius":1.0}},"motion":{"start":[0,0],"target":[1,0],"speed":1},"track":{"keyframes":[[0,0,0]]}}"#;
    let e = serde_json::from_str::<MovingObstacle>(two).unwrap_err().to_string();
    assert!(e.contains("exactly one"), "{e}");
    let order = r#"{"keyframes":[[1,0,0],[0.5,1,0]]}"#;
    let e = serde_json::from_str::<Track>(order).unwrap_err().to_string();
    assert!(e.contains("increase strictly") && e.contains("keyframe 1"), "{e}");
    // The linear form is unchanged.
    let lin = MovingObstacle::new(
        ObstacleShape::disc(1.0).unwrap(),
        Point::origin(),
        Point::new(1.0, 0.0),
        1.0,
    )
    .unwrap();
    let j = serde_json::to_string(&lin).unwrap();
    assert!(j.contains("\"motion\":{\"start\"") && !j.contains("growth"), "{j}");
}
