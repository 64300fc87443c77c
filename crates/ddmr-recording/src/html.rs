//! The animated HTML view: one self-contained page (inline script and
//! canvas, no network) with the run's data embedded as JSON.

use std::fmt::Write as _;
use std::path::Path;

use ddmr_occupancy_grid::Point;

use crate::mcap_file::{replan_reason, safety_reason};
use crate::recording::{DISC_SEGMENTS, write_atomically};
use crate::{Recording, RecordingError};

/// The page's template; `/*DATA*/` is replaced by the run's JSON and
/// `<!--TITLE-->` by its title.
const TEMPLATE: &str = include_str!("view.html");

/// Width (or height, whichever is longer) of the map's canvas, CSS pixels.
pub const CANVAS_PX: f64 = 800.0;

/// Most map cells drawn; a larger map is drawn in blocks of cells (each
/// block as its most occupied or costliest cell).
pub const MAX_DRAWN_CELLS: usize = 4_000_000;

/// JSON text of numbers rounded to `decimals` places (trailing zeros cut).
struct Numbers {
    out: String,
}

impl Numbers {
    fn new() -> Self {
        Self { out: String::new() }
    }

    fn num(&mut self, x: f64, decimals: usize) {
        if !x.is_finite() {
            self.out.push_str("null");
            return;
        }
        let start = self.out.len();
        let _ = write!(self.out, "{x:.decimals$}");
        if self.out[start..].contains('.') {
            while self.out.ends_with('0') {
                self.out.pop();
            }
            if self.out.ends_with('.') {
                self.out.pop();
            }
        }
        if &self.out[start..] == "-0" {
            self.out.truncate(start);
            self.out.push('0');
        }
    }

    fn array(&mut self, key: &str, values: impl Iterator<Item = f64>, decimals: usize) {
        let _ = write!(self.out, "\"{key}\":[");
        for (i, v) in values.enumerate() {
            if i > 0 {
                self.out.push(',');
            }
            self.num(v, decimals);
        }
        self.out.push_str("],");
    }

    fn points(&mut self, key: &str, points: &[Point], decimals: usize) {
        self.array(key, points.iter().flat_map(|p| [p.x, p.y]), decimals);
    }

    fn raw(&mut self, key: &str, json: &str) {
        let _ = write!(self.out, "\"{key}\":{json},");
    }
}

/// Run-length code of `cells`: `[value, count, value, count, ...]`.
fn run_lengths(cells: impl Iterator<Item = u8>) -> String {
    let mut out = String::from("[");
    let mut run: Option<(u8, usize)> = None;
    let mut first = true;
    let mut flush = |out: &mut String, (v, n): (u8, usize)| {
        let _ = write!(out, "{}{v},{n}", if first { "" } else { "," });
        first = false;
    };
    for c in cells {
        run = match run {
            Some((v, n)) if v == c => Some((v, n + 1)),
            Some(r) => {
                flush(&mut out, r);
                Some((c, 1))
            }
            None => Some((c, 1)),
        };
    }
    if let Some(r) = run {
        flush(&mut out, r);
    }
    out.push(']');
    out
}

