//! `Path::to_csv` / `Path::from_csv`: exact round trips and errors that name
//! the line and column.

use crate::strategies;

use ddmr_kinematics::{Direction, KinematicsError, Path, PathCsvError, Pose2};
use proptest::prelude::*;
use strategies::pose;

/// A valid path: 1 to 20 poses, any directions, non-decreasing times
/// (including repeated ones) from any start.
fn path() -> impl Strategy<Value = Path> {
    (1usize..20)
        .prop_flat_map(|n| {
            (
                proptest::collection::vec(pose(), n),
                proptest::collection::vec(any::<bool>(), n - 1),
                -1e6f64..1e6,
                proptest::collection::vec(prop_oneof![Just(0.0), 0.0f64..10.0], n),
            )
        })
        .prop_map(|(poses, reverse, start, steps)| {
            let directions = reverse
                .into_iter()
                .map(|r| if r { Direction::Reverse } else { Direction::Forward })
                .collect();
            let mut t = start;
            let times = steps
                .iter()
                .map(|dt| {
                    t += dt;
                    t
                })
                .collect();
            Path::new(poses, directions, times).expect("valid by construction")
        })
}

proptest! {
    #[test]
    fn csv_round_trip_is_exact(path in path()) {
        let csv = path.to_csv();
        prop_assert_eq!(csv.lines().count(), path.len() + 1);
        let back = Path::from_csv(&csv).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(back, path);
    }
}

#[test]
fn reads_crlf_blank_lines_and_a_direction_on_the_last_row() {
    let text = "t, x, y, theta, direction\r\n\r\n0,0,0,0,Reverse\r\n1.5,-1,0,0,forward\r\n";
    let path = Path::from_csv(text).unwrap();
    assert_eq!(path.directions(), &[Direction::Reverse]);
    assert_eq!(path.times(), &[0.0, 1.5]);
    assert_eq!(
        path.poses()[1],
        Pose2 {
            x: -1.0,
            y: 0.0,
            theta: 0.0
        }
    );
}

#[test]
fn errors_name_line_and_column() {
    let header = "t,x,y,theta,direction\n";
    let cases: [(String, PathCsvError); 6] = [
        (
            "x,y,theta,t,direction\n".into(),
            PathCsvError::Header {
                line: 1,
                found: "x,y,theta,t,direction".into(),
            },
        ),
        (
            String::new(),
            PathCsvError::Header {
                line: 1,
                found: String::new(),
            },
        ),
        (
            format!("{header}0,0,0,0\n"),
            PathCsvError::FieldCount { line: 2, got: 4 },
        ),
        (
            format!("{header}0,0,0,0,forward\n1,2,oops,0,\n"),
            PathCsvError::Number {
                line: 3,
                column: "y",
                text: "oops".into(),
            },
        ),
        (
            format!("{header}0,0,0,0,sideways\n1,1,0,0,\n"),
            PathCsvError::Direction {
                line: 2,
                text: "sideways".into(),
            },
        ),
        (
            format!("{header}0,0,0,0,\n1,1,0,0,\n"),
            PathCsvError::Direction {
                line: 2,
                text: String::new(),
            },
        ),
    ];
    for (text, expected) in cases {
        assert_eq!(Path::from_csv(&text).unwrap_err(), expected, "{text:?}");
    }
    let message = PathCsvError::Number {
        line: 3,
        column: "y",
        text: "oops".into(),
    }
    .to_string();
    assert!(message.contains("line 3, column y"), "{message}");
}

#[test]
fn rows_that_are_not_a_path_name_the_offending_line() {
    let text = "t,x,y,theta,direction\n2,0,0,0,forward\n\n1,1,0,0,\n";
    let err = Path::from_csv(text).unwrap_err();
    assert_eq!(
        err,
        PathCsvError::Path {
            line: Some(4),
            source: KinematicsError::TimesDecrease {
                index: 1,
                previous: 2.0,
                value: 1.0
            },
        }
    );
    assert!(
        err.to_string().starts_with("path CSV line 4: path time 1 is 1"),
        "{err}"
    );
    assert_eq!(
        Path::from_csv("t,x,y,theta,direction\n").unwrap_err(),
        PathCsvError::Path {
            line: None,
            source: KinematicsError::EmptyPath
        }
    );
    let nan = Path::from_csv("t,x,y,theta,direction\n0,NaN,0,0,\n").unwrap_err();
    assert!(matches!(nan, PathCsvError::Path { line: Some(2), .. }), "{nan:?}");
}
