//! Navigation among moving obstacles: every planner x follower x
//! prediction over seeded DynaBARN-style worlds (20 per difficulty by
//! default) and over any scenario files given on the command line.
//!
//! `cargo run --release --example dynamic_worlds -- [--quick] [--worlds N]
//! [--seed S] [--out DIR] [--planners ID,ID] [--followers ID,ID]
//! [--predictions ID,ID] [--replan-improvement S|none] [--write-worlds DIR]
//! [--html] [--mcap] [FILE.json ...]`
//!
//! Writes `results.json` (the declared set-up and every run) and
//! `REPORT.md` (the best pair per prediction against the targets, then a
//! table per difficulty) to the output directory (default
//! `target/dynamic_worlds`). `--quick` (CI): two worlds per difficulty.
//! `--html` and `--mcap` write every run's animated HTML page and MCAP
//! recording (Foxglove's schemas) to `OUT/runs/`.
//! `--write-worlds DIR` also writes every generated world as a scenario
//! file (the format of `ddmr::scenarios`), to rerun or edit. With files and
//! `--worlds 0`, only the files run. Planner ids are the registry's
//! (`ddmr::planners::planners()`; default: those that plan in space-time),
//! follower ids `ddmr::navigation::FOLLOWERS`, prediction ids
//! `ddmr_experiments::dynamic::PREDICTIONS`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use ddmr::rng::{ChaCha8Rng, SeedableRng};
use ddmr::scenarios::DynaBarn;
use ddmr_experiments::dynamic::{
    DynamicResults, DynamicSetup, Recordings, report, run_dynamic_recorded, world_seed, worlds,
};
use ddmr_experiments::progress::Progress;
use ddmr_experiments::tracking::RunObserver;

struct Options {
    setup: DynamicSetup,
    out: PathBuf,
    write_worlds: Option<PathBuf>,
    html: bool,
    mcap: bool,
}

fn split(value: &std::ffi::OsStr) -> Vec<String> {
    value
        .to_string_lossy()
        .split(',')
        .filter(|s| !s.is_empty())
        .map(str::to_owned)
        .collect()
}

fn parse() -> Result<Options, String> {
    use lexopt::Arg::{Long, Short, Value};
    let mut parser = lexopt::Parser::from_env();
    let mut quick = false;
    let mut worlds_n = None;
    let mut seed = None;
    let mut out = PathBuf::from("target/dynamic_worlds");
    let mut planners = None;
    let mut followers = None;
    let mut predictions = None;
    let mut files = Vec::new();
    let mut write_worlds = None;
    let mut replan_improvement = None;
    let (mut html, mut mcap) = (false, false);
    let err = |e: lexopt::Error| e.to_string();
    while let Some(arg) = parser.next().map_err(err)? {
        match arg {
            Long("quick") => quick = true,
            Long("html") => html = true,
            Long("mcap") => mcap = true,
            Long("worlds") => {
                let v = parser.value().map_err(err)?.to_string_lossy().into_owned();
                worlds_n = Some(
                    v.parse::<usize>()
                        .map_err(|_| format!("--worlds takes a whole number, got `{v}`"))?,
                );
            }
            Long("seed") => {
                let v = parser.value().map_err(err)?.to_string_lossy().into_owned();
                seed = Some(
                    v.parse::<u64>()
                        .map_err(|_| format!("--seed takes a whole number, got `{v}`"))?,
                );
            }
            Long("out") => out = PathBuf::from(parser.value().map_err(err)?),
            Long("planners") => planners = Some(split(&parser.value().map_err(err)?)),
            Long("followers") => followers = Some(split(&parser.value().map_err(err)?)),
            Long("predictions") => predictions = Some(split(&parser.value().map_err(err)?)),
            Long("replan-improvement") => {
                let v = parser.value().map_err(err)?.to_string_lossy().into_owned();
                replan_improvement = Some(if v == "none" {
                    None
                } else {
                    Some(
                        v.parse::<f64>()
                            .map_err(|_| format!("--replan-improvement takes seconds or `none`, got `{v}`"))?,
                    )
                });
            }
            Long("write-worlds") => write_worlds = Some(PathBuf::from(parser.value().map_err(err)?)),
            Value(v) => files.push(PathBuf::from(v)),
            Long("help") | Short('h') => {
                return Err("usage: dynamic_worlds [--quick] [--worlds N] [--seed S] [--out DIR] [--planners ID,ID] [--followers ID,ID] [--predictions ID,ID] [--replan-improvement S|none] [--write-worlds DIR] [--html] [--mcap] [FILE.json ...]".into());
            }
            other => return Err(other.unexpected().to_string()),
        }
    }
    let mut setup = if quick {
        DynamicSetup::quick()
    } else {
        DynamicSetup::full()
    };
    if let Some(n) = worlds_n {
        setup.worlds_per_difficulty = n;
    }
    if let Some(s) = seed {
        setup.seed = s;
    }
    if let Some(p) = planners {
        setup.planners = p;
    }
    if let Some(f) = followers {
        setup.followers = f;
    }
    if let Some(p) = predictions {
        setup.predictions = p;
    }
    if let Some(r) = replan_improvement {
        setup.replan_improvement = r;
    }
    setup.files = files;
    Ok(Options {
        setup,
        out,
        write_worlds,
        html,
        mcap,
    })
}

struct Observe(Progress);

impl RunObserver for Observe {
    fn finished(&self, done: usize, total: usize) {
        self.0.observe(done, total);
    }
}

fn write(path: &std::path::Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("dynamic_worlds: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let o = parse()?;
    let clock = Instant::now();
    let worlds = worlds(&o.setup).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&o.out).map_err(|e| format!("cannot create {}: {e}", o.out.display()))?;
    if let Some(dir) = &o.write_worlds {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        for d in ddmr::scenarios::Difficulty::ALL {
            for i in 0..o.setup.worlds_per_difficulty {
                let mut rng = ChaCha8Rng::seed_from_u64(world_seed(o.setup.seed, d, i));
                let file = DynaBarn::new().generate(d, &mut rng).map_err(|e| e.to_string())?;
                let json = file.to_json().map_err(|e| e.to_string())?;
                write(&dir.join(format!("{}-{i:02}.json", d.name())), &json)?;
            }
        }
    }
    let progress = Observe(Progress::new("dynamic worlds", "runs"));
    let recordings = Recordings {
        dir: o.out.join("runs"),
        html: o.html,
        mcap: o.mcap,
    };
    let runs = run_dynamic_recorded(&o.setup, &worlds, &progress, Some(&recordings)).map_err(|e| e.to_string())?;
    progress.0.finish(runs.len());
    let results = DynamicResults { setup: o.setup, runs };
    let json = serde_json::to_string(&results).map_err(|e| e.to_string())?;
    write(&o.out.join("results.json"), &json)?;
    let md = report::markdown(&results);
    write(&o.out.join("REPORT.md"), &md)?;
    let head = md.split("\n## easy").next().unwrap_or(&md);
    println!("{head}");
    println!(
        "wrote REPORT.md and results.json ({} runs over {} worlds) to {} in {:.1} s",
        results.runs.len(),
        worlds.len(),
        o.out.display(),
        clock.elapsed().as_secs_f64()
    );
    Ok(())
}
