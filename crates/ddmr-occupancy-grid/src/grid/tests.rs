use super::*;
use crate::shape::ObstacleShape;
use ddmr_kinematics::validate::{Expected, ParamError};

fn grid() -> OccupancyGrid {
    OccupancyGrid::new(10, 5, 0.5, Point::new(-1.0, 2.0)).unwrap()
}

#[test]
fn conversions_and_bounds() {
    let g = grid();
    assert_eq!(g.world_to_cell(Point::new(-1.0, 2.0)), Some((0, 0)));
    assert_eq!(g.world_to_cell(Point::new(3.99, 4.49)), Some((9, 4)));
    assert_eq!(g.world_to_cell(Point::new(4.0, 3.0)), None);
    assert_eq!(g.world_to_cell(Point::new(-1.01, 3.0)), None);
    assert_eq!(g.world_to_cell(Point::new(f64::NAN, 3.0)), None);
    assert_eq!(g.cell_center(1, 2), Some(Point::new(-0.25, 3.25)));
    assert_eq!(g.cell_center(10, 0), None);
    assert_eq!(g.bounds(), (Point::new(-1.0, 2.0), Point::new(4.0, 4.5)));
}

#[test]
fn set_and_query() {
    let mut g = grid();
    assert!(g.is_free(Point::new(0.1, 2.1)));
    g.set_cell(2, 0, true).unwrap();
    assert!(!g.is_free(Point::new(0.1, 2.1)));
    assert!(g.is_occupied_cell(2, 0));
    assert!(g.is_occupied_cell(20, 0));
    assert!(!g.is_free(Point::new(100.0, 2.1)));
    assert_eq!(g.count_occupied(), 1);
    g.set_cell(2, 0, false).unwrap();
    assert_eq!(g.count_occupied(), 0);
    assert!(matches!(
        g.set_cell(10, 0, true),
        Err(GridError::CellOutOfRange { ix: 10, .. })
    ));
    assert_eq!(g.set_point(Point::new(0.1, 2.1), true), Ok(true));
    assert_eq!(g.set_point(Point::new(50.0, 2.1), true), Ok(false));
    assert!(g.set_point(Point::new(f64::NAN, 2.1), true).is_err());
}

