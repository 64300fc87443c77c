//! Command-line options shared by the reproduction examples.

use std::path::PathBuf;

use crate::shard::{Shard, ShardError};

/// Options every reproduction example takes: `--out DIR`, `--seeds N`,
/// `--quick`, `--render FILE`, `--shard K/N`, `--merge FILE...`,
/// `--continuous`, `--full-grid`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Args {
    /// Output directory (default `target/paper`).
    pub out: PathBuf,
    /// Number of seeds per configuration (default 30; `--quick` lowers the default to 3).
    pub seeds: usize,
    /// Few seeds and a smaller budget, for CI.
    pub quick: bool,
    /// Re-render REPORT.md and the figures from this results.json instead of running anything.
    pub render: Option<PathBuf>,
    /// Run only this slice of the work (default [`Shard::WHOLE`], all of it).
    pub shard: Shard,
    /// Merge these shard results instead of running anything (default: none).
    pub merge: Vec<PathBuf>,
    /// Tune in continuous time ([`crate::continuous_tuning`]) instead of
    /// with the discrete loop.
    pub continuous: bool,
    /// Run the whole declared set-up sweep ([`crate::setup_sweep`], 384
    /// cells, 2 to 10 minutes on 2 cores) instead of its declared quick
    /// subset.
    pub full_grid: bool,
}

impl Default for Args {
    fn default() -> Self {
        Self {
            out: PathBuf::from("target/paper"),
            seeds: 30,
            quick: false,
            render: None,
            shard: Shard::WHOLE,
            merge: Vec::new(),
            continuous: false,
            full_grid: false,
        }
    }
}

/// A command line that could not be understood.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ArgsError {
    /// An option that needs a value came last.
    #[error("option {0} needs a value, e.g. `{0} 10`")]
    MissingValue(String),
    /// `--seeds` was not a positive whole number.
    #[error("--seeds takes a whole number of at least 1, got `{0}`")]
    BadSeeds(String),
    /// An option nobody knows (or a value where an option belongs).
    #[error(
        "unknown option `{0}`; the options are --out DIR, --seeds N, --quick, --render FILE, --shard K/N, --merge FILE..., --continuous, --full-grid, --help"
    )]
    Unknown(String),
    /// A flag given a value, as in `--quick=yes`.
    #[error("option {option} takes no value, got `{value}`; write just {option}")]
    UnexpectedValue {
        /// The flag, e.g. `--quick`.
        option: String,
        /// The value it was given.
        value: String,
    },
    /// `--shard` was not K/N with 1 <= K <= N.
    #[error("--shard {0}")]
    BadShard(#[source] ShardError),
    /// Two options that exclude each other, as `--merge` with `--shard`.
    #[error("{first} and {second} cannot be combined; give one of them")]
    Conflict {
        /// The first option given.
        first: &'static str,
        /// The second.
        second: &'static str,
    },
    /// `--help` was given: the caller prints [`Args::USAGE`].
    #[error("{}", Args::USAGE)]
    Help,
}

impl From<lexopt::Error> for ArgsError {
    fn from(e: lexopt::Error) -> Self {
        match e {
            lexopt::Error::MissingValue { option } => Self::MissingValue(option.unwrap_or_else(|| "an option".into())),
            lexopt::Error::UnexpectedOption(option) => Self::Unknown(option),
            lexopt::Error::UnexpectedArgument(value) => Self::Unknown(value.to_string_lossy().into_owned()),
            lexopt::Error::UnexpectedValue { option, value } => Self::UnexpectedValue {
                option,
                value: value.to_string_lossy().into_owned(),
            },
            // Only from `Parser::value().parse()` and friends, which `parse` does not use.
            other => Self::Unknown(other.to_string()),
        }
    }
}

impl Args {
    /// The usage text (`--help`): every option with its default.
    pub const USAGE: &'static str = "\
Usage: cargo run --release --example <name> -- [OPTIONS]

Options:
  --out DIR        output folder for results.json, REPORT.md and the figures (default: target/paper)
  --seeds N        seeds per configuration, at least 1 (default: 30, or 3 with --quick)
  --quick          few seeds and a small budget, for CI (default: off)
  --render FILE    rewrite REPORT.md and the figures in DIR from an existing results.json, running nothing (default: none, run the experiments)
  --shard K/N      run only the K-th of N slices of the runs and write just results.json (default: 1/1, everything)
  --merge FILE...  merge the results.json of all N shards into one results.json, REPORT.md and figures in DIR (default: none)
  --continuous     tune the PIDs in continuous time (ode45, filtered derivative) instead of the discrete loop; slow, use with --quick and few --seeds (default: off)
  --full-grid      run all 384 cells of the declared set-up grid for the paper's gains (2 to 10 min on 2 cores) instead of its 36-cell quick subset (default: off)
  -h, --help       print this help and exit (default: off)";

