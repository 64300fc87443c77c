//! Every registered planner (grid A*, Theta*, the sampling planners and
//! Hybrid A*, taken from the crates' registries, so planners added later
//! show up here) on real ROS maps from Nav2, over seeded random start/goal
//! pairs. Prints per map and planner how many pairs it solved, whether the
//! paths are collision-free, the median planning time and the median (and
//! worst) path length (plus, for a path that ends within the goal
//! tolerance, the rest of the way to the goal) divided by a lower bound
//! computed here: the exact
//! shortest path through the free cells of the world's inflated grid
//! (`examples/support/shortest_path.rs`, A* over the visibility graph of
//! the blocked region's corners). Writes one SVG per map with every
//! planner's paths over the map and its costmap (Nav2's inflation with the
//! defaults of `nav2_bringup`'s `nav2_params.yaml`: inflation radius
//! 0.55 m, cost scaling factor 3.0), and the tables as Markdown.
//!
//! Maps: `depot` and `tb3_sandbox`, copied into `examples/python/maps/`
//! (Apache-2.0, see its README), always; `warehouse` (1006 x 1674 cells)
//! and the planner-benchmark map `100by100_15` (2000 x 2000 cells, 4 MB),
//! too large to copy into the repository, from `../shared/maps/nav2/`
//! beside the workspace when present (or the directory `DDMR_NAV2_MAPS`
//! names).
//!
//! `cargo run --release --example real_maps -- [--out DIR] [--pairs N] [--seed S] [--quick]`
//!
//! `--quick` (for CI): the depot map only, two pairs. Defaults: five pairs,
//! seed 1, output in `target/examples-out/real_maps`.

#[path = "support/map_svg.rs"]
mod map_svg;
#[path = "support/shortest_path.rs"]
mod shortest_path;

use std::fmt::Write as _;
use std::path::{Path as FsPath, PathBuf};
use std::time::Duration;

use ddmr::occupancy_grid::{
    Costmap, InflationConfig, OccupancyGrid, Path, PlanRequest, PlannerEntry, PlannerSettings, Point, Pose2,
    RosMapOptions, World,
};
use ddmr::rng::{ChaCha8Rng, SeedableRng};
use map_svg::{Layer, PALETTE, map_svg};
use shortest_path::Corners;

/// Nav2's `nav2_params.yaml` (nav2_bringup) inflation layer: `inflation_radius: 0.55`,
/// `cost_scaling_factor: 3.0`.
const INFLATION_RADIUS: f64 = 0.55;
const COST_SCALING_FACTOR: f64 = 3.0;
/// Validation distance of the sampling planners, metres (a cell of the 0.05 m maps).
const VALIDATION_DISTANCE: f64 = 0.05;
/// The goal tolerance of every request, metres.
const GOAL_TOLERANCE: f64 = 0.05;
/// The wall-time limit of every plan.
const WALL_TIME: Duration = Duration::from_secs(2);
/// How many random draws a pair may take before the map gives up.
const PAIR_ATTEMPTS: usize = 10_000;

/// A map to plan on.
struct MapSpec {
    name: &'static str,
    yaml: PathBuf,
    robot_radius: f64,
    /// The sampling planners' connection distance, metres.
    connection: f64,
}

/// The command line.
struct Args {
    out: PathBuf,
    pairs: usize,
    seed: u64,
    quick: bool,
}

const USAGE: &str = "usage: real_maps [--out DIR] [--pairs N] [--seed S] [--quick]";

fn parse_args() -> Result<Args, lexopt::Error> {
    use lexopt::prelude::*;
    let mut args = Args {
        out: PathBuf::from("target/examples-out/real_maps"),
        pairs: 5,
        seed: 1,
        quick: false,
    };
    let mut pairs = None;
    let mut parser = lexopt::Parser::from_env();
    while let Some(arg) = parser.next()? {
        match arg {
            Long("out") => args.out = parser.value()?.into(),
            Long("pairs") => pairs = Some(parser.value()?.parse()?),
            Long("seed") => args.seed = parser.value()?.parse()?,
            Long("quick") => args.quick = true,
            Long("help") | Short('h') => {
                println!("{USAGE}");
                std::process::exit(0);
            }
            _ => return Err(arg.unexpected()),
        }
    }
    args.pairs = pairs.unwrap_or(if args.quick { 2 } else { 5 }).clamp(1, 100);
    Ok(args)
}