#[test]
fn constructor_errors() {
    let o = Point::origin();
    assert!(matches!(
        OccupancyGrid::new(0, 5, 1.0, o),
        Err(GridError::EmptyGrid { .. })
    ));
    assert!(matches!(
        OccupancyGrid::new(1 << 20, 1 << 20, 1.0, o),
        Err(GridError::TooLarge { .. })
    ));
    assert!(matches!(
        OccupancyGrid::new(usize::MAX, 2, 1.0, o),
        Err(GridError::TooLarge { .. })
    ));
    assert!(matches!(
        OccupancyGrid::new(5, 5, 0.0, o),
        Err(GridError::Param(ParamError {
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(matches!(
        OccupancyGrid::new(5, 5, f64::NAN, o),
        Err(GridError::Param(ParamError {
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        OccupancyGrid::new(5, 5, 1e-320, o),
        Err(GridError::Param(ParamError {
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        OccupancyGrid::new(5, 5, 1.0, Point::new(f64::INFINITY, 0.0)),
        Err(GridError::Param(ParamError {
            name: "origin x",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        OccupancyGrid::from_cells(2, 2, 1.0, o, &[true; 3]),
        Err(GridError::SizeMismatch { expected: 4, got: 3 })
    ));
}

#[test]
fn fill_rect_covers_cell_centres() {
    let mut g = OccupancyGrid::new(10, 10, 1.0, Point::origin()).unwrap();
    // Centres at 0.5, 1.5, ...: [1.0, 3.5] covers centres 1.5, 2.5, 3.5 in x.
    let n = g.fill_rect(Point::new(3.5, 2.0), Point::new(1.0, 0.0), true).unwrap();
    assert_eq!(n, 3 * 2);
    assert!(g.is_occupied_cell(1, 0) && g.is_occupied_cell(3, 1) && !g.is_occupied_cell(4, 0));
    assert!(!g.is_occupied_cell(1, 2));
    assert_eq!(g.fill_rect(Point::new(20.0, 20.0), Point::new(30.0, 30.0), true), Ok(0));
}

#[test]
fn rasterise_disc() {
    let mut g = OccupancyGrid::new(20, 20, 0.5, Point::origin()).unwrap();
    let disc = ObstacleShape::disc(1.0).unwrap();
    g.rasterise(&disc, Point::new(5.0, 5.0), 0.0, true).unwrap();
    for iy in 0..20 {
        for ix in 0..20 {
            let c = g.cell_center(ix, iy).unwrap();
            let inside = (c - Point::new(5.0, 5.0)).norm() <= 1.0;
            assert_eq!(g.is_occupied_cell(ix, iy), inside, "cell ({ix}, {iy})");
        }
    }
}

#[test]
fn rasterise_parry_matches_own_shapes() {
    use parry2d_f64::math::{Pose, Vector};
    use parry2d_f64::shape::Cuboid;
    let mut a = OccupancyGrid::new(40, 40, 0.25, Point::origin()).unwrap();
    let mut b = a.clone();
    let rect = ObstacleShape::rectangle(3.0, 1.0).unwrap();
    let na = a.rasterise(&rect, Point::new(5.0, 4.0), 0.6, true).unwrap();
    let cuboid = Cuboid::new(Vector::new(1.5, 0.5));
    let nb = b
        .rasterise_parry(&cuboid, &Pose::new(Vector::new(5.0, 4.0), 0.6), true)
        .unwrap();
    assert_eq!(a, b);
    assert_eq!(na, nb);
    // Area check: 3 m^2 of 1/16 m^2 cells is about 48 cells.
    assert!((40..=56).contains(&na), "{na}");
    let bad = Pose::new(Vector::new(f64::NAN, 0.0), 0.0);
    assert!(b.rasterise_parry(&cuboid, &bad, true).is_err());
}

#[test]
fn exact_segment_through_corner_is_conservative() {
    let mut g = OccupancyGrid::new(4, 4, 1.0, Point::origin()).unwrap();
    g.set_cell(1, 0, true).unwrap();
    // Passes exactly through the corner (1, 1), touching cell (1, 0) at a point.
    assert!(!g.segment_is_free_exact(Point::new(0.5, 0.5), Point::new(1.5, 1.5)));
    assert!(g.segment_is_free_exact(Point::new(0.5, 0.5), Point::new(0.5, 3.5)));
    assert!(!g.segment_is_free_exact(Point::new(0.5, 0.5), Point::new(3.5, 0.5)));
    assert!(!g.segment_is_free_exact(Point::new(0.5, 0.5), Point::new(4.5, 0.5)));
}

#[test]
fn sampled_segment_matlab_semantics() {
    let mut g = OccupancyGrid::new(100, 10, 0.1, Point::origin()).unwrap();
    g.set_cell(50, 0, true).unwrap(); // x in [5.0, 5.1)
    // Samples every 0.2 m from 4.0 land at 4.0, 4.2, ..., 5.0 -> hits.
    assert!(!g.segment_is_free(Point::new(4.0, 0.05), Point::new(6.0, 0.05), 0.2));
    // Samples at 4.95 + 0.3 k skip the occupied cell.
    assert!(g.segment_is_free(Point::new(4.95, 0.05), Point::new(5.25, 0.05), 0.3));
    assert!(!g.segment_is_free(Point::new(4.95, 0.05), Point::new(5.25, 0.05), 0.01));
    // NaN validation distance falls back to the exact check.
    assert!(!g.segment_is_free(Point::new(4.95, 0.05), Point::new(5.25, 0.05), f64::NAN));
}
