//! The MCAP writer: Foxglove's schemas in JSON, stamped in the run's clock.

use std::collections::BTreeMap;
use std::io::Cursor;
use std::path::Path;

use mcap::{Compression, WriteOptions, Writer};
use serde_json::{Value, json};

use ddmr_navigation::{ReplanReason, SafetyReason};
use ddmr_occupancy_grid::{MovingObstacle, Point};

use crate::foxglove::{self as fx, nanos};
use crate::recording::{Frame, obstacle_outline, write_atomically};
use crate::{Recording, RecordingError};

/// Every channel of a recording: topic, schema name, and what it holds.
pub const CHANNELS: [(&str, &str, &str); 10] = [
    (
        "/map",
        "foxglove.Grid",
        "the static map (0 free, 100 occupied), once at the start",
    ),
    (
        "/costmap",
        "foxglove.Grid",
        "the cost layer the cost-aware planners read (0..=254), once",
    ),
    (
        "/footprint",
        "foxglove.SceneUpdate",
        "the robot's footprint in base_link (frame-locked), once",
    ),
    ("/tf", "foxglove.FrameTransform", "map -> base_link, every frame"),
    (
        "/obstacles",
        "foxglove.SceneUpdate",
        "the moving obstacles' outlines, every frame",
    ),
    (
        "/predicted_obstacles",
        "foxglove.SceneUpdate",
        "where the plan in force predicted them, every frame",
    ),
    ("/plan", "foxglove.PosesInFrame", "each plan's path, when it is made"),
    (
        "/trajectory",
        "foxglove.PosesInFrame",
        "the driven path so far (every 0.5 s and the current pose), every second and at the end",
    ),
    (
        "/scalars",
        "ddmr.Scalars",
        "speeds, clearance, gap, plan index, braking, every frame",
    ),
    (
        "/events",
        "ddmr.Event",
        "replans (with their reasons), safety stops and the outcome",
    ),
];

/// The topic of the planner trees, written with [`Recording::with_trees`].
pub const TREE_TOPIC: &str = "/planner_tree";

/// Seconds between two poses of `/trajectory`'s path.
const TRAJECTORY_SPACING: f64 = 0.5;

/// Most poses the `/trajectory` messages hold together. Each message is
/// the trajectory so far, so their total grows with the square of the
/// run's length; a message goes out every simulated second (and at the
/// last frame) until the total would pass this cap, and every 2, 4, 8 ...
/// seconds for runs long enough that it would (beyond about 1,000 s).
pub const MAX_TRAJECTORY_POSES: usize = 1 << 20;

/// A short name of a replan reason, and its details.
pub(crate) fn replan_reason(r: ReplanReason) -> (&'static str, Value) {
    match r {
        ReplanReason::Initial => ("initial", json!({})),
        ReplanReason::Period => ("period", json!({})),
        ReplanReason::PredictedCollision { at } => ("predicted collision", json!({ "at": at })),
        ReplanReason::GoalMoved { distance } => ("goal moved", json!({ "distance": distance })),
        ReplanReason::PathEnded => ("path ended", json!({})),
        _ => ("other", json!({})),
    }
}

/// A short name of a safety reason, and its details.
pub(crate) fn safety_reason(r: SafetyReason) -> (&'static str, Value) {
    match r {
        SafetyReason::PredictedHit { at, obstacle } => ("predicted hit", json!({ "at": at, "obstacle": obstacle })),
        SafetyReason::StaticMap { at } => ("static map", json!({ "at": at })),
        _ => ("other", json!({})),
    }
}

struct Out {
    writer: Writer<Cursor<Vec<u8>>>,
    channels: BTreeMap<&'static str, u16>,
    sequence: u32,
    buffer: Vec<u8>,
}

impl Out {
    fn put(&mut self, topic: &str, t: f64, message: &impl serde::Serialize) -> Result<(), RecordingError> {
        let id = self.channels[topic];
        self.buffer.clear();
        serde_json::to_writer(&mut self.buffer, message).map_err(|e| RecordingError::Mcap(e.to_string()))?;
        let data = &self.buffer;
        self.sequence = self.sequence.wrapping_add(1);
        let header = mcap::records::MessageHeader {
            channel_id: id,
            sequence: self.sequence,
            log_time: nanos(t),
            publish_time: nanos(t),
        };
        self.writer
            .write_to_known_channel(&header, data)
            .map_err(|e| mcap_error(&e))?;
        Ok(())
    }
}

