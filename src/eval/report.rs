//! The report: every run file of a sweep directory -> `runs.csv` (deterministic),
//! `timings.csv`, `summary.md` (mean and standard error per scenario x strategy x K) and
//! the Fig. 5 plots (`fig5-<scenario>.svg` and `.png`).

use std::path::Path;

use plotters::prelude::*;

use crate::cluster::Strategy;
use crate::io::write_atomic;

use super::RunRecord;

fn io_err(path: &Path, e: impl std::fmt::Display) -> miette::Report {
    miette::miette!(
        help = "check that the directory exists and is readable and writable",
        "cannot access `{}`: {e}",
        path.display()
    )
}

fn strategy_rank(s: &str) -> usize {
    Strategy::ALL
        .iter()
        .position(|x| x.name() == s)
        .unwrap_or(Strategy::ALL.len())
}

/// Every run file in `DIR/runs/`, sorted by scenario, dataset, strategy (in
/// `Strategy::ALL` order), K and init.
pub fn read_runs(dir: &Path) -> miette::Result<Vec<RunRecord>> {
    let runs_dir = dir.join("runs");
    let mut out = Vec::new();
    let entries = std::fs::read_dir(&runs_dir).map_err(|e| io_err(&runs_dir, e))?;
    for entry in entries {
        let path = entry.map_err(|e| io_err(&runs_dir, e))?.path();
        if path.extension().and_then(|e| e.to_str()) != Some("json") {
            continue;
        }
        let bytes = std::fs::read(&path).map_err(|e| io_err(&path, e))?;
        let r: RunRecord = serde_json::from_slice(&bytes).map_err(|e| {
            miette::miette!(
                help = "delete the file; the next `capel eval` reruns it",
                "`{}` is not a run file: {e}",
                path.display()
            )
        })?;
        out.push(r);
    }
    out.sort_by(|a, b| {
        (
            &a.scenario,
            a.dataset,
            strategy_rank(&a.strategy),
            a.k,
            a.init,
        )
            .cmp(&(
                &b.scenario,
                b.dataset,
                strategy_rank(&b.strategy),
                b.k,
                b.init,
            ))
    });
    Ok(out)
}

/// Mean and standard error of one quantity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stat {
    pub mean: f64,
    pub se: f64,
}

fn stat(xs: &[f64]) -> Stat {
    let n = xs.len() as f64;
    if xs.is_empty() {
        return Stat { mean: 0.0, se: 0.0 };
    }
    let mean = xs.iter().sum::<f64>() / n;
    let se = if xs.len() > 1 {
        (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt()
    } else {
        0.0
    };
    Stat { mean, se }
}

/// The runs of one scenario x strategy x K, summarised.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    pub scenario: String,
    pub strategy: String,
    pub k: usize,
    pub runs: usize,
    /// loss, centroid, distribution, planning.
    pub stats: [Stat; 4],
}

/// Groups sorted runs by scenario, strategy and K.
pub fn summarise(runs: &[RunRecord]) -> Vec<Summary> {
    let mut keys: Vec<(String, usize, usize)> = runs
        .iter()
        .map(|r| (r.scenario.clone(), strategy_rank(&r.strategy), r.k))
        .collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .map(|(scenario, rank, k)| {
            let group: Vec<&RunRecord> = runs
                .iter()
                .filter(|r| {
                    r.scenario == scenario && strategy_rank(&r.strategy) == rank && r.k == k
                })
                .collect();
            let col =
                |f: fn(&RunRecord) -> f64| stat(&group.iter().map(|r| f(r)).collect::<Vec<_>>());
            Summary {
                strategy: group
                    .first()
                    .map(|r| r.strategy.clone())
                    .unwrap_or_default(),
                scenario,
                k,
                runs: group.len(),
                stats: [
                    col(|r| r.loss),
                    col(|r| r.centroid),
                    col(|r| r.distribution),
                    col(|r| r.planning),
                ],
            }
        })
        .collect()
}

fn runs_csv(runs: &[RunRecord]) -> String {
    let mut s = String::from(
        "scenario,dataset,strategy,K,init,loss,loss_action,loss_likelihood,loss_penalty,loss_eff,iterations,centroid,distribution,planning\n",
    );
    for r in runs {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            r.scenario,
            r.dataset,
            r.strategy,
            r.k,
            r.init,
            r.loss,
            r.loss_action,
            r.loss_likelihood,
            r.loss_penalty,
            r.loss_eff,
            r.iterations,
            r.centroid,
            r.distribution,
            r.planning
        ));
    }
    s
}

