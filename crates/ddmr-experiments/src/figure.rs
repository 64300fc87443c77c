//! SVG figures drawn with plotters: line charts with bands, grouped bar
//! charts and path plots with obstacles and search trees.

use plotters::coord::Shift;
use plotters::prelude::*;

/// Why a figure could not be drawn.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum FigureError {
    /// The drawing backend failed.
    #[error("could not draw figure `{title}`: {message}")]
    Draw {
        /// The figure's title.
        title: String,
        /// The backend's message.
        message: String,
    },
    /// There was nothing finite to draw.
    #[error("figure `{0}` has no finite data points; check the series passed to it")]
    Empty(String),
}

/// The colour of the i-th series (a colour-blind-safe palette, Wong 2011).
pub fn palette(i: usize) -> RGBColor {
    const P: [RGBColor; 8] = [
        RGBColor(0, 114, 178),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(230, 159, 0),
        RGBColor(86, 180, 233),
        RGBColor(0, 0, 0),
        RGBColor(240, 228, 66),
    ];
    P[i % P.len()]
}

/// One named line, optionally with a shaded band (e.g. the interquartile range).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    /// Legend label.
    pub name: String,
    /// The line's points.
    pub points: Vec<(f64, f64)>,
    /// Optional band as (x, low, high).
    pub band: Vec<(f64, f64, f64)>,
    /// Draw as a dashed reference line rather than a solid one.
    pub dashed: bool,
}

impl Series {
    /// A solid line without a band.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            ..Self::default()
        }
    }

    /// Adds a band.
    #[must_use]
    pub fn with_band(mut self, band: Vec<(f64, f64, f64)>) -> Self {
        self.band = band;
        self
    }

    /// Draws the line dashed.
    #[must_use]
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
}

/// A line chart.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LineFigure {
    /// Title above the plot.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Logarithmic y axis (non-positive values are dropped).
    pub log_y: bool,
    /// Same scale on both axes (for x-y trajectories).
    pub equal_aspect: bool,
}

fn draw_err<E: std::fmt::Debug>(title: &str) -> impl Fn(E) -> FigureError + '_ {
    move |e| FigureError::Draw {
        title: title.to_string(),
        message: format!("{e:?}"),
    }
}

fn range_of(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return None;
    }
    if hi - lo < 1e-12 * (1.0 + hi.abs()) {
        let pad = 0.5 * (1.0 + hi.abs());
        return Some((lo - pad, hi + pad));
    }
    let pad = 0.04 * (hi - lo);
    Some((lo - pad, hi + pad))
}

const SIZE: (u32, u32) = (800, 560);