fn maps(quick: bool) -> Vec<MapSpec> {
    let here = FsPath::new(env!("CARGO_MANIFEST_DIR"));
    let copied = here.join("examples/python/maps");
    let shared = std::env::var_os("DDMR_NAV2_MAPS").map_or_else(|| here.join("../shared/maps/nav2"), PathBuf::from);
    let spec = |name, dir: &FsPath, robot_radius, connection| MapSpec {
        name,
        yaml: dir.join(format!("{name}.yaml")),
        robot_radius,
        connection,
    };
    let mut out = vec![spec("depot", &copied, 0.3, 1.0)];
    if quick {
        return out;
    }
    out.push(spec("tb3_sandbox", &copied, 0.15, 0.5));
    for m in [
        spec("warehouse", &shared, 0.3, 1.0),
        spec("100by100_15", &shared, 0.3, 2.0),
    ] {
        if m.yaml.exists() {
            out.push(m);
        } else {
            println!("{}: {} not found, skipped", m.name, m.yaml.display());
        }
    }
    out
}

/// Every registered planner, in registry order.
fn registry() -> Vec<&'static PlannerEntry> {
    ddmr::planners::planners().collect()
}

/// 4-connected components of the free cells of `grid` (`u32::MAX` for
/// blocked cells), so that pairs are drawn in one component.
fn components(grid: &OccupancyGrid) -> Vec<u32> {
    let (w, h) = (grid.width(), grid.height());
    let mut label = vec![u32::MAX; w * h];
    let mut next = 0u32;
    let mut stack = Vec::new();
    for seed in 0..w * h {
        if label[seed] != u32::MAX || grid.is_occupied_cell(seed % w, seed / w) {
            continue;
        }
        label[seed] = next;
        stack.push(seed);
        while let Some(i) = stack.pop() {
            let (x, y) = (i % w, i / w);
            let nbrs = [
                (x > 0).then(|| i - 1),
                (x + 1 < w).then(|| i + 1),
                (y > 0).then(|| i - w),
                (y + 1 < h).then(|| i + w),
            ];
            for j in nbrs.into_iter().flatten() {
                if label[j] == u32::MAX && !grid.is_occupied_cell(j % w, j / w) {
                    label[j] = next;
                    stack.push(j);
                }
            }
        }
        next += 1;
    }
    label
}

/// `n` start/goal pairs drawn free with [`World::sample_free`], in one
/// connected component and at least a third of the free space's diagonal apart.
fn draw_pairs(world: &World, n: usize, rng: &mut ChaCha8Rng) -> Vec<(Point, Point)> {
    let grid = world.inflated_grid();
    let label = components(grid);
    let component = |p: Point| grid.world_to_cell(p).map(|(x, y)| label[y * grid.width() + x]);
    // A third of the diagonal of the free cells' bounding box (a map may be
    // mostly unknown around a small arena).
    let (mut lo, mut hi) = ((usize::MAX, usize::MAX), (0, 0));
    for (i, _) in label.iter().enumerate().filter(|(_, l)| **l != u32::MAX) {
        let (x, y) = (i % grid.width(), i / grid.width());
        (lo, hi) = ((lo.0.min(x), lo.1.min(y)), (hi.0.max(x), hi.1.max(y)));
    }
    let cells = libm::hypot(hi.0.saturating_sub(lo.0) as f64, hi.1.saturating_sub(lo.1) as f64);
    let min_sep = cells * grid.resolution() / 3.0;
    let mut pairs = Vec::with_capacity(n);
    for _ in 0..PAIR_ATTEMPTS {
        if pairs.len() == n {
            break;
        }
        let (Some(a), Some(b)) = (world.sample_free(rng, 0.0), world.sample_free(rng, 0.0)) else {
            break;
        };
        if (b - a).norm() >= min_sep && component(a).is_some() && component(a) == component(b) {
            pairs.push((a, b));
        }
    }
    pairs
}

/// One planner's results on one map.
struct Row {
    label: &'static str,
    solved: usize,
    collisions: usize,
    times_ms: Vec<f64>,
    ratios: Vec<f64>,
    paths: Vec<Path>,
}

fn median(v: &[f64]) -> Option<f64> {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    (n > 0).then(|| {
        if n % 2 == 1 {
            s[n / 2]
        } else {
            0.5 * (s[n / 2 - 1] + s[n / 2])
        }
    })
}

fn fmt(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "-".into(), |v| format!("{v:.digits$}"))
}

