//! The check that every setting of a configuration declared with
//! [`settings!`](crate::settings) is serialised, replayed and tested
//! (feature `testing`, for the crates' `tests/suite/serde_roundtrip.rs`).

use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::{Value, json};

/// One setting's case: its name, a valid value other than its default,
/// and an invalid value with the parameter its error names (`None`: an
/// infallible setting).
pub type SettingCase = (&'static str, Value, Option<(Value, &'static str)>);

/// Fails when a setting lacks a serialised field, a replayed setter or a
/// case: `settings` (the configuration's `SETTINGS`) and the serialised
/// keys of `full` (a configuration with every field serialised, e.g. with
/// `skip_serializing_if` fields set) name the same settings, the cases name
/// them in `settings`' order, each valid value read alone changes the
/// configuration (so its setter is replayed), and each invalid one is
/// rejected with an error that starts with its parameter's name (the
/// setter's [`ParamError`](crate::ParamError)).
///
/// # Panics
/// On the first of these that does not hold, naming the setting.
pub fn check_settings<C>(settings: &[&str], full: &C, cases: &[SettingCase])
where
    C: Serialize + DeserializeOwned + Default + PartialEq + std::fmt::Debug,
{
    let serialised = serde_json::to_value(full).expect("the configuration serialises");
    let keys: Vec<&str> = serialised
        .as_object()
        .expect("the configuration serialises as a record")
        .keys()
        .map(String::as_str)
        .collect();
    let mut sorted = settings.to_vec();
    sorted.sort_unstable();
    assert_eq!(keys, sorted, "serialised fields (sorted) vs SETTINGS");
    let named: Vec<&str> = cases.iter().map(|c| c.0).collect();
    assert_eq!(named, settings, "every setting needs a case, in SETTINGS' order");
    for (name, valid, invalid) in cases {
        let read: C =
            serde_json::from_value(json!({ *name: valid })).unwrap_or_else(|e| panic!("{name} = {valid}: {e}"));
        assert_ne!(read, C::default(), "{name} = {valid} is not replayed");
        if let Some((bad, param)) = invalid {
            let err = serde_json::from_value::<C>(json!({ *name: bad }))
                .expect_err(name)
                .to_string();
            assert!(err.starts_with(&format!("{param} must be ")), "{name} = {bad}: {err}");
        }
    }
}
