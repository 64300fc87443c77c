//! With the `serde` feature: plans, limits, settings and world descriptions
//! survive JSON, and JSON that breaks a constructor's checks is rejected
//! with that constructor's message.
#![cfg(feature = "serde")]

use std::time::Duration;

use ddmr_occupancy_grid::{
    Goal, GridError, LinearMotion, MotionPolicy, MovingObstacle, ObstacleShape, OccupancyGrid, Path, Plan, PlanLimits,
    PlanStats, PlannerSettings, Point, Pose2, StopReason, World,
};
use serde::{Serialize, de::DeserializeOwned};

fn round_trip<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(value: &T) {
    let json = serde_json::to_string(value).expect("serialises");
    let back: T = serde_json::from_str(&json).expect("deserialises");
    assert_eq!(&back, value, "{json}");
}

/// For types without `PartialEq`: JSON -> value -> JSON is the identity.
fn json_round_trip<T: Serialize + DeserializeOwned>(value: &T) -> String {
    let json = serde_json::to_string(value).expect("serialises");
    let back: T = serde_json::from_str(&json).expect("deserialises");
    assert_eq!(serde_json::to_string(&back).unwrap(), json);
    json
}

fn rejected<T: DeserializeOwned + std::fmt::Debug>(json: &str, expected: &str) {
    let err = serde_json::from_str::<T>(json).expect_err(json).to_string();
    assert!(err.contains(expected), "{err:?} should contain {expected:?}");
}

#[test]
fn plans_and_stats_round_trip() {
    let path = Path::from_points(&[Point::new(0.0, 0.0), Point::new(3.0, 4.0)], 1.0, 0.5).unwrap();
    let mut stats = PlanStats::new();
    stats.iterations = 42;
    stats.nodes = 7;
    stats.wall_time = Duration::from_micros(1234);
    stats.tree_edges.push((Point::new(0.0, 0.0), Point::new(1.0, 2.0)));
    round_trip(&Plan::new(path, stats).with_raw_length(6.5));
    for reason in [
        StopReason::IterationLimit { limit: 10 },
        StopReason::NodeLimit { limit: 3 },
        StopReason::TimeLimit,
        StopReason::Exhausted,
        StopReason::Blocked,
    ] {
        round_trip(&reason);
    }
    round_trip(
        &PlanLimits::new()
            .with_max_iterations(500)
            .with_max_wall_time(Duration::from_millis(20)),
    );
    round_trip(&PlannerSettings::default().with_validation_distance(0.05).unwrap());
}

#[test]
fn invalid_settings_are_rejected() {
    let expected = PlannerSettings::default()
        .with_validation_distance(-1.0)
        .unwrap_err()
        .to_string();
    rejected::<PlannerSettings>(
        r#"{"validation_distance":-1.0,"max_connection_distance":1.0}"#,
        &expected,
    );
}

#[test]
fn motions_goals_and_shapes_round_trip() {
    let motion = LinearMotion::new(Point::new(1.0, 2.0), Point::new(5.0, -1.0), 0.25)
        .unwrap()
        .with_policy(MotionPolicy::PingPong);
    round_trip(&motion);
    round_trip(&Goal::moving(Point::new(0.0, 0.0), Point::new(3.0, 0.0), 0.1, 0.5).unwrap());
    for shape in [
        ObstacleShape::disc(0.7).unwrap(),
        ObstacleShape::rectangle(2.0, 0.5).unwrap(),
        ObstacleShape::regular_polygon(6, 1.5).unwrap(),
        ObstacleShape::convex_polygon(&[Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(0.0, 1.0)]).unwrap(),
    ] {
        let json = json_round_trip(&shape);
        let back: ObstacleShape = serde_json::from_str(&json).unwrap();
        assert_eq!(back.kind_name(), shape.kind_name());
        assert_eq!(back.bounding_radius(), shape.bounding_radius(), "{json}");
    }
    let obstacle = MovingObstacle::new(
        ObstacleShape::rectangle(1.0, 2.0).unwrap(),
        Point::new(4.0, 4.0),
        Point::new(8.0, 4.0),
        0.5,
    )
    .unwrap()
    .with_orientation(0.3)
    .unwrap();
    let json = json_round_trip(&obstacle);
    let back: MovingObstacle = serde_json::from_str(&json).unwrap();
    for t in [0.0, 3.0, 100.0] {
        assert_eq!(back.position_at(t), obstacle.position_at(t));
        assert_eq!(back.aabb_at(t), obstacle.aabb_at(t));
    }
}

