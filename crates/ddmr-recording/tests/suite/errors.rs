//! Bad input: typed errors, and nothing half-written left behind.

use crate::common;

use std::sync::OnceLock;

use ddmr::recording::{Recording, RecordingError};

fn run() -> &'static common::Run {
    static RUN: OnceLock<common::Run> = OnceLock::new();
    RUN.get_or_init(common::run)
}

fn names_in(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn fresh_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("ddmr-recording-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_record_without_samples_is_refused() {
    let mut rec = run().record.clone();
    rec.trajectory.clear();
    let err = Recording::new(&run().world, &rec).unwrap_err();
    assert!(matches!(err, RecordingError::NoSamples), "{err}");
    assert!(err.to_string().contains("no trajectory samples"));
}

#[test]
fn non_finite_and_negative_times_are_refused() {
    let mut rec = run().record.clone();
    rec.trajectory[3].pose.x = f64::NAN;
    let err = Recording::new(&run().world, &rec).unwrap_err();
    assert!(
        matches!(
            err,
            RecordingError::NotFinite {
                what: "a sample's x",
                ..
            }
        ),
        "{err}"
    );
    let mut rec = run().record.clone();
    for s in &mut rec.trajectory {
        s.t -= 1.0;
    }
    let err = Recording::new(&run().world, &rec).unwrap_err();
    assert!(matches!(err, RecordingError::NegativeTime { .. }), "{err}");
    let mut rec = run().record.clone();
    rec.trajectory.swap(1, 2);
    assert!(matches!(
        Recording::new(&run().world, &rec).unwrap_err(),
        RecordingError::Setting { .. }
    ));
}

#[test]
fn rates_out_of_range_are_refused() {
    for rate in [0.0, -1.0, f64::NAN, f64::INFINITY, 1000.5] {
        let r = Recording::new(&run().world, &run().record).unwrap().with_rate(rate);
        assert!(
            matches!(r, Err(RecordingError::Setting { name: "rate_hz", .. })),
            "{rate}"
        );
    }
}

#[test]
fn an_unwritable_path_leaves_nothing() {
    let dir = fresh_dir("unwritable");
    let rec = Recording::new(&run().world, &run().record).unwrap();
    // A missing directory.
    let missing = dir.join("no-such-dir").join("run.mcap");
    assert!(matches!(rec.write_mcap(&missing), Err(RecordingError::Io { .. })));
    assert!(matches!(
        rec.write_html(dir.join("no-such-dir/run.html")),
        Err(RecordingError::Io { .. })
    ));
    // A destination that is a directory: the temporary file is written, the
    // rename fails, and the temporary file is removed.
    std::fs::create_dir(dir.join("taken.mcap")).unwrap();
    let err = rec.write_mcap(dir.join("taken.mcap")).unwrap_err();
    assert!(matches!(err, RecordingError::Io { .. }), "{err}");
    assert!(err.to_string().contains("taken.mcap"), "{err}");
    assert_eq!(names_in(&dir), ["taken.mcap"]);
    // A good path: exactly the file, no temporary left.
    rec.write_mcap(dir.join("run.mcap")).unwrap();
    rec.write_html(dir.join("run.html")).unwrap();
    assert_eq!(names_in(&dir), ["run.html", "run.mcap", "taken.mcap"]);
    assert_eq!(std::fs::read(dir.join("run.mcap")).unwrap(), rec.mcap_bytes().unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn too_many_frames_are_refused_before_allocating() {
    let mut rec = run().record.clone();
    let last = *rec.trajectory.last().unwrap();
    let mut far = last;
    far.t = 1e9;
    rec.trajectory.push(far);
    let r = Recording::new(&run().world, &rec).unwrap();
    assert!(matches!(
        r.mcap_bytes(),
        Err(RecordingError::TooLarge { what: "frames", .. })
    ));
    assert!(matches!(r.html(), Err(RecordingError::TooLarge { what: "frames", .. })));
}