impl Recording<'_> {
    /// The animated view as one HTML page: play/pause, speed, a time
    /// slider and a timeline of replans and safety stops; the map with its
    /// cost layer, the obstacles at the slider's time and where the plan
    /// in force predicted them, the robot's footprint (with a ring of
    /// fixed screen size around it), the plan in force, the trajectory so
    /// far, the goal, and the planner's tree with [`Recording::with_trees`].
    /// Opening it with `#t=SECONDS` (or `#t=end`) shows that instant,
    /// `#play` starts playing.
    ///
    /// # Errors
    /// [`RecordingError::TooLarge`] past [`crate::MAX_FRAMES`],
    /// [`crate::MAX_TREE_EDGES`] or [`crate::MAX_OBSTACLE_FRAMES`].
    pub fn html(&self) -> Result<String, RecordingError> {
        let frames = self.frames()?;
        self.tree_edges()?;
        self.obstacle_frames(frames.len())?;
        let rec = self.record;
        let world = self.world;
        let (lo, hi) = world.bounds();
        let scale = CANVAS_PX / (hi.x - lo.x).max(hi.y - lo.y);
        let mut d = Numbers::new();
        d.out.push('{');
        d.array("bounds", [lo.x, lo.y, hi.x, hi.y].into_iter(), 6);
        d.array("scale", std::iter::once(scale), 9);
        d.raw(
            "outcome",
            &serde_json::to_string(rec.outcome.name()).unwrap_or_default(),
        );
        self.map_json(&mut d);
        d.points("footprint", &world.footprint().outline(DISC_SEGMENTS), 4);
        d.array("t", frames.iter().map(|f| f.t), 3);
        let sample = |f: &crate::recording::Frame| rec.trajectory[f.sample];
        d.array("x", frames.iter().map(|f| sample(f).pose.x), 3);
        d.array("y", frames.iter().map(|f| sample(f).pose.y), 3);
        d.array("th", frames.iter().map(|f| sample(f).pose.theta), 3);
        d.array("v", frames.iter().map(|f| sample(f).twist.v), 3);
        d.array("w", frames.iter().map(|f| sample(f).twist.omega), 3);
        d.array("clr", frames.iter().map(|f| sample(f).clearance), 3);
        d.array("plan", frames.iter().map(|f| f.plan.map_or(-1.0, |p| p as f64)), 0);
        if let Some(goal) = self.goal {
            d.array(
                "goal",
                frames.iter().flat_map(|f| {
                    let g = goal.position_at(f.t);
                    [g.x, g.y]
                }),
                3,
            );
            d.array("tol", std::iter::once(goal.tolerance()), 4);
        }
        self.obstacles_json(&mut d, &frames);
        self.plans_json(&mut d);
        self.events_json(&mut d);
        d.out.pop();
        d.out.push('}');
        let data = d.out.replace("</", "<\\/");
        let title = escape(&self.title);
        Ok(TEMPLATE.replace("<!--TITLE-->", &title).replace("/*DATA*/", &data))
    }

    /// Writes [`Recording::html`] to `path` (through a temporary file
    /// renamed into place: on failure nothing is left at `path`).
    ///
    /// # Errors
    /// As [`Recording::html`], and [`RecordingError::Io`].
    pub fn write_html(&self, path: impl AsRef<Path>) -> Result<(), RecordingError> {
        write_atomically(path.as_ref(), self.html()?.as_bytes())
    }

    fn map_json(&self, d: &mut Numbers) {
        let grid = self.world.grid();
        let costs = self.world.costmap();
        let (w, h) = (costs.width(), costs.height());
        // Blocks of k x k cells, so that at most MAX_DRAWN_CELLS are drawn.
        let mut k = 1usize;
        while (w / k + 1).saturating_mul(h / k + 1) > MAX_DRAWN_CELLS {
            k += 1;
        }
        let (bw, bh) = (w.div_ceil(k), h.div_ceil(k));
        let block = |bx: usize, by: usize| {
            let mut best = 0u8;
            for iy in by * k..((by + 1) * k).min(h) {
                for ix in bx * k..((bx + 1) * k).min(w) {
                    let occupied = grid.is_occupied_cell(ix, iy);
                    let c = if occupied {
                        255
                    } else {
                        costs.cell_cost(ix, iy).unwrap_or(0).min(254)
                    };
                    best = best.max(c);
                }
            }
            best
        };
        let cells = (0..bh)
            .flat_map(|by| (0..bw).map(move |bx| (bx, by)))
            .map(|(bx, by)| block(bx, by));
        let o = costs.origin();
        let _ = write!(d.out, "\"map\":{{\"w\":{bw},\"h\":{bh},\"cell\":");
        d.num(costs.resolution() * k as f64, 6);
        d.out.push_str(",\"x0\":");
        d.num(o.x, 6);
        d.out.push_str(",\"y0\":");
        d.num(o.y, 6);
        let _ = write!(d.out, ",\"cells\":{}}},", run_lengths(cells));
    }

    fn obstacles_json(&self, d: &mut Numbers, frames: &[crate::recording::Frame]) {
        let predictions = self.predictions();
        d.out.push_str("\"obstacles\":[");
        for (i, o) in self.world.obstacles().iter().enumerate() {
            d.out.push('{');
            let (s, c) = libm::sincos(o.orientation());
            let outline: Vec<Point> = o
                .shape()
                .outline(DISC_SEGMENTS)
                .into_iter()
                .map(|v| Point::new(c * v.x - s * v.y, s * v.x + c * v.y))
                .collect();
            d.points("outline", &outline, 4);
            d.array(
                "p",
                frames.iter().flat_map(|f| {
                    let p = o.position_at(f.t);
                    [p.x, p.y]
                }),
                3,
            );
            if o.growth().0 != 0.0 {
                d.array("grow", frames.iter().map(|f| o.growth_at(f.t)), 3);
            }
            d.array(
                "pred",
                frames.iter().flat_map(|f| {
                    f.plan.map_or([f64::NAN, f64::NAN], |p| {
                        let q = predictions[p]
                            .get(i)
                            .map_or(Point::new(f64::NAN, f64::NAN), |q| q.position_at(f.t));
                        [q.x, q.y]
                    })
                }),
                3,
            );
            d.out.pop();
            d.out.push_str("},");
        }
        if !self.world.obstacles().is_empty() {
            d.out.pop();
        }
        d.out.push_str("],");
    }

    fn plans_json(&self, d: &mut Numbers) {
        d.out.push_str("\"plans\":[");
        for (i, p) in self.record.plans.iter().enumerate() {
            if i > 0 {
                d.out.push(',');
            }
            d.out.push('{');
            d.array("t", std::iter::once(p.t), 3);
            d.points("pts", &p.plan.path.points(), 3);
            if self.trees {
                d.array(
                    "tree",
                    p.plan.stats.tree_edges.iter().flat_map(|(a, b)| [a.x, a.y, b.x, b.y]),
                    2,
                );
            }
            d.out.pop();
            d.out.push('}');
        }
        d.out.push_str("],");
    }

    fn events_json(&self, d: &mut Numbers) {
        let rec = self.record;
        d.out.push_str("\"events\":[");
        let mut first = true;
        let mut push = |d: &mut Numbers, t: f64, kind: &str, reason: &str, until: Option<f64>| {
            if !first {
                d.out.push(',');
            }
            first = false;
            d.out.push_str("{\"t\":");
            d.num(t, 3);
            let _ = write!(d.out, ",\"kind\":\"{kind}\",\"reason\":\"{reason}\"");
            if let Some(u) = until {
                d.out.push_str(",\"until\":");
                d.num(u, 3);
            }
            d.out.push('}');
        };
        for (i, p) in rec.plans.iter().enumerate() {
            push(
                d,
                p.t,
                if i == 0 { "plan" } else { "replan" },
                replan_reason(p.reason).0,
                None,
            );
        }
        for e in &rec.safety_events {
            push(d, e.t, "safety", safety_reason(e.reason).0, e.until);
        }
        d.out.push_str("],");
    }
}

/// `text` with HTML's special characters escaped.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_lengths_count_runs() {
        assert_eq!(run_lengths([0u8, 0, 0, 5, 5, 0].into_iter()), "[0,3,5,2,0,1]");
        assert_eq!(run_lengths(std::iter::empty()), "[]");
    }

    #[test]
    fn numbers_are_rounded_and_trimmed() {
        let mut n = Numbers::new();
        for x in [1.25, 2.0, -0.0004, f64::NAN, 1e-3] {
            n.num(x, 3);
            n.out.push(' ');
        }
        assert_eq!(n.out, "1.25 2 0 null 0.001 ");
    }

    #[test]
    fn titles_are_escaped() {
        assert_eq!(escape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
    }
}
