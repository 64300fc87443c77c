//! Plans on a real ROS `map_server` map: loads the TurtleBot3 world shipped
//! in the repository (`crates/ddmr-occupancy-grid/tests/data/turtlebot3_world`),
//! inflates it for a 0.1 m robot, snaps a start and a goal onto free space
//! with `World::nearest_free`, and plans between them with Hybrid A* and with
//! a seeded BiRRT. Each path is written as CSV by `Path::to_csv` (`t,x,y,theta,direction`) and
//! both are drawn over the map in one small hand-written SVG.
//!
//! Run with `cargo run --release --example plan_on_ros_map [-- OUT_DIR]`;
//! the files go to `OUT_DIR` (default `target/examples-out`).

use std::fmt::Write as _;
use std::path::{Path as FsPath, PathBuf};

use ddmr::hybrid_astar::{HybridAStar, HybridAStarConfig};
use ddmr::occupancy_grid::{OccupancyGrid, Path, PlanRequest, Point, Pose2, RosMapOptions, World};
use ddmr::prelude::*;
use ddmr::sampling_planners::{BiRrt, BiRrtConfig};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out_dir = std::env::args_os()
        .nth(1)
        .map_or_else(|| PathBuf::from("target/examples-out"), PathBuf::from);
    std::fs::create_dir_all(&out_dir)?;

    let yaml =
        FsPath::new(env!("CARGO_MANIFEST_DIR")).join("crates/ddmr-occupancy-grid/tests/data/turtlebot3_world/map.yaml");
    // Unknown cells count as occupied (the default), so plans stay inside the mapped arena.
    let grid = OccupancyGrid::load_ros_map(&yaml, RosMapOptions::default())?;
    println!(
        "map: {} x {} cells at {} m, {} occupied (incl. unknown)",
        grid.width(),
        grid.height(),
        grid.resolution(),
        grid.count_occupied()
    );
    let world = World::new(grid, 0.1)?;

    // The TurtleBot3 world's spawn point and a point across the arena,
    // pulled onto free space for the 0.1 m robot.
    let start = world.nearest_free(Point::new(-2.0, -0.5)).ok_or("no free start")?;
    let goal = world.nearest_free(Point::new(1.8, 0.6)).ok_or("no free goal")?;
    println!(
        "start ({:.2}, {:.2}), goal ({:.2}, {:.2})",
        start.x, start.y, goal.x, goal.y
    );
    let request = PlanRequest::new(
        &world,
        Pose2::new(start.x, start.y, 0.0),
        Pose2::new(goal.x, goal.y, 0.0),
    )
    .with_goal_tolerance(0.1)
    .with_goal_heading_tolerance(None)
    .with_nominal_speed(0.2);

    // A small arena: a tight turning radius, as a TurtleBot can turn on the spot.
    let mut hybrid = HybridAStar::new(HybridAStarConfig::default().with_turning_radius(0.3)?);
    let config = BiRrtConfig::default()
        .with_max_connection_distance(0.5)?
        .with_validation_distance(0.02)?
        .with_shortcut(true);
    let mut birrt = BiRrt::with_seed(config, 42);

    let mut paths = Vec::new();
    for (name, planner) in [("hybrid_astar", &mut hybrid as &mut dyn Planner), ("birrt", &mut birrt)] {
        let plan = planner.plan(&request)?;
        // The planners only return free paths; a user check costs little.
        if !world.path_is_free(&plan.path, 0.01) {
            return Err(format!("{name}: the path collides").into());
        }
        println!(
            "{name:>12}: length {:.2} m (raw {:.2} m), {} poses, {} cusps, centre-to-wall distance >= {:.2} m, planned in {:.2} ms",
            plan.path.length(),
            plan.raw_length,
            plan.path.len(),
            plan.path.cusps(),
            world.path_clearance(&plan.path.resample(0.02)?),
            plan.stats.wall_time.as_secs_f64() * 1e3
        );
        let csv = out_dir.join(format!("{name}.csv"));
        std::fs::write(&csv, plan.path.to_csv())?;
        println!("{:>12}  wrote {}", "", csv.display());
        paths.push(plan.path);
    }

    let svg = out_dir.join("plan_on_ros_map.svg");
    std::fs::write(&svg, map_svg(&world, &paths, start, goal))?;
    println!("wrote {}", svg.display());
    Ok(())
}

/// An SVG of the map's occupied cells inside the bounding box of its free
/// space (one rect per run of occupied cells in a row) and the paths as polylines.
fn map_svg(world: &World, paths: &[Path], start: Point, goal: Point) -> String {
    let grid = world.grid();
    let (w, h) = (grid.width(), grid.height());
    // The mapped arena is a small part of the 19.2 m x 19.2 m image: crop to the free cells plus a margin.
    let (mut c0, mut c1, mut r0, mut r1) = (w, 0, h, 0);
    for r in 0..h {
        for c in 0..w {
            if !grid.is_occupied_cell(c, r) {
                (c0, c1, r0, r1) = (c0.min(c), c1.max(c), r0.min(r), r1.max(r));
            }
        }
    }
    let margin = 4;
    let (c0, r0) = (c0.saturating_sub(margin), r0.saturating_sub(margin));
    let (c1, r1) = ((c1 + margin).min(w - 1), (r1 + margin).min(h - 1));
    let res = grid.resolution();
    let origin = grid.origin();
    // Pixels per cell; SVG y grows downwards, grid rows upwards.
    let px = 4.0;
    let width = (c1 - c0 + 1) as f64 * px;
    let height = (r1 - r0 + 1) as f64 * px;
    let to_svg = |p: Point| {
        let x = ((p.x - origin.x) / res - c0 as f64) * px;
        let y = height - ((p.y - origin.y) / res - r0 as f64) * px;
        (x, y)
    };

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}">"#
    );
    let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#fff"/>"##);
    let _ = writeln!(s, r##"<g fill="#444">"##);
    for r in r0..=r1 {
        let mut c = c0;
        while c <= c1 {
            if grid.is_occupied_cell(c, r) {
                let run_start = c;
                while c <= c1 && grid.is_occupied_cell(c, r) {
                    c += 1;
                }
                let _ = writeln!(
                    s,
                    r#"<rect x="{}" y="{}" width="{}" height="{px}"/>"#,
                    (run_start - c0) as f64 * px,
                    height - (r + 1 - r0) as f64 * px,
                    (c - run_start) as f64 * px
                );
            } else {
                c += 1;
            }
        }
    }
    s.push_str("</g>\n");
    for (path, colour) in paths.iter().zip(["#d62728", "#1f77b4"]) {
        let points: Vec<String> = path
            .points()
            .iter()
            .map(|&p| {
                let (x, y) = to_svg(p);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline fill="none" stroke="{colour}" stroke-width="2" points="{}"/>"#,
            points.join(" ")
        );
    }
    for (p, colour) in [(start, "#2ca02c"), (goal, "#ff7f0e")] {
        let (x, y) = to_svg(p);
        let _ = writeln!(s, r#"<circle cx="{x:.1}" cy="{y:.1}" r="5" fill="{colour}"/>"#);
    }
    let _ = writeln!(
        s,
        r##"<text x="6" y="16" font-family="sans-serif" font-size="13"><tspan fill="#d62728">Hybrid A*</tspan> <tspan fill="#1f77b4">BiRRT</tspan></text>"##
    );
    s.push_str("</svg>\n");
    s
}