    /// Parses the options (without the program name). `--out=DIR` and
    /// `--seeds=N` work too.
    ///
    /// # Errors
    /// [`ArgsError`] for a missing value, a bad seed count or shard, an
    /// unknown option, a value given to a flag, two of `--render`, `--shard`
    /// and `--merge`, or `--help`.
    pub fn parse<I: IntoIterator<Item = String>>(args: I) -> Result<Self, ArgsError> {
        use lexopt::Arg::{Long, Short, Value};
        let mut out = Args::default();
        let mut seeds = None;
        let mut modes: Vec<&'static str> = Vec::new();
        // The lexopt crate splits the command line now (`--seeds=5`, `--` and non-UTF-8 paths included).
        let mut parser = lexopt::Parser::from_args(args);
        while let Some(arg) = parser.next()? {
            match arg {
                Long("out") => out.out = PathBuf::from(parser.value()?),
                Long("seeds") => {
                    let v = parser.value()?.to_string_lossy().into_owned();
                    match v.parse::<usize>() {
                        Ok(n) if n >= 1 => seeds = Some(n),
                        _ => return Err(ArgsError::BadSeeds(v)),
                    }
                }
                Long("quick") => out.quick = true,
                Long("continuous") => out.continuous = true,
                Long("full-grid") => out.full_grid = true,
                Long("render") => {
                    modes.push("--render");
                    out.render = Some(PathBuf::from(parser.value()?));
                }
                Long("shard") => {
                    modes.push("--shard");
                    let v = parser.value()?.to_string_lossy().into_owned();
                    out.shard = v.parse().map_err(ArgsError::BadShard)?;
                }
                Long("merge") => {
                    modes.push("--merge");
                    out.merge.extend(parser.values()?.map(PathBuf::from));
                }
                Long("help") | Short('h') => return Err(ArgsError::Help),
                Long(_) | Short(_) | Value(_) => return Err(arg.unexpected().into()),
            }
        }
        modes.dedup();
        if let [first, second, ..] = modes[..] {
            return Err(ArgsError::Conflict { first, second });
        }
        out.seeds = seeds.unwrap_or(if out.quick { 3 } else { 30 });
        Ok(out)
    }

