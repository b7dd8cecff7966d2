//! A picture of a scene's colliders: front view (from +x, the robot's side) and top view,
//! each collider drawn as the outline of its projection, coloured per object, and
//! optionally labelled arrows (a model's learned directions at the graspable objects).

use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use rapier3d::prelude::*;

use super::error::SimError;
use super::world::World;

const SIZE: (u32, u32) = (1200, 640);

/// How long an arrow is drawn, in metres.
const ARROW_LENGTH: f64 = 0.12;

/// A labelled arrow in world coordinates: from `from` along the unit vector `direction`.
#[derive(Clone, Debug)]
pub struct Arrow {
    /// Where the arrow starts, world frame, metres.
    pub from: [f64; 3],
    /// Its unit direction, world frame.
    pub direction: [f64; 3],
    /// The text drawn at its tip.
    pub label: String,
}

impl Arrow {
    /// The arrow's shaft in a view's plane (`view` 0: front, 1: top) and its head's two
    /// barbs.
    fn projected(&self, view: usize) -> [(f64, f64); 4] {
        let project = |p: [f64; 3]| {
            if view == 0 {
                (-p[1], p[2])
            } else {
                (-p[1], p[0])
            }
        };
        let tip = [0, 1, 2].map(|i| self.from[i] + ARROW_LENGTH * self.direction[i]);
        let (a, b) = (project(self.from), project(tip));
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = (dx * dx + dy * dy).sqrt().max(1e-9);
        let (ux, uy) = (dx / len, dy / len);
        let head = 0.25 * ARROW_LENGTH;
        let barb = |s: f64| {
            (
                b.0 - head * (ux * 0.87 - s * uy * 0.5),
                b.1 - head * (uy * 0.87 + s * ux * 0.5),
            )
        };
        [a, b, barb(1.0), barb(-1.0)]
    }
}

/// One projected collider: its owner's label and the convex outline.
struct Outline {
    label: Option<String>,
    colour: RGBColor,
    front: Vec<(f64, f64)>,
    top: Vec<(f64, f64)>,
}

/// The eight corners of a collider's box (its cuboid, else its world bounding box).
fn corners(pose: &Pose, shape: &dyn rapier3d::parry::shape::Shape) -> Vec<Vector> {
    let signs = [-1.0, 1.0];
    let mut out = Vec::with_capacity(8);
    if let Some(c) = shape.as_cuboid() {
        let h = c.half_extents;
        for sx in signs {
            for sy in signs {
                for sz in signs {
                    out.push(pose.transform_point(Vector::new(sx * h.x, sy * h.y, sz * h.z)));
                }
            }
        }
    } else {
        let b = shape.compute_aabb(pose);
        for x in [b.mins.x, b.maxs.x] {
            for y in [b.mins.y, b.maxs.y] {
                for z in [b.mins.z, b.maxs.z] {
                    out.push(Vector::new(x, y, z));
                }
            }
        }
    }
    out
}

/// Convex hull (monotone chain), closed.
fn hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    if let Some(&first) = lower.first() {
        lower.push(first);
    }
    lower
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

fn outlines(world: &World<'_>) -> Vec<Outline> {
    let scene = world.scene();
    world
        .colliders()
        .into_iter()
        .map(|(owner, pose, shape)| {
            let pts = corners(&pose, shape);
            // Seen from +x, world +y is on the left: the horizontal axis is -y.
            let front = hull(
                pts.iter()
                    .map(|p| (-f64::from(p.y), f64::from(p.z)))
                    .collect(),
            );
            let top = hull(
                pts.iter()
                    .map(|p| (-f64::from(p.y), f64::from(p.x)))
                    .collect(),
            );
            let label = owner.map(|i| format!("{} {}", scene.objects[i].name, scene.objects[i].ty));
            let colour = owner.map_or(RGBColor(90, 90, 90), |i| PALETTE[i.index() % PALETTE.len()]);
            Outline {
                label,
                colour,
                front,
                top,
            }
        })
        .collect()
}

