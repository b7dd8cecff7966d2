//! The report's figures, each as `<stem>.svg` and `<stem>.png`: Fig. 4 (centroid success
//! case by case at K = 9), Fig. 5 (loss and success rates against K, one series per
//! strategy), Fig. 6 (one clustering in spherical coordinates) and the reliability
//! diagrams of the models' predictions.
//!
//! Series are told apart by colour (a colour-blind-safe palette), marker and dash, and
//! strategies sit side by side around each integer K, so that equal series (all zeros,
//! say) stay visible.

use std::path::Path;

use plotters::coord::CoordTranslate;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::io::write_atomic;

use super::tables::{CaseTable, FIG4_K, Pooled, Stat, Summary, strategy_rank};

type DrawResult<T, DB> = Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn io_err(path: &Path, e: impl std::fmt::Display) -> miette::Report {
    miette::miette!(
        help = "check that the directory exists and is writable",
        "cannot write `{}`: {e}",
        path.display()
    )
}

/// Okabe & Ito's colour-blind-safe colours (yellow left out: unreadable on white).
const SERIES: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// Twelve distinguishable colours for clusters (Tol's muted and bright schemes).
const CLUSTERS: [RGBColor; 12] = [
    RGBColor(51, 34, 136),
    RGBColor(136, 204, 238),
    RGBColor(68, 170, 153),
    RGBColor(17, 119, 51),
    RGBColor(153, 153, 51),
    RGBColor(221, 204, 119),
    RGBColor(204, 102, 119),
    RGBColor(136, 34, 85),
    RGBColor(170, 68, 153),
    RGBColor(238, 102, 119),
    RGBColor(102, 102, 102),
    RGBColor(0, 0, 0),
];

fn series_colour(i: usize) -> RGBColor {
    SERIES[i % SERIES.len()]
}

fn cluster_colour(i: usize) -> RGBColor {
    CLUSTERS[i % CLUSTERS.len()]
}

/// Draws marker `shape` (circle, triangle, square, diamond, cross, then hollow versions)
/// at `at`, `size` pixels across its half.
fn draw_marker<DB: DrawingBackend, CT: CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    at: CT::From,
    shape: usize,
    colour: RGBColor,
    size: i32,
) -> DrawResult<(), DB>
where
    CT::From: Clone,
{
    let style = if (shape / 5).is_multiple_of(2) {
        colour.filled()
    } else {
        colour.stroke_width(2)
    };
    let s = size;
    let base = EmptyElement::at(at);
    match shape % 5 {
        0 => area.draw(&(base + Circle::new((0, 0), s, style))),
        1 => area.draw(&(base + TriangleMarker::new((0, 0), s + 1, style))),
        2 => area.draw(&(base + Rectangle::new([(-s, -s), (s, s)], style))),
        3 => area.draw(
            &(base
                + Polygon::new(
                    vec![(0, -s - 1), (s + 1, 0), (0, s + 1), (-s - 1, 0)],
                    style,
                )),
        ),
        _ => area.draw(&(base + Cross::new((0, 0), s, colour.stroke_width(2)))),
    }
}

/// The centroid mark: a white disc, black ring and a cross in the cluster's colour.
fn draw_centroid<DB: DrawingBackend, CT: CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    at: CT::From,
    colour: RGBColor,
) -> DrawResult<(), DB>
where
    CT::From: Clone,
{
    area.draw(
        &(EmptyElement::at(at)
            + Circle::new((0, 0), 9, WHITE.filled())
            + Circle::new((0, 0), 9, BLACK.stroke_width(2))
            + Cross::new((0, 0), 6, colour.stroke_width(3))),
    )
}

