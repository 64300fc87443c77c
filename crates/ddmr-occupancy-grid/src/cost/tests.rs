use super::*;
use crate::mapfile::{MapError, MapMode, PgmImage, RosMapYaml};
use ddmr_kinematics::validate::{Expected, ParamError};

/// Nav2's computeCost written out independently (distance in metres).
fn nav2(d: f64, inscribed: f64, inflation: f64, k: f64) -> u8 {
    if d == 0.0 {
        254
    } else if d <= inscribed * (1.0 + 1e-9) {
        253
    } else if d <= inflation * (1.0 + 1e-9) {
        (252.0 * libm::exp(-k * (d - inscribed))).floor() as u8
    } else {
        0
    }
}

#[test]
fn a_single_obstacle_cell_gets_the_closed_form_at_every_distance() {
    let mut g = OccupancyGrid::new(41, 31, 0.05, Point::new(-1.0, 2.0)).unwrap();
    g.set_cell(17, 12, true).unwrap();
    for (inscribed, inflation, k) in [(0.1, 0.55, 10.0), (0.3, 1.0, 3.0), (0.0, 2.0, 1.5), (0.2, 0.2, 8.0)] {
        let config = InflationConfig::new(inscribed, inflation, k).unwrap();
        let c = Costmap::new(&g, &config);
        for iy in 0..31 {
            for ix in 0..41 {
                let d = 0.05 * libm::hypot(ix as f64 - 17.0, iy as f64 - 12.0);
                assert_eq!(
                    c.cell_cost(ix, iy),
                    Some(nav2(d, inscribed, inflation, k)),
                    "cell ({ix}, {iy}), d = {d}, {config:?}"
                );
            }
        }
    }
}

#[test]
fn the_boundaries_follow_nav2() {
    let config = InflationConfig::new(0.3, 1.0, 5.0).unwrap();
    assert_eq!(config.cost(0.0), LETHAL_OBSTACLE);
    assert_eq!(config.cost(-1.0), LETHAL_OBSTACLE);
    assert_eq!(config.cost(f64::NAN), LETHAL_OBSTACLE);
    // Six cells of 0.05 m are stored as 0.30000000000000004: inscribed still.
    assert_eq!(config.cost(6.0 * 0.05), INSCRIBED_INFLATED_OBSTACLE);
    assert_eq!(config.cost(0.3 + 1e-6), 251); // 252 * exp(-5e-6) = 251.998...
    assert_eq!(config.cost(1.0), (252.0 * libm::exp(-3.5f64)) as u8);
    assert_eq!(config.cost(1.0 + 1e-6), FREE_SPACE);
    assert_eq!(config.cost(f64::INFINITY), FREE_SPACE);
    // Nav2's defaults.
    let d = InflationConfig::default();
    assert_eq!(
        (
            d.inscribed_radius(),
            d.inflation_radius(),
            d.cost_scaling_factor(),
            d.unknown()
        ),
        (0.1, 0.55, 10.0, UnknownCells::Lethal)
    );
}

#[test]
fn bad_configurations_are_rejected_with_typed_errors() {
    let param = |r: Result<InflationConfig, GridError>, name: &str, expected: Expected| {
        assert!(
            matches!(&r, Err(GridError::Param(ParamError { name: n, expected: e, .. })) if *n == name && *e == expected),
            "{r:?}"
        );
    };
    param(
        InflationConfig::new(-0.1, 1.0, 1.0),
        "inscribed_radius",
        Expected::NonNegative,
    );
    param(
        InflationConfig::new(0.1, f64::NAN, 1.0),
        "inflation_radius",
        Expected::Finite,
    );
    param(
        InflationConfig::new(0.1, 1.0, 0.0),
        "cost_scaling_factor",
        Expected::Positive,
    );
    param(
        InflationConfig::default().with_cost_scaling_factor(f64::INFINITY),
        "cost_scaling_factor",
        Expected::Finite,
    );
    param(
        InflationConfig::default().with_inflation_radius(-1.0),
        "inflation_radius",
        Expected::NonNegative,
    );
    let e = InflationConfig::new(0.5, 0.4, 1.0).unwrap_err();
    assert_eq!(
        e,
        GridError::InflationRadius {
            inflation_radius: 0.4,
            inscribed_radius: 0.5
        }
    );
    assert!(e.to_string().contains("raise inflation_radius"), "{e}");
    assert!(matches!(
        InflationConfig::default().with_inscribed_radius(0.6),
        Err(GridError::InflationRadius { .. })
    ));
    assert!(matches!(
        InflationConfig::default().with_inflation_radius(0.05),
        Err(GridError::InflationRadius { .. })
    ));
    // Raising the inflation radius first makes room for a larger inscribed radius.
    let c = InflationConfig::default()
        .with_inflation_radius(2.0)
        .and_then(|c| c.with_inscribed_radius(0.6))
        .unwrap();
    assert_eq!((c.inscribed_radius(), c.inflation_radius()), (0.6, 2.0));
    // Equal radii are allowed (a step from 253 to 0).
    assert!(InflationConfig::new(0.4, 0.4, 1.0).is_ok());
}

