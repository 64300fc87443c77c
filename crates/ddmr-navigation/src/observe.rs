//! Observing the moving obstacles and the goal: noisy positions at the
//! sensing rate, one Kalman filter per obstacle and one for the goal, and
//! the predictions made from the estimates.

use ddmr_occupancy_grid::{Goal, GridError, Motion, MovingObstacle, Point, World};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::config::NavConfig;
use crate::predict::extrapolate;

mod kalman;
mod turn;

pub use kalman::{Estimate, INITIAL_VELOCITY_STD, MIN_MEASUREMENT_STD};
pub use turn::{MAX_TURN_RATE, MIN_TURN_SPEED, TurnRate};

/// What a robot with a position sensor knows about the moving obstacles and
/// the goal under [`Prediction::Observed`](crate::Prediction::Observed).
///
/// - **Observations.** [`Tracker::observe`] measures, at one time, the
///   position of every moving obstacle whose surface is within the sensing
///   range of the robot's centre ([`NavConfig::sensing_range`]; all of them
///   without a range) and the goal's position (always; a beacon), each
///   coordinate plus Gaussian noise of [`NavConfig::sensing_noise`] metres
///   drawn from a ChaCha8 generator seeded with [`NavConfig::sensing_seed`]
///   (two draws per measurement, x then y; obstacles in index order, then the
///   goal; none when the noise is zero). The navigator observes every
///   [`NavConfig::sensing_period`], first at the start time.
/// - **Association** is perfect: a measurement is tagged with its
///   obstacle's index, and the obstacle's shape and orientation are known
///   (only its motion is estimated).
/// - **Estimation.** Each obstacle and the goal has its own [`Estimate`], a
///   constant-velocity Kalman filter with white-acceleration process noise
///   of density [`NavConfig::process_noise`] and measurement variance
///   `max(sensing_noise, MIN_MEASUREMENT_STD)²`, started at its first
///   sighting with zero velocity and velocity standard deviation
///   [`INITIAL_VELOCITY_STD`].
/// - **Timeout.** A track not measured for longer than
///   [`NavConfig::track_timeout`] is dropped: its obstacle is not predicted
///   until it is seen again, and then starts a new track.
/// - **Prediction.** From time `now` an obstacle is predicted at its
///   estimate carried to `now`, moving on at the estimated velocity in a
///   straight line, its shape dilated by
///   `k σp + (k σv + floor) (t - now)` at time `t >= now`, where `σp` and
///   `σv` are the per-axis standard deviations of the estimate's position
///   and velocity at `now`, `k` is [`NavConfig::growth_sigmas`] and `floor`
///   is [`NavConfig::growth_floor`] (m/s): uncertainty widens the
///   obstacle, and the more the longer the look-ahead, up to
///   `t = now + h` for a [`NavConfig::growth_horizon`] `h`, after which the
///   radius stays as it is then. With [`NavConfig::turn_prediction`] the
///   obstacle moves on a circular arc instead, at the estimated speed and
///   its [`TurnRate`] (the angle between successive filtered velocities
///   over the time between them, clamped to ±[`MAX_TURN_RATE`] and
///   smoothed, from speeds of at least [`MIN_TURN_SPEED`]), for up to 3 s
///   or half a turn, then straight on along the arc's last tangent; the
///   growth is the same. The goal is predicted
///   at its estimate moving at the estimated velocity.
#[derive(Debug, Clone)]
pub struct Tracker {
    range: Option<f64>,
    noise: f64,
    q: f64,
    timeout: f64,
    sigmas: f64,
    floor: f64,
    horizon: Option<f64>,
    turns_on: bool,
    rng: ChaCha8Rng,
    tracks: Vec<Option<Estimate>>,
    turns: Vec<Option<TurnRate>>,
    goal: Option<Estimate>,
}

impl Tracker {
    /// A tracker with no track yet, its generator seeded from `config`.
    pub fn new(config: &NavConfig) -> Self {
        Self {
            range: config.sensing_range(),
            noise: config.sensing_noise(),
            q: config.process_noise(),
            timeout: config.track_timeout(),
            sigmas: config.growth_sigmas(),
            floor: config.growth_floor(),
            horizon: config.growth_horizon(),
            turns_on: config.turn_prediction(),
            rng: ChaCha8Rng::seed_from_u64(config.sensing_seed()),
            tracks: Vec::new(),
            turns: Vec::new(),
            goal: None,
        }
    }

    /// The measurement variance per axis.
    fn r(&self) -> f64 {
        let s = self.noise.max(MIN_MEASUREMENT_STD);
        s * s
    }