impl LineFigure {
    /// A chart with a title and axis labels and no series yet.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Self::default()
        }
    }

    /// Adds a series.
    #[must_use]
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// Logarithmic y axis.
    #[must_use]
    pub fn log_y(mut self) -> Self {
        self.log_y = true;
        self
    }

    /// Equal scale on both axes.
    #[must_use]
    pub fn equal_aspect(mut self) -> Self {
        self.equal_aspect = true;
        self
    }

    /// Renders the chart as an SVG document.
    ///
    /// A logarithmic y axis is drawn as a linear axis over `log10(y)` with
    /// labels `10^k`-scaled back, at most twelve decades deep (plotters'
    /// own log axis draws one mesh line per sub-decade and never finishes
    /// on a range that reaches `f64::MIN_POSITIVE`).
    ///
    /// # Errors
    /// [`FigureError::Empty`] when no series has a finite point, [`FigureError::Draw`] if plotters fails.
    pub fn to_svg(&self) -> Result<String, FigureError> {
        let log = self.log_y;
        let keep = |y: f64| y.is_finite() && (!log || y > 0.0);
        let ty = |y: f64| if log { libm::log10(y) } else { y };
        let all_y = || {
            self.series.iter().flat_map(|s| {
                s.points
                    .iter()
                    .map(|p| p.1)
                    .chain(s.band.iter().flat_map(|b| [b.1, b.2]))
                    .filter(|&y| keep(y))
                    .map(ty)
            })
        };
        let xs = self.series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
        let (Some(mut xr), Some(mut yr)) = (range_of(xs), range_of(all_y())) else {
            return Err(FigureError::Empty(self.title.clone()));
        };
        if log {
            yr.0 = yr.0.max(yr.1 - 12.0);
        }
        if self.equal_aspect {
            let (w, h) = (xr.1 - xr.0, yr.1 - yr.0);
            let target = (f64::from(SIZE.0) - 80.0) / (f64::from(SIZE.1) - 90.0);
            if w / h < target {
                let grow = 0.5 * (h * target - w);
                xr = (xr.0 - grow, xr.1 + grow);
            } else {
                let grow = 0.5 * (w / target - h);
                yr = (yr.0 - grow, yr.1 + grow);
            }
        }
        let floor = yr.0;
        // Points below the visible floor of a log axis sit on the floor.
        let map = |(x, y): (f64, f64)| (x, ty(y).max(floor));
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
            let e = draw_err(&self.title);
            root.fill(&WHITE).map_err(&e)?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&self.title, ("sans-serif", 20))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
                .map_err(&e)?;
            let y_fmt = |v: &f64| {
                if log {
                    format!("{:.2e}", libm::pow(10f64, *v))
                } else {
                    format!("{v:.3}")
                }
            };
            chart
                .configure_mesh()
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .y_label_formatter(&y_fmt)
                .draw()
                .map_err(&e)?;
            for (i, s) in self.series.iter().enumerate() {
                let c = palette(i);
                let band: Vec<_> = s
                    .band
                    .iter()
                    .filter(|b| b.0.is_finite() && keep(b.1) && keep(b.2))
                    .collect();
                if !band.is_empty() {
                    let upper = band.iter().map(|b| map((b.0, b.2)));
                    let lower: Vec<_> = band.iter().map(|b| map((b.0, b.1))).collect();
                    let poly: Vec<_> = upper.chain(lower.into_iter().rev()).collect();
                    chart
                        .draw_series(std::iter::once(Polygon::new(poly, c.mix(0.12))))
                        .map_err(&e)?;
                }
                let pts: Vec<_> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|p| p.0.is_finite() && keep(p.1))
                    .map(map)
                    .collect();
                let anno = if s.dashed {
                    chart
                        .draw_series(DashedLineSeries::new(pts, 6, 4, c.stroke_width(2)))
                        .map_err(&e)?
                } else {
                    chart.draw_series(LineSeries::new(pts, c.stroke_width(2))).map_err(&e)?
                };
                anno.label(&s.name)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(&e)?;
            root.present().map_err(&e)?;
        }
        Ok(svg)
    }
}

/// One bar series: name, one value per category, optional (low, high) whisker per category.
pub type BarSeries = (String, Vec<f64>, Vec<(f64, f64)>);

/// A grouped bar chart: one group per category, one bar per series in each group,
/// with optional error bars (low, high).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BarFigure {
    /// Title above the plot.
    pub title: String,
    /// y-axis label.
    pub y_label: String,
    /// Category labels along x (e.g. goal points).
    pub categories: Vec<String>,
    /// Series: name, one value per category, optional (low, high) per category.
    pub series: Vec<BarSeries>,
}

impl BarFigure {
    /// Renders the chart as an SVG document.
    ///
    /// # Errors
    /// [`FigureError::Empty`] when there is no finite value, [`FigureError::Draw`] if plotters fails.
    pub fn to_svg(&self) -> Result<String, FigureError> {
        let vals = self
            .series
            .iter()
            .flat_map(|s| s.1.iter().copied().chain(s.2.iter().flat_map(|e| [e.0, e.1])));
        let Some((_, hi)) = range_of(vals.chain(std::iter::once(0.0))) else {
            return Err(FigureError::Empty(self.title.clone()));
        };
        let n_cat = self.categories.len().max(1);
        let n_ser = self.series.len().max(1);
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
            let e = draw_err(&self.title);
            root.fill(&WHITE).map_err(&e)?;
            let cats = self.categories.clone();
            let mut chart = ChartBuilder::on(&root)
                .caption(&self.title, ("sans-serif", 20))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(0f64..n_cat as f64, 0f64..hi * 1.05)
                .map_err(&e)?;
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(n_cat * 2 + 1)
                .x_label_formatter(&|x: &f64| {
                    let k = x.floor() as usize;
                    if (x - x.floor() - 0.5).abs() < 1e-6 && k < cats.len() {
                        cats[k].clone()
                    } else {
                        String::new()
                    }
                })
                .y_desc(&self.y_label)
                .draw()
                .map_err(&e)?;
            let width = 0.8 / n_ser as f64;
            for (j, (name, values, errs)) in self.series.iter().enumerate() {
                let c = palette(j);
                let bars = values.iter().enumerate().filter(|(_, v)| v.is_finite()).map(|(k, &v)| {
                    let x0 = k as f64 + 0.1 + j as f64 * width;
                    Rectangle::new([(x0, 0.0), (x0 + width * 0.92, v)], c.filled())
                });
                chart
                    .draw_series(bars)
                    .map_err(&e)?
                    .label(name)
                    .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], c.filled()));
                let whiskers = errs
                    .iter()
                    .enumerate()
                    .filter(|(_, r)| r.0.is_finite() && r.1.is_finite())
                    .map(|(k, r)| {
                        let xm = k as f64 + 0.1 + (j as f64 + 0.46) * width;
                        PathElement::new(vec![(xm, r.0), (xm, r.1)], BLACK.stroke_width(1))
                    });
                chart.draw_series(whiskers).map_err(&e)?;
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(&e)?;
            root.present().map_err(&e)?;
        }
        Ok(svg)
    }
}