#[test]
fn invalid_world_parts_are_rejected_with_the_constructor_message() {
    let expected = ObstacleShape::disc(-1.0).unwrap_err().to_string();
    rejected::<ObstacleShape>(r#"{"Disc":{"radius":-1.0}}"#, &expected);
    let expected = ObstacleShape::convex_polygon(&[Point::new(0.0, 0.0), Point::new(1.0, 1.0), Point::new(2.0, 2.0)])
        .unwrap_err()
        .to_string();
    rejected::<ObstacleShape>(r#"{"Polygon":{"vertices":[[0,0],[1,1],[2,2]]}}"#, &expected);
    let expected = LinearMotion::new(Point::new(0.0, 0.0), Point::new(1.0, 0.0), -2.0)
        .unwrap_err()
        .to_string();
    rejected::<LinearMotion>(r#"{"start":[0,0],"target":[1,0],"speed":-2.0}"#, &expected);
    let expected = Goal::fixed(Point::new(0.0, 0.0), 0.0).unwrap_err().to_string();
    rejected::<Goal>(
        r#"{"motion":{"start":[0,0],"target":[0,0],"speed":0},"tolerance":0.0}"#,
        &expected,
    );
}

#[test]
fn grids_and_worlds_round_trip_compactly() {
    let mut grid = OccupancyGrid::new(100, 70, 0.1, Point::new(-1.0, 2.0)).unwrap();
    for (ix, iy) in [(0, 0), (99, 69), (50, 3), (63, 0), (64, 0)] {
        grid.set_cell(ix, iy, true).unwrap();
    }
    round_trip(&grid);
    let json = serde_json::to_string(&grid).unwrap();
    // 7000 cells in 110 words, not 7000 values.
    assert!(json.len() < 2000, "{} bytes", json.len());

    let obstacle = MovingObstacle::fixed(ObstacleShape::disc(0.5).unwrap(), Point::new(3.0, 5.0)).unwrap();
    let world = World::new(grid.clone(), 0.2).unwrap().with_obstacle(obstacle);
    let json = json_round_trip(&world);
    let back: World = serde_json::from_str(&json).unwrap();
    assert_eq!(back.grid(), world.grid());
    assert_eq!(back.inflated_grid(), world.inflated_grid());
    assert_eq!(back.robot_radius(), 0.2);
    for p in [Point::new(3.0, 5.0), Point::new(0.0, 4.0), Point::new(-0.95, 2.05)] {
        assert_eq!(back.is_free_at(p, 1.0), world.is_free_at(p, 1.0), "{p:?}");
    }
    let pose = Pose2::new(0.0, 4.0, 0.0);
    assert_eq!(
        back.clearance_at(pose.position(), 0.0),
        world.clearance_at(pose.position(), 0.0)
    );
}

#[test]
fn invalid_grids_are_rejected_with_the_constructor_message() {
    let expected = OccupancyGrid::new(0, 5, 0.1, Point::origin()).unwrap_err().to_string();
    rejected::<OccupancyGrid>(
        r#"{"width":0,"height":5,"resolution":0.1,"origin":[0,0],"bits":[]}"#,
        &expected,
    );
    let expected = GridError::CellBits {
        expected: 1,
        got: 2,
        cells: 10,
    }
    .to_string();
    rejected::<OccupancyGrid>(
        r#"{"width":5,"height":2,"resolution":0.1,"origin":[0,0],"bits":[0,0]}"#,
        &expected,
    );
    // Bit 10 is past the last of the 10 cells.
    let expected = GridError::CellBits {
        expected: 1,
        got: 1,
        cells: 10,
    }
    .to_string();
    rejected::<OccupancyGrid>(
        r#"{"width":5,"height":2,"resolution":0.1,"origin":[0,0],"bits":[1024]}"#,
        &expected,
    );
    let grid = r#"{"width":5,"height":2,"resolution":0.1,"origin":[0,0],"bits":[1023]}"#;
    let full: OccupancyGrid = serde_json::from_str(grid).unwrap();
    assert!(full.is_occupied_cell(4, 1));
    let expected = World::new(full, -0.5).unwrap_err().to_string();
    rejected::<World>(&format!(r#"{{"grid":{grid},"robot_radius":-0.5}}"#), &expected);
}

#[test]
fn every_inflation_setting_has_a_field_and_a_replayed_setter() {
    use ddmr_occupancy_grid::InflationConfig;
    use ddmr_params::testing::{SettingCase, check_settings};
    use serde_json::json;
    let cases: Vec<SettingCase> = vec![
        ("inscribed_radius", json!(0.3), Some((json!(-1.0), "inscribed_radius"))),
        ("inflation_radius", json!(1.0), Some((json!(-1.0), "inflation_radius"))),
        (
            "cost_scaling_factor",
            json!(3.0),
            Some((json!(0.0), "cost_scaling_factor")),
        ),
        ("unknown", json!("NoInformation"), None),
    ];
    check_settings(InflationConfig::SETTINGS, &InflationConfig::default(), &cases);
    assert_eq!(
        serde_json::to_string(&InflationConfig::default()).unwrap(),
        r#"{"inscribed_radius":0.1,"inflation_radius":0.55,"cost_scaling_factor":10.0,"unknown":"Lethal"}"#
    );
    // The radii are replayed together, so their order is checked whichever is read first.
    let expected = InflationConfig::default().with_radii(0.5, 0.4).unwrap_err().to_string();
    rejected::<InflationConfig>(r#"{"inflation_radius":0.4,"inscribed_radius":0.5}"#, &expected);
    let wide: InflationConfig = serde_json::from_str(r#"{"inflation_radius":2.0,"inscribed_radius":1.0}"#).unwrap();
    assert_eq!((wide.inscribed_radius(), wide.inflation_radius()), (1.0, 2.0));
}

#[test]
fn footprints_costmaps_and_footprint_worlds_round_trip() {
    use ddmr_occupancy_grid::{Costmap, Footprint, InflationConfig, UnknownCells};
    let rect = Footprint::rectangle(0.8, 0.5).unwrap();
    round_trip(&rect);
    round_trip(&Footprint::disc(0.3).unwrap());
    let json = serde_json::to_string(&rect).unwrap();
    assert!(json.starts_with(r#"{"Polygon":{"vertices":"#), "{json}");
    let expected = Footprint::polygon(&[Point::new(0.0, 0.0), Point::new(1.0, 1.0)])
        .unwrap_err()
        .to_string();
    rejected::<Footprint>(r#"{"Polygon":{"vertices":[[0,0],[1,1]]}}"#, &expected);

    let config = InflationConfig::new(0.2, 1.0, 3.0)
        .unwrap()
        .with_unknown(UnknownCells::NoInformation);
    round_trip(&config);
    let expected = InflationConfig::new(0.5, 0.4, 1.0).unwrap_err().to_string();
    rejected::<InflationConfig>(
        r#"{"inscribed_radius":0.5,"inflation_radius":0.4,"cost_scaling_factor":1.0}"#,
        &expected,
    );

    let mut grid = OccupancyGrid::new(30, 20, 0.1, Point::new(-1.0, 2.0)).unwrap();
    grid.set_cell(10, 10, true).unwrap();
    let costs = Costmap::new(&grid, &config);
    round_trip(&costs);
    let expected = GridError::SizeMismatch { expected: 2, got: 1 }.to_string();
    rejected::<Costmap>(
        r#"{"width":2,"height":1,"resolution":0.1,"origin":[0,0],"costs":[0]}"#,
        &expected,
    );

    // A world with a footprint keeps it; a disc world's JSON has no footprint key.
    let world = World::new(grid.clone(), 0.2).unwrap().with_footprint(rect.clone());
    let json = json_round_trip(&world);
    let back: World = serde_json::from_str(&json).unwrap();
    assert_eq!(back.footprint(), &rect);
    assert_eq!(back.robot_radius(), world.robot_radius());
    assert_eq!(back.inflated_grid(), world.inflated_grid());
    let pose = Pose2::new(0.3, 3.0, 0.7);
    assert_eq!(back.check_pose_static(pose), world.check_pose_static(pose));
    assert!(!json_round_trip(&World::new(grid.clone(), 0.2).unwrap()).contains("footprint"));

    // A cost layer set on the world survives, and one that does not fit the
    // grid is refused with `with_costmap`'s message; a world without one
    // has no `costmap` key and derives the same default layer again.
    let mut other = OccupancyGrid::new(30, 20, 0.1, Point::new(-1.0, 2.0)).unwrap();
    other.set_cell(3, 4, true).unwrap();
    let layer = Costmap::new(&other, &config);
    let world = World::new(grid.clone(), 0.2)
        .unwrap()
        .with_costmap(layer.clone())
        .unwrap();
    assert_ne!(
        &layer,
        World::new(grid.clone(), 0.2).unwrap().costmap(),
        "pick a layer unlike the default"
    );
    let json = json_round_trip(&world);
    let back: World = serde_json::from_str(&json).unwrap();
    assert!(back.has_costmap());
    assert_eq!(back.costmap(), &layer);
    let plain = World::new(grid.clone(), 0.2).unwrap();
    let json = json_round_trip(&plain);
    assert!(!json.contains("costmap"), "{json}");
    let back: World = serde_json::from_str(&json).unwrap();
    assert!(!back.has_costmap());
    assert_eq!(back.costmap(), plain.costmap());
    let small = Costmap::new(
        &OccupancyGrid::new(10, 20, 0.1, Point::new(-1.0, 2.0)).unwrap(),
        &config,
    );
    let expected = World::new(grid.clone(), 0.2)
        .unwrap()
        .with_costmap(small.clone())
        .unwrap_err()
        .to_string();
    let world_json = serde_json::to_string(&World::new(grid, 0.2).unwrap()).unwrap();
    let bad = format!(
        "{},\"costmap\":{}}}",
        world_json.strip_suffix('}').expect("a JSON object"),
        serde_json::to_string(&small).unwrap()
    );
    rejected::<World>(&bad, &expected);
}