fn mcap_error(e: &mcap::McapError) -> RecordingError {
    RecordingError::Mcap(e.to_string())
}

impl Recording<'_> {
    /// The recording as an MCAP file in memory: the channels of
    /// [`CHANNELS`] (and [`TREE_TOPIC`] with trees), JSON-encoded with
    /// JSON Schemas named after Foxglove's types, LZ4-compressed chunks,
    /// every message stamped (log and publish time) with its simulated
    /// time in nanoseconds.
    ///
    /// # Errors
    /// [`RecordingError::TooLarge`] past [`crate::MAX_FRAMES`],
    /// [`crate::MAX_TREE_EDGES`] or [`crate::MAX_OBSTACLE_FRAMES`]; [`RecordingError::Mcap`] if the writer fails.
    pub fn mcap_bytes(&self) -> Result<Vec<u8>, RecordingError> {
        let frames = self.frames()?;
        self.tree_edges()?;
        self.obstacle_frames(frames.len())?;
        let options = WriteOptions::new()
            .compression(Some(Compression::Lz4))
            .profile("")
            .library(concat!("ddmr-recording ", env!("CARGO_PKG_VERSION")));
        let mut writer = options.create(Cursor::new(Vec::new())).map_err(|e| mcap_error(&e))?;
        let mut channels = BTreeMap::new();
        let mut schemas = BTreeMap::new();
        let topics = CHANNELS
            .iter()
            .map(|&(t, s, _)| (t, s))
            .chain(self.trees.then_some((TREE_TOPIC, "foxglove.SceneUpdate")));
        for (topic, schema) in topics {
            let sid = match schemas.get(schema) {
                Some(&id) => id,
                None => {
                    let id = writer
                        .add_schema(schema, "jsonschema", &fx::schema(schema))
                        .map_err(|e| mcap_error(&e))?;
                    schemas.insert(schema, id);
                    id
                }
            };
            let cid = writer
                .add_channel(sid, topic, "json", &BTreeMap::new())
                .map_err(|e| mcap_error(&e))?;
            channels.insert(topic, cid);
        }
        let mut out = Out {
            writer,
            channels,
            sequence: 0,
            buffer: Vec::new(),
        };
        self.write_static(&mut out, frames[0].t)?;
        self.write_frames(&mut out, &frames)?;
        self.write_events(&mut out)?;
        out.writer.finish().map_err(|e| mcap_error(&e))?;
        Ok(out.writer.into_inner().into_inner())
    }

    /// Writes [`Recording::mcap_bytes`] to `path` (through a temporary
    /// file renamed into place: on failure nothing is left at `path`).
    ///
    /// # Errors
    /// As [`Recording::mcap_bytes`], and [`RecordingError::Io`].
    pub fn write_mcap(&self, path: impl AsRef<Path>) -> Result<(), RecordingError> {
        write_atomically(path.as_ref(), &self.mcap_bytes()?)
    }

    fn write_static(&self, out: &mut Out, t0: f64) -> Result<(), RecordingError> {
        let grid = self.world.grid();
        let (w, h) = (grid.width(), grid.height());
        let mut occupancy = Vec::with_capacity(w * h);
        for iy in 0..h {
            occupancy.extend((0..w).map(|ix| if grid.is_occupied_cell(ix, iy) { 100u8 } else { 0 }));
        }
        let res = grid.resolution();
        out.put(
            "/map",
            t0,
            &fx::grid(t0, grid.origin(), res, w, "occupancy", &occupancy),
        )?;
        drop(occupancy);
        let costs = self.world.costmap();
        let (cw, ch) = (costs.width(), costs.height());
        let mut cells = Vec::with_capacity(cw * ch);
        for iy in 0..ch {
            cells.extend((0..cw).map(|ix| costs.cell_cost(ix, iy).unwrap_or(255)));
        }
        let cost = fx::grid(t0, costs.origin(), costs.resolution(), cw, "cost", &cells);
        out.put("/costmap", t0, &cost)?;
        let outline = self.world.footprint().outline(crate::recording::DISC_SEGMENTS);
        let footprint = fx::entity(
            t0,
            "base_link",
            "footprint",
            true,
            vec![fx::line(1, &outline, 0.05, fx::color(0.9, 0.0, 0.5, 1.0))],
            Vec::new(),
        );
        out.put("/footprint", t0, &fx::scene_update(vec![footprint]))
    }

    fn write_frames(&self, out: &mut Out, frames: &[Frame]) -> Result<(), RecordingError> {
        let rec = self.record;
        let predictions = self.predictions();
        let picks = trajectory_picks(&rec.trajectory);
        let period = trajectory_period(frames, &picks, (self.rate_hz.round() as usize).max(1));
        let mut so_far = TrajectorySoFar::default();
        let mut next_plan = 0usize;
        for (k, f) in frames.iter().enumerate() {
            let s = &rec.trajectory[f.sample];
            while next_plan < rec.plans.len() && rec.plans[next_plan].t <= f.t + 1e-9 {
                self.write_plan(out, next_plan)?;
                next_plan += 1;
            }
            out.put(
                "/tf",
                f.t,
                &fx::frame_transform(f.t, "map", "base_link", s.pose.x, s.pose.y, s.pose.theta),
            )?;
            let ids: Vec<String> = (0..self.world.obstacles().len())
                .map(|i| format!("obstacle/{i}"))
                .collect();
            let obstacles = self
                .world
                .obstacles()
                .iter()
                .enumerate()
                .map(|(i, o)| obstacle_entity(f.t, &ids[i], o, false))
                .collect();
            out.put("/obstacles", f.t, &fx::scene_update(obstacles))?;
            let pids: Vec<String> = (0..self.world.obstacles().len())
                .map(|i| format!("predicted/{i}"))
                .collect();
            let predicted = f.plan.map_or_else(Vec::new, |p| {
                predictions[p]
                    .iter()
                    .enumerate()
                    .map(|(i, o)| obstacle_entity(f.t, pids.get(i).map_or("predicted", String::as_str), o, true))
                    .collect()
            });
            out.put("/predicted_obstacles", f.t, &fx::scene_update(predicted))?;
            let braking = rec
                .safety_events
                .iter()
                .any(|e| e.t <= f.t + 1e-9 && e.until.is_none_or(|u| f.t < u));
            let finite = |x: f64| x.is_finite().then_some(x);
            let scalars = Scalars {
                t: f.t,
                v: s.twist.v,
                omega: s.twist.omega,
                clearance: finite(s.clearance),
                gap: finite(s.clearance - rec.robot_radius),
                plan: f.plan,
                braking,
            };
            out.put("/scalars", f.t, &scalars)?;
            if k % period == 0 || k + 1 == frames.len() {
                out.put("/trajectory", f.t, &so_far.at(&rec.trajectory, &picks, f))?;
            }
        }
        Ok(())
    }

    fn write_plan(&self, out: &mut Out, i: usize) -> Result<(), RecordingError> {
        let p = &self.record.plans[i];
        let path = fx::poses_in_frame(p.t, p.plan.path.poses().iter().map(|q| (q.x, q.y, q.theta)));
        out.put("/plan", p.t, &path)?;
        if self.trees {
            let points: Vec<Point> = p.plan.stats.tree_edges.iter().flat_map(|&(a, b)| [a, b]).collect();
            let tree = fx::entity(
                p.t,
                "map",
                "tree",
                false,
                vec![fx::line(2, &points, 0.02, fx::color(0.5, 0.5, 0.5, 0.6))],
                Vec::new(),
            );
            out.put(TREE_TOPIC, p.t, &fx::scene_update(vec![tree]))?;
        }
        Ok(())
    }

    fn write_events(&self, out: &mut Out) -> Result<(), RecordingError> {
        let rec = self.record;
        // Events go out in time order, after the frames of their instants.
        let mut events: Vec<(f64, Value)> = Vec::new();
        for (i, p) in rec.plans.iter().enumerate() {
            let (reason, detail) = replan_reason(p.reason);
            let kind = if i == 0 { "plan" } else { "replan" };
            events.push((
                p.t,
                json!({ "t": p.t, "kind": kind, "reason": reason, "detail": detail }),
            ));
        }
        for e in &rec.safety_events {
            let (reason, mut detail) = safety_reason(e.reason);
            detail["speed"] = json!(e.speed);
            detail["until"] = json!(e.until);
            events.push((
                e.t,
                json!({ "t": e.t, "kind": "safety", "reason": reason, "detail": detail }),
            ));
        }
        let end = self.time_range().1;
        events.push((
            end,
            json!({ "t": end, "kind": "outcome", "reason": rec.outcome.name(), "detail": {} }),
        ));
        events.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (t, e) in events {
            out.put("/events", t.max(0.0), &e)?;
        }
        Ok(())
    }
}

