//! The MCAP read back with the `mcap` crate's reader: channels, schemas,
//! message counts, time ranges and decoded values checked against the
//! record and the world (not against the writer's own numbers).

use crate::common;

use std::collections::BTreeMap;

use ddmr::recording::{CHANNELS, LENGTH_STEPS, QUATERNION_STEPS, Recording, TREE_TOPIC};
use serde_json::Value;

/// Half the step lengths are rounded to, plus rounding: the most a written
/// coordinate may differ from the record's.
const HALF_STEP: f64 = 0.5 / LENGTH_STEPS + 1e-12;

/// Decodes standard base64 (an independent decoder, for the grids' data).
fn unbase64(s: &str) -> Vec<u8> {
    let val = |c: u8| match c {
        b'A'..=b'Z' => u32::from(c - b'A'),
        b'a'..=b'z' => u32::from(c - b'a') + 26,
        b'0'..=b'9' => u32::from(c - b'0') + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {c}"),
    };
    let mut out = Vec::new();
    for chunk in s.as_bytes().chunks(4) {
        let pad = chunk.iter().filter(|&&c| c == b'=').count();
        let n = chunk
            .iter()
            .map(|&c| if c == b'=' { 0 } else { val(c) })
            .fold(0u32, |n, v| (n << 6) | v);
        let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        out.extend_from_slice(&bytes[..3 - pad]);
    }
    out
}

/// A channel as read: schema name, message encoding, messages as (log time ns, JSON).
type Topic = (String, String, Vec<(u64, Value)>);

struct Read {
    topics: BTreeMap<String, Topic>,
}

fn read(bytes: &[u8]) -> Read {
    let mut topics: BTreeMap<String, Topic> = BTreeMap::new();
    for m in mcap::MessageStream::new(bytes).expect("an MCAP file") {
        let m = m.expect("a message");
        let schema = m.channel.schema.as_ref().expect("a schema");
        assert_eq!(schema.encoding, "jsonschema");
        let s: Value = serde_json::from_slice(&schema.data).expect("the schema is JSON");
        assert_eq!(s["title"], schema.name.as_str());
        assert_eq!(m.log_time, m.publish_time);
        let entry = topics
            .entry(m.channel.topic.clone())
            .or_insert_with(|| (schema.name.clone(), m.channel.message_encoding.clone(), Vec::new()));
        entry
            .2
            .push((m.log_time, serde_json::from_slice(&m.data).expect("a JSON message")));
    }
    Read { topics }
}

fn ns(t: f64) -> u64 {
    (t * 1e9).round() as u64
}