/// Renders `draw` as `<stem>.svg` and `<stem>.png` of `size` pixels.
fn save(
    stem: &Path,
    size: (u32, u32),
    svg_draw: impl Fn(DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), String>,
    png_draw: impl Fn(DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), String>,
) -> miette::Result<()> {
    let svg = stem.with_extension("svg");
    let mut text = String::new();
    svg_draw(SVGBackend::with_string(&mut text, size).into_drawing_area())
        .map_err(|e| io_err(&svg, e))?;
    write_atomic(&svg, text.as_bytes()).map_err(|e| io_err(&svg, e))?;
    let png = stem.with_extension("png");
    let dir = png.parent().unwrap_or(Path::new("."));
    let tmp = tempfile::Builder::new()
        .suffix(".png")
        .tempfile_in(dir)
        .map_err(|e| io_err(&png, e))?;
    png_draw(BitMapBackend::new(tmp.path(), size).into_drawing_area())
        .map_err(|e| io_err(&png, e))?;
    tmp.persist(&png).map_err(|e| io_err(&png, e.error))?;
    Ok(())
}

/// One legend row after another across `area`: marker, line (dashed or solid) and name.
fn legend_row<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, usize, RGBColor, bool)],
) -> DrawResult<(), DB> {
    let (w, h) = area.dim_in_pixel();
    let step = (w as i32 / entries.len().max(1) as i32).min(220);
    let y = h as i32 / 2;
    let start = (w as i32 - step * entries.len() as i32) / 2;
    for (i, (name, shape, colour, dashed)) in entries.iter().enumerate() {
        let x = start + step * i as i32;
        if *dashed {
            for dx in [0, 10, 20, 30] {
                area.draw(&PathElement::new(
                    vec![(x + dx, y), (x + dx + 6, y)],
                    colour.stroke_width(2),
                ))?;
            }
        } else {
            area.draw(&PathElement::new(
                vec![(x, y), (x + 36, y)],
                colour.stroke_width(2),
            ))?;
        }
        draw_marker(area, (x + 18, y), *shape, *colour, 5)?;
        area.draw(&Text::new(
            name.clone(),
            (x + 44, y - 8),
            ("sans-serif", 16).into_font(),
        ))?;
    }
    Ok(())
}

const PANELS: [&str; 4] = [
    "loss",
    "centroid success",
    "distribution success",
    "planning success",
];

/// "n = 15 runs per point", or the range when points differ (each point then shows its n).
fn n_label(rows: &[&Summary]) -> (String, bool) {
    let lo = rows.iter().map(|s| s.runs).min().unwrap_or(0);
    let hi = rows.iter().map(|s| s.runs).max().unwrap_or(0);
    if lo == hi {
        (format!("n = {lo} runs per point"), false)
    } else {
        (
            format!("n = {lo}..{hi} runs per point (written beside each point)"),
            true,
        )
    }
}

