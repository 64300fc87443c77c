//! Serde helpers that keep non-finite floats in JSON: a finite number is
//! written as a number, infinity and NaN as the strings `"inf"`, `"-inf"`
//! and `"nan"` (plain JSON has no such numbers, and serde_json would
//! write `null`, which does not read back as an `f64`).

use serde::{Deserialize, Deserializer, Serialize, Serializer};

#[derive(Serialize, Deserialize)]
#[serde(untagged)]
enum Repr {
    Num(f64),
    Str(String),
}

fn to_repr(x: f64) -> Repr {
    if x.is_finite() {
        Repr::Num(x)
    } else if x.is_nan() {
        Repr::Str("nan".into())
    } else if x > 0.0 {
        Repr::Str("inf".into())
    } else {
        Repr::Str("-inf".into())
    }
}

fn from_repr<E: serde::de::Error>(r: Repr) -> Result<f64, E> {
    match r {
        Repr::Num(x) => Ok(x),
        Repr::Str(s) => match s.as_str() {
            "inf" => Ok(f64::INFINITY),
            "-inf" => Ok(f64::NEG_INFINITY),
            "nan" => Ok(f64::NAN),
            _ => Err(E::custom(format!(
                "expected a number, \"inf\", \"-inf\" or \"nan\", got \"{s}\""
            ))),
        },
    }
}

/// For `#[serde(with = "crate::json_float")]` on an `f64` field.
pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    to_repr(*x).serialize(s)
}

/// For `#[serde(with = "crate::json_float")]` on an `f64` field.
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    from_repr(Repr::deserialize(d)?)
}

/// For `#[serde(with = "crate::json_float::vec")]` on a `Vec<f64>` field.
pub mod vec {
    use super::*;

    /// Serialises each element as [`super::serialize`] does.
    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        v.iter().map(|x| to_repr(*x)).collect::<Vec<_>>().serialize(s)
    }

    /// Reads what [`serialize`] wrote.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Vec::<Repr>::deserialize(d)?.into_iter().map(from_repr).collect()
    }
}

/// For `#[serde(with = "crate::json_float::option")]` on an `Option<f64>` field.
pub mod option {
    use super::*;

    /// Serialises `Some(x)` as [`super::serialize`] does, `None` as null.
    pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        v.map(to_repr).serialize(s)
    }

    /// Reads what [`serialize`] wrote.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        Option::<Repr>::deserialize(d)?.map(from_repr).transpose()
    }
}

#[cfg(test)]
mod tests {
    #[derive(serde::Serialize, serde::Deserialize, Debug)]
    struct T {
        #[serde(with = "crate::json_float")]
        a: f64,
        #[serde(with = "crate::json_float::vec")]
        b: Vec<f64>,
        #[serde(with = "crate::json_float::option")]
        c: Option<f64>,
    }

    #[test]
    fn non_finite_round_trip() {
        let t = T {
            a: f64::INFINITY,
            b: vec![1.5, f64::NEG_INFINITY, f64::NAN],
            c: Some(f64::NAN),
        };
        let s = serde_json::to_string(&t).unwrap();
        assert_eq!(s, r#"{"a":"inf","b":[1.5,"-inf","nan"],"c":"nan"}"#);
        let back: T = serde_json::from_str(&s).unwrap();
        assert_eq!(back.a, f64::INFINITY);
        assert_eq!(back.b[..2], [1.5, f64::NEG_INFINITY]);
        assert!(back.b[2].is_nan() && back.c.unwrap().is_nan());
        let err = serde_json::from_str::<T>(r#"{"a":"big","b":[],"c":null}"#).unwrap_err();
        assert!(err.to_string().contains("\"big\""), "{err}");
    }
}
