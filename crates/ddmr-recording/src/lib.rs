//! Recordings of a navigation run, to watch instead of read: an MCAP file
//! that Foxglove opens, and one self-contained animated HTML page.
//!
//! A [`Recording`] joins a [`NavigationRecord`](ddmr_navigation::NavigationRecord)
//! with the [`World`](ddmr_occupancy_grid::World) it ran in (and
//! optionally its goal and the navigator's prediction); frames are taken
//! at a fixed rate (20 Hz by default) in the run's own clock.
//!
//! - [`Recording::write_mcap`]: MCAP with Foxglove's well-known schemas in
//!   JSON encoding ([`CHANNELS`]): `foxglove.Grid` for the map and the
//!   cost layer, `foxglove.SceneUpdate` for the obstacles, their predicted
//!   positions and the footprint, `foxglove.PosesInFrame` for the plans
//!   and the trajectory, `foxglove.FrameTransform` for the robot's frame
//!   (`map` -> `base_link`), and JSON channels of the scalars (speeds,
//!   clearance, braking) and events (replans with their reasons, safety
//!   stops, the outcome); the planner trees on request. Messages are
//!   stamped with the simulated time in nanoseconds; chunks are LZ4
//!   compressed. Positions, lengths and the footprint's outline are written
//!   to 0.1 mm ([`LENGTH_STEPS`]) and orientations' quaternion components
//!   to 1e-6 ([`QUATERNION_STEPS`]): short decimals compress, 17-digit
//!   ones do not, and this halves a file (a DynaBARN hard world with 24
//!   discs, 100 s at 20 Hz: 3.7 MB). The scalars are written as recorded.
//! - [`Recording::write_html`]: one page with no server and no network
//!   (inline script, canvas): play/pause, speed, a time slider, the map and
//!   cost layer, the obstacles at the slider's time and where the plan in
//!   force predicted them, the footprint, the plan in force, the trajectory
//!   so far, the goal, and replans and safety stops on a timeline.
//!
//! Both writers write a temporary file beside the destination and rename it
//! into place when it is complete, so a failure (an unwritable path) leaves
//! nothing that looks finished; a record without samples is a
//! [`RecordingError::NoSamples`].
//!
//! ```
//! use ddmr::kinematics::{DiffDrive, Pose2};
//! use ddmr::navigation::Navigator;
//! use ddmr::occupancy_grid::{Goal, OccupancyGrid, Point, StraightLine, World};
//! use ddmr::recording::Recording;
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let world = World::new(OccupancyGrid::new(100, 50, 0.1, Point::origin())?, 0.2)?;
//! let goal = Goal::fixed(Point::new(8.0, 2.5), 0.3)?;
//! let mut nav = Navigator::new(world.clone(), DiffDrive::default(), StraightLine::new(0.05)?)?;
//! let record = nav.run(Pose2::new(1.0, 2.5, 0.0), &goal)?;
//! let recording = Recording::new(&world, &record)?.with_goal(&goal);
//! let mcap = recording.mcap_bytes()?;
//! assert_eq!(&mcap[..8], b"\x89MCAP0\r\n");
//! let page = recording.html()?;
//! assert!(page.starts_with("<!DOCTYPE html>") && !page.contains("http://") && !page.contains("https://"));
//! # Ok(()) }
//! ```

/// The README's example, compiled and run as a doc test.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

mod error;
mod foxglove;
mod html;
mod mcap_file;
mod recording;

pub use error::RecordingError;
pub use foxglove::{LENGTH_STEPS, QUATERNION_STEPS};
pub use html::{CANVAS_PX, MAX_DRAWN_CELLS};
pub use mcap_file::{CHANNELS, MAX_TRAJECTORY_POSES, TREE_TOPIC};
pub use recording::{DEFAULT_RATE_HZ, MAX_FRAMES, MAX_OBSTACLE_FRAMES, MAX_TREE_EDGES, Recording};