fn draw_fig5<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    scenario: &str,
    rows: &[&Summary],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let (n_text, n_each) = n_label(rows);
    let root = root
        .titled(
            &format!("{scenario}: mean ± 1 s.e. against K; {n_text}"),
            ("sans-serif", 22),
        )
        .map_err(err)?;
    let (legend, body) = root.split_vertically(34);
    let mut strategies: Vec<&str> = rows.iter().map(|s| s.strategy.as_str()).collect();
    strategies.sort_by_key(|s| strategy_rank(s));
    strategies.dedup();
    let entries: Vec<(String, usize, RGBColor, bool)> = strategies
        .iter()
        .enumerate()
        .map(|(i, s)| (s.to_string(), i, series_colour(i), i % 2 == 1))
        .collect();
    legend_row(&legend, &entries).map_err(err)?;
    let mut ks: Vec<usize> = rows.iter().map(|s| s.k).collect();
    ks.sort_unstable();
    ks.dedup();
    // The K axis counts hundredths of K, so that ticks fall on integer K only.
    let kmin = ks.first().copied().unwrap_or(5) as i32 * 100;
    let kmax = ks.last().copied().unwrap_or(12) as i32 * 100;
    // Strategies side by side within 0.7 of each K.
    let width = 70.0 / strategies.len().max(1) as f64;
    let offset =
        |i: usize| ((i as f64 - (strategies.len() as f64 - 1.0) / 2.0) * width).round() as i32;
    let cap = ((width * 0.3).min(6.0).round() as i32).max(2);
    for (panel, area) in body.split_evenly((2, 2)).into_iter().enumerate() {
        let (lo, hi) = if panel == 0 {
            let lo = rows
                .iter()
                .map(|s| s.stats[0].mean - s.stats[0].se)
                .fold(f64::INFINITY, f64::min);
            let hi = rows
                .iter()
                .map(|s| s.stats[0].mean + s.stats[0].se)
                .fold(f64::NEG_INFINITY, f64::max);
            let pad = ((hi - lo) * 0.05).max(1.0);
            (lo - pad, hi + pad)
        } else {
            (-0.03, 1.05)
        };
        let mut chart = ChartBuilder::on(&area)
            .caption(PANELS[panel], ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(
                (kmin - 50..kmax + 50)
                    .with_key_points(ks.iter().map(|&k| k as i32 * 100).collect()),
                lo..hi,
            )
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("K")
            .x_label_formatter(&|x| format!("{}", x / 100))
            .light_line_style(WHITE)
            .draw()
            .map_err(err)?;
        for (i, strategy) in strategies.iter().enumerate() {
            let colour = series_colour(i);
            let pts: Vec<(i32, Stat, usize)> = rows
                .iter()
                .filter(|s| s.strategy == *strategy)
                .map(|s| (s.k as i32 * 100 + offset(i), s.stats[panel], s.runs))
                .collect();
            let line = pts.iter().map(|(k, s, _)| (*k, s.mean));
            if i % 2 == 1 {
                chart
                    .draw_series(DashedLineSeries::new(line, 6, 4, colour.stroke_width(2)))
                    .map_err(err)?;
            } else {
                chart
                    .draw_series(LineSeries::new(line, colour.stroke_width(2)))
                    .map_err(err)?;
            }
            for (k, s, _) in &pts {
                let (a, b) = (s.mean - s.se, s.mean + s.se);
                chart
                    .draw_series([
                        PathElement::new(vec![(*k, a), (*k, b)], colour.stroke_width(1)),
                        PathElement::new(vec![(k - cap, a), (k + cap, a)], colour.stroke_width(1)),
                        PathElement::new(vec![(k - cap, b), (k + cap, b)], colour.stroke_width(1)),
                    ])
                    .map_err(err)?;
            }
            for (k, s, _) in &pts {
                draw_marker(chart.plotting_area(), (*k, s.mean), i, colour, 5).map_err(err)?;
            }
            if n_each {
                chart
                    .draw_series(pts.iter().map(|(k, s, n)| {
                        Text::new(
                            format!("{n}"),
                            (*k, s.mean + s.se),
                            ("sans-serif", 10).into_font().color(&colour),
                        )
                    }))
                    .map_err(err)?;
            }
        }
    }
    root.present().map_err(err)
}

/// Fig. 5 for one scenario as `<stem>.svg` and `<stem>.png`.
pub fn plot_fig5(summaries: &[Summary], scenario: &str, stem: &Path) -> miette::Result<()> {
    let rows: Vec<&Summary> = summaries
        .iter()
        .filter(|s| s.scenario == scenario)
        .collect();
    save(
        stem,
        (1500, 1000),
        |root| draw_fig5(root, scenario, &rows),
        |root| draw_fig5(root, scenario, &rows),
    )
}

/// One experience of Fig. 6.
#[derive(Clone, Debug, PartialEq)]
pub struct Fig6Point {
    /// The commanded direction.
    pub direction: [f64; 3],
    /// Its cluster, in model order (0 is `c1`).
    pub cluster: usize,
    /// The type of the grasped object.
    pub object_type: String,
}

fn azimuth(d: &[f64; 3]) -> f64 {
    d[1].atan2(d[0]).to_degrees()
}

fn elevation(d: &[f64; 3]) -> f64 {
    let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if n == 0.0 {
        0.0
    } else {
        (d[2] / n).clamp(-1.0, 1.0).asin().to_degrees()
    }
}

/// Signed shortest turn from azimuth `from` to `to`, in (-180, 180].
fn turn(from: f64, to: f64) -> f64 {
    let d = (to - from).rem_euclid(360.0);
    if d > 180.0 { d - 360.0 } else { d }
}