/// An obstacle at time `t`: a disc as a flat `foxglove.CylinderPrimitive`
/// (its diameter grown by its growth), any other shape as its outline.
fn obstacle_entity<'a>(t: f64, id: &'a str, o: &MovingObstacle, predicted: bool) -> fx::Entity<'a> {
    let rgba = if predicted {
        fx::color(1.0, 0.6, 0.0, 0.8)
    } else {
        fx::color(0.2, 0.2, 0.2, 1.0)
    };
    if o.shape().kind_name() != "disc" {
        return fx::entity(
            t,
            "map",
            id,
            false,
            vec![fx::line(1, &obstacle_outline(o, t), 0.08, rgba)],
            Vec::new(),
        );
    }
    let p = o.position_at(t);
    let grow = o.growth_at(t);
    let d = 2.0 * (o.bounding_radius() + if grow.is_finite() { grow } else { 0.0 });
    fx::entity(t, "map", id, false, Vec::new(), vec![fx::disc(p.x, p.y, d, rgba)])
}

/// One frame's message on `/scalars` (`null` for an infinite clearance).
#[derive(serde::Serialize)]
struct Scalars {
    t: f64,
    v: f64,
    omega: f64,
    clearance: Option<f64>,
    gap: Option<f64>,
    plan: Option<usize>,
    braking: bool,
}

