//! The unvalidated mirror of [`Bounds`] for `serde(try_from)`:
//! deserialising runs the constructor, so serialised data cannot build a
//! box with `lower >= upper` ([`Budget`](crate::Budget)'s mirror is the one
//! `ddmr_params::settings!` writes).

use crate::{Bounds, OptimizeError};

/// The fields of a [`Bounds`].
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BoundsRaw {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl TryFrom<BoundsRaw> for Bounds {
    type Error = OptimizeError;

    fn try_from(raw: BoundsRaw) -> Result<Self, Self::Error> {
        Bounds::new(raw.lower, raw.upper)
    }
}
