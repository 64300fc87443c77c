//! Reeds-Shepp curves: the shortest paths of a car of turning radius `R`
//! that drives both forward and in reverse (Reeds and Shepp, "Optimal paths
//! for a car that goes both forwards and backwards", Pacific J. Math. 145(2),
//! 1990).
//!
//! Reeds and Shepp show that a shortest path is one of 48 *words* made of at
//! most five segments (arcs `L`/`R` of radius `R`, straight lines `S`), each
//! driven forward (`+`) or in reverse (`-`), with cusps (`|`) where the gear
//! changes. The words fall into five families, each obtained from a few base
//! words by three symmetries: *time-flip* (every gear reversed, which mirrors
//! the goal across the start's lateral axis), *reflection* (left and right
//! swapped, mirroring across the heading axis) and *backwards* (the segments
//! in reverse order). The base words, solved in closed form in the start's
//! frame scaled to a unit radius (paper section 8, formulas 8.1 to 8.11,
//! re-derived here from the circle centres and checked against OMPL), are:
//!
//! | family | base words | words |
//! |---|---|---|
//! | CSC | `L+S+L+` (8.1), `L+S+R+` (8.2) | 8 |
//! | CCC | `L+R-L+` (C\|C\|C), `L+R-L-` (C\|CC, 8.3/8.4) and its backwards `L-R-L+` (CC\|C) | 12 |
//! | CCCC | `L+R+L-R-` (CCu\|CuC, 8.7), `L+R-L-R+` (C\|CuCu\|C, 8.8) | 8 |
//! | CCSC | `L+R-S-L-`, `L+R-S-R-` (C\|C(pi/2)SC, 8.9/8.10) and their backwards (CSC(pi/2)\|C) | 16 |
//! | CCSCC | `L+R-S-L-R+` (C\|C(pi/2)SC(pi/2)\|C, 8.11) | 4 |
//!
//! [`shortest_path`] tries every word and keeps the shortest;
//! [`shortest_length`] does the same without building the path (the
//! Hybrid A* heuristic calls it once per node).
//!
//! ```
//! use ddmr_kinematics::Pose2;
//! use hybrid_astar::reeds_shepp;
//! # fn main() -> Result<(), hybrid_astar::HybridAStarError> {
//! // Parallel parking: one metre to the left, same heading, radius 1 m.
//! let start = Pose2::new(0.0, 0.0, 0.0);
//! let goal = Pose2::new(0.0, 1.0, 0.0);
//! let path = reeds_shepp::shortest_path(start, goal, 1.0).expect("valid input");
//! assert!(path.length() >= 1.0);
//! let poses = path.sample(0.05)?;
//! assert_eq!(poses.last(), Some(&goal));
//! println!("{} of length {:.3} m", path.word().name(), path.length());
//! # Ok(()) }
//! ```

use core::f64::consts::{FRAC_PI_2, PI};

use ddmr_kinematics::{Direction, Pose2, normalize_angle};

use crate::curve::{Chain, CurvePath, SIGN_EPS, Segment, SegmentKind, normalised_goal, valid_inputs};

/// The five families of Reeds-Shepp words.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Family {
    /// Arc, straight, arc (8 words).
    Csc,
    /// Three arcs with one or two cusps: C|C|C, C|CC, CC|C (12 words).
    Ccc,
    /// Four arcs: CCu|CuC and C|CuCu|C (8 words).
    Cccc,
    /// Two arcs (one a quarter circle), a straight and an arc, or the reverse order (16 words).
    Ccsc,
    /// Arc, quarter circle, straight, quarter circle, arc (4 words).
    Ccscc,
}

/// The closed-form base words; every one of the 48 words is one of these under
/// time-flip and reflection.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Base {
    /// 8.1 `L+S+L+`.
    Lsl,
    /// 8.2 `L+S+R+`.
    Lsr,
    /// 8.3 `L+R-L+` (last arc forward).
    LrlCusps,
    /// 8.3/8.4 `L+R-L-` (last arc in reverse), also used backwards.
    LrlOneCusp,
    /// 8.7 `L+R+L-R-`.
    LrlrU,
    /// 8.8 `L+R-L-R+`.
    LrlrM,
    /// 8.9 `L+R-S-L-`, also used backwards.
    Lrsl,
    /// 8.10 `L+R-S-R-`, also used backwards.
    Lrsr,
    /// 8.11 `L+R-S-L-R+`.
    Lrslr,
}

