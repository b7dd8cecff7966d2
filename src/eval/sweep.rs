//! The sweep: collect (or reuse) datasets, learn every strategy x K x init x dataset,
//! evaluate, and keep each finished run as its own JSON file, so a killed sweep resumes
//! where it stopped. Hands run files to the report.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use crate::cluster::{self, FinalModels, LearnData, ModelName, Params, Strategy, canonical_order};
use crate::experience::read_examples;
use crate::io::write_atomic;
use crate::load::{CheckedScenario, checked_scenario};
use crate::logic::Symbols;
use crate::rules::learn::LearnParams;
use crate::sim::{Scene, collect, settled_scene};

use crate::syntax::{parse_model, print_model};

use super::episode::{PradaSettings, Replay};
use super::measure::{EvalParams, evaluate};
use super::plots::{Fig6Point, plot_fig6};
use super::record::RunRecord;
use super::report::write_reports;

/// What `capel eval` sweeps over.
#[derive(Clone, Debug)]
pub struct SweepArgs {
    /// The scenario files; each is a scenario of the sweep.
    pub scenarios: Vec<PathBuf>,
    /// The domain of the scenarios (otherwise found by name).
    pub domain: Option<PathBuf>,
    /// The sweep's directory: datasets, run files and reports.
    pub out: PathBuf,
    /// Datasets 1..=datasets (the dataset number is its collection seed).
    pub datasets: u64,
    /// The values of K.
    pub ks: Vec<usize>,
    /// Initialisations 1..=inits (the clustering seed).
    pub inits: u64,
    /// The strategies to run.
    pub strategies: Vec<Strategy>,
    /// Experiences per dataset (default: the scenario's `:collect :experiences`).
    pub experiences: Option<u64>,
    /// Worker threads (default: rayon's); outputs do not depend on it.
    pub jobs: Option<usize>,
    /// `(i, n)`: run only the runs whose index in the full sweep is `i` mod `n`.
    pub shard: Option<(usize, usize)>,
    /// Repetitions of the planning test per run.
    pub planning_reps: usize,
    /// Which experiences the evaluated rule sets are learned from.
    pub final_models: FinalModels,
    /// Their alpha (`None`: chosen by cross-validation).
    pub final_alpha: Option<f64>,
    /// The outcome semantics every model is learned with.
    pub semantics: crate::logic::Semantics,
    /// The Dirichlet pseudo-count of the printed models' outcome distributions.
    pub prior: f64,
    /// How the planning test searches each decision (`--planner`).
    pub planner: crate::plan::PlannerKind,
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> miette::Report {
    miette::miette!(
        help = "check that the directory exists and is writable",
        "cannot write `{}`: {e}",
        path.display()
    )
}

struct Prepared {
    path: PathBuf,
    scene: Scene,
    scenario: crate::syntax::ast::Scenario,
    domain: crate::syntax::ast::Domain,
    symbols: Symbols,
    /// Per dataset: examples and commanded directions.
    data: Vec<(Vec<crate::logic::Example>, Vec<[f64; 3]>)>,
}

impl Prepared {
    /// Dataset `d` (1-based) as learning input.
    fn learn_data(&self, d: usize) -> Option<LearnData<'_>> {
        let (examples, directions) = self.data.get(d.checked_sub(1)?)?;
        Some(LearnData {
            domain: &self.domain,
            symbols: &self.symbols,
            examples,
            directions,
        })
    }
}

