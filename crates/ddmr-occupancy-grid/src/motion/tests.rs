use super::*;
use crate::{GridError, ObstacleShape};
use approx::assert_abs_diff_eq;
use ddmr_kinematics::validate::{Expected, ParamError};

#[test]
fn policies() {
    let m = LinearMotion::new(Point::new(0.0, 0.0), Point::new(3.0, 4.0), 1.0).unwrap();
    assert_eq!(m.position_at(-1.0), m.start());
    assert_eq!(m.position_at(f64::NAN), m.start());
    assert_abs_diff_eq!(m.position_at(2.5).x, 1.5, epsilon = 1e-12);
    assert_eq!(m.position_at(5.0), m.target());
    assert_eq!(m.position_at(100.0), m.target());
    assert_abs_diff_eq!(m.arrival_time(), 5.0);
    let p = m.with_policy(MotionPolicy::PingPong);
    assert_abs_diff_eq!(p.position_at(7.5).x, 1.5, epsilon = 1e-12);
    assert_abs_diff_eq!(p.velocity_at(7.5).x, -0.6, epsilon = 1e-12);
    let l = m.with_policy(MotionPolicy::Loop);
    assert_abs_diff_eq!(l.position_at(7.5).x, 1.5, epsilon = 1e-12);
    assert_abs_diff_eq!(l.velocity_at(7.5).x, 0.6, epsilon = 1e-12);
    assert!(LinearMotion::new(Point::origin(), Point::origin(), -1.0).is_err());
    assert!(LinearMotion::new(Point::origin(), Point::new(f64::NAN, 0.0), 1.0).is_err());
}

#[test]
fn obstacle_distance_moves_with_it() {
    let o = MovingObstacle::new(
        ObstacleShape::disc(1.0).unwrap(),
        Point::new(0.0, 0.0),
        Point::new(10.0, 0.0),
        2.0,
    )
    .unwrap();
    assert_abs_diff_eq!(o.distance_at(Point::new(10.0, 0.0), 0.0), 9.0, epsilon = 1e-12);
    assert_abs_diff_eq!(o.distance_at(Point::new(10.0, 0.0), 2.0), 5.0, epsilon = 1e-12);
    assert!(o.collides_with_disc(Point::new(10.0, 0.0), 0.5, 4.3));
    assert!(!o.collides_with_disc(Point::new(10.0, 0.0), 0.5, 4.0));
    assert!(o.contains_at(Point::new(10.0, 0.0), 9.0));
}

#[test]
fn one_query_gives_the_distance_and_the_disc_test_bit_for_bit() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let shapes = [
        ObstacleShape::disc(1.0).unwrap(),
        ObstacleShape::rectangle(2.0, 0.5).unwrap(),
    ];
    for shape in shapes {
        let base = MovingObstacle::new(shape, Point::new(0.0, 0.0), Point::new(6.0, 2.0), 1.5).unwrap();
        for policy in [MotionPolicy::StopAtTarget, MotionPolicy::PingPong, MotionPolicy::Loop] {
            let o = base.clone().with_policy(policy);
            for _ in 0..4000 {
                let p = Point::new(rng.random_range(-4.0..10.0), rng.random_range(-4.0..6.0));
                // Times before the start and at NaN exercise the
                // undefined-position branch.
                let t = if rng.random_bool(0.05) {
                    f64::NAN
                } else {
                    rng.random_range(-2.0..20.0)
                };
                let r = rng.random_range(0.0..1.5);
                let (d, hit) = o.distance_and_disc_hit(p, r, t);
                assert_eq!(d.to_bits(), o.distance_at(p, t).to_bits(), "{p:?} {t}");
                assert_eq!(hit, o.collides_with_disc(p, r, t), "{p:?} {t} {r}");
            }
        }
    }
}

#[test]
fn goal() {
    let g = Goal::moving(Point::new(0.0, 0.0), Point::new(0.0, 10.0), 0.5, 0.25).unwrap();
    assert!(g.is_moving());
    assert!(g.is_reached(Point::new(0.0, 1.1), 2.0));
    assert!(!g.is_reached(Point::new(0.0, 1.3), 2.0));
    assert!(matches!(
        Goal::fixed(Point::origin(), 0.0),
        Err(GridError::Param(ParamError {
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(!Goal::fixed(Point::origin(), 1.0).unwrap().is_moving());
}
