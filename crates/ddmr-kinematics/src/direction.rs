//! [`Direction`]: forward or reverse, the one driving-direction type of the
//! workspace (planned path segments, curve segments, navigation).

use std::fmt;

/// The direction a segment is driven in.
///
/// ```
/// use ddmr::kinematics::Direction;
/// assert_eq!(Direction::Reverse.sign(), -1.0);
/// assert_eq!(Direction::Forward.flipped(), Direction::Reverse);
/// assert_eq!(Direction::default(), Direction::Forward);
/// assert_eq!(Direction::Reverse.to_string(), "reverse");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Direction {
    /// Along the heading (+1).
    #[default]
    Forward,
    /// Against the heading (-1).
    Reverse,
}

impl Direction {
    /// +1 forward, -1 in reverse.
    #[must_use]
    pub fn sign(self) -> f64 {
        match self {
            Self::Forward => 1.0,
            Self::Reverse => -1.0,
        }
    }

    /// The sign character used in curve words: `+` or `-`.
    #[must_use]
    pub fn symbol(self) -> char {
        match self {
            Self::Forward => '+',
            Self::Reverse => '-',
        }
    }

    /// The other direction.
    #[must_use]
    pub fn flipped(self) -> Self {
        match self {
            Self::Forward => Self::Reverse,
            Self::Reverse => Self::Forward,
        }
    }

    /// Whether this is [`Direction::Reverse`].
    #[must_use]
    pub fn is_reverse(self) -> bool {
        self == Self::Reverse
    }
}

impl fmt::Display for Direction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Forward => "forward",
            Self::Reverse => "reverse",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flipping_twice_is_identity_and_negates_the_sign() {
        for d in [Direction::Forward, Direction::Reverse] {
            assert_eq!(d.flipped().flipped(), d);
            assert_eq!(d.flipped().sign(), -d.sign());
            assert_ne!(d.flipped().symbol(), d.symbol());
        }
    }
}
