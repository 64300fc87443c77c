//! A seeded generator of DynaBARN-style worlds.
//!
//! The recipe follows the published description of DynaBARN (Nair, Xiao et
//! al., "DynaBARN: Benchmarking Metric Ground Navigation in Dynamic
//! Environments", SSRR 2022): a 20 x 20 m arena walled on three sides,
//! cylinders of radius 0.5 m on smooth looping tracks through random
//! points of the arena, the robot starting outside the open side at
//! (11, 0) facing the arena (heading pi) and the goal at (-9, 0) within
//! 1 m, 100 s to get there. What the description leaves open is chosen
//! here and stated on [`DynaBarn`].

use rand::{Rng, RngExt};

use ddmr_occupancy_grid::{Interpolation, Keyframe, MovingObstacle, ObstacleShape, Track, TrackEnd};
use ddmr_params::validate;

use crate::error::ScenarioError;
use crate::file::{Arena, GoalSpec, ScenarioFile, Wall};

/// How hard a generated world is: how many obstacles, how fast.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Difficulty {
    /// 5 to 14 obstacles at 0.5 to 0.9 m/s.
    Easy,
    /// 15 to 19 obstacles at 1.0 to 1.4 m/s.
    Medium,
    /// 20 to 24 obstacles at 1.5 to 1.9 m/s.
    Hard,
}

impl Difficulty {
    /// Every difficulty, easiest first.
    pub const ALL: [Difficulty; 3] = [Self::Easy, Self::Medium, Self::Hard];

    /// The smallest and largest obstacle count (inclusive).
    pub fn obstacle_counts(self) -> (usize, usize) {
        match self {
            Self::Easy => (5, 14),
            Self::Medium => (15, 19),
            Self::Hard => (20, 24),
        }
    }

    /// The range segment speeds are drawn from, m/s.
    pub fn speeds(self) -> (f64, f64) {
        match self {
            Self::Easy => (0.5, 0.9),
            Self::Medium => (1.0, 1.4),
            Self::Hard => (1.5, 1.9),
        }
    }

    /// `"easy"`, `"medium"` or `"hard"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Easy => "easy",
            Self::Medium => "medium",
            Self::Hard => "hard",
        }
    }

    /// The difficulty of a [`Difficulty::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|d| d.name() == name)
    }
}

/// Half the arena's side, metres.
const HALF: f64 = 10.0;
/// Wall thickness, metres.
const WALL: f64 = 0.2;
/// Free border round the walls and beyond the start, metres.
const BORDER: f64 = 0.2;
/// Most waypoints per track.
const MAX_WAYPOINTS: usize = 64;

/// The generator's settings. Defaults: cells of 0.05 m, the paper's robot
/// radius 0.2 m, 4 to 7 waypoints per track.
///
/// Choices where DynaBARN's description is silent:
/// - walls 0.2 m thick just outside the arena at x = -10, y = -10 and
///   y = 10; the map reaches 2.4 m past the open side so the start lies on it;
/// - waypoints uniform in `[-9.5, 9.5]^2` (a disc's radius from the
///   walls), each track a closed Catmull-Rom loop through them (the first
///   waypoint repeated at the end), so obstacles loop forever without a jump;
/// - one speed per segment, uniform in the difficulty's range; a segment
///   lasts its arc length (Simpson's rule, 64 intervals, on the curve, which
///   does not depend on the times) divided by its speed, so the mean speed
///   along the segment is the drawn one;
/// - every track starts at t = 0 at its first keyframe, as DynaBARN's
///   obstacles are at their first keyframe when the robot starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynaBarn {
    resolution: f64,
    robot_radius: f64,
    waypoints: (usize, usize),
}

impl Default for DynaBarn {
    fn default() -> Self {
        Self {
            resolution: 0.05,
            robot_radius: 0.2,
            waypoints: (4, 7),
        }
    }
}

impl DynaBarn {
    /// The defaults.
    pub fn new() -> Self {
        Self::default()
    }

    /// With another cell side, metres.
    ///
    /// # Errors
    /// [`ScenarioError::Param`] for a side that is not positive and finite
    /// or above 1 m.
    pub fn with_resolution(mut self, resolution: f64) -> Result<Self, ScenarioError> {
        validate::positive("resolution", resolution, "the cell side is in metres, e.g. 0.05")?;
        validate::at_most(
            "resolution",
            resolution,
            1.0,
            "cells larger than 1 m cannot show a 0.5 m obstacle",
        )?;
        self.resolution = resolution;
        Ok(self)
    }

    /// With another robot radius, metres.
    ///
    /// # Errors
    /// [`ScenarioError::Param`] for a radius that is negative, not finite or above 2 m.
    pub fn with_robot_radius(mut self, radius: f64) -> Result<Self, ScenarioError> {
        validate::non_negative("robot_radius", radius, "the robot radius is in metres, e.g. 0.2")?;
        validate::at_most(
            "robot_radius",
            radius,
            2.0,
            "a robot wider than 4 m does not fit the arena's gaps",
        )?;
        self.robot_radius = radius;
        Ok(self)
    }