/// The indices of the trajectory samples `/trajectory`'s paths are made
/// of: the first, then each first sample at least [`TRAJECTORY_SPACING`]
/// after the last one picked. Each sample's pick depends on the samples
/// before it only, so the picks of the trajectory up to a sample are these
/// up to it.
fn trajectory_picks(samples: &[ddmr_navigation::TrajectorySample]) -> Vec<usize> {
    let mut picks = Vec::new();
    let Some(first) = samples.first() else {
        return picks;
    };
    let mut next = first.t;
    for (i, s) in samples.iter().enumerate() {
        if s.t + 1e-9 >= next {
            picks.push(i);
            next = s.t + TRAJECTORY_SPACING;
        }
    }
    picks
}

/// Frames between two `/trajectory` messages: `every` (a simulated
/// second), doubled until the messages (each the picks up to its frame's
/// sample, and that sample) hold at most [`MAX_TRAJECTORY_POSES`] poses
/// together, or only the first and the last frame send one.
fn trajectory_period(frames: &[Frame], picks: &[usize], every: usize) -> usize {
    let poses = |period: usize| {
        let mut total = 0usize;
        let mut upto = 0usize;
        for (k, f) in frames.iter().enumerate() {
            if k % period == 0 || k + 1 == frames.len() {
                while upto < picks.len() && picks[upto] <= f.sample {
                    upto += 1;
                }
                total = total.saturating_add(upto + 1);
            }
        }
        total
    };
    let mut period = every;
    while period < frames.len() && poses(period) > MAX_TRAJECTORY_POSES {
        period = period.saturating_mul(2);
    }
    period
}

/// The `/trajectory` path grown frame by frame: the picked poses so far.
#[derive(Default)]
struct TrajectorySoFar {
    poses: Vec<(f64, f64, f64)>,
    upto: usize,
}

