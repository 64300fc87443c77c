//! docs/architecture.md's dependency table is the rule: every workspace
//! crate's normal dependencies on other workspace crates (as `cargo
//! metadata` reads the Cargo.toml files) must be among those the table
//! allows, the table must list every workspace crate, and the table itself
//! must be layered: a crate may only be allowed crates of a lower layer.

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

/// `crate -> allowed workspace dependencies`, parsed from the table.
fn allowed() -> BTreeMap<String, BTreeSet<String>> {
    let doc = include_str!("../docs/architecture.md");
    let mut rules = BTreeMap::new();
    for line in doc.lines() {
        let cells: Vec<&str> = line.trim().trim_matches('|').split('|').map(str::trim).collect();
        if cells.len() != 3 || !cells[0].starts_with('`') {
            continue;
        }
        let name = cells[0].trim_matches('`').to_owned();
        let deps = cells[2]
            .split(',')
            .map(|d| d.trim().trim_matches('`').to_owned())
            .filter(|d| !d.is_empty() && d != "—")
            .collect();
        rules.insert(name, deps);
    }
    rules
}

/// `crate -> workspace crates in its [dependencies]`, from cargo metadata.
fn actual() -> BTreeMap<String, BTreeSet<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let out = Command::new(cargo)
        .args(["metadata", "--no-deps", "--format-version", "1", "--offline"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON");
    let packages = meta["packages"].as_array().expect("packages");
    let members: BTreeSet<String> = packages
        .iter()
        .map(|p| p["name"].as_str().expect("name").to_owned())
        .collect();
    packages
        .iter()
        .map(|p| {
            let deps = p["dependencies"]
                .as_array()
                .expect("dependencies")
                .iter()
                .filter(|d| d["kind"].is_null()) // normal dependencies only
                .map(|d| d["name"].as_str().expect("name").to_owned())
                .filter(|d| members.contains(d))
                .collect();
            (p["name"].as_str().expect("name").to_owned(), deps)
        })
        .collect()
}

/// `crate -> layer` (`None` for the facade and the bindings, which sit on
/// top of every layer), parsed from the table.
fn layers() -> BTreeMap<String, Option<u32>> {
    include_str!("../docs/architecture.md")
        .lines()
        .filter_map(|line| {
            let cells: Vec<&str> = line.trim().trim_matches('|').split('|').map(str::trim).collect();
            (cells.len() == 3 && cells[0].starts_with('`'))
                .then(|| (cells[0].trim_matches('`').to_owned(), cells[1].parse().ok()))
        })
        .collect()
}

#[test]
fn the_table_is_layered() {
    let layers = layers();
    for (name, deps) in allowed() {
        let Some(own) = layers[&name] else { continue };
        for dep in deps {
            let theirs = layers.get(&dep).copied().flatten();
            assert!(
                theirs.is_some_and(|l| l < own),
                "{name} (layer {own}) may depend on {dep} (layer {theirs:?}): only lower layers are allowed"
            );
        }
    }
    let facade_like = layers.values().filter(|l| l.is_none()).count();
    assert_eq!(facade_like, 2, "the facade and the bindings: {layers:?}");
}

#[test]
fn cargo_toml_files_follow_the_architecture_table() {
    let rules = allowed();
    let actual = actual();
    assert!(rules.len() >= 9, "the table was not found: {rules:?}");
    for (name, deps) in &actual {
        let Some(ok) = rules.get(name) else {
            panic!("{name} is a workspace crate but has no row in docs/architecture.md");
        };
        let extra: Vec<_> = deps.difference(ok).collect();
        assert!(
            extra.is_empty(),
            "{name} depends on {extra:?}, which docs/architecture.md does not allow"
        );
    }
    for name in rules.keys() {
        assert!(
            actual.contains_key(name),
            "docs/architecture.md lists {name}, which is not a workspace crate"
        );
    }
}
