//! The probing scenarios: invalid requests, iteration and time limits,
//! determinism. See [`SCENARIOS`](super::SCENARIOS).

use std::time::Duration;

use ddmr_kinematics::Pose2;

use super::scenarios::{Outcome, Suite, expect_no_path};
use super::{Query, detour_query, open_query, random_query, walled_goal_query};
use crate::{Plan, PlanError, PlanLimits, PlanRequest, PlanStats, Planner, StopReason};

/// One invalid request: a label, the query, the start and goal overrides,
/// what error is expected, and whether the case applies to the planner.
struct InvalidCase<'q> {
    label: &'static str,
    query: &'q Query,
    start: Option<Pose2>,
    goal: Option<Pose2>,
    expect: fn(&PlanError) -> bool,
    enabled: bool,
}

pub(super) fn invalid_requests<P: Planner, F: FnMut(u64) -> P>(s: &mut Suite<'_, F>) {
    s.begin("invalid-requests");
    let seed = s.options.first_seed;
    let (Some(open), Some(walled)) = (s.world(None, open_query()), s.world(None, detour_query())) else {
        return;
    };
    let moving = s.options.checks_moving_obstacles;
    let in_wall = Pose2::new(5.0, 3.0, 0.0);
    let case = |label, query, start, goal, expect, enabled| InvalidCase {
        label,
        query,
        start,
        goal,
        expect,
        enabled,
    };
    let start_outside: fn(&PlanError) -> bool = |e| matches!(e, PlanError::StartOutsideMap { .. });
    let goal_outside: fn(&PlanError) -> bool = |e| matches!(e, PlanError::GoalOutsideMap { .. });
    let start_hit: fn(&PlanError) -> bool = |e| matches!(e, PlanError::StartInCollision { .. });
    let goal_hit: fn(&PlanError) -> bool = |e| matches!(e, PlanError::GoalInCollision { .. });
    let param: fn(&PlanError) -> bool = |e| matches!(e, PlanError::Param(_));
    let cases = [
        case(
            "start off the map",
            &open,
            Some(Pose2::new(-1.0, 5.0, 0.0)),
            None,
            start_outside,
            true,
        ),
        case(
            "goal off the map",
            &open,
            None,
            Some(Pose2::new(5.0, 10.5, 0.0)),
            goal_outside,
            true,
        ),
        case("start in a wall", &walled, Some(in_wall), None, start_hit, true),
        case("goal in a wall", &walled, None, Some(in_wall), goal_hit, true),
        case(
            "start in a moving obstacle",
            &open,
            Some(Pose2::new(1.0, 9.0, 0.0)),
            None,
            start_hit,
            moving,
        ),
        case(
            "start x is NaN",
            &open,
            Some(Pose2::new(f64::NAN, 1.0, 0.0)),
            None,
            param,
            true,
        ),
        case(
            "goal y is infinite",
            &open,
            None,
            Some(Pose2::new(5.0, f64::INFINITY, 0.0)),
            param,
            true,
        ),
    ];
    for c in cases.iter().filter(|c| c.enabled) {
        let mut request = c.query.request_with(s.options.limits);
        request.start = c.start.unwrap_or(request.start);
        request.goal = c.goal.unwrap_or(request.goal);
        invalid_case(s, seed, c.label, &request, c.expect);
    }
    let request = open.request_with(s.options.limits).with_nominal_speed(0.0);
    invalid_case(s, seed, "nominal speed 0", &request, |e| {
        matches!(e, PlanError::Param(_))
    });
    let request = open.request_with(s.options.limits).with_goal_tolerance(-1.0);
    invalid_case(s, seed, "negative goal tolerance", &request, |e| {
        matches!(e, PlanError::Param(_))
    });
}

fn invalid_case<P: Planner, F: FnMut(u64) -> P>(
    s: &mut Suite<'_, F>,
    seed: u64,
    label: &str,
    request: &PlanRequest<'_>,
    expect: fn(&PlanError) -> bool,
) {
    let wanted = request.validate().err();
    let call = s.call(seed, request);
    let got = match &call.outcome {
        Outcome::Plan(_) => "a path".to_owned(),
        Outcome::Error(e) if expect(e) => return,
        Outcome::Error(e) => format!("{e:?}"),
        Outcome::Panic(_) => return,
    };
    let wanted = wanted.map_or_else(|| "an error".to_owned(), |e| format!("{e:?}"));
    s.fail(Some(seed), format!("{label}: expected {wanted}, got {got}"));
}

