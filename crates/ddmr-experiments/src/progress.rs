//! Progress of a part of the reproduction: a bar on a terminal, plain lines
//! in a log file.
//!
//! When standard error is not a terminal (a log file, a batch job), a part
//! prints one line each time another 10 % of its runs have finished, the
//! last one (100 %) when the part is done:
//!
//! ```
//! use std::time::Duration;
//! use ddmr_experiments::progress::progress_line;
//! assert_eq!(
//!     progress_line("tracking circle", 144, 360, Duration::from_secs_f64(12.3)),
//!     "tracking circle: 40% (144/360 runs), 12.3 s elapsed, about 18.5 s left"
//! );
//! ```

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// The log line for `done` of `total` runs of `part` after `elapsed`: the
/// percentage (rounded down), the counts, the elapsed time and the time left
/// if the remaining runs take as long on average as the finished ones.
pub fn progress_line(part: &str, done: usize, total: usize, elapsed: Duration) -> String {
    let secs = elapsed.as_secs_f64();
    if total == 0 {
        return format!("{part}: no runs (in this shard), {secs:.1} s elapsed, done");
    }
    let percent = done.min(total) * 100 / total;
    if done >= total {
        return format!("{part}: 100% ({done}/{total} runs), {secs:.1} s elapsed, done");
    }
    let left = if done == 0 {
        "time left unknown".to_owned()
    } else {
        format!("about {:.1} s left", secs * (total - done) as f64 / done as f64)
    };
    format!("{part}: {percent}% ({done}/{total} runs), {secs:.1} s elapsed, {left}")
}

/// The tenth of the work that `done` of `total` runs have reached (0 to 10),
/// if it is past `printed` (the tenth of the last line printed): a line is
/// due. Runs may report out of order; a smaller `done` prints nothing.
pub fn line_due(printed: usize, done: usize, total: usize) -> Option<usize> {
    if total == 0 {
        return None;
    }
    let tenth = done.min(total) * 10 / total;
    (tenth > printed).then_some(tenth)
}

/// Progress of one part, as a bar or as log lines (see the module docs).
#[derive(Debug)]
pub struct Progress {
    part: String,
    start: Instant,
    view: View,
}

#[derive(Debug)]
enum View {
    Bar(ProgressBar),
    /// The tenth of the last line printed.
    Lines(Mutex<usize>),
}

impl Progress {
    /// Progress of `part` (e.g. `tracking circle`) counted in `unit`s (e.g.
    /// `optimizer runs`): a bar if standard error is a terminal, log lines
    /// otherwise.
    pub fn new(part: &str, unit: &str) -> Self {
        let view = if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(0);
            bar.set_style(
                ProgressStyle::with_template(&format!("{part} {{bar:40}} {{pos}}/{{len}} {unit}, eta {{eta}}"))
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            View::Bar(bar)
        } else {
            View::Lines(Mutex::new(0))
        };
        Self {
            part: part.to_owned(),
            start: Instant::now(),
            view,
        }
    }

    /// `done` of `total` runs have finished (from any thread).
    pub fn observe(&self, done: usize, total: usize) {
        match &self.view {
            View::Bar(bar) => {
                bar.set_length(total as u64);
                bar.set_position(done as u64);
            }
            View::Lines(printed) => {
                // A poisoned lock only means another line failed to print; keep counting.
                let mut printed = printed.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                if let Some(tenth) = line_due(*printed, done, total) {
                    *printed = tenth;
                    eprintln!("{}", progress_line(&self.part, done, total, self.start.elapsed()));
                }
            }
        }
    }

    /// The part is over after `runs` runs: clears the bar, or prints the
    /// line of a part that had nothing to run (one that ran printed its
    /// 100 % line already).
    pub fn finish(&self, runs: usize) {
        match &self.view {
            View::Bar(bar) => bar.finish_and_clear(),
            View::Lines(_) if runs == 0 => eprintln!("{}", progress_line(&self.part, 0, 0, self.start.elapsed())),
            View::Lines(_) => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines_for(total: usize) -> Vec<(usize, usize)> {
        let mut printed = 0;
        let mut out = Vec::new();
        for done in 1..=total {
            if let Some(t) = line_due(printed, done, total) {
                printed = t;
                out.push((done, t));
            }
        }
        out
    }

    #[test]
    fn one_line_per_tenth() {
        let l = lines_for(360);
        assert_eq!(l.len(), 10);
        assert_eq!(l[0], (36, 1));
        assert_eq!(l[3], (144, 4));
        assert_eq!(l[9], (360, 10));
        // Fewer runs than tenths: one line per run, the last at completion.
        let l = lines_for(7);
        assert_eq!(l.len(), 7);
        assert_eq!(l.last(), Some(&(7, 10)));
        assert_eq!(lines_for(1), [(1, 10)]);
        // 25 runs: the tenths reached at 3, 5, 8, 10, 13, 15, 18, 20, 23, 25.
        let at: Vec<usize> = lines_for(25).iter().map(|&(d, _)| d).collect();
        assert_eq!(at, [3, 5, 8, 10, 13, 15, 18, 20, 23, 25]);
    }

    #[test]
    fn out_of_order_and_empty_reports_print_nothing_new() {
        assert_eq!(line_due(4, 143, 360), None);
        assert_eq!(line_due(4, 144, 360), None);
        assert_eq!(line_due(4, 180, 360), Some(5));
        assert_eq!(line_due(10, 360, 360), None);
        assert_eq!(line_due(0, 0, 0), None);
        assert_eq!(line_due(0, 9, 3), Some(10));
    }

    #[test]
    fn line_text() {
        let s = Duration::from_secs_f64;
        assert_eq!(
            progress_line("tracking circle", 144, 360, s(12.3)),
            "tracking circle: 40% (144/360 runs), 12.3 s elapsed, about 18.5 s left"
        );
        assert_eq!(
            progress_line("planning", 1, 3, s(2.0)),
            "planning: 33% (1/3 runs), 2.0 s elapsed, about 4.0 s left"
        );
        assert_eq!(
            progress_line("planning", 3, 3, s(6.04)),
            "planning: 100% (3/3 runs), 6.0 s elapsed, done"
        );
        assert_eq!(
            progress_line("tracking step", 0, 0, s(0.0)),
            "tracking step: no runs (in this shard), 0.0 s elapsed, done"
        );
        assert!(progress_line("x", 0, 5, s(1.0)).ends_with("time left unknown"));
    }
}