impl TrajectorySoFar {
    /// The path at frame `f` (frames in time order): the picks up to its
    /// sample, and that sample's pose when it is not the last pick.
    fn at(&mut self, samples: &[ddmr_navigation::TrajectorySample], picks: &[usize], f: &Frame) -> fx::PosesInFrame {
        while self.upto < picks.len() && picks[self.upto] <= f.sample {
            let p = samples[picks[self.upto]].pose;
            self.poses.push((p.x, p.y, p.theta));
            self.upto += 1;
        }
        let last = samples[f.sample].pose;
        let last = (last.x, last.y, last.theta);
        let tail = (self.poses.last() != Some(&last)).then_some(last);
        fx::poses_in_frame(f.t, self.poses.iter().copied().chain(tail))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ddmr_kinematics::{Pose2, Twist};
    use ddmr_navigation::TrajectorySample;
    use proptest::prelude::*;

    /// The path at frame `f` straight from its definition: every sample up
    /// to `f`'s picked greedily, then `f`'s own pose if it is not the last.
    fn reference(samples: &[TrajectorySample], f: &Frame) -> Vec<(f64, f64, f64)> {
        let samples = &samples[..=f.sample];
        let mut next = samples[0].t;
        let mut poses = Vec::new();
        for s in samples {
            if s.t + 1e-9 >= next {
                poses.push((s.pose.x, s.pose.y, s.pose.theta));
                next = s.t + TRAJECTORY_SPACING;
            }
        }
        let last = samples[samples.len() - 1].pose;
        if poses.last() != Some(&(last.x, last.y, last.theta)) {
            poses.push((last.x, last.y, last.theta));
        }
        poses
    }

    proptest! {
        /// The incremental path equals the reference at every frame, for
        /// uneven sample times (repeats included) and any frame times.
        #[test]
        fn the_path_so_far_is_the_reference(
            gaps in prop::collection::vec(prop_oneof![Just(0.0), 0.0f64..1.2], 1..80),
            every in 1usize..5,
        ) {
            let mut t = 0.0;
            let samples: Vec<TrajectorySample> = gaps
                .iter()
                .enumerate()
                .map(|(i, g)| {
                    t += g;
                    let x = i as f64 * 0.1;
                    TrajectorySample { t, pose: Pose2::new(x, -x, 0.0), twist: Twist::new(0.0, 0.0), clearance: 1.0 }
                })
                .collect();
            let picks = trajectory_picks(&samples);
            let frames: Vec<Frame> = (0..samples.len())
                .step_by(every)
                .chain(std::iter::once(samples.len() - 1))
                .map(|i| Frame { t: samples[i].t, sample: i, plan: None })
                .collect();
            let mut so_far = TrajectorySoFar::default();
            for f in &frames {
                let got = so_far.at(&samples, &picks, f);
                let want = fx::poses_in_frame(f.t, reference(&samples, f).into_iter());
                prop_assert_eq!(serde_json::to_string(&got).unwrap(), serde_json::to_string(&want).unwrap());
            }
        }
    }

    #[test]
    fn short_runs_send_the_path_every_second_and_long_ones_less_often() {
        let run = |seconds: usize| {
            let samples: Vec<TrajectorySample> = (0..=seconds * 10)
                .map(|k| TrajectorySample {
                    t: k as f64 * 0.1,
                    pose: Pose2::new(k as f64, 0.0, 0.0),
                    twist: Twist::new(0.0, 0.0),
                    clearance: 1.0,
                })
                .collect();
            let frames: Vec<Frame> = (0..=seconds * 20)
                .map(|k| Frame {
                    t: k as f64 * 0.05,
                    sample: k / 2,
                    plan: None,
                })
                .collect();
            let picks = trajectory_picks(&samples);
            trajectory_period(&frames, &picks, 20)
        };
        assert_eq!(run(600), 20);
        assert_eq!(run(1000), 20);
        // 5,000 s: about 2.5e7 poses every second; every 32 s is under the cap.
        let p = run(5000);
        assert!(p > 20 && p <= 20 * 32, "{p}");
    }
}
