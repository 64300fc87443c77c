//! [`CurvePath`]: what a Reeds-Shepp and a Dubins path share (the word, the
//! segments, the end poses, evaluation and sampling), and the segment chain
//! behind it.

use ddmr_kinematics::{Direction, Pose2, validate};

use super::{CurveSample, MAX_SAMPLES, Run, Segment, SegmentKind};
use crate::HybridAStarError;

/// A shortest-path curve between two poses: the word it instantiates
/// (`W`: a [`reeds_shepp::Word`](crate::reeds_shepp::Word) or a
/// [`dubins::DubinsWord`](crate::dubins::DubinsWord)) and its segments in
/// metres. [`ReedsSheppPath`](crate::reeds_shepp::ReedsSheppPath) and
/// [`DubinsPath`](crate::dubins::DubinsPath) are this type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePath<W> {
    pub(crate) word: W,
    pub(crate) chain: Chain,
}

impl<W: Copy> CurvePath<W> {
    /// The path of `word` through the first `count` of `segments`.
    pub(crate) fn new(word: W, start: Pose2, goal: Pose2, radius: f64, segments: [Segment; 5], count: usize) -> Self {
        Self {
            word,
            chain: Chain {
                start,
                goal,
                radius,
                segments,
                count,
            },
        }
    }

    /// Total length in metres (forward and reverse distances added).
    #[must_use]
    pub fn length(&self) -> f64 {
        self.chain.length()
    }

    /// The word this path is an instance of.
    #[must_use]
    pub fn word(&self) -> W {
        self.word
    }

    /// The segments in driving order: steering, direction and length in
    /// metres (all forward for Dubins). A segment may have length zero (a
    /// degenerate instance of its word).
    #[must_use]
    pub fn segments(&self) -> &[Segment] {
        self.chain.segments()
    }

    /// The start pose.
    #[must_use]
    pub fn start(&self) -> Pose2 {
        self.chain.start
    }

    /// The goal pose.
    #[must_use]
    pub fn goal(&self) -> Pose2 {
        self.chain.goal
    }

    /// The turning radius in metres.
    #[must_use]
    pub fn turning_radius(&self) -> f64 {
        self.chain.radius
    }

    /// The number of direction changes (cusps) along the path, ignoring
    /// zero-length segments (always 0 for Dubins).
    #[must_use]
    pub fn cusps(&self) -> usize {
        let mut last = None;
        let mut n = 0;
        for seg in self.segments().iter().filter(|s| s.length > 0.0) {
            if last.is_some_and(|d| d != seg.direction) {
                n += 1;
            }
            last = Some(seg.direction);
        }
        n
    }

    /// The pose `s` metres along the path, `s` clamped into `[0, length]`;
    /// `pose_at(length)` is the goal exactly.
    #[must_use]
    pub fn pose_at(&self, s: f64) -> Pose2 {
        self.chain.pose_at(s)
    }

    /// Poses at most `step` metres apart along the path, including the start,
    /// every segment junction (so cusps are exact) and, as the last pose, the
    /// goal pose exactly.
    ///
    /// # Errors
    /// [`HybridAStarError::Param`] for a `step` that is not finite and
    /// positive, [`HybridAStarError::TooManySamples`] when `step` is so small
    /// that more than [`MAX_SAMPLES`](crate::curve::MAX_SAMPLES) poses would
    /// be returned.
    pub fn sample(&self, step: f64) -> Result<Vec<Pose2>, HybridAStarError> {
        Ok(self.chain.sample_detailed(step)?.into_iter().map(|s| s.pose).collect())
    }

    /// Like [`sample`](Self::sample), with the arc length, direction and steering of each sample.
    ///
    /// # Errors
    /// As [`sample`](Self::sample).
    pub fn sample_detailed(&self, step: f64) -> Result<Vec<CurveSample>, HybridAStarError> {
        self.chain.sample_detailed(step)
    }