    /// Parses `std::env::args()`.
    ///
    /// # Errors
    /// As [`Args::parse`].
    pub fn from_env() -> Result<Self, ArgsError> {
        Self::parse(std::env::args().skip(1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &[&str]) -> Result<Args, ArgsError> {
        Args::parse(s.iter().map(|x| (*x).to_string()))
    }

    #[test]
    fn defaults_and_quick() {
        assert_eq!(parse(&[]).unwrap(), Args::default());
        let q = parse(&["--quick"]).unwrap();
        assert!(q.quick);
        assert_eq!(q.seeds, 3);
        let q = parse(&["--quick", "--seeds", "5", "--out", "/tmp/x"]).unwrap();
        assert_eq!((q.seeds, q.out), (5, PathBuf::from("/tmp/x")));
        assert!(!q.continuous);
        assert!(parse(&["--quick", "--continuous"]).unwrap().continuous);
        assert!(!q.full_grid);
        assert!(parse(&["--full-grid"]).unwrap().full_grid);
        assert_eq!(
            parse(&["--render", "r.json"]).unwrap().render,
            Some(PathBuf::from("r.json"))
        );
    }

    #[test]
    fn errors() {
        assert_eq!(parse(&["--seeds"]), Err(ArgsError::MissingValue("--seeds".into())));
        assert_eq!(parse(&["--seeds", "0"]), Err(ArgsError::BadSeeds("0".into())));
        assert_eq!(parse(&["--seeds", "-3"]), Err(ArgsError::BadSeeds("-3".into())));
        assert_eq!(parse(&["--out"]), Err(ArgsError::MissingValue("--out".into())));
        assert_eq!(parse(&["--render"]), Err(ArgsError::MissingValue("--render".into())));
        assert_eq!(parse(&["--fast"]), Err(ArgsError::Unknown("--fast".into())));
        assert_eq!(parse(&["--help"]), Err(ArgsError::Help));
        assert_eq!(parse(&["-h"]), Err(ArgsError::Help));
        assert_eq!(parse(&["stray"]), Err(ArgsError::Unknown("stray".into())));
        assert_eq!(parse(&["-q"]), Err(ArgsError::Unknown("-q".into())));
        assert_eq!(
            parse(&["--quick=yes"]),
            Err(ArgsError::UnexpectedValue {
                option: "--quick".into(),
                value: "yes".into()
            })
        );
        assert!(ArgsError::BadSeeds("x".into()).to_string().contains("`x`"));
        assert!(
            ArgsError::Unknown("--fast".into())
                .to_string()
                .contains("--render FILE")
        );
    }

    #[test]
    fn shard_and_merge() {
        let a = parse(&["--shard", "2/8", "--seeds", "4"]).unwrap();
        assert_eq!((a.shard, a.seeds), (Shard::new(2, 8).unwrap(), 4));
        assert_eq!(parse(&[]).unwrap().shard, Shard::WHOLE);
        let m = parse(&["--merge", "a.json", "b.json", "--out", "o"]).unwrap();
        assert_eq!(m.merge, [PathBuf::from("a.json"), PathBuf::from("b.json")]);
        assert_eq!(m.out, PathBuf::from("o"));
        assert_eq!(parse(&["--merge"]), Err(ArgsError::MissingValue("--merge".into())));
        assert_eq!(parse(&["--shard"]), Err(ArgsError::MissingValue("--shard".into())));
        let bad = |v: &str| parse(&["--shard", v]).unwrap_err();
        assert_eq!(
            bad("0/3"),
            ArgsError::BadShard(ShardError::OutOfRange { index: 0, count: 3 })
        );
        assert_eq!(
            bad("4/3"),
            ArgsError::BadShard(ShardError::OutOfRange { index: 4, count: 3 })
        );
        assert_eq!(bad("1/0"), ArgsError::BadShard(ShardError::NoShards { index: 1 }));
        assert_eq!(bad("a/b"), ArgsError::BadShard(ShardError::NotANumber("a/b".into())));
        assert_eq!(bad("3"), ArgsError::BadShard(ShardError::NotAFraction("3".into())));
        // The messages name the value and say what to write.
        let msg = bad("4/3").to_string();
        assert!(msg.contains("4/3") && msg.contains("between 1 and 3"), "{msg}");
        let msg = bad("3").to_string();
        assert!(msg.contains("`3`") && msg.contains("2/8"), "{msg}");
        assert_eq!(
            parse(&["--shard", "1/2", "--merge", "a.json"]),
            Err(ArgsError::Conflict {
                first: "--shard",
                second: "--merge"
            })
        );
        assert_eq!(
            parse(&["--merge", "a.json", "--render", "r.json"]),
            Err(ArgsError::Conflict {
                first: "--merge",
                second: "--render"
            })
        );
        assert!(parse(&["--shard", "1/2", "--shard", "2/2"]).is_ok());
    }

    #[test]
    fn equals_form_and_values_that_look_like_options() {
        let a = parse(&["--seeds=7", "--out=/tmp/y", "--render", "--odd.json"]).unwrap();
        assert_eq!(a.seeds, 7);
        assert_eq!(a.out, PathBuf::from("/tmp/y"));
        assert_eq!(a.render, Some(PathBuf::from("--odd.json")));
    }

    #[test]
    fn help_lists_every_option_with_its_default() {
        let help = ArgsError::Help.to_string();
        assert_eq!(help, Args::USAGE);
        let lines: Vec<&str> = help.lines().filter(|l| l.trim_start().starts_with('-')).collect();
        for option in [
            "--out DIR",
            "--seeds N",
            "--quick",
            "--render FILE",
            "--shard K/N",
            "--merge FILE...",
            "--continuous",
            "--full-grid",
            "--help",
        ] {
            let line = lines
                .iter()
                .find(|l| l.contains(option))
                .unwrap_or_else(|| panic!("--help does not list {option}:\n{help}"));
            assert!(line.contains("(default: "), "{option} has no default in --help: {line}");
        }
        assert_eq!(
            lines.len(),
            9,
            "an option in --help that the test does not know:\n{help}"
        );
        // Each option that --help names parses.
        for ok in [
            &["--out", "d"][..],
            &["--seeds", "4"],
            &["--quick"],
            &["--render", "r.json"],
            &["--shard", "2/8"],
            &["--merge", "a.json", "b.json"],
            &["--continuous"],
            &["--full-grid"],
        ] {
            assert!(parse(ok).is_ok(), "{ok:?}");
        }
    }
}
