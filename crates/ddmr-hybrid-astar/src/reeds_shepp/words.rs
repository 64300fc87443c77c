//! The word table: the five families, the nine closed-form base words and
//! the 48 words they give under time-flip, reflection and backwards.

use ddmr_kinematics::Direction;

use crate::curve::SegmentKind;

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
pub(super) enum Base {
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
    pub(super) fn pattern(self) -> &'static [SegmentKind] {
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

    pub(super) fn directions(self) -> &'static [Direction] {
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

    pub(super) fn family(self) -> Family {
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
pub(super) struct WordSpec {
    base: Base,
    backwards: bool,
    name: &'static str,
}

/// The twelve (base, backwards) slots; each is used with the four
/// combinations of time-flip and reflection, in the order none, flip,
/// reflect, both. The names are checked against the derived patterns in a test.
pub(super) const SLOTS: [(Base, bool, [&str; 4]); 12] = [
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

pub(super) fn spec(index: usize) -> WordSpec {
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
pub struct Word(pub(super) u8);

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
    pub(super) fn flip(self) -> bool {
        self.0 & 1 == 1
    }

    /// Reflected (left and right swapped).
    pub(super) fn reflect(self) -> bool {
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
    pub(super) fn pattern_array(self) -> ([(SegmentKind, Direction); 5], usize) {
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