/// The whole-degree azimuth the plot centres on, so that its edges (the centre ± 180)
/// split as few clusters as possible: the edge is the whole degree crossed by the fewest
/// shortest arcs from a point's cluster centroid to the point (ties: the edge farthest
/// from every centroid, then the smallest). `points`: (azimuth, cluster); `centroids`:
/// the clusters' azimuths.
pub fn azimuth_centre(points: &[(f64, usize)], centroids: &[f64]) -> i32 {
    let mut best: Option<(usize, f64, i32)> = None;
    for edge in 0..360 {
        let e = f64::from(edge);
        let split = points
            .iter()
            .filter(|(az, k)| {
                let Some(&c) = centroids.get(*k) else {
                    return false;
                };
                let d = turn(c, *az);
                let x = turn(c, e);
                (d > 0.0 && x > 0.0 && x < d) || (d < 0.0 && x < 0.0 && x > d)
            })
            .count();
        let clearance = centroids
            .iter()
            .map(|&c| turn(c, e).abs())
            .fold(180.0, f64::min);
        let better = match best {
            None => true,
            Some((s, c, _)) => split < s || (split == s && clearance > c),
        };
        if better {
            best = Some((split, clearance, edge));
        }
    }
    let edge = best.map_or(180, |(_, _, e)| e);
    let centre = (edge + 180) % 360;
    if centre > 180 { centre - 360 } else { centre }
}

/// `az` shifted by whole turns into `[centre - 180, centre + 180)`.
fn unwrap_azimuth(az: f64, centre: f64) -> f64 {
    centre + (az - centre + 180.0).rem_euclid(360.0) - 180.0
}

fn draw_fig6<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    points: &[Fig6Point],
    centroids: &[[f64; 3]],
    title: &str,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let (w, _) = root.dim_in_pixel();
    let (plot, side) = root.split_horizontally(w.saturating_sub(190));
    let arcs: Vec<(f64, usize)> = points
        .iter()
        .map(|p| (azimuth(&p.direction), p.cluster))
        .collect();
    let centre = azimuth_centre(&arcs, &centroids.iter().map(azimuth).collect::<Vec<_>>());
    // The azimuth axis counts tenths of degrees, with ticks every 45 degrees.
    let lo = (centre - 180) * 10;
    let ticks: Vec<i32> = (lo..=lo + 3600).filter(|x| x % 450 == 0).collect();
    let x_of = |az: f64| (unwrap_azimuth(az, f64::from(centre)) * 10.0).round() as i32;
    let mut chart = ChartBuilder::on(&plot)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d((lo..lo + 3600).with_key_points(ticks), -90.0..90.0)
        .map_err(err)?;
    let wrap = |x: &i32| {
        let v = (x / 10 + 180).rem_euclid(360) - 180;
        format!("{v}")
    };
    chart
        .configure_mesh()
        .x_desc("azimuth (deg)")
        .y_desc("elevation (deg)")
        .x_label_formatter(&wrap)
        .light_line_style(WHITE)
        .draw()
        .map_err(err)?;
    let mut types: Vec<&str> = points.iter().map(|p| p.object_type.as_str()).collect();
    types.sort_unstable();
    types.dedup();
    let shape_of = |t: &str| types.iter().position(|x| *x == t).unwrap_or(0);
    let area = chart.plotting_area();
    for p in points {
        let at = (x_of(azimuth(&p.direction)), elevation(&p.direction));
        draw_marker(
            area,
            at,
            shape_of(&p.object_type),
            cluster_colour(p.cluster),
            3,
        )
        .map_err(err)?;
    }
    for (k, c) in centroids.iter().enumerate() {
        let at = (x_of(azimuth(c)), elevation(c));
        draw_centroid(area, at, cluster_colour(k)).map_err(err)?;
        area.draw(
            &(EmptyElement::at(at)
                + Text::new(
                    format!("c{}", k + 1),
                    (10, -18),
                    ("sans-serif", 14).into_font(),
                )),
        )
        .map_err(err)?;
    }
    // The legend: clusters (with their non-void members), object types, centroids.
    let font = ("sans-serif", 14).into_font();
    let mut y = 40;
    side.draw(&Text::new("cluster (non-void)", (5, y - 20), font.clone()))
        .map_err(err)?;
    for k in 0..centroids.len() {
        let n = points.iter().filter(|p| p.cluster == k).count();
        draw_marker(&side, (14, y), 0, cluster_colour(k), 5).map_err(err)?;
        side.draw(&Text::new(
            format!("c{} ({n})", k + 1),
            (28, y - 7),
            font.clone(),
        ))
        .map_err(err)?;
        y += 20;
    }
    y += 16;
    side.draw(&Text::new("grasped object", (5, y - 20), font.clone()))
        .map_err(err)?;
    for (i, t) in types.iter().enumerate() {
        draw_marker(&side, (14, y), i, RGBColor(90, 90, 90), 5).map_err(err)?;
        side.draw(&Text::new(t.to_string(), (28, y - 7), font.clone()))
            .map_err(err)?;
        y += 20;
    }
    y += 10;
    draw_centroid(&side, (14, y), BLACK).map_err(err)?;
    side.draw(&Text::new("centroid", (28, y - 7), font))
        .map_err(err)?;
    root.present().map_err(err)
}

