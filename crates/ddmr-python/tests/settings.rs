//! The planner constructors of the bindings take every setting of the Rust
//! configuration they build, under its Rust name: this reads each one's
//! `#[pyo3(signature = ...)]` in `src/planning/planner.rs` and compares its
//! keyword arguments with the configuration's `SETTINGS`, so a setting
//! added in Rust fails here until Python can set it too. (The grid
//! planners' constructors take only `cost_penalty`.)

use std::collections::BTreeSet;

use ddmr_hybrid_astar::HybridAStarConfig;
use ddmr_sampling_planners::{BiRrtConfig, RrtConfig, RrtStarConfig};

/// The keyword arguments (`name = None`) of the `#[pyo3(signature = ...)]`
/// just before `fn {method}(`.
fn keywords(method: &str) -> BTreeSet<String> {
    let source = include_str!("../src/planning/planner.rs");
    let at = source
        .find(&format!("fn {method}("))
        .unwrap_or_else(|| panic!("no fn {method}"));
    let sig = &source[source[..at].rfind("#[pyo3(signature = (").expect("a signature")..at];
    let sig = &sig[..sig.find("))]").expect("the signature's end")];
    sig.split([',', '('])
        .filter_map(|arg| arg.trim().strip_suffix("= None").map(|name| name.trim().to_owned()))
        .collect()
}

fn names(settings: &[&str]) -> BTreeSet<String> {
    settings.iter().map(|s| (*s).to_owned()).collect()
}

#[test]
fn every_setting_is_a_keyword_argument() {
    assert_eq!(keywords("rrt"), names(RrtConfig::SETTINGS));
    assert_eq!(keywords("birrt"), names(BiRrtConfig::SETTINGS));
    assert_eq!(keywords("rrt_star"), names(RrtStarConfig::SETTINGS));
    assert_eq!(keywords("hybrid_astar"), names(HybridAStarConfig::SETTINGS));
}
