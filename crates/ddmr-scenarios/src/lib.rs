//! Dynamic-world scenarios for a differential-drive robot: a JSON world
//! format and a seeded generator of DynaBARN-style worlds.
//!
//! - [`ScenarioFile`]: the file as written (plain data, serde), and
//!   [`Scenario`]: the validated world, start pose, goal and time limit it
//!   builds ([`Scenario::load`], [`Scenario::from_json`]);
//! - [`DynaBarn`] with [`Difficulty`]: worlds after DynaBARN's published
//!   recipe (Nair, Xiao et al., 2022): a 20 x 20 m arena walled on three
//!   sides, 5 to 24 discs of radius 0.5 m on closed Catmull-Rom tracks at
//!   0.5 to 1.9 m/s, start (11, 0, pi), goal (-9, 0) within 1 m, 100 s.
//!
//! ## The scenario format
//!
//! One JSON object; unknown fields are errors, nothing is dropped.
//!
//! | field | type | meaning |
//! |---|---|---|
//! | `name` | string, optional | a name for reports |
//! | `arena` | `{origin: [x, y], size: [w, h], resolution}` | an empty map, metres; or: |
//! | `map` | path | a ROS `map_server` YAML file, relative to the scenario file |
//! | `walls` | `[{min: [x, y], max: [x, y]}]`, optional | filled rectangles |
//! | `robot_radius` | number | metres |
//! | `start` | `[x, y, theta]` | metres, radians |
//! | `goal` | `{at: [x, y]}` or `{motion}` or `{track}`, plus `tolerance` | a fixed or moving goal |
//! | `time_limit` | number | seconds, at most 86,400 |
//! | `obstacles` | list, optional | each `{shape, motion}` or `{shape, track}`, optional `angle` (radians) |
//!
//! A `shape` is `{"Disc": {"radius": r}}`, `{"Rectangle": {"width": w,
//! "height": h}}` or `{"Polygon": {"vertices": [[x, y], ...]}}` (convex,
//! about the reference point). A `motion` is a straight line
//! `{start: [x, y], target: [x, y], speed, policy}` with policy
//! `"StopAtTarget"` (default), `"PingPong"` or `"Loop"`. A `track` is
//! `{keyframes: [[t, x, y], ...], interpolation, end, time_offset}`:
//! times strictly increasing, `interpolation` `"linear"` or
//! `"catmull_rom"` (default), `end` `"stop"` (default), `"jump"` or
//! `"closed"` (the last keyframe repeats the first position), `time_offset`
//! seconds (default 0; the track's clock reads `t + time_offset`). Tracks
//! may leave the arena. A bad value is reported with its line and column
//! and the constructor's reason ([`ScenarioError::Json`]).
//!
//! ```
//! use ddmr::scenarios::Scenario;
//! # fn main() -> Result<(), ddmr::scenarios::ScenarioError> {
//! let json = r#"{
//!   "arena": {"origin": [0, 0], "size": [10, 6], "resolution": 0.05},
//!   "walls": [{"min": [4.9, 0], "max": [5.1, 2]}],
//!   "robot_radius": 0.2,
//!   "start": [1, 3, 0],
//!   "goal": {"at": [9, 3], "tolerance": 0.5},
//!   "time_limit": 60,
//!   "obstacles": [{
//!     "shape": {"Disc": {"radius": 0.5}},
//!     "track": {"keyframes": [[0, 5, 5], [4, 5, 1], [8, 5, 5]], "end": "closed"}
//!   }]
//! }"#;
//! let s = Scenario::from_json(json, None)?;
//! assert_eq!(s.world().obstacles().len(), 1);
//! let p = s.world().obstacles()[0].position_at(2.0);
//! assert!((p.x - 5.0).abs() < 1e-12 && p.y > 1.0 && p.y < 5.0);
//! // A keyframe out of order is an error naming it, with the line.
//! let bad = json.replace("[4, 5, 1]", "[-1, 5, 1]");
//! let e = Scenario::from_json(&bad, None).unwrap_err().to_string();
//! assert!(e.contains("keyframe 1") && e.contains("line"), "{e}");
//! # Ok(()) }
//! ```
//!
//! Generated worlds:
//!
//! ```
//! use ddmr::rng::{ChaCha8Rng, SeedableRng};
//! use ddmr::scenarios::{Difficulty, DynaBarn};
//! # fn main() -> Result<(), ddmr::scenarios::ScenarioError> {
//! let mut rng = ChaCha8Rng::seed_from_u64(7);
//! let file = DynaBarn::new().generate(Difficulty::Hard, &mut rng)?;
//! assert!((20..=24).contains(&file.obstacles.len()));
//! let scenario = file.build(None)?;
//! assert_eq!(scenario.time_limit(), 100.0);
//! # Ok(()) }
//! ```
//!
//! ## Related crates
//!
//! Builds [`World`](ddmr_occupancy_grid::World)s, [`Track`](ddmr_occupancy_grid::Track)s and
//! [`Goal`](ddmr_occupancy_grid::Goal)s of [`ddmr_occupancy_grid`]; the
//! navigation crate (`ddmr-navigation`) runs them, and the facade
//! [`ddmr`](https://docs.rs/ddmr) re-exports this crate as `ddmr::scenarios`.

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

mod dynabarn;
mod error;
mod file;

pub use dynabarn::{Difficulty, DynaBarn};
pub use error::ScenarioError;
pub use file::{
    Arena, GoalSpec, MAX_ARENA_CELLS_PER_SIDE, MAX_FILE_BYTES, MAX_TIME_LIMIT, MAX_WALL_CELLS, Scenario, ScenarioFile,
    Wall,
};