/// Fig. 6 as `<stem>.svg` and `<stem>.png`: experiences in spherical coordinates of their
/// commanded direction (azimuth, centred by [`azimuth_centre`], and elevation in
/// degrees), coloured by cluster, one marker per grasped object type, the centroids
/// (model order) marked and named.
pub fn plot_fig6(
    points: &[Fig6Point],
    centroids: &[[f64; 3]],
    title: &str,
    stem: &Path,
) -> miette::Result<()> {
    save(
        stem,
        (940, 480),
        |root| draw_fig6(root, points, centroids, title),
        |root| draw_fig6(root, points, centroids, title),
    )
}

fn draw_reliability<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    scenario: &str,
    rows: &[Pooled],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(
            &format!(
                "{scenario}: reliability of the predicted change over the centroid test \
                 (10 equal-width bins, all runs pooled; n = pairs per bin)"
            ),
            ("sans-serif", 20),
        )
        .map_err(err)?;
    let cols = rows.len().clamp(1, 3);
    let grid = rows.len().div_ceil(cols).max(1);
    let areas = root.split_evenly((grid, cols));
    for (i, (row, area)) in rows.iter().zip(areas).enumerate() {
        let (strategy, runs, cal) = (&row.strategy, row.runs, &row.calibration);
        let colour = series_colour(i);
        let mut chart = ChartBuilder::on(&area)
            .caption(
                format!(
                    "{strategy} ({runs} run{}): ECE {:.3}, Brier {:.3}",
                    if runs == 1 { "" } else { "s" },
                    cal.ece(),
                    cal.brier()
                ),
                ("sans-serif", 15),
            )
            .margin(8)
            .x_label_area_size(35)
            .y_label_area_size(45)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("predicted probability")
            .y_desc("observed frequency")
            .light_line_style(WHITE)
            .draw()
            .map_err(err)?;
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, 0.0), (1.0, 1.0)],
                6,
                4,
                RGBColor(120, 120, 120).stroke_width(1),
            ))
            .map_err(err)?;
        let pts: Vec<(f64, f64, u64)> = cal
            .bins
            .iter()
            .filter(|b| b.n > 0)
            .map(|b| {
                (
                    b.predicted / b.n as f64,
                    b.observed as f64 / b.n as f64,
                    b.n,
                )
            })
            .collect();
        chart
            .draw_series(pts.iter().map(|&(p, y, _)| {
                PathElement::new(vec![(p, p), (p, y)], RGBColor(213, 94, 0).stroke_width(2))
            }))
            .map_err(err)?;
        for &(p, y, _) in &pts {
            draw_marker(chart.plotting_area(), (p, y), 0, colour, 4).map_err(err)?;
        }
        for &(p, y, n) in &pts {
            chart
                .plotting_area()
                .draw(
                    &(EmptyElement::at((p, y))
                        + Text::new(
                            format!("n={n}"),
                            (if p > 0.8 { -52 } else { 6 }, 2),
                            ("sans-serif", 12).into_font(),
                        )),
                )
                .map_err(err)?;
        }
    }
    root.present().map_err(err)
}