/// A map figure: the world's bounds, static occupied rectangles, obstacle
/// outlines (e.g. a moving obstacle drawn at several times, fading with
/// time), search-tree edges and named paths.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PathFigure {
    /// Title above the plot.
    pub title: String,
    /// World bounds: (min x, min y, max x, max y).
    pub bounds: (f64, f64, f64, f64),
    /// Static occupied areas as axis-aligned rectangles (x0, y0, x1, y1).
    pub static_rects: Vec<(f64, f64, f64, f64)>,
    /// Obstacle outlines as closed polygons with an opacity in (0, 1].
    pub obstacles: Vec<(Vec<(f64, f64)>, f64)>,
    /// Search-tree edges, drawn thin and grey.
    pub tree_edges: Vec<((f64, f64), (f64, f64))>,
    /// Named paths (one legend entry each).
    pub paths: Vec<Series>,
    /// Marked points (label, position): start, goals.
    pub markers: Vec<(String, (f64, f64))>,
}

impl PathFigure {
    /// Renders the map as an SVG document.
    ///
    /// # Errors
    /// [`FigureError::Empty`] for empty bounds, [`FigureError::Draw`] if plotters fails.
    pub fn to_svg(&self) -> Result<String, FigureError> {
        let (x0, y0, x1, y1) = self.bounds;
        if !(x1 > x0 && y1 > y0) {
            return Err(FigureError::Empty(self.title.clone()));
        }
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (760, 760)).into_drawing_area();
            let e = draw_err(&self.title);
            root.fill(&WHITE).map_err(&e)?;
            draw_map(&root, self).map_err(&e)?;
            root.present().map_err(&e)?;
        }
        Ok(svg)
    }
}