#[test]
fn channels_schemas_counts_and_times() {
    let run = common::run();
    let rec = &run.record;
    assert!(rec.outcome.is_reached(), "{:?}", rec.outcome);
    assert!(rec.plans.len() >= 3, "the run replans: {}", rec.plans.len());
    let recording = Recording::new(&run.world, rec).unwrap().with_goal(&run.goal);
    let bytes = recording.mcap_bytes().unwrap();
    let r = read(&bytes);
    let names: Vec<&str> = r.topics.keys().map(String::as_str).collect();
    let mut expected: Vec<&str> = CHANNELS.iter().map(|c| c.0).collect();
    expected.sort_unstable();
    assert_eq!(names, expected);
    for (topic, schema, _) in CHANNELS {
        assert_eq!(r.topics[topic].0, schema, "{topic}");
        assert_eq!(r.topics[topic].1, "json", "{topic}");
    }
    let (t0, t1) = (rec.trajectory[0].t, rec.trajectory.last().unwrap().t);
    // Frames every 0.05 s from t0, and the last sample's time.
    let frames = ((t1 - t0) * 20.0 - 1e-9).floor() as usize + 2;
    let frames = if ((t1 - t0) * 20.0).fract() < 1e-9 {
        frames - 1
    } else {
        frames
    };
    for topic in ["/tf", "/obstacles", "/predicted_obstacles", "/scalars"] {
        let msgs = &r.topics[topic].2;
        assert_eq!(msgs.len(), frames, "{topic}");
        assert_eq!(msgs[0].0, ns(t0), "{topic}");
        assert_eq!(msgs.last().unwrap().0, ns(t1), "{topic}");
        assert!(msgs.windows(2).all(|w| w[0].0 < w[1].0), "{topic}: times increase");
    }
    for topic in ["/map", "/costmap", "/footprint"] {
        assert_eq!(r.topics[topic].2.len(), 1, "{topic}");
    }
    let plans = &r.topics["/plan"].2;
    assert_eq!(plans.len(), rec.plans.len());
    for (m, p) in plans.iter().zip(&rec.plans) {
        assert_eq!(m.0, ns(p.t));
        assert_eq!(m.1["poses"].as_array().unwrap().len(), p.plan.path.len());
    }
    // Events: every plan, every safety stop, the outcome.
    let events = &r.topics["/events"].2;
    assert_eq!(events.len(), rec.plans.len() + rec.safety_events.len() + 1);
    assert_eq!(events.last().unwrap().1["reason"], "reached");
    assert_eq!(events[0].1["reason"], "initial");
    // The trajectory: once a second and at the end; its last pose is the last sample's.
    let traj = &r.topics["/trajectory"].2;
    assert_eq!(
        traj.len(),
        ((frames - 1) / 20) + 1 + usize::from((frames - 1) % 20 != 0)
    );
    let last = traj.last().unwrap().1["poses"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .clone();
    let s = rec.trajectory.last().unwrap().pose;
    assert!((last["position"]["x"].as_f64().unwrap() - s.x).abs() <= HALF_STEP);
    assert!((last["position"]["y"].as_f64().unwrap() - s.y).abs() <= HALF_STEP);
    assert!(!r.topics.contains_key(TREE_TOPIC));
}

#[test]
fn decoded_values_match_the_world_and_the_record() {
    let run = common::run();
    let rec = &run.record;
    let bytes = Recording::new(&run.world, rec).unwrap().mcap_bytes().unwrap();
    let r = read(&bytes);
    // Every transform is the pose of the last sample at or before its stamp.
    for (t, m) in &r.topics["/tf"].2 {
        let s = rec.trajectory.iter().rev().find(|s| ns(s.t) <= *t + 1).unwrap();
        assert_eq!(m["parent_frame_id"], "map");
        assert_eq!(m["child_frame_id"], "base_link");
        assert!((m["translation"]["x"].as_f64().unwrap() - s.pose.x).abs() <= HALF_STEP);
        assert!((m["translation"]["y"].as_f64().unwrap() - s.pose.y).abs() <= HALF_STEP);
        let (z, w) = (
            m["rotation"]["z"].as_f64().unwrap(),
            m["rotation"]["w"].as_f64().unwrap(),
        );
        // Components to 1e-6: a unit norm within 3e-6, the angle within 4e-6.
        assert!((z * z + w * w - 1.0).abs() < 3e-6);
        let theta = 2.0 * libm::atan2(z, w);
        let d =
            (theta - s.pose.theta + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
        assert!(d.abs() < 4e-6, "{theta} vs {}", s.pose.theta);
        for x in [z, w] {
            assert_eq!(x, (x * QUATERNION_STEPS).round() / QUATERNION_STEPS);
        }
    }
    // The disc, a flat cylinder 2 m across where its motion (straight down
    // from (10, 9) at 0.25 m/s) puts it.
    for (t, m) in &r.topics["/obstacles"].2 {
        let tsec = *t as f64 * 1e-9;
        let y_expected = (9.0 - 0.25 * tsec).max(0.0);
        let c = &m["entities"][0]["cylinders"][0];
        assert_eq!(m["entities"][0]["id"], "obstacle/0");
        assert!((c["pose"]["position"]["x"].as_f64().unwrap() - 10.0).abs() < 1e-9);
        let y = c["pose"]["position"]["y"].as_f64().unwrap();
        assert!((y - y_expected).abs() <= HALF_STEP, "t = {tsec}");
        // Written as a whole number of 0.1 mm steps: at most four decimals.
        assert_eq!(y, (y * LENGTH_STEPS).round() / LENGTH_STEPS);
        assert!(
            m["entities"][0]["cylinders"][0]["pose"]["position"]["y"]
                .to_string()
                .split('.')
                .nth(1)
                .is_none_or(|d| d.len() <= 4)
        );
        assert_eq!(c["size"]["x"], 2.0);
        assert_eq!(c["size"]["y"], 2.0);
    }
    // Constant-velocity prediction of a constant-velocity disc: the
    // predicted disc is the true one while the disc moves.
    for ((_, a), (_, b)) in r.topics["/obstacles"]
        .2
        .iter()
        .zip(&r.topics["/predicted_obstacles"].2)
        .take(50)
    {
        let pa = &a["entities"][0]["cylinders"][0]["pose"]["position"];
        let pb = &b["entities"][0]["cylinders"][0]["pose"]["position"];
        assert!((pa["y"].as_f64().unwrap() - pb["y"].as_f64().unwrap()).abs() < 1e-9);
    }
    // The map decodes to the grid, row 0 at the origin.
    let map = &r.topics["/map"].2[0].1;
    assert_eq!(map["column_count"], 200);
    assert_eq!(map["fields"][0]["type"], 1);
    let cells = unbase64(map["data"].as_str().unwrap());
    assert_eq!(cells.len(), 200 * 100);
    for iy in 0..100 {
        for ix in 0..200 {
            let expected = if ix == 100 && iy < 20 { 100 } else { 0 };
            assert_eq!(cells[iy * 200 + ix], expected, "cell ({ix}, {iy})");
        }
    }
    let cost = unbase64(r.topics["/costmap"].2[0].1["data"].as_str().unwrap());
    assert_eq!(cost.len(), 200 * 100);
    assert_eq!(cost[10 * 200 + 100], 254, "the wall is lethal");
    assert_eq!(cost[90 * 200 + 10], 0, "far from the wall is free");
    // Scalars: speeds as recorded, gap = clearance - radius.
    for (t, m) in &r.topics["/scalars"].2 {
        let s = rec.trajectory.iter().rev().find(|s| ns(s.t) <= *t + 1).unwrap();
        assert_eq!(m["v"].as_f64().unwrap(), s.twist.v);
        assert_eq!(m["omega"].as_f64().unwrap(), s.twist.omega);
        let gap = m["gap"].as_f64().unwrap();
        assert!((gap - (s.clearance - rec.robot_radius)).abs() < 1e-12);
    }
}

#[test]
fn trees_on_request() {
    let run = common::run();
    let mut rec = run.record.clone();
    rec.plans[0].plan.stats.tree_edges = vec![(
        ddmr::occupancy_grid::Point::new(1.0, 1.0),
        ddmr::occupancy_grid::Point::new(2.0, 3.0),
    )];
    let bytes = Recording::new(&run.world, &rec)
        .unwrap()
        .with_trees(true)
        .mcap_bytes()
        .unwrap();
    let r = read(&bytes);
    let trees = &r.topics[TREE_TOPIC].2;
    assert_eq!(trees.len(), rec.plans.len());
    let line = &trees[0].1["entities"][0]["lines"][0];
    assert_eq!(line["type"], 2);
    assert_eq!(line["points"][1]["y"], 3.0);
}
