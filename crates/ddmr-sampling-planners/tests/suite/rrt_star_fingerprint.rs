//! Plain RRT* is pinned bit for bit: the sharing with Informed RRT* and the
//! k-nearest variant must not change a single draw or comparison of it.
//!
//! Recorded on x86-64 Linux before Informed RRT* shared the loop, and
//! re-recorded on 2026-12-21 when `ln` and `hypot` moved from the
//! platform's C library to the `libm` crate (docs/architecture.md,
//! "Determinism"): since then the same bits on every x86-64 CPU and OS.
#![cfg(target_arch = "x86_64")]

use crate::strategies;

use ddmr_occupancy_grid::{Plan, PlanRequest, Planner, Pose2};
use ddmr_sampling_planners::{RrtStar, RrtStarConfig};
use strategies::{CLUTTER, CROSSING_SQUARE, world_with};

/// FNV-1a over the plan's every pose, time, raw length and statistics.
fn fingerprint(plan: &Plan) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: u64| {
        for b in x.to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    for (p, &t) in plan.path.poses().iter().zip(plan.path.times()) {
        for v in [p.x, p.y, p.theta, t] {
            eat(v.to_bits());
        }
    }
    eat(plan.raw_length.to_bits());
    eat(plan.stats.iterations as u64);
    eat(plan.stats.nodes as u64);
    for (a, b) in &plan.stats.tree_edges {
        for v in [a.x, a.y, b.x, b.y] {
            eat(v.to_bits());
        }
    }
    h
}

fn plans() -> Vec<(String, u64)> {
    let still = world_with(&CLUTTER, &[], 0.15);
    let moving = world_with(&CLUTTER, &[CROSSING_SQUARE], 0.15);
    let mut out = Vec::new();
    for (wname, world) in [("static", &still), ("moving", &moving)] {
        let req = PlanRequest::new(world, Pose2::new(1.0, 1.0, 0.0), Pose2::new(11.0, 11.0, 0.0))
            .with_goal_tolerance(0.2)
            .with_max_iterations(2500);
        for (cname, config) in [
            (
                "default",
                RrtStarConfig::default().with_validation_distance(0.05).unwrap(),
            ),
            (
                "shortcut-5m",
                RrtStarConfig::default()
                    .with_validation_distance(0.05)
                    .unwrap()
                    .with_max_connection_distance(5.0)
                    .unwrap()
                    .with_shortcut(true),
            ),
            (
                "first",
                RrtStarConfig::default()
                    .with_validation_distance(0.05)
                    .unwrap()
                    .with_stop_at_first_solution(true),
            ),
        ] {
            for seed in [0u64, 7] {
                let plan = RrtStar::with_seed(config, seed).plan(&req).expect("solved");
                out.push((format!("{wname}/{cname}/{seed}"), fingerprint(&plan)));
            }
        }
    }
    out
}

#[test]
fn plain_rrt_star_is_bit_identical_to_before_informed_rrt_star() {
    let want: &[(&str, u64)] = &[
        ("static/default/0", 0x887c40166a7037a3),
        ("static/default/7", 0x424de310639336f6),
        ("static/shortcut-5m/0", 0x7d5c06475c93ad2f),
        ("static/shortcut-5m/7", 0x158b0753e190e2ec),
        ("static/first/0", 0x7f36c03bc27ee26c),
        ("static/first/7", 0x940942e464f49580),
        ("moving/default/0", 0x5e8629d4ac7b3bf9),
        ("moving/default/7", 0x8e26a9af9392c861),
        ("moving/shortcut-5m/0", 0x87ea17c39d0de43f),
        ("moving/shortcut-5m/7", 0x5448772eead6aa56),
        ("moving/first/0", 0x7f36c03bc27ee26c),
        ("moving/first/7", 0x940942e464f49580),
    ];
    let got = plans();
    assert_eq!(got.len(), want.len());
    let mut differ = Vec::new();
    for (name, h) in want {
        let g = got.iter().find(|(n, _)| n == name).map(|(_, h)| *h);
        if g != Some(*h) {
            differ.push(format!("(\"{name}\", {:#018x}),", g.unwrap_or(0)));
        }
    }
    assert!(differ.is_empty(), "fingerprints differ:\n{}", differ.join("\n"));
}
