//! An SVG of a map's costmap (Nav2's inflation gradient) with planners'
//! paths over it, for `examples/real_maps.rs` (included with `#[path]`).
//!
//! The picture is cropped to the free cells (plus a margin). Large maps are drawn in blocks of cells (each block takes its most
//! expensive cell), so that the picture stays at most about `MAX_PIXELS`
//! blocks wide; each row of blocks is one `<rect>` per run of equal colour.

use std::fmt::Write as _;

use ddmr::occupancy_grid::{Costmap, INSCRIBED_INFLATED_OBSTACLE, LETHAL_OBSTACLE, OccupancyGrid, Path, Point};

/// The most blocks along the longer side of the picture.
const MAX_PIXELS: usize = 700;

/// Fill colours of the inflation gradient, cheapest first (1..=252 in equal bands).
const GRADIENT: [&str; 6] = ["#fff5eb", "#fee6ce", "#fdd0a2", "#fdae6b", "#fd8d3c", "#e6550d"];

/// Stroke colours of the paths, one per planner (repeating).
pub const PALETTE: [&str; 10] = [
    "#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f", "#000000",
];

/// One planner's paths on the map, with its label and colour.
pub struct Layer<'a> {
    /// Legend text.
    pub label: &'a str,
    /// Stroke colour.
    pub colour: &'a str,
    /// Its paths (one per start/goal pair it solved).
    pub paths: Vec<Path>,
}

/// The colour class of a cell: 0 free, 1..=6 the gradient bands, 7
/// inscribed, 8 lethal or occupied.
fn class(grid: &OccupancyGrid, costs: &Costmap, ix: usize, iy: usize) -> u8 {
    if grid.is_occupied_cell(ix, iy) {
        return 8;
    }
    match costs.cell_cost(ix, iy).unwrap_or(LETHAL_OBSTACLE) {
        0 => 0,
        c if c >= LETHAL_OBSTACLE => 8,
        INSCRIBED_INFLATED_OBSTACLE => 7,
        // 1..=252 into six bands: at most 5 after the division.
        c => 1 + ((u16::from(c) - 1) * 6 / 252) as u8,
    }
}

fn colour(class: u8) -> &'static str {
    match class {
        1..=6 => GRADIENT[usize::from(class - 1)],
        7 => "#a63603",
        _ => "#252525",
    }
}

/// The SVG: the costmap in blocks, the start (circle) and goal (square) of
/// every pair, and every layer's paths as polylines with a legend.
pub fn map_svg(grid: &OccupancyGrid, costs: &Costmap, pairs: &[(Point, Point)], layers: &[Layer<'_>]) -> String {
    // Crop to the free cells plus a margin: a map may be mostly unknown
    // around a small arena.
    let (mut c0, mut c1, mut r0, mut r1) = (grid.width(), 0, grid.height(), 0);
    for r in 0..grid.height() {
        for c in 0..grid.width() {
            if !grid.is_occupied_cell(c, r) {
                (c0, c1, r0, r1) = (c0.min(c), c1.max(c), r0.min(r), r1.max(r));
            }
        }
    }
    if c0 > c1 {
        (c0, c1, r0, r1) = (0, grid.width() - 1, 0, grid.height() - 1);
    }
    let margin = 10;
    let (c0, r0) = (c0.saturating_sub(margin), r0.saturating_sub(margin));
    let (c1, r1) = (
        (c1 + margin).min(grid.width() - 1),
        (r1 + margin).min(grid.height() - 1),
    );
    let (w, h) = (c1 - c0 + 1, r1 - r0 + 1);
    let block = w.max(h).div_ceil(MAX_PIXELS).max(1);
    let (bw, bh) = (w.div_ceil(block), h.div_ceil(block));
    let px = (900.0 / bw.max(bh) as f64).clamp(1.0, 8.0);
    let (width, height) = (bw as f64 * px, bh as f64 * px);
    let legend = 18.0 * layers.len() as f64 + 10.0;
    let res = grid.resolution();
    let corner = Point::new(grid.origin().x + c0 as f64 * res, grid.origin().y + r0 as f64 * res);
    let scale = px / (res * block as f64);
    let to_svg = |p: Point| ((p.x - corner.x) * scale, height - (p.y - corner.y) * scale);

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{:.0}" viewBox="0 0 {width:.1} {:.1}">"#,
        height + legend,
        height + legend
    );
    let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#fff"/>"##);
    let _ = writeln!(s, r#"<g shape-rendering="crispEdges">"#);
    for by in 0..bh {
        let mut row: Vec<u8> = Vec::with_capacity(bw);
        for bx in 0..bw {
            let mut c = 0u8;
            for iy in r0 + by * block..r0 + ((by + 1) * block).min(h) {
                for ix in c0 + bx * block..c0 + ((bx + 1) * block).min(w) {
                    c = c.max(class(grid, costs, ix, iy));
                }
            }
            row.push(c);
        }
        let y = height - (by + 1) as f64 * px;
        let mut bx = 0;
        while bx < bw {
            let c = row[bx];
            let run = bx;
            while bx < bw && row[bx] == c {
                bx += 1;
            }
            if c != 0 {
                let _ = writeln!(
                    s,
                    r#"<rect x="{:.2}" y="{y:.2}" width="{:.2}" height="{px:.2}" fill="{}"/>"#,
                    run as f64 * px,
                    (bx - run) as f64 * px,
                    colour(c)
                );
            }
        }
    }
    s.push_str("</g>\n");
    let stroke = (width.max(height) / 500.0).max(1.0);
    for layer in layers {
        let _ = writeln!(
            s,
            r#"<g fill="none" stroke="{}" stroke-width="{stroke:.2}" stroke-opacity="0.85">"#,
            layer.colour
        );
        for path in &layer.paths {
            let points: Vec<String> = path
                .poses()
                .iter()
                .map(|p| {
                    let (x, y) = to_svg(p.position());
                    format!("{x:.1},{y:.1}")
                })
                .collect();
            let _ = writeln!(s, r#"<polyline points="{}"/>"#, points.join(" "));
        }
        s.push_str("</g>\n");
    }
    let mark = 3.0 * stroke;
    for (i, &(a, b)) in pairs.iter().enumerate() {
        let ((ax, ay), (gx, gy)) = (to_svg(a), to_svg(b));
        let _ = writeln!(
            s,
            r##"<circle cx="{ax:.1}" cy="{ay:.1}" r="{mark:.1}" fill="#2ca02c" stroke="#000"/><rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#d62728" stroke="#000"/><text x="{:.1}" y="{:.1}" font-size="{:.0}" font-family="sans-serif">{i}</text>"##,
            gx - mark,
            gy - mark,
            2.0 * mark,
            2.0 * mark,
            ax + mark,
            ay - mark,
            4.0 * mark
        );
    }
    for (k, layer) in layers.iter().enumerate() {
        let y = height + 14.0 + 18.0 * k as f64;
        let _ = writeln!(
            s,
            r#"<line x1="8" y1="{:.1}" x2="32" y2="{:.1}" stroke="{}" stroke-width="3"/><text x="38" y="{y:.1}" font-size="13" font-family="sans-serif">{} ({} paths)</text>"#,
            y - 4.0,
            y - 4.0,
            layer.colour,
            layer.label,
            layer.paths.len()
        );
    }
    s.push_str("</svg>\n");
    s
}
