//! Markdown tables for REPORT.md.

use std::fmt::Write as _;

/// A Markdown table: a header row and rows of cells.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// Column headers.
    pub headers: Vec<String>,
    /// Rows; each has as many cells as there are headers.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// An empty table with the given headers.
    pub fn new<S: Into<String>, I: IntoIterator<Item = S>>(headers: I) -> Self {
        Self {
            headers: headers.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row (cells beyond the header count are dropped, missing ones left empty).
    pub fn push<S: Into<String>, I: IntoIterator<Item = S>>(&mut self, cells: I) {
        let mut row: Vec<String> = cells.into_iter().map(Into::into).collect();
        row.resize(self.headers.len(), String::new());
        self.rows.push(row);
    }

    /// The table in GitHub-flavoured Markdown (`|` in cells escaped).
    pub fn to_markdown(&self) -> String {
        let esc = |s: &str| s.replace('|', "\\|");
        let mut out = String::new();
        let line = |cells: &[String]| format!("| {} |\n", cells.iter().map(|c| esc(c)).collect::<Vec<_>>().join(" | "));
        out.push_str(&line(&self.headers));
        let _ = writeln!(out, "|{}", "---|".repeat(self.headers.len()));
        for r in &self.rows {
            out.push_str(&line(r));
        }
        out
    }

    /// Parses a table written by [`Table::to_markdown`] back (for tests that
    /// recompute REPORT.md from results.json). Returns `None` if `text` has
    /// no header and separator line.
    pub fn parse_markdown(text: &str) -> Option<Table> {
        let mut lines = text.lines().filter(|l| l.trim_start().starts_with('|'));
        let split = |l: &str| -> Vec<String> {
            let inner = l.trim().trim_start_matches('|').trim_end_matches('|');
            let mut cells = Vec::new();
            let mut cur = String::new();
            let mut chars = inner.chars().peekable();
            while let Some(c) = chars.next() {
                if c == '\\' && chars.peek() == Some(&'|') {
                    cur.push('|');
                    chars.next();
                } else if c == '|' {
                    cells.push(cur.trim().to_string());
                    cur.clear();
                } else {
                    cur.push(c);
                }
            }
            cells.push(cur.trim().to_string());
            cells
        };
        let headers = split(lines.next()?);
        let sep = lines.next()?;
        if !sep.contains("---") {
            return None;
        }
        let rows = lines.map(split).collect();
        Some(Table { headers, rows })
    }
}

/// Formats a number with `sig` significant digits, switching to scientific
/// notation for very small or large magnitudes (as the paper's tables do).
pub fn fmt_sig(x: f64, sig: usize) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let mag = libm::log10(x.abs()).floor() as i32;
    if !(-3..6).contains(&mag) {
        return format!("{:.*e}", sig.saturating_sub(1), x);
    }
    let decimals = (sig as i32 - 1 - mag).max(0) as usize;
    format!("{x:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markdown_round_trip_with_pipes() {
        let mut t = Table::new(["a", "b|c"]);
        t.push(["1", "x|y"]);
        t.push(["2"]);
        let md = t.to_markdown();
        assert!(md.starts_with("| a | b\\|c |\n|---|---|\n"), "{md}");
        assert_eq!(Table::parse_markdown(&md), Some(t));
        assert_eq!(Table::parse_markdown("no table"), None);
    }

    #[test]
    fn significant_digits() {
        assert_eq!(fmt_sig(127.5336, 4), "127.5");
        assert_eq!(fmt_sig(0.012345, 3), "0.0123");
        assert_eq!(fmt_sig(6.223e-6, 3), "6.22e-6");
        assert_eq!(fmt_sig(0.0, 3), "0");
        assert_eq!(fmt_sig(f64::INFINITY, 3), "inf");
        assert_eq!(fmt_sig(-2.5, 2), "-2.5");
    }
}
