//! Domain tests (`capel test`): a scenario's expectations run in the simulator. Step
//! after `sim` and `plan`: each expectation (and the implicit settle check of every
//! configuration) becomes a [`Verdict`] with what was observed, which [`report`] turns
//! into text, JSON or JUnit XML.
//!
//! Trial `t` of an expectation draws its direction noise (and, for `never`, its direction)
//! from `experience_rng(seed, t)`, `seed` being the expectation's `:seed` or the scenario's
//! `:collect` seed; a plan trial also seeds PRADA with `seed + t`. Expectations run in
//! parallel and report in file order, so a run is the same whatever the thread count.

pub mod report;
mod verdict;

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use rand_distr::{Distribution, UnitSphere};
use rayon::prelude::*;

use crate::cluster::{self, Params, Strategy};
use crate::diff::{Tolerance, diff_models};
use crate::execute::plan_and_execute;
use crate::experience::{effect_counts, effect_text, to_example};
use crate::io::write_atomic;
use crate::load::load_model;
use crate::logic::Symbols;
use crate::plan::PradaParams;
use crate::sim::{
    Scene, SceneObjectId, SimError, collect, effect, execute, experience_rng, unsettled_joints,
};
use crate::syntax::ast::{
    Conjunction, DEFAULT_SETTLE_TOLERANCE, Domain, Expect, Expectation, File, Scenario,
};
use crate::syntax::{Diagnostics, print_atom, print_checked};

pub use verdict::Verdict;

/// What a snapshot expectation does with a learned model that differs from its file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Snapshots {
    /// Fail, with the diff.
    Check,
    /// Write the learned model to the snapshot file (and pass).
    Accept,
}

/// Why expectations could not be run at all (a failed expectation is a [`Verdict`]).
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum ExpectError {
    /// The scenario could not be simulated.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Sim(#[from] SimError),
    /// A file could not be loaded or checked.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Load(#[from] Diagnostics),
    /// A snapshot's model could not be learned.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Learn(#[from] cluster::LearnError),
    #[error("cannot write snapshot `{path}`: {source}")]
    #[diagnostic(
        code(capel::test::snapshot),
        help("check that the directory exists and is writable")
    )]
    /// A snapshot file could not be written (`--accept`).
    Write {
        /// The snapshot file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// One unit of work: an expectation of the file, or a configuration's settle check.
enum Job<'a> {
    Settle(usize),
    Expect(&'a Expectation),
}

/// Scenario files: each path itself, or for a directory every `*.scenario` below it, in
/// path order.
pub fn scenario_files(paths: &[PathBuf]) -> std::io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut stack = vec![p.clone()];
            let mut found = Vec::new();
            while let Some(dir) = stack.pop() {
                for entry in std::fs::read_dir(&dir)? {
                    let path = entry?.path();
                    if path.is_dir() {
                        stack.push(path);
                    } else if path.extension().is_some_and(|e| e == "scenario") {
                        found.push(path);
                    }
                }
            }
            found.sort();
            out.extend(found);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// Runs the expectations of `scenario` (read from `path`, its domain `domain`) whose name
/// contains `filter`, and the settle check of every configuration not marked
/// `:unsettled` (named `settle-CONFIG`).
pub fn run(
    scenario: &Scenario,
    domain: &Domain,
    path: &Path,
    filter: Option<&str>,
    snapshots: Snapshots,
) -> Result<Vec<Verdict>, ExpectError> {
    let scene = Scene::load(scenario, path)?;
    let wanted = |name: &str| filter.is_none_or(|f| name.contains(f));
    let mut jobs = Vec::new();
    for (i, c) in scenario.configs.iter().enumerate() {
        if !c.unsettled && wanted(&format!("settle-{}", c.name.node)) {
            jobs.push(Job::Settle(i));
        }
    }
    for e in &scenario.expectations {
        if wanted(&e.name.node) {
            jobs.push(Job::Expect(e));
        }
    }
    let ctx = Context {
        scenario,
        domain,
        base: path.parent().unwrap_or(Path::new(".")),
        scene: &scene,
        snapshots,
    };
    jobs.par_iter()
        .map(|job| match job {
            Job::Settle(i) => Ok(ctx.settle(*i)),
            Job::Expect(e) => ctx.expectation(e),
        })
        .collect()
}

struct Context<'a> {
    scenario: &'a Scenario,
    domain: &'a Domain,
    base: &'a Path,
    scene: &'a Scene,
    snapshots: Snapshots,
}