/// Plans every pair with every planner on `spec`'s map; returns the table
/// (Markdown) and writes the SVG.
fn run_map(spec: &MapSpec, args: &Args) -> Result<String, Box<dyn std::error::Error>> {
    let grid = OccupancyGrid::load_ros_map(&spec.yaml, RosMapOptions::default())?;
    let world = World::new(grid, spec.robot_radius)?;
    let g = world.grid();
    println!(
        "\n## {}: {} x {} cells at {} m, robot radius {} m",
        spec.name,
        g.width(),
        g.height(),
        g.resolution(),
        spec.robot_radius
    );
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let pairs = draw_pairs(&world, args.pairs, &mut rng);
    if pairs.is_empty() {
        return Err(format!("{}: no free start/goal pair found", spec.name).into());
    }
    let settings = PlannerSettings::default()
        .with_validation_distance(VALIDATION_DISTANCE)?
        .with_max_connection_distance(spec.connection)?;
    let entries = registry();
    let mut rows: Vec<Row> = entries
        .iter()
        .map(|e| Row {
            label: e.label,
            solved: 0,
            collisions: 0,
            times_ms: Vec::new(),
            ratios: Vec::new(),
            paths: Vec::new(),
        })
        .collect();
    let corners = Corners::new(&world);
    println!("lower bound: {} corners of the blocked region", corners.len());
    for (i, &(a, b)) in pairs.iter().enumerate() {
        let request = PlanRequest::new(&world, Pose2::new(a.x, a.y, 0.0), Pose2::new(b.x, b.y, 0.0))
            .with_goal_tolerance(GOAL_TOLERANCE)
            .with_goal_heading_tolerance(None)
            .with_max_wall_time(WALL_TIME);
        let mut lengths = vec![None; entries.len()];
        for (k, entry) in entries.iter().enumerate() {
            let seed = args.seed.wrapping_mul(1000).wrapping_add(i as u64);
            let mut planner = (entry.build)(&settings, seed)?;
            let plan = match planner.plan(&request) {
                Ok(plan) => plan,
                Err(e) => {
                    println!("  {} on pair {i}: {e}", entry.label);
                    continue;
                }
            };
            let row = &mut rows[k];
            row.solved += 1;
            row.times_ms.push(plan.stats.wall_time.as_secs_f64() * 1e3);
            if !world.path_is_free(&plan.path, VALIDATION_DISTANCE) {
                row.collisions += 1;
            }
            // To the goal itself: a path may end within the goal tolerance of it.
            lengths[k] = Some(plan.path.length() + (plan.path.last().position() - b).norm());
            row.paths.push(plan.path);
        }
        // The shortest path is no longer than any path found (to the goal);
        // the longest plus a margin keeps clear of rounding.
        let upper = lengths.iter().flatten().copied().fold(f64::NEG_INFINITY, f64::max);
        let bound = upper
            .is_finite()
            .then(|| corners.shortest(a, b, upper + 0.01))
            .flatten();
        println!(
            "pair {i}: ({:.2}, {:.2}) -> ({:.2}, {:.2}), straight {:.2} m, lower bound {} m",
            a.x,
            a.y,
            b.x,
            b.y,
            (b - a).norm(),
            fmt(bound, 2)
        );
        if let Some(bound) = bound.filter(|&l| l > 0.0) {
            for (row, len) in rows.iter_mut().zip(&lengths) {
                if let Some(len) = len {
                    row.ratios.push(len / bound);
                }
            }
        }
    }

    let mut table = String::new();
    let _ = writeln!(
        table,
        "\n{} ({} x {} cells at {} m, robot radius {} m, {} pairs, seed {}):\n",
        spec.name,
        g.width(),
        g.height(),
        g.resolution(),
        spec.robot_radius,
        pairs.len(),
        args.seed
    );
    let _ = writeln!(
        table,
        "| planner | solved | collisions | median time (ms) | median length / lower bound | worst |"
    );
    let _ = writeln!(table, "|---|---|---|---|---|---|");
    for row in &rows {
        let worst = row.ratios.iter().copied().reduce(f64::max);
        let _ = writeln!(
            table,
            "| {} | {}/{} | {} | {} | {} | {} |",
            row.label,
            row.solved,
            pairs.len(),
            row.collisions,
            fmt(median(&row.times_ms), 2),
            fmt(median(&row.ratios), 3),
            fmt(worst, 3)
        );
    }
    print!("{table}");

    let inflation = InflationConfig::new(spec.robot_radius, INFLATION_RADIUS, COST_SCALING_FACTOR)?;
    let costs = Costmap::from_distance_field(world.distance_field(), &inflation);
    let layers: Vec<Layer<'_>> = rows
        .into_iter()
        .zip(PALETTE.iter().cycle())
        .map(|(row, colour)| Layer {
            label: row.label,
            colour,
            paths: row.paths,
        })
        .collect();
    let svg = args.out.join(format!("{}.svg", spec.name));
    std::fs::write(&svg, map_svg(world.grid(), &costs, &pairs, &layers))?;
    println!("wrote {}", svg.display());
    Ok(table)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}\n{USAGE}");
            std::process::exit(2);
        }
    };
    std::fs::create_dir_all(&args.out)?;
    let started = std::time::Instant::now();
    let mut report = String::from("# Real maps (examples/real_maps)\n");
    for spec in maps(args.quick) {
        report.push_str(&run_map(&spec, &args)?);
    }
    let md = args.out.join("real_maps.md");
    std::fs::write(&md, &report)?;
    println!("\nwrote {} in {:.1} s", md.display(), started.elapsed().as_secs_f64());
    Ok(())
}
