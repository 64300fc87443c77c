//! Footprints, inflation settings and cost layers from adversarial numbers
//! (NaN, infinities, zero, subnormals, huge values, degenerate polygons):
//! every constructor returns a typed error or a value whose promised
//! quantities are finite, and the queries on it return without panicking.

use ddmr_kinematics::Pose2;
use ddmr_occupancy_grid::{Costmap, Footprint, InflationConfig, OccupancyGrid, Point, World};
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