    /// With another range of waypoints per track (inclusive).
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] unless `2 <= min <= max <= 64`.
    pub fn with_waypoints(mut self, min: usize, max: usize) -> Result<Self, ScenarioError> {
        if !(2 <= min && min <= max && max <= MAX_WAYPOINTS) {
            return Err(ScenarioError::Invalid {
                field: "waypoints",
                reason: "give 2 <= min <= max <= 64 waypoints per track",
            });
        }
        self.waypoints = (min, max);
        Ok(self)
    }

    /// The cell side, metres.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// The robot radius, metres.
    pub fn robot_radius(&self) -> f64 {
        self.robot_radius
    }

    /// The range of waypoints per track.
    pub fn waypoints(&self) -> (usize, usize) {
        self.waypoints
    }

    /// A world of `difficulty` with every random number drawn from `rng`
    /// (the same seed gives the same file on any machine).
    ///
    /// # Errors
    /// [`ScenarioError::Grid`] if a track cannot be built (not expected for
    /// the ranges above; reported rather than hidden).
    pub fn generate<R: Rng + ?Sized>(
        &self,
        difficulty: Difficulty,
        rng: &mut R,
    ) -> Result<ScenarioFile, ScenarioError> {
        let (lo, hi) = difficulty.obstacle_counts();
        let count = rng.random_range(lo..=hi);
        let disc = ObstacleShape::disc(0.5)?;
        let mut obstacles = Vec::with_capacity(count);
        for _ in 0..count {
            let track = self.track(difficulty, rng)?;
            obstacles.push(MovingObstacle::with_motion(disc.clone(), track));
        }
        let lo = -HALF - WALL - BORDER;
        let far = HALF + 2.4;
        Ok(ScenarioFile {
            name: format!("dynabarn {}", difficulty.name()),
            arena: Some(Arena {
                origin: [lo, lo],
                size: [far - lo, 2.0 * (HALF + WALL + BORDER)],
                resolution: self.resolution,
            }),
            map: None,
            walls: vec![
                Wall {
                    min: [-HALF - WALL, -HALF - WALL],
                    max: [-HALF, HALF + WALL],
                },
                Wall {
                    min: [-HALF - WALL, -HALF - WALL],
                    max: [HALF, -HALF],
                },
                Wall {
                    min: [-HALF - WALL, HALF],
                    max: [HALF, HALF + WALL],
                },
            ],
            robot_radius: self.robot_radius,
            start: [11.0, 0.0, core::f64::consts::PI],
            goal: GoalSpec {
                at: Some([-9.0, 0.0]),
                motion: None,
                track: None,
                tolerance: 1.0,
            },
            time_limit: 100.0,
            obstacles,
        })
    }

    fn track<R: Rng + ?Sized>(&self, difficulty: Difficulty, rng: &mut R) -> Result<Track, ScenarioError> {
        let (wmin, wmax) = self.waypoints;
        let k = rng.random_range(wmin..=wmax);
        let reach = HALF - 0.5;
        let mut points: Vec<(f64, f64)> = (0..k)
            .map(|_| (rng.random_range(-reach..=reach), rng.random_range(-reach..=reach)))
            .collect();
        points.push(points[0]);
        // The curve's shape does not depend on the keyframe times: build it
        // with unit times, measure each segment, then time it by its speed.
        let unit: Vec<Keyframe> = points
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| Keyframe::new(i as f64, x, y))
            .collect();
        let shape = Track::new(unit, Interpolation::CatmullRom, TrackEnd::Closed)?;
        let (slow, fast) = difficulty.speeds();
        let mut t = 0.0;
        let mut keys = Vec::with_capacity(points.len());
        keys.push(Keyframe::new(0.0, points[0].0, points[0].1));
        for (i, &(x, y)) in points.iter().enumerate().skip(1) {
            let length = arc_length(&shape, (i - 1) as f64);
            let speed = rng.random_range(slow..=fast);
            // Coincident waypoints give a zero-length segment: give it a
            // short pause instead of a zero duration.
            t += (length / speed).max(0.05);
            keys.push(Keyframe::new(t, x, y));
        }
        Ok(Track::new(keys, Interpolation::CatmullRom, TrackEnd::Closed)?)
    }
}

/// Arc length of the unit-time segment starting at `t0`: Simpson's rule
/// with 64 intervals on the speed.
fn arc_length(track: &Track, t0: f64) -> f64 {
    const N: usize = 64;
    let h = 1.0 / N as f64;
    // Inside the segment: a hair off its ends, where the speed is that of
    // the neighbouring segment's formula.
    let speed = |s: f64| track.velocity_at(t0 + s.clamp(1e-12, 1.0 - 1e-12)).norm();
    let mut sum = speed(0.0) + speed(1.0);
    for j in 1..N {
        let w = if j % 2 == 1 { 4.0 } else { 2.0 };
        sum += w * speed(j as f64 * h);
    }
    sum * h / 3.0
}