fn prepare(args: &SweepArgs, path: &Path) -> miette::Result<Prepared> {
    let checked = checked_scenario(path, args.domain.as_deref())?;
    let scene = settled_scene(&checked)?;
    let CheckedScenario {
        scenario,
        domain,
        mut symbols,
        ..
    } = checked;
    cluster::action_template(&domain, &symbols)?;
    let data_dir = args.out.join("data");
    std::fs::create_dir_all(&data_dir).map_err(|e| io_err(&data_dir, e))?;
    let mut data = Vec::new();
    for d in 1..=args.datasets {
        let file = data_dir.join(format!("{}-{d}.jsonl", scene.name));
        if !file.exists() {
            let n = args.experiences.unwrap_or(scene.experiences);
            let ds = collect(&scene, n, d)?;
            write_atomic(&file, ds.to_jsonl()?.as_bytes()).map_err(|e| io_err(&file, e))?;
        }
        let ds = read_examples(&file, &mut symbols)?;
        check_dataset(args, &file, ds.examples.len())?;
        let dirs = ds.experiences.iter().map(|e| e.direction).collect();
        data.push((ds.examples, dirs));
    }
    Ok(Prepared {
        path: path.to_path_buf(),
        scene,
        scenario,
        domain,
        symbols,
        data,
    })
}

/// A dataset file (collected now or by an earlier sweep into the same directory) holds
/// what this sweep asks for: `--experiences` experiences when given, and at least the
/// largest K.
fn check_dataset(args: &SweepArgs, file: &Path, n: usize) -> miette::Result<()> {
    if let Some(want) = args.experiences
        && n as u64 != want
    {
        return Err(miette::miette!(
            code = "capel::eval::dataset",
            help = "an earlier sweep collected it with another `--experiences`: use another \
                    output directory, or remove its `data/`",
            "`{}` holds {n} experiences, but `--experiences` asks for {want}",
            file.display()
        ));
    }
    let k = args.ks.iter().copied().max().unwrap_or(0);
    if k > n {
        return Err(miette::miette!(
            code = "capel::eval::dataset",
            help = "K is at most the number of experiences per dataset: lower `--k`, or \
                    collect more with `--experiences`",
            "`{}` holds {n} experiences, fewer than K = {k}",
            file.display()
        ));
    }
    Ok(())
}

struct Job {
    scenario: usize,
    dataset: u64,
    strategy: Strategy,
    k: usize,
    init: u64,
    path: PathBuf,
}

fn run_one(args: &SweepArgs, p: &Prepared, job: &Job) -> miette::Result<RunRecord> {
    let data = p
        .learn_data(job.dataset as usize)
        .ok_or_else(|| miette::miette!("internal error: no dataset {}", job.dataset))?;
    let params = Params {
        k: job.k,
        seed: job.init,
        final_models: args.final_models,
        final_alpha: args.final_alpha,
        prior: args.prior,
        learn: LearnParams {
            seed: job.init,
            semantics: args.semantics,
            ..Default::default()
        },
        ..Params::default()
    };
    let t = Instant::now();
    let name = format!("{}-eval", p.scene.name);
    let (model, c) = cluster::learn_model(
        &data,
        job.strategy,
        &params,
        ModelName {
            name: &name,
            data: None,
        },
    )?;
    // Every test runs on the model as its text reads back, so that the run file's copy
    // replays exactly.
    let text = print_model(&model);
    let model = parse_model(&text, &name)?;
    let learn_seconds = t.elapsed().as_secs_f64();
    let members = c.partition.members();
    let clusters: Vec<Vec<[f64; 3]>> = canonical_order(&c)
        .iter()
        .map(|&k| members[k].iter().map(|&e| data.directions[e]).collect())
        .collect();
    let t = Instant::now();
    let prada = PradaSettings {
        planner: args.planner,
        ..PradaSettings::default()
    };
    let s = evaluate(
        &p.scene,
        &p.scenario,
        &p.domain,
        &model,
        Some(&clusters),
        &EvalParams {
            seed: job.init,
            planning_reps: args.planning_reps,
            prada,
        },
    )?;
    Ok(RunRecord {
        scenario: p.scene.name.clone(),
        dataset: job.dataset,
        strategy: job.strategy.name().to_string(),
        k: job.k,
        init: job.init,
        loss: c.loss.total(),
        loss_action: c.loss.action,
        loss_likelihood: c.loss.likelihood,
        loss_penalty: c.loss.penalty,
        loss_eff: c.loss.eff,
        iterations: c.iterations,
        centroid: s.centroid,
        centroid_cases: s.centroid_cases.clone(),
        distribution: s.distribution.unwrap_or(0.0),
        planning: s.planning,
        planning_reps: s.planning_reps,
        brier: s.calibration.brier(),
        ece: s.calibration.ece(),
        calibration: s.calibration,
        learn_seconds,
        eval_seconds: t.elapsed().as_secs_f64(),
        replay: Replay {
            scenario: p.path.clone(),
            domain: args.domain.clone(),
            model: text,
            seed: job.init,
            prada,
            episodes: s.episodes,
        },
    })
}