/// A 7 x 1 corridor: occupied at x = 0, unknown at x = 1 and 4..=6.
fn corridor() -> (OccupancyGrid, OccupancyGrid) {
    let mut g = OccupancyGrid::new(7, 1, 0.1, Point::origin()).unwrap();
    g.set_cell(0, 0, true).unwrap();
    let mut u = OccupancyGrid::new(7, 1, 0.1, Point::origin()).unwrap();
    for ix in [0, 1, 4, 5, 6] {
        u.set_cell(ix, 0, true).unwrap(); // (0, 0) is occupied and unknown: occupied wins
    }
    (g, u)
}

#[test]
fn unknown_cells_follow_the_policy() {
    let (g, u) = corridor();
    let base = InflationConfig::new(0.1, 0.25, 2.0).unwrap();
    let known = |d: f64| base.cost(d);
    let row = |policy| {
        let c = Costmap::with_unknown(&g, &u, &base.with_unknown(policy)).unwrap();
        c.as_slice().to_vec()
    };
    // Free: as if the unknown cells were free.
    assert_eq!(row(UnknownCells::Free), Costmap::new(&g, &base).as_slice());
    assert_eq!(row(UnknownCells::Free)[..3], [254, 253, known(0.2)]);
    // NoInformation: unknown cells keep 255 unless within the inscribed radius.
    assert_eq!(
        row(UnknownCells::NoInformation),
        [254, 253, known(0.2), 0, 255, 255, 255]
    );
    // Lethal: unknown cells are obstacles and inflate around themselves.
    assert_eq!(row(UnknownCells::Lethal), [254, 254, 253, 253, 254, 254, 254]);
    let l = InflationConfig::new(0.0, 0.3, 2.0).unwrap();
    let c = Costmap::with_unknown(&g, &u, &l).unwrap();
    assert_eq!(c.as_slice()[2..4], [l.cost(0.1), l.cost(0.1)]);
}

#[test]
fn an_unknown_mask_of_another_geometry_is_rejected() {
    let (g, _) = corridor();
    for (mask, what) in [
        (OccupancyGrid::new(6, 1, 0.1, Point::origin()).unwrap(), "size"),
        (OccupancyGrid::new(7, 1, 0.2, Point::origin()).unwrap(), "resolution"),
        (OccupancyGrid::new(7, 1, 0.1, Point::new(0.0, 1.0)).unwrap(), "origin"),
    ] {
        let e = Costmap::with_unknown(&g, &mask, &InflationConfig::default()).unwrap_err();
        assert_eq!(e, GridError::GeometryMismatch { what });
    }
}