impl Base {
    fn pattern(self) -> &'static [SegmentKind] {
        use SegmentKind::{Left as L, Right as R, Straight as S};
        match self {
            Self::Lsl => &[L, S, L],
            Self::Lsr => &[L, S, R],
            Self::LrlCusps | Self::LrlOneCusp => &[L, R, L],
            Self::LrlrU | Self::LrlrM => &[L, R, L, R],
            Self::Lrsl => &[L, R, S, L],
            Self::Lrsr => &[L, R, S, R],
            Self::Lrslr => &[L, R, S, L, R],
        }
    }

    fn directions(self) -> &'static [Direction] {
        use Direction::{Forward as F, Reverse as B};
        match self {
            Self::Lsl | Self::Lsr => &[F, F, F],
            Self::LrlCusps => &[F, B, F],
            Self::LrlOneCusp => &[F, B, B],
            Self::LrlrU => &[F, F, B, B],
            Self::LrlrM => &[F, B, B, F],
            Self::Lrsl | Self::Lrsr => &[F, B, B, B],
            Self::Lrslr => &[F, B, B, B, F],
        }
    }

    fn family(self) -> Family {
        match self {
            Self::Lsl | Self::Lsr => Family::Csc,
            Self::LrlCusps | Self::LrlOneCusp => Family::Ccc,
            Self::LrlrU | Self::LrlrM => Family::Cccc,
            Self::Lrsl | Self::Lrsr => Family::Ccsc,
            Self::Lrslr => Family::Ccscc,
        }
    }
}

/// One row of the word table: a base word and the symmetries applied to it.
#[derive(Debug, Clone, Copy)]
struct WordSpec {
    base: Base,
    backwards: bool,
    name: &'static str,
}

/// The twelve (base, backwards) slots; each is used with the four
/// combinations of time-flip and reflection, in the order none, flip,
/// reflect, both. The names are checked against the derived patterns in a test.
const SLOTS: [(Base, bool, [&str; 4]); 12] = [
    (Base::Lsl, false, ["L+S+L+", "L-S-L-", "R+S+R+", "R-S-R-"]),
    (Base::Lsr, false, ["L+S+R+", "L-S-R-", "R+S+L+", "R-S-L-"]),
    (Base::LrlCusps, false, ["L+R-L+", "L-R+L-", "R+L-R+", "R-L+R-"]),
    (Base::LrlOneCusp, false, ["L+R-L-", "L-R+L+", "R+L-R-", "R-L+R+"]),
    (Base::LrlOneCusp, true, ["L-R-L+", "L+R+L-", "R-L-R+", "R+L+R-"]),
    (Base::LrlrU, false, ["L+R+L-R-", "L-R-L+R+", "R+L+R-L-", "R-L-R+L+"]),
    (Base::LrlrM, false, ["L+R-L-R+", "L-R+L+R-", "R+L-R-L+", "R-L+R+L-"]),
    (Base::Lrsl, false, ["L+R-S-L-", "L-R+S+L+", "R+L-S-R-", "R-L+S+R+"]),
    (Base::Lrsr, false, ["L+R-S-R-", "L-R+S+R+", "R+L-S-L-", "R-L+S+L+"]),
    (Base::Lrsl, true, ["L-S-R-L+", "L+S+R+L-", "R-S-L-R+", "R+S+L+R-"]),
    (Base::Lrsr, true, ["R-S-R-L+", "R+S+R+L-", "L-S-L-R+", "L+S+L+R-"]),
    (
        Base::Lrslr,
        false,
        ["L+R-S-L-R+", "L-R+S+L+R-", "R+L-S-R-L+", "R-L+S+R+L-"],
    ),
];

fn spec(index: usize) -> WordSpec {
    let (base, backwards, names) = SLOTS[index / 4];
    WordSpec {
        base,
        backwards,
        name: names[index % 4],
    }
}