/// Fig. 6 for every swept strategy: dataset 1, init 1, K = 6 (or the sweep's first K),
/// relearned (deterministically) for the plot: `fig6-<scenario>-<strategy>.{svg,png}`.
fn fig6(args: &SweepArgs, p: &Prepared) -> miette::Result<()> {
    let Some(&k) = args.ks.iter().find(|&&k| k == 6).or(args.ks.first()) else {
        return Ok(());
    };
    let Some(data) = p.learn_data(1) else {
        return Ok(());
    };
    let (examples, dirs) = (data.examples, data.directions);
    let input = cluster::input(&data)?;
    let params = Params {
        k,
        seed: 1,
        learn: LearnParams {
            seed: 1,
            ..Default::default()
        },
        ..Params::default()
    };
    let jobs: Vec<Strategy> = args.strategies.clone();
    jobs.par_iter()
        .map(|&strategy| {
            let c = cluster::run(&input, &params, strategy);
            let order = canonical_order(&c);
            let mut rank = vec![0; order.len()];
            for (i, &cl) in order.iter().enumerate() {
                rank[cl] = i;
            }
            let points: Vec<Fig6Point> = examples
                .iter()
                .enumerate()
                .filter(|(_, ex)| !ex.is_void())
                .map(|(e, ex)| Fig6Point {
                    direction: dirs[e],
                    cluster: rank[c.partition.assign[e]],
                    object_type: ex
                        .args
                        .first()
                        .and_then(|&o| p.scene.object_index(p.symbols.object_name(o)).ok())
                        .map(|i| p.scene.objects[i].ty.clone())
                        .unwrap_or_default(),
                })
                .collect();
            let centroids: Vec<[f64; 3]> =
                order.iter().map(|&k| c.partition.centroids[k]).collect();
            let title = format!(
                "{}, {}, K = {k}: non-void experiences of dataset 1 by cluster",
                p.scene.name,
                strategy.name()
            );
            plot_fig6(
                &points,
                &centroids,
                &title,
                &args
                    .out
                    .join(format!("fig6-{}-{}", p.scene.name, strategy.name())),
            )
        })
        .collect::<miette::Result<Vec<()>>>()?;
    Ok(())
}

/// A run without what may differ between slices of one sweep: timings and the paths
/// the scenario and domain were given by.
fn comparable(mut r: RunRecord) -> RunRecord {
    r.learn_seconds = 0.0;
    r.eval_seconds = 0.0;
    r.replay.scenario = PathBuf::new();
    r.replay.domain = None;
    r
}

