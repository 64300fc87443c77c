//! Tests of the ROS map YAML reader and writer.

use super::*;
use ddmr_kinematics::validate::{Expected, ParamError};

fn key_error(text: &str) -> (usize, &'static str) {
    match RosMapYaml::parse(text).unwrap_err() {
        MapError::YamlValue { line, key, .. } => (line, key),
        e => panic!("expected a YamlValue error, got {e}"),
    }
}

#[test]
fn yaml_parse_and_errors() {
    let y = "image: \"my map.pgm\"  # comment\nresolution: 0.05\norigin: [-10.0, -10, 0.0]\nnegate: 0\nmode: trinary\n";
    let m = RosMapYaml::parse(y).unwrap();
    assert_eq!(m.image, "my map.pgm");
    assert_eq!(m.origin, [-10.0, -10.0, 0.0]);
    assert_eq!(RosMapYaml::parse(&m.to_yaml().unwrap()).unwrap(), m);
    assert_eq!(
        key_error("image: a.pgm\nresolution: abc\norigin: [0,0,0]\n"),
        (2, "resolution")
    );
    let e = RosMapYaml::parse("image: a.pgm\norigin: [0,0,0]\n").unwrap_err();
    assert_eq!(e, MapError::MissingKey { key: "resolution" });
    let e = RosMapYaml::parse("image: a.pgm\nimage: b.pgm\n").unwrap_err();
    assert!(matches!(e, MapError::Yaml { line: 2, .. }), "{e}");
    // One key to YAML, though written differently.
    let e = RosMapYaml::parse("image: a.pgm\n\"image\": b.pgm\n").unwrap_err();
    assert!(matches!(e, MapError::Yaml { line: 2, .. }), "{e}");
    let e = RosMapYaml::parse("image: a.pgm\nresolution: -1\norigin: [0,0,0]\n").unwrap_err();
    assert!(matches!(
        e,
        MapError::Grid(GridError::Param(ParamError {
            expected: Expected::Positive,
            ..
        }))
    ));
    assert_eq!(key_error("image: a.pgm\nresolution: 1\norigin: [0,0]\n"), (3, "origin"));
    assert_eq!(
        key_error("image: a.pgm\nresolution: 1\norigin: [0,x,0]\n"),
        (3, "origin")
    );
    assert_eq!(key_error("image: a.pgm\nresolution: 1\norigin: 0\n"), (3, "origin"));
    let e = RosMapYaml::parse("image: a.pgm\nresolution: 1\norigin: [0,0,0]\nfree_thresh: 0.9\n").unwrap_err();
    assert!(matches!(e, MapError::Metadata { .. }));
    let y = "image: a.pgm\nresolution: 1\norigin: [0,0,0]\nfree_thresh: 1.5\n";
    assert_eq!(key_error(y), (4, "free_thresh"));
    let e = RosMapYaml::parse("image: ''\nresolution: 1\norigin: [0,0,0]\n").unwrap_err();
    assert!(matches!(e, MapError::Metadata { .. }));
    assert_eq!(
        key_error("image: a.pgm\nresolution: 1\norigin: [0,0,0]\nmode: bitmap\n"),
        (4, "mode")
    );
    let raw = RosMapYaml::parse("image: a.pgm\nresolution: 1\norigin: [0,0,0]\nmode: raw\n").unwrap();
    assert_eq!(raw.mode, MapMode::Raw);
    assert_eq!(RosMapYaml::parse(&raw.to_yaml().unwrap()).unwrap(), raw);
    assert_eq!(
        key_error("image: a.pgm\nresolution: 1\norigin: [0,0,0]\nnegate: 2\n"),
        (4, "negate")
    );
    assert_eq!(key_error("image: [a]\nresolution: 1\norigin: [0,0,0]\n"), (1, "image"));
    for bad in [".nan", ".inf", "1e999", "nan", "[1]", "{a: 1}", ""] {
        let y = format!("image: a.pgm\nresolution: {bad}\norigin: [0,0,0]\n");
        assert_eq!(key_error(&y), (2, "resolution"), "{bad}");
    }
}

#[test]
fn block_style_reads() {
    let y = "# saved by hand\n---\nimage: map.pgm\nresolution: 0.05\norigin:\n  - -10\n  - -10.5   # metres\n  - 0\nnegate: false\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let m = RosMapYaml::parse(y).unwrap();
    assert_eq!(m.origin, [-10.0, -10.5, 0.0]);
    assert_eq!((m.resolution, m.negate), (0.05, false));
    // Unknown keys may hold any YAML, nested too.
    let y = "image: map.pgm\nresolution: 1\norigin: [1, 2, 3]\nextra:\n  a: [1, {b: 2}]\n  c: |\n    text\n";
    assert_eq!(RosMapYaml::parse(y).unwrap().origin, [1.0, 2.0, 3.0]);
}