/// Whether the change from `before` to `after` is `expected`: every literal changed that
/// way (an atom made true, or with `not` made false); `(and)` means nothing changed.
fn matches(expected: &Conjunction, before: &[String], after: &[String]) -> bool {
    let (added, removed) = effect(before, after);
    if expected.literals.is_empty() {
        return added.is_empty() && removed.is_empty();
    }
    expected.literals.iter().all(|l| {
        let atom = print_atom(&l.atom);
        if l.positive {
            added.contains(&atom)
        } else {
            removed.contains(&atom)
        }
    })
}

fn counted(seen: Vec<String>) -> Vec<(String, usize)> {
    let mut counts: std::collections::BTreeMap<String, usize> = Default::default();
    for s in seen {
        *counts.entry(s).or_default() += 1;
    }
    let mut out: Vec<(String, usize)> = counts.into_iter().collect();
    out.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    out
}

impl Context<'_> {
    fn outcome(&self, name: &str, kind: &str) -> Verdict {
        Verdict {
            scenario: self.scenario.name.node.clone(),
            name: name.to_string(),
            kind: kind.to_string(),
            passed: false,
            successes: 0,
            trials: 0,
            required: String::new(),
            seen: Vec::new(),
            detail: Vec::new(),
        }
    }

    fn settle(&self, config: usize) -> Verdict {
        let c = &self.scenario.configs[config];
        let tolerance = c
            .settle_tolerance
            .as_ref()
            .map_or(DEFAULT_SETTLE_TOLERANCE, |t| t.get());
        let mut out = self.outcome(&format!("settle-{}", c.name.node), "settle");
        out.required = format!("every joint within {tolerance} of its value");
        let (moved, trials) = unsettled_joints(self.scene, self.scenario, config);
        out.trials = trials as u64;
        out.successes = (trials - moved.len()) as u64;
        for u in moved {
            out.detail.push(format!(
                "joint of `{}`: set {:.4}, reached {:.4} after settling (moved {:.4}); \
                 a value outside the joint's URDF limits is pushed back to them, and a part \
                 that gravity pulls needs joint friction above its gravity torque m·g·r \
                 (N·m for a hinge, N for a slide); or mark the configuration `:unsettled`",
                self.scene.objects[u.object].name,
                u.set,
                u.reached,
                (u.reached - u.set).abs()
            ));
        }
        out.passed = out.successes == out.trials;
        out
    }

    /// Trial `t`: a fresh copy of `config`, then `obj` pushed along the direction
    /// `direction` draws (or returns), noise from the stream (`seed`, `t`).
    fn trial(
        &self,
        config: usize,
        obj: SceneObjectId,
        seed: u64,
        t: u64,
        direction: impl FnOnce(&mut rand_chacha::ChaCha12Rng) -> [f64; 3],
    ) -> Result<crate::sim::Trace, ExpectError> {
        let mut world = self.scene.world(config)?;
        let mut rng = experience_rng(seed, t);
        let [x, y, z] = direction(&mut rng);
        Ok(execute(
            &mut world,
            obj,
            Vector3::new(x, y, z),
            &self.scene.settings,
            &mut rng,
        )?)
    }

    fn seed(&self, seed: Option<&crate::syntax::Spanned<u64>>) -> u64 {
        seed.map_or(self.scene.seed, |s| s.node)
    }

    /// An `effect` expectation: the effect in at least the required share of trials.
    fn effect(&self, out: &mut Verdict, body: &Expect) -> Result<(), ExpectError> {
        let Expect::Effect {
            from,
            object,
            direction,
            effect: expected,
            trials,
            at_least,
            seed,
        } = body
        else {
            return Ok(());
        };
        let config = self.scene.config_index(&from.node)?;
        let obj = self.scene.object_index(&object.node)?;
        let seed = self.seed(seed.as_ref());
        let d = direction.node.map(|x| x.get());
        let mut seen = Vec::new();
        for t in 0..trials.node {
            let tr = self.trial(config, obj, seed, t, |_| d)?;
            out.successes += u64::from(matches(expected, &tr.before, &tr.after));
            seen.push(effect_text(&tr.before, &tr.after));
        }
        out.trials = trials.node;
        out.seen = counted(seen);
        out.required = format!(
            "{} in >= {:.2} of trials",
            crate::syntax::print_conjunction(expected),
            at_least.get()
        );
        out.passed = out.rate() >= at_least.get() - 1e-12;
        Ok(())
    }

    /// A `never` expectation: the effect under none of the uniformly drawn directions.
    fn never(&self, out: &mut Verdict, body: &Expect) -> Result<(), ExpectError> {
        let Expect::Never {
            from,
            object,
            effect: unwanted,
            directions,
            seed,
        } = body
        else {
            return Ok(());
        };
        let config = self.scene.config_index(&from.node)?;
        let obj = self.scene.object_index(&object.node)?;
        let seed = self.seed(seed.as_ref());
        let mut seen = Vec::new();
        for t in 0..directions.node {
            let mut drawn = [0.0; 3];
            let tr = self.trial(config, obj, seed, t, |rng| {
                drawn = UnitSphere.sample(rng);
                drawn
            })?;
            let [x, y, z] = drawn;
            let happened = matches(unwanted, &tr.before, &tr.after);
            out.successes += u64::from(!happened);
            if happened {
                out.detail.push(format!(
                    "direction ({x:.3} {y:.3} {z:.3}) caused it: {}",
                    effect_text(&tr.before, &tr.after)
                ));
            }
            seen.push(effect_text(&tr.before, &tr.after));
        }
        out.trials = directions.node;
        out.seen = counted(seen);
        out.required = format!(
            "{} under none of {} uniform directions",
            crate::syntax::print_conjunction(unwanted),
            directions.node
        );
        out.passed = out.successes == out.trials;
        Ok(())
    }

    fn expectation(&self, e: &Expectation) -> Result<Verdict, ExpectError> {
        let mut out = self.outcome(&e.name.node, e.body.kind());
        match &e.body {
            Expect::Effect { .. } => self.effect(&mut out, &e.body)?,
            Expect::Never { .. } => self.never(&mut out, &e.body)?,
            Expect::Plan {
                task,
                model,
                trials,
                at_least,
                seed,
            } => self.plan(
                &mut out,
                &task.node,
                &model.node,
                trials.node,
                at_least.get(),
                self.seed(seed.as_ref()),
            )?,
            Expect::Snapshot {
                model,
                strategy,
                k,
                seed,
                experiences,
                tolerance,
                angle_tolerance,
            } => {
                let tol = Tolerance {
                    probability: tolerance
                        .as_ref()
                        .map_or(Tolerance::default().probability, |t| t.get()),
                    angle_deg: angle_tolerance
                        .as_ref()
                        .map_or(Tolerance::default().angle_deg, |t| t.get()),
                };
                let strategy = Strategy::parse(&strategy.node).unwrap_or(Strategy::CapelSimul);
                let n = experiences
                    .as_ref()
                    .map_or(self.scene.experiences, |n| n.node);
                self.snapshot(
                    &mut out,
                    &model.node,
                    strategy,
                    k.node as usize,
                    seed.node,
                    n,
                    tol,
                )?;
            }
        }
        Ok(out)
    }

    fn plan(
        &self,
        out: &mut Verdict,
        task: &str,
        model: &str,
        trials: u64,
        at_least: f64,
        seed: u64,
    ) -> Result<(), ExpectError> {
        let (model, domain) = load_model(&self.base.join(model), None)?;
        let (config, goal, max) = crate::plan::task_of(self.scenario, Some(task), None, None)?;
        let config = self.scene.config_index(&config)?;
        let directions = crate::execute::directions(&model);
        let mut seen = Vec::new();
        for t in 0..trials {
            let mut planner = crate::execute::planner_for(&model, &domain, self.scene)?;
            let (goal, _) = planner.goal(&goal)?;
            let mut world = self.scene.world(config)?;
            let params = PradaParams {
                seed: seed.wrapping_add(t),
                ..PradaParams::default()
            };
            let e = plan_and_execute(
                &mut planner,
                &mut world,
                &goal,
                &directions,
                max,
                &params,
                &mut experience_rng(seed, t),
            )?;
            out.successes += u64::from(e.reached);
            let steps: Vec<&str> = e.steps.iter().map(|s| s.action.as_str()).collect();
            seen.push(format!(
                "{} [{}]",
                if e.reached { "reached" } else { "not reached" },
                steps.join(" ")
            ));
        }
        out.trials = trials;
        out.seen = counted(seen);
        out.required = format!("goal reached in >= {at_least:.2} of executions");
        out.passed = out.rate() >= at_least - 1e-12;
        Ok(())
    }

    #[expect(clippy::too_many_arguments, reason = "the snapshot's settings")]
    fn snapshot(
        &self,
        out: &mut Verdict,
        file: &str,
        strategy: Strategy,
        k: usize,
        seed: u64,
        n: u64,
        tol: Tolerance,
    ) -> Result<(), ExpectError> {
        let data = collect(self.scene, n, self.scene.seed)?.experiences;
        let mut symbols = Symbols::from_domain(self.domain).map_err(|e| {
            Diagnostics::from(crate::syntax::Problem::error(
                "capel::test::domain",
                e.to_string(),
                crate::syntax::Span::default(),
            ))
        })?;
        let examples = data
            .iter()
            .map(|e| to_example(e, &mut symbols))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| {
                Diagnostics::from(crate::syntax::Problem::error(
                    "capel::test::experience",
                    e.to_string(),
                    crate::syntax::Span::default(),
                ))
            })?;
        let directions: Vec<[f64; 3]> = data.iter().map(|e| e.direction).collect();
        let params = Params {
            k,
            seed,
            learn: Params::learn_params(seed),
            ..Params::default()
        };
        let path = self.base.join(file);
        let name = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("snapshot")
            .to_string();
        let data_in = cluster::LearnData {
            domain: self.domain,
            symbols: &symbols,
            examples: &examples,
            directions: &directions,
        };
        let (learned, _) = cluster::learn_model(
            &data_in,
            strategy,
            &params,
            cluster::ModelName {
                name: &name,
                data: None,
            },
        )?;
        let seen = effect_counts(&data);
        out.trials = 1;
        out.required = format!("equal to `{file}` under `capel diff`");
        out.seen = seen;
        let old = match std::fs::read_to_string(&path) {
            Err(_) => Err(format!("no snapshot `{}` yet", path.display())),
            Ok(t) => crate::syntax::parse_model(&t, file).map_err(|d| {
                format!(
                    "snapshot `{}` does not parse ({} problems; `capel check` shows them)",
                    path.display(),
                    d.problems.len()
                )
            }),
        };
        let differs = match &old {
            Err(why) => {
                out.detail.push(why.clone());
                true
            }
            Ok(m) => {
                let d = diff_models(m, &learned, tol);
                if !d.is_empty() {
                    out.detail
                        .push(format!("--- {file} (snapshot)\n+++ learned now\n{d}"));
                }
                !d.is_empty()
            }
        };
        if differs && self.snapshots == Snapshots::Accept {
            let text = print_checked(&File::Model(learned), file).map_err(Diagnostics::from)?;
            write_atomic(&path, text.as_bytes()).map_err(|source| ExpectError::Write {
                path: path.clone(),
                source,
            })?;
            out.detail
                .push(format!("accepted: wrote `{}`", path.display()));
        }
        out.passed = !differs || self.snapshots == Snapshots::Accept;
        out.successes = u64::from(out.passed);
        Ok(())
    }
}
