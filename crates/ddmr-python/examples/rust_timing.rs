//! The Rust side of `benches/overhead.py`: the same plans and optimizer
//! runs, timed from Rust, so the Python figures can be read as overhead on
//! top of these. Run with `cargo run --release -p ddmr-python --example rust_timing`.

use std::time::Instant;

use ddmr_kinematics::Pose2;
use ddmr_metaheuristics::{Budget, Optimizer, Pso, TestFunction, WithDim};
use ddmr_occupancy_grid::{OccupancyGrid, PlanRequest, PlannerSettings, Point, World, find_planner};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let world = World::new(OccupancyGrid::new(50, 50, 0.1, Point::origin())?, 0.1)?;
    let request = PlanRequest::new(&world, Pose2::new(0.5, 0.5, 0.0), Pose2::new(4.5, 4.5, 0.0));
    let registries = [
        ddmr_sampling_planners::PLANNERS,
        &[ddmr_occupancy_grid::STRAIGHT_LINE][..],
    ];
    for id in ["StraightLine", "BiRrt"] {
        let entry = find_planner(&registries, id).ok_or("registered")?;
        let mut planner = (entry.build)(&PlannerSettings::default(), 1)?;
        let n = 20_000;
        let mut best = f64::INFINITY;
        for _ in 0..7 {
            let t = Instant::now();
            for _ in 0..n {
                std::hint::black_box(planner.plan(&request)?);
            }
            best = best.min(t.elapsed().as_secs_f64() / f64::from(n));
        }
        println!(
            "plan {id:>12}: {:7.2} us per call from Rust (best of 7 x {n})",
            best * 1e6
        );
    }
    let f = TestFunction::Sphere;
    let objective = WithDim::new(6, |x: &[f64]| f.evaluate(x));
    let bounds = f.bounds(6)?;
    let budget = Budget::new(30, 100)?;
    let mut best = f64::INFINITY;
    let mut evaluations = 0;
    for _ in 0..20 {
        let t = Instant::now();
        let r = Pso::default().minimize(&objective, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(1))?;
        best = best.min(t.elapsed().as_secs_f64());
        evaluations = r.evaluations;
    }
    println!(
        "PSO 30 x 100 on the sphere in 6-D: {:.3} ms for {evaluations} evaluations from Rust",
        best * 1e3
    );
    Ok(())
}
