//! The README's table of planners and their capabilities is what the
//! planners declare (`Planner::capabilities`), row for row, and lists every
//! registered planner.

use ddmr::occupancy_grid::Capabilities;

/// `(label, id) -> capability names`, parsed from the README's table.
fn readme_rows() -> Vec<(String, Vec<&'static str>)> {
    let readme = include_str!("../README.md");
    let start = readme
        .find("| planner (id) |")
        .expect("the README has the capabilities table");
    let mut lines = readme[start..].lines();
    let header: Vec<String> = lines
        .next()
        .map(|h| h.trim_matches('|').split('|').map(|c| c.trim().to_owned()).collect())
        .unwrap_or_default();
    assert_eq!(
        header[1..],
        Capabilities::ALL_NAMES.map(|n| n.to_owned()),
        "column order"
    );
    lines
        .skip(1)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split('|').map(str::trim).collect();
            let id = cells[0].rsplit('`').nth(1).expect("an id in backquotes").to_owned();
            let names = Capabilities::ALL_NAMES
                .iter()
                .zip(&cells[1..])
                .filter(|(_, c)| **c == "yes")
                .map(|(n, _)| *n)
                .collect();
            (id, names)
        })
        .collect()
}

#[test]
fn readme_table_matches_the_declarations() {
    let rows = readme_rows();
    let registered: Vec<_> = ddmr::planners::planners().collect();
    assert_eq!(rows.len(), registered.len(), "one row per registered planner");
    for (row, entry) in rows.iter().zip(&registered) {
        assert_eq!(row.0, entry.id, "rows in registry order");
        assert_eq!(row.1, entry.capabilities().names(), "{}", entry.id);
    }
}