/// One of the 48 Reeds-Shepp words, e.g. `L+R-S-L-` (left forward, cusp,
/// right in reverse for a quarter circle, straight in reverse, left in reverse).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Word(u8);

impl Word {
    /// The number of words.
    pub const COUNT: usize = 48;

    /// Every word, each once.
    pub fn all() -> impl Iterator<Item = Word> {
        // COUNT fits in u8.
        (0..48u8).map(Word)
    }

    /// The word's name: steering letter and gear sign per segment, e.g. `"L+S+R+"`.
    #[must_use]
    pub fn name(self) -> &'static str {
        spec(usize::from(self.0)).name
    }

    /// The family the word belongs to.
    #[must_use]
    pub fn family(self) -> Family {
        spec(usize::from(self.0)).base.family()
    }

    /// Time-flipped (all gears reversed).
    fn flip(self) -> bool {
        self.0 & 1 == 1
    }

    /// Reflected (left and right swapped).
    fn reflect(self) -> bool {
        self.0 & 2 == 2
    }

    /// The steering and direction of each segment, derived from the base word and
    /// the symmetries (not from the name).
    #[must_use]
    pub fn pattern(self) -> Vec<(SegmentKind, Direction)> {
        let (arr, n) = self.pattern_array();
        arr[..n].to_vec()
    }

    /// [`pattern`](Self::pattern) without allocating.
    fn pattern_array(self) -> ([(SegmentKind, Direction); 5], usize) {
        let spec = spec(usize::from(self.0));
        let kinds = spec.base.pattern();
        let directions = spec.base.directions();
        let n = kinds.len();
        let mut out = [(SegmentKind::Straight, Direction::Forward); 5];
        for (i, slot) in out.iter_mut().enumerate().take(n) {
            let j = if spec.backwards { n - 1 - i } else { i };
            let k = if self.reflect() { kinds[j].reflected() } else { kinds[j] };
            let g = if self.flip() {
                directions[j].flipped()
            } else {
                directions[j]
            };
            *slot = (k, g);
        }
        (out, n)
    }
}

impl core::fmt::Display for Word {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// A Reeds-Shepp path between two poses: its [`Word`] and its segments, in
/// metres (accessors, evaluation and sampling on [`CurvePath`]).
pub type ReedsSheppPath = CurvePath<Word>;

/// The unit-radius problem, seen through one combination of the symmetries,
/// with the two circle-centre offsets every base word starts from.
#[derive(Debug, Clone, Copy)]
struct Frame {
    phi: f64,
    /// Goal's left centre minus the start's left centre `(0, 1)`, and its norm.
    ll: (f64, f64, f64),
    /// Goal's right centre minus the start's left centre, and its norm.
    lr: (f64, f64, f64),
    /// Polar angles of `ll` and `lr`, computed on first use.
    ll_theta: Option<f64>,
    lr_theta: Option<f64>,
}

impl Frame {
    fn new(x: f64, y: f64, phi: f64, sin_phi: f64, cos_phi: f64) -> Self {
        let ll = (x - sin_phi, y - 1.0 + cos_phi);
        let lr = (x + sin_phi, y - 1.0 - cos_phi);
        Self {
            phi,
            ll: (ll.0, ll.1, (ll.0 * ll.0 + ll.1 * ll.1).sqrt()),
            lr: (lr.0, lr.1, (lr.0 * lr.0 + lr.1 * lr.1).sqrt()),
            ll_theta: None,
            lr_theta: None,
        }
    }

    /// The four frames of one problem: none, time-flip `(x, y, phi) -> (-x, y, -phi)`,
    /// reflection `(x, y, phi) -> (x, -y, -phi)`, both `(x, y, phi) -> (-x, -y, phi)`.
    fn symmetries(x: f64, y: f64, phi: f64, s: f64, c: f64) -> [Self; 4] {
        [
            Self::new(x, y, phi, s, c),
            Self::new(-x, y, -phi, -s, c),
            Self::new(x, -y, -phi, -s, c),
            Self::new(-x, -y, phi, s, c),
        ]
    }

    fn ll_theta(&mut self) -> f64 {
        let (xi, eta, _) = self.ll;
        *self.ll_theta.get_or_insert_with(|| eta.atan2(xi))
    }

