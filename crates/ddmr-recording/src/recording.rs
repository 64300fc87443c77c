//! [`Recording`]: a navigation run with its world, ready to be written.

use std::borrow::Cow;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use ddmr_navigation::{NavigationRecord, Prediction, predicted_obstacles};
use ddmr_occupancy_grid::{Goal, MovingObstacle, Point, World};

use crate::RecordingError;

/// The default frame rate of the recordings, frames per second.
pub const DEFAULT_RATE_HZ: f64 = 20.0;

/// Most frames a recording holds (a 10 000 s run at 20 Hz).
pub const MAX_FRAMES: usize = 200_000;

/// Most planner-tree edges a recording holds over all plans.
pub const MAX_TREE_EDGES: usize = 2_000_000;

/// Most obstacle frames a recording holds: each frame draws every moving
/// obstacle (and where the plan in force predicted it), and each plan
/// keeps its own prediction of every obstacle, so `(frames + plans) x
/// obstacles` is capped (a 10 000 s run at 20 Hz with 10 obstacles, or a
/// 100 s one with 1 000).
pub const MAX_OBSTACLE_FRAMES: usize = 2_000_000;

/// Segments of a disc's outline.
pub(crate) const DISC_SEGMENTS: usize = 24;

/// One instant of the recording: its time, the trajectory sample shown
/// then (the last one at or before it) and the plan in force (the last
/// one made at or before it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame {
    pub t: f64,
    pub sample: usize,
    pub plan: Option<usize>,
}

/// A navigation run as the writers see it: the [`NavigationRecord`], the
/// [`World`] it ran in, optionally its [`Goal`], and what the navigator
/// predicted ([`Prediction`], for the predicted obstacle positions).
///
/// Frames are taken at a fixed rate ([`Recording::with_rate`], default
/// [`DEFAULT_RATE_HZ`]) from the first trajectory sample to the last one
/// (which is always a frame); each shows the last trajectory sample at or
/// before its time, the plan in force then, the obstacles where their
/// motions put them, and where the prediction made with the plan in force
/// puts them ([`Prediction::Observed`] is shown as
/// [`Prediction::ConstantVelocity`] from the true state, the noiseless
/// limit: the run's own estimates are not in the record).
#[derive(Debug, Clone)]
pub struct Recording<'a> {
    pub(crate) world: &'a World,
    pub(crate) record: &'a NavigationRecord,
    pub(crate) goal: Option<&'a Goal>,
    pub(crate) prediction: Prediction,
    pub(crate) rate_hz: f64,
    pub(crate) trees: bool,
    pub(crate) title: String,
}

impl<'a> Recording<'a> {
    /// The recording of `record`, a run in `world`.
    ///
    /// # Errors
    /// [`RecordingError::NoSamples`] for a record without trajectory
    /// samples; [`RecordingError::NotFinite`] for a sample or plan with a
    /// non-finite time or pose; [`RecordingError::NegativeTime`] for a
    /// time before 0; [`RecordingError::Setting`] for sample times that
    /// go backwards.
    pub fn new(world: &'a World, record: &'a NavigationRecord) -> Result<Self, RecordingError> {
        let first = record.trajectory.first().ok_or(RecordingError::NoSamples)?;
        let mut previous = first.t;
        for s in &record.trajectory {
            finite("a sample's time", s.t)?;
            finite("a sample's x", s.pose.x)?;
            finite("a sample's y", s.pose.y)?;
            finite("a sample's heading", s.pose.theta)?;
            if s.t < previous {
                return Err(RecordingError::Setting {
                    name: "a sample's time",
                    value: s.t,
                    expected: "sample times must not decrease",
                });
            }
            previous = s.t;
        }
        if first.t < 0.0 {
            return Err(RecordingError::NegativeTime {
                what: "the first sample's time",
                value: first.t,
            });
        }
        for p in &record.plans {
            finite("a plan's time", p.t)?;
            if p.t < 0.0 {
                return Err(RecordingError::NegativeTime {
                    what: "a plan's time",
                    value: p.t,
                });
            }
        }
        Ok(Self {
            world,
            record,
            goal: None,
            prediction: Prediction::Exact,
            rate_hz: DEFAULT_RATE_HZ,
            trees: false,
            title: format!("{} with {}", record.planner, record.follower),
        })
    }

    /// With the goal drawn (where its motion puts it at each frame).
    #[must_use]
    pub fn with_goal(mut self, goal: &'a Goal) -> Self {
        self.goal = Some(goal);
        self
    }

    /// With the prediction the navigator ran with (default
    /// [`Prediction::Exact`]: the predicted positions are the true ones).
    #[must_use]
    pub fn with_prediction(mut self, prediction: Prediction) -> Self {
        self.prediction = prediction;
        self
    }

    /// With the planner's search trees (each plan's
    /// `PlanStats::tree_edges`; off by default: they can be large).
    #[must_use]
    pub fn with_trees(mut self, trees: bool) -> Self {
        self.trees = trees;
        self
    }

    /// With a title (default: planner and follower names).
    #[must_use]
    pub fn with_title(mut self, title: impl Into<String>) -> Self {
        self.title = title.into();
        self
    }

    /// With frames taken `rate_hz` times per simulated second.
    ///
    /// # Errors
    /// [`RecordingError::Setting`] unless `0 < rate_hz <= 1000`.
    pub fn with_rate(mut self, rate_hz: f64) -> Result<Self, RecordingError> {
        if !(rate_hz > 0.0 && rate_hz <= 1000.0) {
            return Err(RecordingError::Setting {
                name: "rate_hz",
                value: rate_hz,
                expected: "frames per second in (0, 1000], e.g. 20",
            });
        }
        self.rate_hz = rate_hz;
        Ok(self)
    }

