//! The inflation of a grid with unknown cells.

use super::{Costmap, INSCRIBED_INFLATED_OBSTACLE, InflationConfig, LETHAL_OBSTACLE, NO_INFORMATION, UnknownCells};
use crate::grid::OccupancyGrid;

/// The cost layer of `grid` with the cells set in `unknown` unknown; the
/// two grids have one geometry.
///
/// The obstacles the distance field is computed from are the occupied
/// cells, plus the unknown ones under [`UnknownCells::Lethal`]. A known
/// cell gets [`InflationConfig::cost`] of its distance; an unknown cell
/// gets `LETHAL_OBSTACLE` (`Lethal`), the cost of its distance (`Free`), or
/// Nav2's update rule for a `NO_INFORMATION` cell with `inflate_unknown`
/// off (`NoInformation`): the new cost if it is at least
/// `INSCRIBED_INFLATED_OBSTACLE`, else `max(NO_INFORMATION, cost)`, which
/// is 255. (Nav2's inflation layer, `updateCosts`: `if (old_cost ==
/// NO_INFORMATION && (inflate_unknown_ ? (cost > FREE_SPACE) : (cost >=
/// INSCRIBED_INFLATED_OBSTACLE))) master_array[index] = cost; else
/// master_array[index] = std::max(old_cost, cost);`.)
pub(super) fn inflate(grid: &OccupancyGrid, unknown: &OccupancyGrid, config: &InflationConfig) -> Costmap {
    let policy = config.unknown();
    let words = unknown.as_words();
    let is_unknown = |i: usize| (words[i >> 6] >> (i & 63)) & 1 == 1;
    let field = if policy == UnknownCells::Lethal {
        let mut sources = grid.clone();
        sources.set_where(is_unknown);
        sources.distance_field()
    } else {
        grid.distance_field()
    };
    let mut costmap = Costmap::from_distance_field(&field, config);
    if policy == UnknownCells::NoInformation {
        let occupied = grid.as_words();
        for (i, c) in costmap.costs.iter_mut().enumerate() {
            let known_occupied = (occupied[i >> 6] >> (i & 63)) & 1 == 1;
            if is_unknown(i) && !known_occupied && *c < INSCRIBED_INFLATED_OBSTACLE {
                *c = NO_INFORMATION;
            }
        }
    }
    debug_assert!(
        policy != UnknownCells::Lethal
            || costmap
                .costs
                .iter()
                .enumerate()
                .all(|(i, &c)| !is_unknown(i) || c == LETHAL_OBSTACLE)
    );
    costmap
}