fn timings_csv(runs: &[RunRecord]) -> String {
    let mut s = String::from("scenario,dataset,strategy,K,init,learn_seconds,eval_seconds\n");
    for r in runs {
        s.push_str(&format!(
            "{},{},{},{},{},{:.3},{:.3}\n",
            r.scenario, r.dataset, r.strategy, r.k, r.init, r.learn_seconds, r.eval_seconds
        ));
    }
    s
}

fn summary_md(summaries: &[Summary]) -> String {
    let mut s = String::from(
        "# Evaluation summary\n\nMean ± standard error over datasets and initialisations \
         (`runs` runs each). Success rates are fractions in [0, 1].\n",
    );
    let mut scenario = None;
    for x in summaries {
        if scenario != Some(&x.scenario) {
            scenario = Some(&x.scenario);
            s.push_str(&format!(
                "\n## {}\n\n| strategy | K | runs | loss | centroid | distribution | planning |\n|---|---|---|---|---|---|---|\n",
                x.scenario
            ));
        }
        let [l, c, d, p] = x.stats;
        s.push_str(&format!(
            "| {} | {} | {} | {:.2} ± {:.2} | {:.3} ± {:.3} | {:.3} ± {:.3} | {:.3} ± {:.3} |\n",
            x.strategy, x.k, x.runs, l.mean, l.se, c.mean, c.se, d.mean, d.se, p.mean, p.se
        ));
    }
    s
}

const PANELS: [&str; 4] = [
    "loss",
    "centroid success",
    "distribution success",
    "planning success",
];

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    scenario: &str,
    summaries: &[&Summary],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(
            &format!("{scenario}: mean ± s.e. against K"),
            ("sans-serif", 22),
        )
        .map_err(err)?;
    let kmin = summaries.iter().map(|s| s.k).min().unwrap_or(5) as f64;
    let kmax = summaries.iter().map(|s| s.k).max().unwrap_or(12) as f64;
    let mut strategies: Vec<&str> = summaries.iter().map(|s| s.strategy.as_str()).collect();
    strategies.sort_by_key(|s| strategy_rank(s));
    strategies.dedup();
    for (panel, area) in root.split_evenly((1, 4)).into_iter().enumerate() {
        let (lo, hi) = if panel == 0 {
            let lo = summaries
                .iter()
                .map(|s| s.stats[0].mean - s.stats[0].se)
                .fold(f64::INFINITY, f64::min);
            let hi = summaries
                .iter()
                .map(|s| s.stats[0].mean + s.stats[0].se)
                .fold(f64::NEG_INFINITY, f64::max);
            let pad = ((hi - lo) * 0.05).max(1.0);
            (lo - pad, hi + pad)
        } else {
            (0.0, 1.05)
        };
        let mut chart = ChartBuilder::on(&area)
            .caption(PANELS[panel], ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(kmin - 0.5..kmax + 0.5, lo..hi)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("K")
            .x_labels(((kmax - kmin) as usize + 1).max(2))
            .draw()
            .map_err(err)?;
        for (i, strategy) in strategies.iter().enumerate() {
            let colour = Palette99::pick(i).to_rgba();
            let pts: Vec<(f64, Stat)> = summaries
                .iter()
                .filter(|s| s.strategy == *strategy)
                .map(|s| (s.k as f64, s.stats[panel]))
                .collect();
            let line = chart
                .draw_series(LineSeries::new(
                    pts.iter().map(|(k, s)| (*k, s.mean)),
                    colour.stroke_width(2),
                ))
                .map_err(err)?;
            if panel == 0 {
                line.label(*strategy).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
            }
            chart
                .draw_series(pts.iter().map(|(k, s)| {
                    PathElement::new(vec![(*k, s.mean - s.se), (*k, s.mean + s.se)], colour)
                }))
                .map_err(err)?;
            chart
                .draw_series(
                    pts.iter()
                        .map(|(k, s)| Circle::new((*k, s.mean), 3, colour.filled())),
                )
                .map_err(err)?;
        }
        if panel == 0 {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(err)?;
        }
    }
    root.present().map_err(err)
}