    /// The frame rate, frames per simulated second.
    pub fn rate_hz(&self) -> f64 {
        self.rate_hz
    }

    /// Times of the first and last frame, seconds.
    pub fn time_range(&self) -> (f64, f64) {
        let t = &self.record.trajectory;
        (t[0].t, t[t.len() - 1].t)
    }

    /// The frames, in time order.
    pub(crate) fn frames(&self) -> Result<Vec<Frame>, RecordingError> {
        let (t0, t1) = self.time_range();
        let span = (t1 - t0) * self.rate_hz;
        if span.is_nan() || span >= MAX_FRAMES as f64 {
            return Err(RecordingError::TooLarge {
                what: "frames",
                count: if span.is_finite() { span as usize } else { usize::MAX },
                cap: MAX_FRAMES,
            });
        }
        // A frame every 1/rate s; the last sample's time closes the list.
        let steps = (span + 1e-9).floor() as usize;
        let mut times: Vec<f64> = (0..=steps)
            .map(|k| t0 + k as f64 / self.rate_hz)
            .filter(|&t| t < t1)
            .collect();
        times.push(t1);
        let samples = &self.record.trajectory;
        let plans = &self.record.plans;
        let (mut s, mut p) = (0usize, 0usize);
        let mut frames = Vec::with_capacity(times.len());
        for t in times {
            while s + 1 < samples.len() && samples[s + 1].t <= t + 1e-9 {
                s += 1;
            }
            while p < plans.len() && plans[p].t <= t + 1e-9 {
                p += 1;
            }
            frames.push(Frame {
                t,
                sample: s,
                plan: p.checked_sub(1),
            });
        }
        Ok(frames)
    }

    /// Checks `(frames + plans) x obstacles` against [`MAX_OBSTACLE_FRAMES`]
    /// (checked arithmetic), before anything is drawn.
    pub(crate) fn obstacle_frames(&self, frames: usize) -> Result<usize, RecordingError> {
        let n = frames
            .checked_add(self.record.plans.len())
            .and_then(|f| f.checked_mul(self.world.obstacles().len()))
            .unwrap_or(usize::MAX);
        if n > MAX_OBSTACLE_FRAMES {
            return Err(RecordingError::TooLarge {
                what: "obstacle frames ((frames + plans) x moving obstacles)",
                count: n,
                cap: MAX_OBSTACLE_FRAMES,
            });
        }
        Ok(n)
    }

    /// Per plan, the obstacles as the prediction saw them when it was made.
    pub(crate) fn predictions(&self) -> Vec<Cow<'a, [MovingObstacle]>> {
        self.record
            .plans
            .iter()
            .map(|p| predicted_obstacles(self.world, self.prediction, p.t))
            .collect()
    }

    /// Total planner-tree edges over the plans when trees are recorded.
    pub(crate) fn tree_edges(&self) -> Result<usize, RecordingError> {
        if !self.trees {
            return Ok(0);
        }
        let n = self
            .record
            .plans
            .iter()
            .try_fold(0usize, |n, p| n.checked_add(p.plan.stats.tree_edges.len()))
            .unwrap_or(usize::MAX);
        if n > MAX_TREE_EDGES {
            return Err(RecordingError::TooLarge {
                what: "planner-tree edges",
                count: n,
                cap: MAX_TREE_EDGES,
            });
        }
        Ok(n)
    }
}

/// `o`'s outline at time `t` in the map frame: its shape turned by its
/// orientation, moved to its position, and pushed out radially by its
/// growth (exact for a disc, an approximation of the dilation otherwise).
pub(crate) fn obstacle_outline(o: &MovingObstacle, t: f64) -> Vec<Point> {
    let at = o.position_at(t);
    let grow = o.growth_at(t);
    let grow = if grow.is_finite() { grow } else { 0.0 };
    let (s, c) = libm::sincos(o.orientation());
    o.shape()
        .outline(DISC_SEGMENTS)
        .into_iter()
        .map(|v| {
            let r = libm::hypot(v.x, v.y);
            let k = if r > 0.0 { 1.0 + grow / r } else { 1.0 };
            let (x, y) = (v.x * k, v.y * k);
            Point::new(at.x + c * x - s * y, at.y + s * x + c * y)
        })
        .collect()
}

fn finite(what: &'static str, value: f64) -> Result<(), RecordingError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(RecordingError::NotFinite { what, value })
    }
}

/// Writes `bytes` to `path` through a temporary file beside it, renamed
/// into place once complete: a failure leaves no file at `path` (and
/// removes the temporary one).
///
/// # Errors
/// [`RecordingError::Io`] if the file cannot be written or renamed.
pub(crate) fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), RecordingError> {
    let io = |path: &Path, source| RecordingError::Io {
        path: path.to_path_buf(),
        source,
    };
    let name = path
        .file_name()
        .ok_or_else(|| io(path, std::io::Error::other("the path names no file")))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".partial-{}", std::process::id()));
    let tmp: PathBuf = path.with_file_name(tmp_name);
    let result = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|()| f.sync_all()))
        .map_err(|e| io(&tmp, e))
        .and_then(|()| std::fs::rename(&tmp, path).map_err(|e| io(path, e)));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