/// Copies the run files of every sweep directory in `dirs` into `out/runs/` and builds
/// the report there; a run present in several directories must be the same run.
pub fn merge(dirs: &[PathBuf], out: &Path) -> miette::Result<usize> {
    let runs_dir = out.join("runs");
    std::fs::create_dir_all(&runs_dir).map_err(|e| io_err(&runs_dir, e))?;
    let mut copied = 0;
    for dir in dirs {
        let from = dir.join("runs");
        let entries = std::fs::read_dir(&from).map_err(|e| {
            miette::miette!(
                help = "pass directories written by `capel eval`",
                "cannot read `{}`: {e}",
                from.display()
            )
        })?;
        let mut names: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().and_then(|e| e.to_str()) == Some("json"))
            .collect();
        names.sort();
        for path in names {
            let bytes = std::fs::read(&path).map_err(|e| io_err(&path, e))?;
            let run: RunRecord = serde_json::from_slice(&bytes)
                .map_err(|e| miette::miette!("`{}` is not a run file: {e}", path.display()))?;
            let Some(name) = path.file_name() else {
                continue;
            };
            let target = runs_dir.join(name);
            if let Ok(old) = std::fs::read(&target) {
                let same = serde_json::from_slice::<RunRecord>(&old)
                    .is_ok_and(|o| comparable(o) == comparable(run.clone()));
                if !same {
                    return Err(miette::miette!(
                        help = "merge slices of one sweep only (same scenarios, datasets and settings)",
                        "`{}` and `{}` disagree",
                        path.display(),
                        target.display()
                    ));
                }
                continue;
            }
            write_atomic(&target, &bytes).map_err(|e| io_err(&target, e))?;
            copied += 1;
        }
    }
    write_reports(out)?;
    Ok(copied)
}

/// Runs the sweep's unfinished runs, then rebuilds `runs.csv`, `timings.csv`,
/// `summary.md` and the plots from every run file. Returns how many runs it ran.
pub fn run_sweep(args: &SweepArgs) -> miette::Result<usize> {
    let runs_dir = args.out.join("runs");
    std::fs::create_dir_all(&runs_dir).map_err(|e| io_err(&runs_dir, e))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
        .map_err(|e| miette::miette!("cannot start the thread pool: {e}"))?;
    pool.install(|| -> miette::Result<usize> {
        let prepared: Vec<Prepared> = args
            .scenarios
            .iter()
            .map(|p| prepare(args, p))
            .collect::<miette::Result<_>>()?;
        let mut jobs = Vec::new();
        let (shard, shards) = args.shard.unwrap_or((0, 1));
        let mut index = 0usize;
        for (si, p) in prepared.iter().enumerate() {
            for dataset in 1..=args.datasets {
                for &strategy in &args.strategies {
                    for &k in &args.ks {
                        for init in 1..=args.inits {
                            index += 1;
                            if (index - 1) % shards.max(1) != shard {
                                continue;
                            }
                            let path = runs_dir.join(RunRecord::file_name(
                                &p.scene.name,
                                dataset,
                                strategy.name(),
                                k,
                                init,
                            ));
                            let finished = std::fs::read(&path)
                                .ok()
                                .is_some_and(|b| serde_json::from_slice::<RunRecord>(&b).is_ok());
                            if !finished {
                                jobs.push(Job {
                                    scenario: si,
                                    dataset,
                                    strategy,
                                    k,
                                    init,
                                    path,
                                });
                            }
                        }
                    }
                }
            }
        }
        let bar = if std::io::stderr().is_terminal() {
            ProgressBar::with_draw_target(Some(jobs.len() as u64), ProgressDrawTarget::stderr())
        } else {
            ProgressBar::hidden()
        };
        if let Ok(style) =
            ProgressStyle::with_template("eval [{bar:40}] {pos}/{len} runs {elapsed} eta {eta}")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        jobs.par_iter()
            .map(|job| {
                let r = run_one(args, &prepared[job.scenario], job)?;
                let text = serde_json::to_string_pretty(&r)
                    .map_err(|e| miette::miette!("cannot serialise a run: {e}"))?;
                write_atomic(&job.path, text.as_bytes()).map_err(|e| io_err(&job.path, e))?;
                bar.inc(1);
                Ok(())
            })
            .collect::<miette::Result<Vec<()>>>()?;
        bar.finish_and_clear();
        for p in &prepared {
            fig6(args, p)?;
        }
        write_reports(&args.out)?;
        Ok(jobs.len())
    })
}