fn bounds(pts: impl Iterator<Item = (f64, f64)>) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 {
        return ((-1.0, 1.0), (-1.0, 1.0));
    }
    let pad = 0.08 * (x1 - x0).max(y1 - y0).max(0.1);
    ((x0 - pad, x1 + pad), (y0 - pad, y1 + pad))
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    shapes: &[Outline],
    arrows: &[Arrow],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let root = root
        .titled(title, ("sans-serif", 22))
        .map_err(|e| e.to_string())?;
    let halves = root.split_evenly((1, 2));
    for (k, area) in halves.iter().enumerate() {
        draw_view(area, k, shapes, arrows)?;
    }
    root.present().map_err(|e| e.to_string())
}

/// One view (`k` 0: front, 1: top) of the outlines and arrows on `area`, with the legend
/// on the front view.
fn draw_view<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    k: usize,
    shapes: &[Outline],
    arrows: &[Arrow],
) -> Result<(), String> {
    let pick = |o: &Outline| {
        if k == 0 {
            o.front.clone()
        } else {
            o.top.clone()
        }
    };
    let ((x0, x1), (y0, y1)) = bounds(
        shapes
            .iter()
            .flat_map(pick)
            .chain(arrows.iter().flat_map(|a| a.projected(k)[..2].to_vec())),
    );
    let (caption, ylabel) = if k == 0 {
        ("front (from +x)", "z [m]")
    } else {
        ("top (from +z)", "x [m]")
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(32)
        .y_label_area_size(44)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("-y [m]")
        .y_desc(ylabel)
        .light_line_style(WHITE)
        .draw()
        .map_err(|e| e.to_string())?;
    for o in shapes {
        let poly = pick(o);
        chart
            .draw_series(std::iter::once(Polygon::new(
                poly.clone(),
                o.colour.mix(0.25),
            )))
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                poly,
                o.colour.stroke_width(2),
            )))
            .map_err(|e| e.to_string())?;
    }
    for a in arrows {
        let [from, tip, left, right] = a.projected(k);
        let style = BLACK.stroke_width(2);
        chart
            .draw_series([
                PathElement::new(vec![from, tip], style),
                PathElement::new(vec![left, tip, right], style),
            ])
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(std::iter::once(Text::new(
                a.label.clone(),
                tip,
                ("sans-serif", 13),
            )))
            .map_err(|e| e.to_string())?;
    }
    if k == 0 {
        legend(&mut chart, shapes)?;
    }
    Ok(())
}

/// The legend: one entry per object.
fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    shapes: &[Outline],
) -> Result<(), String> {
    let mut seen = Vec::new();
    for o in shapes {
        if let Some(l) = &o.label {
            if seen.contains(l) {
                continue;
            }
            seen.push(l.clone());
            let c = o.colour;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    Vec::<(f64, f64)>::new(),
                    c,
                )))
                .map_err(|e| e.to_string())?
                .label(l.clone())
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], c.filled()));
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(())
}

/// Draws `world`'s colliders and `arrows` to `path` (`.svg` or `.png`), written
/// atomically.
pub fn render(
    world: &World<'_>,
    title: &str,
    arrows: &[Arrow],
    path: &Path,
) -> Result<(), SimError> {
    let shapes = outlines(world);
    let fail = |message: String| SimError::Render {
        path: path.to_path_buf(),
        message,
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    match ext.as_str() {
        "svg" => {
            let mut text = String::new();
            draw(
                SVGBackend::with_string(&mut text, SIZE).into_drawing_area(),
                title,
                &shapes,
                arrows,
            )
            .map_err(fail)?;
            crate::io::write_atomic(path, text.as_bytes()).map_err(|source| SimError::Io {
                path: path.to_path_buf(),
                source,
            })
        }
        "png" => {
            let dir = match path.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => Path::new("."),
            };
            let tmp = tempfile::Builder::new()
                .suffix(".png")
                .tempfile_in(dir)
                .map_err(|source| SimError::Io {
                    path: path.to_path_buf(),
                    source,
                })?;
            draw(
                BitMapBackend::new(tmp.path(), SIZE).into_drawing_area(),
                title,
                &shapes,
                arrows,
            )
            .map_err(fail)?;
            tmp.persist(path).map_err(|e| SimError::Io {
                path: path.to_path_buf(),
                source: e.error,
            })?;
            Ok(())
        }
        other => Err(fail(format!("unknown image format `{other}`"))),
    }
}
