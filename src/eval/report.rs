//! The report: every run file of a sweep directory -> `runs.csv` (deterministic),
//! `timings.csv`, `summary.md` (mean and standard error per scenario x strategy x K,
//! pooled calibration per scenario x strategy), the Fig. 5 plots and the reliability
//! diagrams (see [`super::plots`]), and `effects.md` (effect counts of the datasets).

use std::fmt::Write as _;
use std::path::Path;

use crate::io::write_atomic;

use super::plots::{plot_fig4, plot_fig5, plot_reliability};
use super::record::RunRecord;
use super::tables::{CaseTable, FIG4_K, Pooled, Stat, Summary, strategy_rank};

fn io_err(path: &Path, e: impl std::fmt::Display) -> miette::Report {
    miette::miette!(
        help = "check that the directory exists and is readable and writable",
        "cannot access `{}`: {e}",
        path.display()
    )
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

/// Groups sorted runs by scenario, strategy and K.
pub fn summarise(runs: &[RunRecord]) -> Vec<Summary> {
    group_summaries(runs, |r| r.k)
}

/// Groups sorted runs by scenario and strategy, every K together (`k` is 0).
pub fn summarise_over_k(runs: &[RunRecord]) -> Vec<Summary> {
    group_summaries(runs, |_| 0)
}

fn group_summaries(runs: &[RunRecord], k_of: fn(&RunRecord) -> usize) -> Vec<Summary> {
    let mut keys: Vec<(String, usize, usize)> = runs
        .iter()
        .map(|r| (r.scenario.clone(), strategy_rank(&r.strategy), k_of(r)))
        .collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .map(|(scenario, rank, k)| {
            let group: Vec<&RunRecord> = runs
                .iter()
                .filter(|r| {
                    r.scenario == scenario && strategy_rank(&r.strategy) == rank && k_of(r) == k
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
                calibration: [col(|r| r.brier), col(|r| r.ece)],
            }
        })
        .collect()
}

/// One [`CaseTable`] per scenario with runs at K = [`FIG4_K`] that record their cases.
pub fn case_tables(runs: &[RunRecord]) -> Vec<CaseTable> {
    let at_k: Vec<&RunRecord> = runs
        .iter()
        .filter(|r| r.k == FIG4_K && !r.centroid_cases.is_empty())
        .collect();
    let mut scenarios: Vec<&str> = at_k.iter().map(|r| r.scenario.as_str()).collect();
    scenarios.sort_unstable();
    scenarios.dedup();
    scenarios
        .into_iter()
        .map(|scenario| {
            let mine: Vec<&RunRecord> = at_k
                .iter()
                .copied()
                .filter(|r| r.scenario == scenario)
                .collect();
            let mut strategies: Vec<String> = mine.iter().map(|r| r.strategy.clone()).collect();
            strategies.sort_by_key(|s| strategy_rank(s));
            strategies.dedup();
            // Cases in the order the runs list them (the scenario's configurations).
            let mut cases: Vec<String> = Vec::new();
            for r in &mine {
                for c in &r.centroid_cases {
                    if !cases.contains(&c.case) {
                        cases.push(c.case.clone());
                    }
                }
            }
            let of = |s: &String| -> Vec<&RunRecord> {
                mine.iter().copied().filter(|r| &r.strategy == s).collect()
            };
            let runs = strategies.iter().map(|s| of(s).len()).collect();
            let means = cases
                .iter()
                .map(|case| {
                    strategies
                        .iter()
                        .map(|s| {
                            let hits: Vec<f64> = of(s)
                                .iter()
                                .filter_map(|r| r.centroid_cases.iter().find(|c| &c.case == case))
                                .map(|c| f64::from(u8::from(c.success)))
                                .collect();
                            stat(&hits).mean
                        })
                        .collect()
                })
                .collect();
            CaseTable {
                scenario: scenario.to_string(),
                strategies,
                runs,
                cases,
                means,
            }
        })
        .collect()
}

/// The case tables as markdown (`fig4.md`).
fn fig4_md(tables: &[CaseTable]) -> String {
    let mut s = format!(
        "# Centroid success per case at K = {FIG4_K} (paper Fig. 4)\n\nThe fraction of runs \
         at K = {FIG4_K} in which some learned centroid, executed once with noise on the \
         graspable objects, caused the case's change (`+` an atom becomes true, `-` false), \
         from the case's configuration. Figures: `fig4-<scenario>.svg`.\n"
    );
    for t in tables {
        s.push_str(&format!(
            "\n## {}\n\n| case | {} |\n|---|{}\n",
            t.scenario,
            t.strategies
                .iter()
                .zip(&t.runs)
                .map(|(st, n)| format!("{st} ({n})"))
                .collect::<Vec<_>>()
                .join(" | "),
            "---|".repeat(t.strategies.len())
        ));
        for (case, row) in t.cases.iter().zip(&t.means) {
            let cells: Vec<String> = row.iter().map(|m| format!("{m:.2}")).collect();
            s.push_str(&format!("| `{case}` | {} |\n", cells.join(" | ")));
        }
    }
    s
}

fn runs_csv(runs: &[RunRecord]) -> String {
    let mut s = String::from(
        "scenario,dataset,strategy,K,init,loss,loss_action,loss_likelihood,loss_penalty,loss_eff,iterations,centroid,distribution,planning,planning_reps,brier,ece,calibration_n\n",
    );
    for r in runs {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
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
            r.planning,
            r.planning_reps,
            r.brier,
            r.ece,
            r.calibration.n()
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

/// Per scenario, per strategy (in `Strategy::ALL` order): the runs and their pooled
/// calibration.
pub fn pooled_calibration(runs: &[RunRecord]) -> Vec<(String, Vec<Pooled>)> {
    let mut out: Vec<(String, Vec<Pooled>)> = Vec::new();
    for r in runs {
        if out.last().is_none_or(|(s, _)| *s != r.scenario) {
            out.push((r.scenario.clone(), Vec::new()));
        }
        let Some((_, rows)) = out.last_mut() else {
            continue;
        };
        match rows.iter_mut().find(|p| p.strategy == r.strategy) {
            Some(p) => {
                p.runs += 1;
                p.calibration.add(&r.calibration);
            }
            None => rows.push(Pooled {
                strategy: r.strategy.clone(),
                runs: 1,
                calibration: r.calibration.clone(),
            }),
        }
    }
    for (_, rows) in &mut out {
        rows.sort_by_key(|p| strategy_rank(&p.strategy));
    }
    out
}

/// The paper's reading of its sweep (Sec. VII-4): for a strategy and K, the best of the
/// initialisations on each dataset.
#[derive(Clone, Debug, PartialEq)]
pub struct BestInit {
    /// The scenario's name.
    pub scenario: String,
    /// The strategy's name.
    pub strategy: String,
    /// The number of actions K.
    pub k: usize,
    /// Datasets with at least one run.
    pub datasets: usize,
    /// Datasets on which some initialisation reached the goal in every planning episode.
    pub solved: usize,
    /// The mean over datasets of the best initialisation's planning success.
    pub best_planning: f64,
}

/// Per scenario, strategy and K (in [`summarise`]'s order): the best initialisation per
/// dataset.
pub fn best_inits(runs: &[RunRecord]) -> Vec<BestInit> {
    summarise(runs)
        .into_iter()
        .map(|x| {
            let group: Vec<&RunRecord> = runs
                .iter()
                .filter(|r| r.scenario == x.scenario && r.strategy == x.strategy && r.k == x.k)
                .collect();
            let mut datasets: Vec<u64> = group.iter().map(|r| r.dataset).collect();
            datasets.sort_unstable();
            datasets.dedup();
            let best: Vec<f64> = datasets
                .iter()
                .map(|&d| {
                    group
                        .iter()
                        .filter(|r| r.dataset == d)
                        .map(|r| r.planning)
                        .fold(0.0, f64::max)
                })
                .collect();
            BestInit {
                scenario: x.scenario,
                strategy: x.strategy,
                k: x.k,
                datasets: best.len(),
                solved: best.iter().filter(|&&p| p >= 1.0).count(),
                best_planning: best.iter().sum::<f64>() / best.len().max(1) as f64,
            }
        })
        .collect()
}

fn best_inits_md(rows: &[BestInit]) -> String {
    let mut s = String::new();
    let mut scenario = None;
    for x in rows {
        if scenario != Some(&x.scenario) {
            scenario = Some(&x.scenario);
            s.push_str(&format!(
                "\n## {}: the best initialisation per dataset\n\n\
                 `solved`: datasets on which some initialisation reached the goal in every \
                 planning episode; `best planning`: the mean over datasets of the best \
                 initialisation's planning success.\n\n\
                 | strategy | K | solved | best planning |\n|---|---|---|---|\n",
                x.scenario
            ));
        }
        s.push_str(&format!(
            "| {} | {} | {} of {} | {:.3} |\n",
            x.strategy, x.k, x.solved, x.datasets, x.best_planning
        ));
    }
    s
}

fn summary_md(
    summaries: &[Summary],
    over_k: &[Summary],
    best: &[BestInit],
    pooled: &[(String, Vec<Pooled>)],
) -> String {
    let mut s = String::from(
        "# Evaluation summary\n\nMean ± standard error over datasets and initialisations \
         (`runs` runs each). Success rates are fractions in [0, 1]; planning is each run's \
         mean over its repetitions. Brier and ECE: the models' predicted probability of \
         each case's change against the outcome, over the centroid test's executions \
         (10 equal-width bins; docs/src/evaluation.md#evaluation-protocol).\n",
    );
    let mut scenario = None;
    // Per scenario: every K together, then K by K.
    let mut rows: Vec<&Summary> = over_k.iter().chain(summaries).collect();
    rows.sort_by(|a, b| a.scenario.cmp(&b.scenario));
    for x in rows {
        if scenario != Some(&x.scenario) {
            scenario = Some(&x.scenario);
            s.push_str(&format!(
                "\n## {}\n\n| strategy | K | runs | loss | centroid | distribution | planning | Brier | ECE |\n|---|---|---|---|---|---|---|---|---|\n",
                x.scenario
            ));
        }
        let k = if x.k == 0 {
            "all".to_string()
        } else {
            x.k.to_string()
        };
        let [l, c, d, p] = x.stats;
        let [b, e] = x.calibration;
        s.push_str(&format!(
            "| {} | {} | {} | {:.2} ± {:.2} | {:.3} ± {:.3} | {:.3} ± {:.3} | {:.3} ± {:.3} | {:.4} ± {:.4} | {:.4} ± {:.4} |\n",
            x.strategy, k, x.runs, l.mean, l.se, c.mean, c.se, d.mean, d.se, p.mean, p.se, b.mean, b.se, e.mean, e.se
        ));
    }
    s.push_str(&best_inits_md(best));
    for (scenario, rows) in pooled {
        s.push_str(&format!(
            "\n## {scenario}: calibration, all runs pooled (`reliability-{scenario}.svg`)\n\n\
             | strategy | runs | pairs | Brier | ECE |\n|---|---|---|---|---|\n"
        ));
        for p in rows {
            let c = &p.calibration;
            s.push_str(&format!(
                "| {} | {} | {} | {:.4} | {:.4} |\n",
                p.strategy,
                p.runs,
                c.n(),
                c.brier(),
                c.ece()
            ));
        }
    }
    s
}

/// How often each effect occurs in each dataset of `DIR/data/` (`None` without datasets,
/// e.g. after `capel eval merge`).
fn effects_md(dir: &Path) -> miette::Result<Option<String>> {
    let data = dir.join("data");
    let Ok(entries) = std::fs::read_dir(&data) else {
        return Ok(None);
    };
    let mut files: Vec<std::path::PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "jsonl"))
        .collect();
    files.sort_by(|a, b| crate::syntax::natural_cmp(&a.to_string_lossy(), &b.to_string_lossy()));
    let mut t = String::from(
        "# Effects in the datasets\n\nExperiences per relational effect (atoms made true, then `not` those made false; `(and)`: no change).\n",
    );
    for f in files {
        let exps = crate::experience::read_experiences(&f)?;
        let exps: Vec<crate::experience::Experience> = exps.into_iter().map(|(e, _)| e).collect();
        let name = f
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        let _ = write!(
            t,
            "\n## {name} ({} experiences)\n\n| experiences | effect |\n|---|---|\n",
            exps.len()
        );
        for (effect, n) in crate::experience::effect_counts(&exps) {
            let _ = writeln!(t, "| {n} | `{effect}` |");
        }
    }
    Ok(Some(t))
}

/// Rebuilds `runs.csv`, `timings.csv`, `summary.md`, `fig5-<scenario>.{svg,png}` and
/// `reliability-<scenario>.{svg,png}` in `dir` from the run files in `dir/runs/`.
pub fn write_reports(dir: &Path) -> miette::Result<()> {
    let runs = read_runs(dir)?;
    let write = |name: &str, text: String| {
        let p = dir.join(name);
        write_atomic(&p, text.as_bytes()).map_err(|e| io_err(&p, e))
    };
    write("runs.csv", runs_csv(&runs))?;
    write("timings.csv", timings_csv(&runs))?;
    let summaries = summarise(&runs);
    let pooled = pooled_calibration(&runs);
    write(
        "summary.md",
        summary_md(
            &summaries,
            &summarise_over_k(&runs),
            &best_inits(&runs),
            &pooled,
        ),
    )?;
    if let Some(text) = effects_md(dir)? {
        write("effects.md", text)?;
    }
    let tables = case_tables(&runs);
    if !tables.is_empty() {
        write("fig4.md", fig4_md(&tables))?;
    }
    for t in &tables {
        plot_fig4(t, &dir.join(format!("fig4-{}", t.scenario)))?;
    }
    for (s, rows) in &pooled {
        plot_fig5(&summaries, s, &dir.join(format!("fig5-{s}")))?;
        plot_reliability(rows, s, &dir.join(format!("reliability-{s}")))?;
    }
    Ok(())
}