const SIZE: (u32, u32) = (1600, 420);

/// Fig. 5 for one scenario as `<stem>.svg` and `<stem>.png`.
pub fn plot_fig5(summaries: &[Summary], scenario: &str, stem: &Path) -> miette::Result<()> {
    let rows: Vec<&Summary> = summaries
        .iter()
        .filter(|s| s.scenario == scenario)
        .collect();
    let svg = stem.with_extension("svg");
    let mut text = String::new();
    draw(
        SVGBackend::with_string(&mut text, SIZE).into_drawing_area(),
        scenario,
        &rows,
    )
    .map_err(|e| io_err(&svg, e))?;
    write_atomic(&svg, text.as_bytes()).map_err(|e| io_err(&svg, e))?;
    let png = stem.with_extension("png");
    let dir = png.parent().unwrap_or(Path::new("."));
    let tmp = tempfile::Builder::new()
        .suffix(".png")
        .tempfile_in(dir)
        .map_err(|e| io_err(&png, e))?;
    draw(
        BitMapBackend::new(tmp.path(), SIZE).into_drawing_area(),
        scenario,
        &rows,
    )
    .map_err(|e| io_err(&png, e))?;
    tmp.persist(&png).map_err(|e| io_err(&png, e.error))?;
    Ok(())
}

/// Draws Fig. 6: experiences in spherical coordinates of their commanded direction (azimuth
/// and elevation in degrees), coloured by cluster, as `<stem>.svg` and `<stem>.png`.
/// `points`: (direction, cluster) of the non-void experiences.
fn draw6<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    points: &[([f64; 3], usize)],
    title: &str,
) -> Result<(), String> {
    {
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(45)
            .build_cartesian_2d(-180.0..180.0, -90.0..90.0)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("azimuth (deg)")
            .y_desc("elevation (deg)")
            .draw()
            .map_err(err)?;
        chart
            .draw_series(points.iter().map(|(d, c)| {
                let az = d[1].atan2(d[0]).to_degrees();
                let el = d[2].clamp(-1.0, 1.0).asin().to_degrees();
                Circle::new((az, el), 3, Palette99::pick(*c).to_rgba().filled())
            }))
            .map_err(err)?;
        root.present().map_err(err)
    }
}

/// Fig. 6 as `<stem>.svg` and `<stem>.png` (see [`draw6`]).
pub fn plot_fig6(points: &[([f64; 3], usize)], title: &str, stem: &Path) -> miette::Result<()> {
    let draw = |root| draw6(root, points, title);
    let size = (700, 420);
    let svg = stem.with_extension("svg");
    let mut text = String::new();
    draw(SVGBackend::with_string(&mut text, size).into_drawing_area())
        .map_err(|e| io_err(&svg, e))?;
    write_atomic(&svg, text.as_bytes()).map_err(|e| io_err(&svg, e))?;
    let png = stem.with_extension("png");
    let dir = png.parent().unwrap_or(Path::new("."));
    let tmp = tempfile::Builder::new()
        .suffix(".png")
        .tempfile_in(dir)
        .map_err(|e| io_err(&png, e))?;
    draw6(
        BitMapBackend::new(tmp.path(), size).into_drawing_area(),
        points,
        title,
    )
    .map_err(|e| io_err(&png, e))?;
    tmp.persist(&png).map_err(|e| io_err(&png, e.error))?;
    Ok(())
}

/// Rebuilds `runs.csv`, `timings.csv`, `summary.md` and `fig5-<scenario>.{svg,png}` in
/// `dir` from the run files in `dir/runs/`.
pub fn write_reports(dir: &Path) -> miette::Result<()> {
    let runs = read_runs(dir)?;
    let write = |name: &str, text: String| {
        let p = dir.join(name);
        write_atomic(&p, text.as_bytes()).map_err(|e| io_err(&p, e))
    };
    write("runs.csv", runs_csv(&runs))?;
    write("timings.csv", timings_csv(&runs))?;
    let summaries = summarise(&runs);
    write("summary.md", summary_md(&summaries))?;
    let mut scenarios: Vec<&str> = runs.iter().map(|r| r.scenario.as_str()).collect();
    scenarios.dedup();
    for s in scenarios {
        plot_fig5(&summaries, s, &dir.join(format!("fig5-{s}")))?;
    }
    Ok(())
}
