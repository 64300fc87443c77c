//! `serde` support for the planner configurations: each travels as a flat
//! record of its fields, any of which may be left out (taking the
//! `Default` value), and deserialising runs the `with_*` setters, so a
//! value they reject is rejected with their message.

use serde::{Deserialize, Serialize};

use crate::config::Common;
use crate::{BiRrtConfig, ConfigError, RrtConfig, RrtStarConfig};

/// Declares the flat serialised form `$raw` of `$config`: the shared fields
/// plus the parenthesised extra fields (`(name: type => setter)`, with a
/// `?` after a fallible setter), converted both ways.
macro_rules! raw_config {
    ($raw:ident, $config:ident, { $(($field:ident : $ty:ty => $setter:ident $($q:tt)?)),* }) => {
        /// The serialised fields of the configuration.
        #[derive(Serialize, Deserialize)]
        #[serde(default, deny_unknown_fields)]
        pub(crate) struct $raw {
            max_connection_distance: f64,
            validation_distance: f64,
            max_nodes: usize,
            shortcut: bool,
            $($field: $ty,)*
        }

        impl Default for $raw {
            fn default() -> Self {
                $config::default().into()
            }
        }

        impl From<$config> for $raw {
            fn from(c: $config) -> Self {
                let Common { max_connection_distance, validation_distance, max_nodes, shortcut } = c.common;
                Self { max_connection_distance, validation_distance, max_nodes, shortcut, $($field: c.$field,)* }
            }
        }

        impl TryFrom<$raw> for $config {
            type Error = ConfigError;

            fn try_from(raw: $raw) -> Result<Self, Self::Error> {
                let config = $config::default()
                    .with_max_connection_distance(raw.max_connection_distance)?
                    .with_validation_distance(raw.validation_distance)?
                    .with_max_nodes(raw.max_nodes)?
                    .with_shortcut(raw.shortcut);
                $(let config = config.$setter(raw.$field)$($q)?;)*
                Ok(config)
            }
        }
    };
}

raw_config!(RrtConfigRaw, RrtConfig, { (goal_bias: f64 => with_goal_bias?) });
raw_config!(BiRrtConfigRaw, BiRrtConfig, { (connect_heuristic: bool => with_connect_heuristic) });
raw_config!(RrtStarConfigRaw, RrtStarConfig, {
    (goal_bias: f64 => with_goal_bias?),
    (rewire_factor: f64 => with_rewire_factor?),
    (stop_at_first_solution: bool => with_stop_at_first_solution),
    (k_nearest: bool => with_k_nearest)
});