    /// The end pose obtained by driving the segments from the start (without
    /// snapping to the goal); it agrees with [`goal`](Self::goal) to rounding.
    #[must_use]
    pub fn integrated_end(&self) -> Pose2 {
        self.chain.integrated_end()
    }
}

/// A curve of at most five segments from `start` to `goal` with a turning radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Chain {
    pub start: Pose2,
    pub goal: Pose2,
    pub radius: f64,
    pub segments: [Segment; 5],
    pub count: usize,
}

impl Chain {
    pub fn segments(&self) -> &[Segment] {
        &self.segments[..self.count]
    }

    pub fn length(&self) -> f64 {
        self.segments().iter().map(|s| s.length).sum()
    }

    /// The pose `s` metres along the curve (clamped into `[0, length]`).
    pub fn pose_at(&self, s: f64) -> Pose2 {
        let total = self.length();
        if s.is_nan() || s <= 0.0 {
            return self.start;
        }
        if s >= total {
            return self.goal;
        }
        let mut pose = self.start;
        let mut left = s;
        for seg in self.segments() {
            if left <= seg.length {
                return seg.advance_unchecked(pose, left, self.radius);
            }
            pose = seg.advance_unchecked(pose, seg.length, self.radius);
            left -= seg.length;
        }
        self.goal
    }

    /// The non-empty segments as sample runs at most `step` apart.
    pub fn runs(&self, step: f64) -> Result<([Run; 5], usize), HybridAStarError> {
        validate::positive("step", step, "pass the spacing between samples in metres, e.g. 0.1")?;
        #[allow(clippy::cast_precision_loss)]
        if self.length() / step > MAX_SAMPLES as f64 - 6.0 {
            return Err(self.too_many(step));
        }
        let filler = Run::new(
            self.start,
            &Segment::from_parts(SegmentKind::Straight, Direction::Forward, 0.0),
            step,
            0.0,
            self.radius,
        );
        let mut runs = [filler; 5];
        let mut n = 0;
        let mut pose = self.start;
        let mut s0 = 0.0;
        for seg in self.segments() {
            if seg.length <= 0.0 {
                continue;
            }
            let run = Run::new(pose, seg, step, s0, self.radius);
            pose = run.end();
            s0 += seg.length;
            runs[n] = run;
            n += 1;
        }
        Ok((runs, n))
    }

    /// Samples at most `step` apart along the curve, including every segment
    /// junction; the last sample is the goal pose exactly.
    pub fn sample_detailed(&self, step: f64) -> Result<Vec<CurveSample>, HybridAStarError> {
        let (runs, n) = self.runs(step)?;
        let runs = &runs[..n];
        let total = 1 + runs.iter().map(|r| r.count).sum::<usize>();
        let (direction, kind) = runs
            .first()
            .map(|r| (r.direction, r.kind))
            .or_else(|| self.segments().first().map(|s| (s.direction, s.kind)))
            .unwrap_or((Direction::Forward, SegmentKind::Straight));
        let mut out = Vec::with_capacity(total);
        out.push(CurveSample {
            pose: self.start,
            distance: 0.0,
            direction,
            kind,
        });
        for run in runs {
            for k in 1..=run.count {
                out.push(CurveSample {
                    pose: run.pose(k),
                    distance: run.s0 + run.offset(k),
                    direction: run.direction,
                    kind: run.kind,
                });
            }
        }
        if let Some(last) = out.last_mut() {
            last.pose = self.goal;
        }
        Ok(out)
    }

    fn too_many(&self, step: f64) -> HybridAStarError {
        HybridAStarError::TooManySamples {
            length: self.length(),
            step,
            max: MAX_SAMPLES,
        }
    }

    /// Integrates the segments from the start, without snapping to the goal.
    pub fn integrated_end(&self) -> Pose2 {
        self.segments()
            .iter()
            .fold(self.start, |p, seg| seg.advance_unchecked(p, seg.length, self.radius))
    }
}