#[test]
fn accessors_thresholds_and_raw_costs() {
    let (g, u) = corridor();
    let config = InflationConfig::new(0.1, 0.25, 2.0)
        .unwrap()
        .with_unknown(UnknownCells::NoInformation);
    let c = Costmap::with_unknown(&g, &u, &config).unwrap();
    assert_eq!(
        (c.width(), c.height(), c.resolution(), c.origin()),
        (7, 1, 0.1, Point::origin())
    );
    assert_eq!(c.cost_at(Point::new(0.05, 0.05)), LETHAL_OBSTACLE);
    assert_eq!(c.cost_at(Point::new(0.15, 0.05)), INSCRIBED_INFLATED_OBSTACLE);
    assert_eq!(c.cost_at(Point::new(-0.01, 0.05)), LETHAL_OBSTACLE);
    assert_eq!(c.cost_at(Point::new(f64::NAN, 0.05)), LETHAL_OBSTACLE);
    assert_eq!(c.cell_cost(7, 0), None);
    let t = c.threshold(INSCRIBED_INFLATED_OBSTACLE);
    assert_eq!(
        (0..7).map(|ix| t.is_occupied_cell(ix, 0)).collect::<Vec<_>>(),
        [true, true, false, false, true, true, true]
    );
    let h = c.histogram();
    assert_eq!((h[254], h[253], h[0], h[255]), (1, 1, 1, 3));
    let back = Costmap::from_costs(7, 1, 0.1, Point::origin(), c.as_slice().to_vec()).unwrap();
    assert_eq!(back, c);
    assert_eq!(
        Costmap::from_costs(7, 1, 0.1, Point::origin(), vec![0; 6]),
        Err(GridError::SizeMismatch { expected: 7, got: 6 })
    );
    assert!(matches!(
        Costmap::from_costs(0, 1, 0.1, Point::origin(), vec![]),
        Err(GridError::EmptyGrid { .. })
    ));
    // An empty grid is free everywhere.
    let free = Costmap::new(
        &OccupancyGrid::new(3, 3, 1.0, Point::origin()).unwrap(),
        &InflationConfig::default(),
    );
    assert!(free.as_slice().iter().all(|&c| c == FREE_SPACE));
}

#[test]
fn trinary_maps_become_cost_layers_with_their_unknown_cells() {
    // One row: occupied, free, unknown, free.
    let img = PgmImage {
        width: 4,
        height: 1,
        maxval: 255,
        pixels: vec![0, 254, 205, 254],
    };
    let meta = RosMapYaml::new("m.pgm", 0.1, Point::origin());
    let config = InflationConfig::new(0.0, 0.15, 1.0).unwrap();
    let costs = |policy| {
        Costmap::from_ros_map(&img, &meta, &config.with_unknown(policy))
            .unwrap()
            .as_slice()
            .to_vec()
    };
    assert_eq!(costs(UnknownCells::NoInformation), [254, config.cost(0.1), 255, 0]);
    assert_eq!(costs(UnknownCells::Free), [254, config.cost(0.1), 0, 0]);
    assert_eq!(
        costs(UnknownCells::Lethal),
        [254, config.cost(0.1), 254, config.cost(0.1)]
    );
    let mut raw = meta.clone();
    raw.mode = MapMode::Raw;
    assert!(matches!(
        Costmap::from_ros_map(&img, &raw, &config),
        Err(MapError::Metadata { .. })
    ));
    assert!(matches!(
        Costmap::from_cost_image(&img, &meta),
        Err(MapError::Metadata { .. })
    ));
    // A binary grid refuses a raw map.
    assert!(matches!(
        OccupancyGrid::from_ros_map(&img, &raw, crate::RosMapOptions::default()),
        Err(MapError::Metadata { .. })
    ));
}

#[test]
fn cost_files_round_trip_in_both_encodings() {
    let (g, u) = corridor();
    let c = Costmap::with_unknown(
        &g,
        &u,
        &InflationConfig::new(0.1, 0.25, 2.0)
            .unwrap()
            .with_unknown(UnknownCells::NoInformation),
    )
    .unwrap();
    for binary in [true, false] {
        let (yaml, pgm) = c.to_ros_map_bytes("c.pgm", binary).unwrap();
        assert!(yaml.contains("mode: raw"), "{yaml}");
        assert_eq!(Costmap::from_bytes(&yaml, &pgm).unwrap(), c);
    }
    let mut img = c.to_pgm();
    let mut meta = RosMapYaml::new("c.pgm", 0.1, Point::origin());
    meta.mode = MapMode::Raw;
    meta.negate = true;
    assert!(matches!(
        Costmap::from_cost_image(&img, &meta),
        Err(MapError::Metadata { .. })
    ));
    meta.negate = false;
    img.maxval = 1000;
    assert!(matches!(
        Costmap::from_cost_image(&img, &meta),
        Err(MapError::Metadata { .. })
    ));
}