pub(super) fn iteration_limit<P: Planner, F: FnMut(u64) -> P>(s: &mut Suite<'_, F>) {
    s.begin("iteration-limit");
    let (Some(open), Some(walled)) = (s.world(None, open_query()), s.world(None, walled_goal_query(10.0))) else {
        return;
    };
    for n in 1..=s.options.max_probe_iterations.max(1) {
        let seed = s.options.first_seed.wrapping_add(n as u64);
        let limits = PlanLimits {
            max_iterations: Some(n),
            ..s.options.limits
        };
        let request = open.request_with(limits);
        let call = s.call(seed, &request);
        let what = format!("{} with max_iterations = {n}", open.name);
        s.check_limits(seed, &what, &request, &call);
        if let Outcome::Plan(plan) = &call.outcome {
            s.check_plan(seed, &what, &request, plan);
        }
        let request = walled.request_with(limits);
        expect_no_path(s, seed, &walled, &request);
    }
}

pub(super) fn time_limit<P: Planner, F: FnMut(u64) -> P>(s: &mut Suite<'_, F>) {
    s.begin("time-limit");
    let seed = s.options.first_seed;
    let Some(q) = s.world(None, walled_goal_query(40.0)) else {
        return;
    };
    let tiny = s.options.tiny_wall_time;
    // Only the clock should stop the search: a huge iteration limit.
    let limits = PlanLimits::new()
        .with_max_iterations(10_000_000)
        .with_max_wall_time(tiny);
    // `expect_no_path` checks the wall time against `tiny + time_tolerance`.
    // The stop reason is not asserted: a planner that finishes its last step
    // just after the deadline may rightly conclude `Blocked` or `Exhausted`.
    let request = q.request_with(limits);
    expect_no_path(s, seed, &q, &request);
}

/// Stats with the wall time zeroed, for comparisons.
fn timeless(stats: &PlanStats) -> PlanStats {
    PlanStats {
        wall_time: Duration::ZERO,
        ..stats.clone()
    }
}

pub(super) fn determinism<P: Planner, F: FnMut(u64) -> P>(s: &mut Suite<'_, F>) {
    s.begin("determinism");
    if !s.options.deterministic {
        return;
    }
    let first = s.options.first_seed;
    let mut queries: Vec<(u64, Query)> = Vec::new();
    for seed in first..first.saturating_add(4) {
        queries.extend(s.world(Some(seed), random_query(seed)).map(|q| (seed, q)));
    }
    queries.extend(s.world(None, detour_query()).map(|q| (first, q)));
    let clock = s.options.limits.max_wall_time;
    // An anytime planner (RRT*) that the clock stopped returns the best path
    // of however many iterations it managed, which may legitimately differ.
    let clock_stopped = |p: &Plan| clock.is_some_and(|limit| p.stats.wall_time >= limit);
    for (seed, q) in &queries {
        let request = q.request_with(s.options.limits);
        let (a, b) = (s.call(*seed, &request), s.call(*seed, &request));
        let differs = match (&a.outcome, &b.outcome) {
            (Outcome::Plan(x), Outcome::Plan(y)) if clock_stopped(x) || clock_stopped(y) => None,
            (Outcome::Plan(x), Outcome::Plan(y)) => (x.path != y.path).then_some("paths differ").or_else(|| {
                (timeless(&x.stats) != timeless(&y.stats) || x.raw_length.to_bits() != y.raw_length.to_bits())
                    .then_some("stats or raw lengths differ")
            }),
            // A run stopped by the clock may legitimately differ.
            (
                Outcome::Error(PlanError::NoPathFound {
                    reason: StopReason::TimeLimit,
                    ..
                }),
                _,
            )
            | (
                _,
                Outcome::Error(PlanError::NoPathFound {
                    reason: StopReason::TimeLimit,
                    ..
                }),
            )
            | (Outcome::Panic(_), _)
            | (_, Outcome::Panic(_)) => None,
            (
                Outcome::Error(PlanError::NoPathFound { reason: r, stats: x }),
                Outcome::Error(PlanError::NoPathFound { reason: t, stats: y }),
            ) => (r != t || timeless(x) != timeless(y)).then_some("NoPathFound reasons or stats differ"),
            (Outcome::Error(x), Outcome::Error(y)) => (x != y).then_some("errors differ"),
            _ => Some("one run found a path, the other did not"),
        };
        if let Some(d) = differs {
            s.fail(
                Some(*seed),
                format!("{}: two planners from the same seed disagree: {d}", q.name),
            );
        }
    }
}