    fn lr_theta(&mut self) -> f64 {
        let (xi, eta, _) = self.lr;
        *self.lr_theta.get_or_insert_with(|| eta.atan2(xi))
    }
}

#[inline]
fn nonneg(v: f64) -> bool {
    v >= -SIGN_EPS
}

#[inline]
fn nonpos(v: f64) -> bool {
    v <= SIGN_EPS
}

/// `L+R-L?`: the CCC words share one solution; the last arc's sign tells
/// C|C|C from C|CC.
#[inline]
fn solve_ccc(f: &mut Frame, bound: f64) -> Option<(f64, f64, f64)> {
    // Three tangent circles, L R L: the outer centres are 4 |sin(u/2)| apart
    // and the middle arc is driven in reverse.
    let rho = f.ll.2;
    if rho > 4.0 {
        return None;
    }
    let u = -2.0 * (0.25 * rho).min(1.0).asin();
    // t + v = phi + u (mod 2 pi).
    if -u + normalize_angle(f.phi + u).abs() >= bound {
        return None;
    }
    let t = normalize_angle(f.ll_theta() + 0.5 * u + PI);
    let v = normalize_angle(f.phi - t + u);
    nonneg(t).then_some((t, u, v))
}

/// Signed segment lengths (unit radius) of a base word, in the base word's
/// order; `None` when the base word does not connect the frame's goal, or
/// when it cannot be shorter than `bound`.
///
/// Every formula follows from the circle centres: a left arc from the
/// origin keeps its centre at `(0, 1)`, a cusp or tangency between two arcs
/// puts their centres 2 apart, and a straight moves the current centre
/// along the heading. Arcs are taken in (-pi, pi] (Reeds and Shepp show no
/// arc of a shortest path is longer).
#[inline]
fn solve_base(base: Base, f: &mut Frame, bound: f64) -> Option<[f64; 5]> {
    match base {
        Base::Lsl => {
            // The straight joins the two left centres.
            let u = f.ll.2;
            // t + v = phi (mod 2 pi), so |t| + |v| >= |phi|.
            if u + f.phi.abs() >= bound {
                return None;
            }
            let t = f.ll_theta();
            let v = normalize_angle(f.phi - t);
            (nonneg(t) && nonneg(v)).then_some([t, u, v, 0.0, 0.0])
        }
        Base::Lsr => {
            // Inner tangent between the start's left and the goal's right circle.
            let rho = f.lr.2;
            if rho < 2.0 {
                return None;
            }
            let u = (rho * rho - 4.0).sqrt();
            // t - v = phi (mod 2 pi).
            if u + f.phi.abs() >= bound {
                return None;
            }
            let t = normalize_angle(f.lr_theta() + 2.0f64.atan2(u));
            let v = normalize_angle(t - f.phi);
            (nonneg(t) && nonneg(v)).then_some([t, u, v, 0.0, 0.0])
        }
        Base::LrlCusps => {
            let (t, u, v) = solve_ccc(f, bound)?;
            nonneg(v).then_some([t, u, v, 0.0, 0.0])
        }
        Base::LrlOneCusp => {
            let (t, u, v) = solve_ccc(f, bound)?;
            nonpos(v).then_some([t, u, v, 0.0, 0.0])
        }
        Base::LrlrU => {
            // L(t) R(u) L(-u) R(v): the start's left and the goal's right
            // centres are 2 (2 cos u - 1) apart.
            let cu = 0.25 * (2.0 + f.lr.2);
            if cu > 1.0 {
                return None;
            }
            let u = cu.acos();
            // t - v = phi + 2u (mod 2 pi).
            if 2.0 * u + normalize_angle(f.phi + 2.0 * u).abs() >= bound {
                return None;
            }
            let t = normalize_angle(f.lr_theta() + FRAC_PI_2 + u);
            let v = normalize_angle(t - 2.0 * u - f.phi);
            (nonneg(t) && nonpos(v)).then_some([t, u, -u, v, 0.0])
        }
        Base::LrlrM => {
            // L(t) R(s) L(s) R(v), s <= 0: the centres are 2 |2 - e^{-is}| apart.
            let rho = f.lr.2;
            let cs = (20.0 - rho * rho) / 16.0;
            if !(-1.0..=1.0).contains(&cs) {
                return None;
            }
            let s = -cs.acos();
            // t - v = phi (mod 2 pi).
            if -2.0 * s + f.phi.abs() >= bound {
                return None;
            }
            let (ss, cs) = s.sin_cos();
            let t = normalize_angle(f.lr_theta() + FRAC_PI_2 - ss.atan2(2.0 - cs));
            let v = normalize_angle(t - f.phi);
            (nonneg(t) && nonneg(v)).then_some([t, s, s, v, 0.0])
        }
        Base::Lrsl => {
            // L(t) R(-pi/2) S(u) L(v): centre offset e^{it} (-2 + i (u - 2)).
            let rho = f.ll.2;
            if rho < 2.0 {
                return None;
            }
            let r = (rho * rho - 4.0).sqrt();
            let u = 2.0 - r;
            // t + v = phi - pi/2 (mod 2 pi).
            if !nonpos(u) || FRAC_PI_2 - u + normalize_angle(f.phi - FRAC_PI_2).abs() >= bound {
                return None;
            }
            let t = normalize_angle(f.ll_theta() + r.atan2(-2.0));
            let v = normalize_angle(f.phi - t - FRAC_PI_2);
            (nonneg(t) && nonpos(v)).then_some([t, -FRAC_PI_2, u, v, 0.0])
        }
        Base::Lrsr => {
            // L(t) R(-pi/2) S(u) R(v): centre offset e^{i(t + pi/2)} (u - 2).
            let rho = f.lr.2;
            if rho < 2.0 {
                return None;
            }
            let u = 2.0 - rho;
            // t - v = phi - pi/2 (mod 2 pi).
            if FRAC_PI_2 - u + normalize_angle(f.phi - FRAC_PI_2).abs() >= bound {
                return None;
            }
            let t = normalize_angle(f.lr_theta() + FRAC_PI_2);
            let v = normalize_angle(t + FRAC_PI_2 - f.phi);
            (nonneg(t) && nonpos(v)).then_some([t, -FRAC_PI_2, u, v, 0.0])
        }
        Base::Lrslr => {
            // L(t) R(-pi/2) S(u) L(-pi/2) R(v): centre offset e^{it} (-2 + i (u - 4)).
            let rho = f.lr.2;
            if rho < 2.0 {
                return None;
            }
            let u = 4.0 - (rho * rho - 4.0).sqrt();
            // t - v = phi (mod 2 pi).
            if !nonpos(u) || PI - u + f.phi.abs() >= bound {
                return None;
            }
            let t = normalize_angle(f.lr_theta() - (u - 4.0).atan2(-2.0));
            let v = normalize_angle(t - f.phi);
            (nonneg(t) && nonneg(v)).then_some([t, -FRAC_PI_2, u, -FRAC_PI_2, v])
        }
    }
}

/// Calls `visit(word, params)` for every word that connects the unit-radius
/// goal `(x, y, phi)`, in the order of [`Word::all`]; `params` are the word's
/// signed segment lengths in driving order (unit radius). `visit` returns a
/// bound: words that cannot be shorter than it may be skipped.
#[inline]
fn search(x: f64, y: f64, phi: f64, mut visit: impl FnMut(Word, &[f64]) -> f64) {
    let (s, c) = phi.sin_cos();
    let mut direct = Frame::symmetries(x, y, phi, s, c);
    // The reversed path's goal: the start seen from the goal, time-flipped.
    let (xb, yb) = (x * c + y * s, x * s - y * c);
    let mut back = Frame::symmetries(xb, yb, phi, s, c);
    let mut bound = f64::INFINITY;
    for (slot, &(base, backwards, _)) in SLOTS.iter().enumerate() {
        let frames = if backwards { &mut back } else { &mut direct };
        let n = base.pattern().len();
        for (sym, f) in frames.iter_mut().enumerate() {
            if let Some(mut p) = solve_base(base, f, bound) {
                let p = &mut p[..n];
                if backwards {
                    p.reverse();
                }
                if sym & 1 == 1 {
                    for v in p.iter_mut() {
                        *v = -*v;
                    }
                }
                // slot < 12 and sym < 4, so the index fits in u8.
                #[allow(clippy::cast_possible_truncation)]
                let word = Word((slot * 4 + sym) as u8);
                bound = visit(word, p);
            }
        }
    }
}

fn build(word: Word, params: &[f64], start: Pose2, goal: Pose2, radius: f64) -> ReedsSheppPath {
    let (pattern, _) = word.pattern_array();
    let mut segments = [Segment {
        kind: SegmentKind::Straight,
        direction: Direction::Forward,
        length: 0.0,
    }; 5];
    for (i, (&p, &(kind, direction))) in params.iter().zip(pattern.iter()).enumerate() {
        // A value of the wrong sign can only be rounding noise around zero
        // (the solvers reject anything larger).
        let length = if p * direction.sign() >= 0.0 {
            p.abs() * radius
        } else {
            0.0
        };
        segments[i] = Segment {
            kind,
            direction,
            length,
        };
    }
    ReedsSheppPath {
        word,
        chain: Chain {
            start,
            goal,
            radius,
            segments,
            count: params.len(),
        },
    }
}

fn total(params: &[f64]) -> f64 {
    params.iter().map(|v| v.abs()).sum()
}

/// The shortest Reeds-Shepp path from `start` to `goal` for a turning radius in metres.
///
/// Returns `None` only for invalid input: a non-finite pose component, or a
/// radius that is not a finite number greater than zero. Ties between words
/// are broken by the word order of [`Word::all`].
#[must_use]
pub fn shortest_path(start: Pose2, goal: Pose2, turning_radius: f64) -> Option<ReedsSheppPath> {
    if !valid_inputs(&start, &goal, turning_radius) {
        return None;
    }
    let (x, y, phi) = normalised_goal(&start, &goal, turning_radius);
    let mut best: Option<(f64, Word, [f64; 5], usize)> = None;
    search(x, y, phi, |word, p| {
        let len = total(p);
        if best.is_none_or(|(b, ..)| len < b) {
            let mut arr = [0.0; 5];
            arr[..p.len()].copy_from_slice(p);
            best = Some((len, word, arr, p.len()));
        }
        best.map_or(f64::INFINITY, |(b, ..)| b)
    });
    best.map(|(_, word, p, n)| build(word, &p[..n], start, goal, turning_radius))
}

/// The length of the shortest Reeds-Shepp path, in metres, without building it.
///
/// `None` for invalid input, as [`shortest_path`].
#[must_use]
pub fn shortest_length(start: Pose2, goal: Pose2, turning_radius: f64) -> Option<f64> {
    if !valid_inputs(&start, &goal, turning_radius) {
        return None;
    }
    let (x, y, phi) = normalised_goal(&start, &goal, turning_radius);
    Some(unit_shortest_length(x, y, phi) * turning_radius)
}

/// The shortest length for the unit-radius problem from the origin to `(x, y, phi)`.
#[inline]
pub(crate) fn unit_shortest_length(x: f64, y: f64, phi: f64) -> f64 {
    let mut best = f64::INFINITY;
    search(x, y, phi, |_, p| {
        best = best.min(total(p));
        best
    });
    best
}

/// The path of one given word from `start` to `goal`, if that word connects them.
///
/// `None` also for invalid input, as [`shortest_path`].
#[must_use]
pub fn path_for_word(start: Pose2, goal: Pose2, turning_radius: f64, word: Word) -> Option<ReedsSheppPath> {
    all_paths(start, goal, turning_radius)
        .into_iter()
        .find(|p| p.word == word)
}

/// Every word that connects `start` to `goal`, each as a path (in the order of
/// [`Word::all`]); empty for invalid input.
#[must_use]
pub fn all_paths(start: Pose2, goal: Pose2, turning_radius: f64) -> Vec<ReedsSheppPath> {
    if !valid_inputs(&start, &goal, turning_radius) {
        return Vec::new();
    }
    let (x, y, phi) = normalised_goal(&start, &goal, turning_radius);
    let mut out = Vec::new();
    search(x, y, phi, |word, p| {
        out.push(build(word, p, start, goal, turning_radius));
        f64::INFINITY
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::HybridAStarError;
    use approx::assert_abs_diff_eq;
    use ddmr_kinematics::{ParamError, validate::Expected};
    use std::collections::HashSet;

    fn pattern_name(word: Word) -> String {
        word.pattern()
            .iter()
            .flat_map(|(k, g)| [k.letter(), g.symbol()])
            .collect()
    }

    #[test]
    fn forty_eight_distinct_words_named_after_their_patterns() {
        let names: HashSet<String> = Word::all().map(pattern_name).collect();
        assert_eq!(names.len(), Word::COUNT);
        for w in Word::all() {
            assert_eq!(w.name(), pattern_name(w), "word {}", w.0);
        }
        let count = |fam| Word::all().filter(|w| w.family() == fam).count();
        assert_eq!(count(Family::Csc), 8);
        assert_eq!(count(Family::Ccc), 12);
        assert_eq!(count(Family::Cccc), 8);
        assert_eq!(count(Family::Ccsc), 16);
        assert_eq!(count(Family::Ccscc), 4);
    }

    #[test]
    fn straight_ahead_is_a_straight_line() {
        let p = shortest_path(Pose2::default(), Pose2::new(5.0, 0.0, 0.0), 1.0).expect("valid");
        assert_abs_diff_eq!(p.length(), 5.0, epsilon = 1e-12);
        assert_eq!(p.cusps(), 0);
    }

    #[test]
    fn straight_behind_is_a_reverse_line() {
        let p = shortest_path(Pose2::default(), Pose2::new(-3.0, 0.0, 0.0), 2.0).expect("valid");
        assert_abs_diff_eq!(p.length(), 3.0, epsilon = 1e-12);
        assert!(
            p.segments()
                .iter()
                .all(|s| s.length == 0.0 || s.direction == Direction::Reverse)
        );
    }

    #[test]
    fn half_circle_to_the_left() {
        // Goal diametrically opposite on the left circle, heading reversed: pi R.
        let p = shortest_path(Pose2::default(), Pose2::new(0.0, 4.0, PI), 2.0).expect("valid");
        assert_abs_diff_eq!(p.length(), 2.0 * PI, epsilon = 1e-9);
    }

    #[test]
    fn same_pose_has_zero_length() {
        let a = Pose2::new(1.0, 2.0, 0.3);
        let p = shortest_path(a, a, 1.5).expect("valid");
        assert_abs_diff_eq!(p.length(), 0.0, epsilon = 1e-12);
        assert_eq!(p.sample(0.1).expect("valid step"), vec![a]);
    }

    #[test]
    fn invalid_input_gives_none_or_error() {
        let a = Pose2::default();
        let b = Pose2::new(1.0, 1.0, 1.0);
        assert!(shortest_path(a, b, 0.0).is_none());
        assert!(shortest_path(a, b, -1.0).is_none());
        assert!(shortest_path(a, b, f64::NAN).is_none());
        assert!(shortest_path(a, b, f64::INFINITY).is_none());
        assert!(shortest_path(Pose2::new(f64::NAN, 0.0, 0.0), b, 1.0).is_none());
        assert!(shortest_path(a, Pose2::new(0.0, f64::INFINITY, 0.0), 1.0).is_none());
        assert!(shortest_length(a, Pose2::new(0.0, 0.0, f64::NAN), 1.0).is_none());
        assert!(all_paths(a, b, -2.0).is_empty());
        let p = shortest_path(a, b, 1.0).expect("valid");
        assert!(matches!(
            p.sample(0.0),
            Err(HybridAStarError::Param(ParamError {
                expected: Expected::Positive,
                ..
            }))
        ));
        assert!(matches!(
            p.sample(-1.0),
            Err(HybridAStarError::Param(ParamError {
                expected: Expected::Positive,
                ..
            }))
        ));
        assert!(matches!(
            p.sample(f64::NAN),
            Err(HybridAStarError::Param(ParamError {
                expected: Expected::Finite,
                ..
            }))
        ));
        assert!(matches!(p.sample(1e-300), Err(HybridAStarError::TooManySamples { .. })));
    }
}