/// The reliability diagram of one scenario, a panel per strategy (in `rows` order). Points are the bins' mean prediction against the
/// observed frequency; the red bars are the gaps the ECE averages.
pub fn plot_reliability(rows: &[Pooled], scenario: &str, stem: &Path) -> miette::Result<()> {
    let grid = rows.len().div_ceil(3).max(1) as u32;
    save(
        stem,
        (1350, 60 + 400 * grid),
        |root| draw_reliability(root, scenario, rows),
        |root| draw_reliability(root, scenario, rows),
    )
}

/// Fig. 4 as a table of cells: one row per case, one column per strategy, each cell
/// shaded by its success rate and labelled with it.
fn draw_fig4<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    t: &CaseTable,
) -> DrawResult<(), DB> {
    root.fill(&WHITE)?;
    let title = format!(
        "{}: centroid success per case, K = {FIG4_K} (runs per strategy in parentheses)",
        t.scenario
    );
    let root = root.titled(&title, ("sans-serif", 20))?;
    let (w, h) = root.dim_in_pixel();
    let label_w = 330i32;
    let header_h = 40i32;
    let cols = t.strategies.len().max(1) as i32;
    let rows = t.cases.len().max(1) as i32;
    let cell_w = ((w as i32 - label_w - 10) / cols).max(20);
    let cell_h = ((h as i32 - header_h - 10) / rows).clamp(12, 40);
    let font = ("sans-serif", 14);
    for (j, (st, n)) in t.strategies.iter().zip(&t.runs).enumerate() {
        let x = label_w + j as i32 * cell_w;
        root.draw(&Text::new(format!("{st} ({n})"), (x + 4, 10), font))?;
    }
    for (i, (case, row)) in t.cases.iter().zip(&t.means).enumerate() {
        let y = header_h + i as i32 * cell_h;
        root.draw(&Text::new(case.clone(), (6, y + cell_h / 2 - 7), font))?;
        for (j, &m) in row.iter().enumerate() {
            let x = label_w + j as i32 * cell_w;
            let shade = RGBColor(0, 114, 178).mix(0.1 + 0.85 * m.clamp(0.0, 1.0));
            root.draw(&Rectangle::new(
                [(x, y), (x + cell_w - 2, y + cell_h - 2)],
                shade.filled(),
            ))?;
            let ink = if m > 0.55 { WHITE } else { BLACK };
            root.draw(&Text::new(
                format!("{m:.2}"),
                (x + cell_w / 2 - 14, y + cell_h / 2 - 7),
                font.into_font().color(&ink),
            ))?;
        }
    }
    root.present()
}

/// Writes Fig. 4 of one scenario to `<stem>.svg` and `<stem>.png`.
pub fn plot_fig4(t: &CaseTable, stem: &Path) -> miette::Result<()> {
    let height = (80 + 34 * t.cases.len() as u32).clamp(200, 1400);
    let size = (1200, height);
    save(
        stem,
        size,
        |a| draw_fig4(a, t).map_err(|e| e.to_string()),
        |a| draw_fig4(a, t).map_err(|e| e.to_string()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cluster_across_the_back_is_not_split_at_the_plot_edges() {
        // Cluster 0 straddles ±180 degrees, cluster 1 sits at 0.
        let mut points = Vec::new();
        for a in [170.0, 175.0, 179.0, -179.0, -175.0, -170.0] {
            points.push((a, 0));
        }
        for a in [-10.0, -5.0, 0.0, 5.0, 10.0] {
            points.push((a, 1));
        }
        let centre = f64::from(azimuth_centre(&points, &[180.0, 0.0]));
        let edge = centre + 180.0;
        for (a, _) in &points {
            assert!(turn(edge, *a).abs() >= 60.0, "{a} near edge {edge}");
        }
        // Drawn around the centre, the cluster at the back is one run of points.
        let xs: Vec<f64> = points[..6]
            .iter()
            .map(|(a, _)| unwrap_azimuth(*a, centre))
            .collect();
        let span = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - xs.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(span <= 20.0 + 1e-9, "{xs:?}");
    }
}