    /// A standard normal draw (Box-Muller, one of the pair).
    fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.rng.random::<f64>();
        let u2: f64 = self.rng.random();
        libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(core::f64::consts::TAU * u2)
    }

    /// A noisy measurement of `p`.
    fn measure(&mut self, p: Point) -> Point {
        if self.noise > 0.0 {
            let (ex, ey) = (self.normal(), self.normal());
            Point::new(p.x + self.noise * ex, p.y + self.noise * ey)
        } else {
            p
        }
    }

    /// Observes `world`'s moving obstacles and `goal` at time `t` from the
    /// robot's centre `robot`, and updates (or starts, or drops) the tracks.
    pub fn observe(&mut self, world: &World, goal: &Goal, robot: Point, t: f64) {
        let obstacles = world.obstacles();
        self.tracks.resize(obstacles.len(), None);
        self.turns.resize(obstacles.len(), None);
        let (q, r) = (self.q, self.r());
        for (i, o) in obstacles.iter().enumerate() {
            let seen = self.range.is_none_or(|range| o.distance_at(robot, t) <= range);
            if seen {
                let z = self.measure(o.position_at(t));
                // A track and its turn rate start, and are dropped, together.
                match &mut self.tracks[i] {
                    Some(track) => {
                        track.update(z, t, q, r);
                        if let Some(turn) = &mut self.turns[i] {
                            turn.update(track.velocity(), t);
                        }
                    }
                    slot => {
                        let track = Estimate::new(z, t, r);
                        self.turns[i] = Some(TurnRate::new(track.velocity(), t));
                        *slot = Some(track);
                    }
                }
            } else if self.tracks[i].is_some_and(|track| t - track.last_seen() > self.timeout) {
                self.tracks[i] = None;
                self.turns[i] = None;
            }
        }
        let z = self.measure(goal.position_at(t));
        match &mut self.goal {
            Some(track) => track.update(z, t, q, r),
            slot => *slot = Some(Estimate::new(z, t, r)),
        }
    }

    /// The obstacles' tracks by index (`None`: never seen, or dropped).
    pub fn tracks(&self) -> &[Option<Estimate>] {
        &self.tracks
    }

    /// The obstacles' turn rates by index, beside [`Tracker::tracks`].
    pub fn turn_rates(&self) -> &[Option<TurnRate>] {
        &self.turns
    }

    /// The goal's track (`None` before the first observation).
    pub fn goal_track(&self) -> Option<&Estimate> {
        self.goal.as_ref()
    }

    /// The predicted obstacles from time `now` (see [`Tracker`]): one per
    /// live track (seen within the timeout), with `world`'s shape and
    /// orientation for its index.
    pub fn predicted_obstacles(&self, world: &World, now: f64) -> Vec<MovingObstacle> {
        world
            .obstacles()
            .iter()
            .zip(&self.tracks)
            .zip(&self.turns)
            .filter_map(|((o, track), turn)| {
                let track = track.as_ref()?;
                if now - track.last_seen() > self.timeout {
                    return None;
                }
                let rate = if self.turns_on {
                    turn.map_or(0.0, |t| t.rate())
                } else {
                    0.0
                };
                self.predict_one(o, track, rate, now).ok()
            })
            .collect()
    }

    fn predict_one(
        &self,
        o: &MovingObstacle,
        track: &Estimate,
        turn_rate: f64,
        now: f64,
    ) -> Result<MovingObstacle, GridError> {
        let at = track.predicted(now, self.q);
        let [[pp, _], [_, vv]] = at.covariance();
        let v = at.velocity();
        // A straight line where the arc cannot be drawn (no turn, too slow,
        // or times beyond a track's range), so that no seen obstacle goes
        // unpredicted.
        let motion: Motion = match turn::arc(at.position(), v, turn_rate, now) {
            Some(Ok(track)) => track.into(),
            _ => extrapolate(at.position(), (v.x, v.y), now)?.into(),
        };
        let predicted = MovingObstacle::with_motion(o.shape().clone(), motion).with_orientation(o.orientation())?;
        let rate = self.sigmas * libm::sqrt(vv) + self.floor;
        if rate.is_nan() || rate <= 1e-12 {
            return Ok(predicted);
        }
        // Dilated by k σp at `now`: the growth started k σp / rate earlier.
        let lead = self.sigmas * libm::sqrt(pp) / rate;
        let grown = predicted.with_growth(rate, now - lead)?;
        match self.horizon {
            Some(h) => grown.with_growth_until(now + h),
            None => Ok(grown),
        }
    }

    /// Where the goal is expected at time `t`, seen from `now`: its estimate
    /// moving at the estimated velocity (the goal's true position before the
    /// first observation).
    pub fn predicted_goal(&self, goal: &Goal, now: f64, t: f64) -> Point {
        match &self.goal {
            Some(track) => {
                let at = track.predicted(now, self.q);
                let (p, v) = (at.position(), at.velocity());
                let dt = (t - now).max(0.0);
                Point::new(p.x + v.x * dt, p.y + v.y * dt)
            }
            None => goal.position_at(now),
        }
    }
}

#[cfg(test)]
mod tests;