#[test]
fn flow_style_and_scalar_forms_read() {
    let y = "{image: 'it''s.pgm', resolution: 1, origin: [0x10, +1, .5], negate: 1, mode: scale}";
    let m = RosMapYaml::parse(y).unwrap();
    assert_eq!(m.image, "it's.pgm");
    assert_eq!(
        (m.resolution, m.origin, m.negate, m.mode),
        (1.0, [16.0, 1.0, 0.5], true, MapMode::Scale)
    );
    // Double-quoted escapes; quoted numbers read as yaml-cpp reads them.
    let y = "image: \"a\\\"b\\u00e9 # x.pgm\"\nresolution: \"0.05\"\norigin: [0, 0, 0]\n";
    let m = RosMapYaml::parse(y).unwrap();
    assert_eq!((m.image.as_str(), m.resolution), ("a\"bé # x.pgm", 0.05));
    // A leading byte-order mark and Windows line ends.
    let y = "\u{feff}image: m.pgm\r\nresolution: 2\r\norigin: [0, 0, 0]\r\n";
    assert_eq!(RosMapYaml::parse(y).unwrap().resolution, 2.0);
}

#[test]
fn yaml_type_error_names_the_key() {
    let e = RosMapYaml::parse("image: a.pgm\nresolution: \"abc\"\norigin: [0, 0, 0]\n").unwrap_err();
    assert!(
        matches!(&e, MapError::YamlValue { line: 2, key: "resolution", found, .. } if found.contains("abc")),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(msg.contains("`resolution`") && msg.contains("0.05"), "{msg}");
}

#[test]
fn anchors_aliases_deep_nesting_and_syntax_errors_are_refused() {
    let bomb = "a: &a [x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\nc: [*b, *b, *b, *b, *b, *b, *b, *b, *b]\n";
    let e = RosMapYaml::parse(bomb).unwrap_err();
    assert!(matches!(e, MapError::Yaml { line: 1, .. }), "{e}");
    let e = RosMapYaml::parse("image: a.pgm\nresolution: 1\norigin: [0, 0, 0]\nx: *nowhere\n").unwrap_err();
    assert!(matches!(e, MapError::Yaml { line: 4, .. }), "{e}");
    let deep = format!("image: a.pgm\nx: {}{}\n", "[".repeat(100_000), "]".repeat(100_000));
    assert!(matches!(
        RosMapYaml::parse(&deep).unwrap_err(),
        MapError::Yaml { line: 2, .. }
    ));
    let deep = format!("image: a.pgm\nx: {}1\n", "- ".repeat(100_000));
    assert!(matches!(RosMapYaml::parse(&deep).unwrap_err(), MapError::Yaml { .. }));
    let e = RosMapYaml::parse("image: a.pgm\nresolution 0.05\norigin: [0, 0, 0]\n").unwrap_err();
    assert!(
        matches!(&e, MapError::Yaml { line: 2, what } if what.contains("resolution 0.05")),
        "{e}"
    );
    let e = RosMapYaml::parse("image: a.pgm\nresolution: [1\n").unwrap_err();
    assert!(matches!(e, MapError::Yaml { .. }), "{e}");
    let e = RosMapYaml::parse("- image\n- a.pgm\n").unwrap_err();
    assert!(matches!(e, MapError::Yaml { line: 1, .. }), "{e}");
    let e = RosMapYaml::parse("image: a.pgm\n---\nimage: b.pgm\n").unwrap_err();
    assert!(matches!(e, MapError::Yaml { line: 2, .. }), "{e}");
    assert_eq!(
        RosMapYaml::parse("").unwrap_err(),
        MapError::MissingKey { key: "image" }
    );
    assert_eq!(
        RosMapYaml::parse("# only a comment\n").unwrap_err(),
        MapError::MissingKey { key: "image" }
    );
}

#[test]
fn writer_quotes_names_yaml_would_read_as_other_types() {
    for name in ["null", "~", "true", "123", "0x10", ".inf", "-a", "a: b", "a #b", " a"] {
        let text = RosMapYaml::new(name, 0.05, Point::origin()).to_yaml().unwrap();
        assert!(text.starts_with("image: \""), "{name:?}: {text}");
        assert_eq!(RosMapYaml::parse(&text).unwrap().image, name);
    }
    let text = RosMapYaml::new("map.pgm", 0.05, Point::origin()).to_yaml().unwrap();
    assert!(text.starts_with("image: map.pgm\n"), "{text}");
}
