//! The trajectory-tracking experiments of paper section V.D (Tables III to
//! VIII, Figs. 11 to 29): six optimizers tune the paper's two PIDs (six
//! gains) and, beyond the paper, Kanayama's controller (three gains), on the
//! step, circle and infinity references, over many seeds.

mod metrics;
pub mod paper;
mod run;
mod setup;

pub use metrics::{RunMetrics, applied_twist, metrics_of, trace_of};
pub(crate) use run::tracking_jobs;
pub use run::{RunObserver, TrackingRun, run_tracking, run_tracking_shard};
pub use setup::{ControllerKind, TrackingSetup, Trajectory};