fn draw_map<'a>(
    root: &DrawingArea<SVGBackend<'a>, Shift>,
    f: &PathFigure,
) -> Result<(), DrawingAreaErrorKind<<SVGBackend<'a> as DrawingBackend>::ErrorType>> {
    let (x0, y0, x1, y1) = f.bounds;
    let mut chart = ChartBuilder::on(root)
        .caption(&f.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .light_line_style(WHITE)
        .draw()?;
    chart.draw_series(
        f.static_rects
            .iter()
            .map(|&(a, b, c, d)| Rectangle::new([(a, b), (c, d)], BLACK.mix(0.8).filled())),
    )?;
    chart.draw_series(
        f.tree_edges
            .iter()
            .map(|&(a, b)| PathElement::new(vec![a, b], RGBColor(170, 170, 170).stroke_width(1))),
    )?;
    chart.draw_series(f.obstacles.iter().map(|(poly, alpha)| {
        let mut p = poly.clone();
        if let Some(first) = p.first().copied() {
            p.push(first);
        }
        Polygon::new(p, RGBColor(200, 30, 30).mix(alpha.clamp(0.05, 1.0) * 0.6))
    }))?;
    for (i, s) in f.paths.iter().enumerate() {
        let c = palette(i);
        let pts = s.points.clone();
        let anno = if s.dashed {
            chart.draw_series(DashedLineSeries::new(pts, 6, 4, c.stroke_width(2)))?
        } else {
            chart.draw_series(LineSeries::new(pts, c.stroke_width(2)))?
        };
        anno.label(&s.name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    for (label, p) in &f.markers {
        chart.draw_series(std::iter::once(Circle::new(*p, 5, BLACK.filled())))?;
        chart.draw_series(std::iter::once(Text::new(
            label.clone(),
            (p.0 + 1.0, p.1 + 1.0),
            ("sans-serif", 14),
        )))?;
    }
    if !f.paths.is_empty() {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
    }
    Ok(())
}

/// Counts the distinct stroke colours of `<polyline>` elements in an SVG
/// written by this module: each line series is drawn (and its legend entry
/// too) in its own palette colour, so for a [`LineFigure`] this equals the
/// number of series. Used by tests that check figures.
pub fn count_line_colours(svg: &str) -> usize {
    let mut colours = std::collections::BTreeSet::new();
    for chunk in svg.split("<polyline").skip(1) {
        let tag = chunk.split('>').next().unwrap_or("");
        if let Some(i) = tag.find("stroke=\"") {
            let rest = &tag[i + 8..];
            if let Some(j) = rest.find('"') {
                colours.insert(rest[..j].to_string());
            }
        }
    }
    // the axes and mesh are black
    colours.remove("#000000");
    colours.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_figure_draws_each_series_once() {
        let f = LineFigure::new("t", "x", "y")
            .with(Series::new("a", vec![(0.0, 1.0), (1.0, 2.0)]).with_band(vec![(0.0, 0.5, 1.5), (1.0, 1.5, 2.5)]))
            .with(Series::new("b", vec![(0.0, 2.0), (1.0, 0.5)]).dashed())
            .with(Series::new("c", vec![(0.0, 3.0), (1.0, 3.0)]));
        let svg = f.to_svg().unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert_eq!(count_line_colours(&svg), 3);
        for name in ["a", "b", "c"] {
            assert!(svg.contains(&format!("\n{name}\n</text>")), "legend entry {name}");
        }
    }

    #[test]
    fn log_axis_with_tiny_values_finishes() {
        let f = LineFigure::new("t", "x", "y").log_y().with(Series::new(
            "a",
            vec![(0.0, 1e300), (1.0, 1e-300), (2.0, f64::MIN_POSITIVE)],
        ));
        assert!(f.to_svg().is_ok());
        let f = LineFigure::new("t", "x", "y")
            .log_y()
            .with(Series::new("a", vec![(0.0, 1.0), (1.0, 1.0)]));
        assert!(f.to_svg().is_ok());
    }

    #[test]
    fn log_axis_drops_non_positive() {
        let f = LineFigure::new("t", "x", "y")
            .log_y()
            .with(Series::new("a", vec![(0.0, 0.0), (1.0, 1e-3), (2.0, 1e-6)]));
        assert!(f.to_svg().is_ok());
        let empty = LineFigure::new("t", "x", "y")
            .log_y()
            .with(Series::new("a", vec![(0.0, -1.0)]));
        assert_eq!(empty.to_svg(), Err(FigureError::Empty("t".into())));
    }

    #[test]
    fn bars_and_maps() {
        let b = BarFigure {
            title: "len".into(),
            y_label: "m".into(),
            categories: vec!["g1".into(), "g2".into()],
            series: vec![
                ("RRT".into(), vec![1.0, 2.0], vec![(0.5, 1.5), (1.5, 2.5)]),
                ("BiRRT".into(), vec![1.5, f64::NAN], vec![]),
            ],
        };
        let svg = b.to_svg().unwrap();
        assert!(svg.contains("RRT") && svg.contains("g2"));
        let m = PathFigure {
            title: "map".into(),
            bounds: (0.0, 0.0, 10.0, 10.0),
            static_rects: vec![(1.0, 1.0, 2.0, 2.0)],
            obstacles: vec![(vec![(3.0, 3.0), (4.0, 3.0), (4.0, 4.0)], 0.5)],
            tree_edges: vec![((0.0, 0.0), (1.0, 1.0))],
            paths: vec![Series::new("p", vec![(0.0, 0.0), (9.0, 9.0)])],
            markers: vec![("start".into(), (0.0, 0.0))],
        };
        assert!(m.to_svg().unwrap().contains("start"));
        let bad = PathFigure::default();
        assert!(matches!(bad.to_svg(), Err(FigureError::Empty(_))));
    }
}
