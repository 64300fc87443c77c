//! The HTML page: self-contained, and its embedded data is the run's.

use crate::common;

use ddmr::recording::Recording;
use serde_json::Value;

fn data(page: &str) -> Value {
    let open = "<script type=\"application/json\" id=\"ddmr-data\">";
    let start = page.find(open).unwrap() + open.len();
    let end = start + page[start..].find("</script>").unwrap();
    serde_json::from_str(&page[start..end]).unwrap()
}

#[test]
fn the_page_needs_no_network() {
    let run = common::run();
    let page = Recording::new(&run.world, &run.record).unwrap().html().unwrap();
    for banned in ["http://", "https://", "src=", "<link", "import(", "fetch("] {
        assert!(!page.contains(banned), "the page contains {banned:?}");
    }
    assert!(page.contains("id=\"play\"") && page.contains("id=\"slider\"") && page.contains("id=\"speed\""));
}

#[test]
fn the_embedded_data_is_the_runs() {
    let run = common::run();
    let rec = &run.record;
    let page = Recording::new(&run.world, rec)
        .unwrap()
        .with_goal(&run.goal)
        .with_title("a <run>")
        .html()
        .unwrap();
    assert!(page.contains("<title>a &lt;run&gt;</title>"));
    let d = data(&page);
    let t: Vec<f64> = d["t"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert_eq!(t[0], rec.trajectory[0].t);
    assert!((t[t.len() - 1] - rec.trajectory.last().unwrap().t).abs() < 5e-4);
    // Positions in millimetres of the sample at or before each frame.
    for (k, &tk) in t.iter().enumerate() {
        let s = rec.trajectory.iter().rev().find(|s| s.t <= tk + 1e-6).unwrap();
        assert!(
            (d["x"][k].as_f64().unwrap() - s.pose.x).abs() <= 5e-4 + 1e-12,
            "frame {k}"
        );
        assert!(
            (d["y"][k].as_f64().unwrap() - s.pose.y).abs() <= 5e-4 + 1e-12,
            "frame {k}"
        );
    }
    assert_eq!(d["plans"].as_array().unwrap().len(), rec.plans.len());
    let replans = d["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["kind"] == "replan")
        .count();
    assert_eq!(replans, rec.replans());
    // The disc moves straight down from (10, 9) at 0.25 m/s.
    let p = &d["obstacles"][0]["p"];
    for (k, &tk) in t.iter().enumerate() {
        assert!((p[2 * k].as_f64().unwrap() - 10.0).abs() < 1e-9);
        assert!((p[2 * k + 1].as_f64().unwrap() - (9.0 - 0.25 * tk).max(0.0)).abs() <= 1e-3);
    }
    // The map: 200 x 100 cells; the wall piece's 20 cells lethal or occupied.
    assert_eq!(d["map"]["w"], 200);
    let cells = d["map"]["cells"].as_array().unwrap();
    let total: u64 = cells.iter().skip(1).step_by(2).map(|c| c.as_u64().unwrap()).sum();
    assert_eq!(total, 200 * 100);
    let occupied: u64 = cells
        .chunks(2)
        .filter(|c| c[0] == 255)
        .map(|c| c[1].as_u64().unwrap())
        .sum();
    assert_eq!(occupied, 20);
    assert_eq!(d["outcome"], "reached");
    assert_eq!(d["goal"][0], 18.0);
}
