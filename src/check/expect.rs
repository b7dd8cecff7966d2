//! Expectation checks: the configurations, objects, tasks and files an expectation names,
//! and numbers in range (trials, rates, directions, K).

use std::path::Path;

use super::checker::Checker;
use super::model::STRATEGIES;
use super::words::list;
use crate::syntax::ast::{Domain, Expect, Ident, Scenario};
use crate::syntax::closest;
use crate::syntax::{Problem, Real, Spanned};

impl Checker {
    pub(super) fn expectations(&mut self, s: &Scenario, d: &Domain, path: &Path) {
        let base = path.parent().unwrap_or(Path::new("."));
        let objects: Vec<&str> = s.objects.iter().map(|o| o.name.node.as_str()).collect();
        let configs: Vec<&str> = s.configs.iter().map(|c| c.name.node.as_str()).collect();
        let tasks: Vec<&str> = s.tasks.iter().map(|t| t.name.node.as_str()).collect();
        self.unique("expectation", s.expectations.iter().map(|e| &e.name));
        for c in &s.configs {
            if let Some(t) = &c.settle_tolerance
                && t.node.get().partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
            {
                self.out_of_range(
                    t,
                    "`:settle-tolerance` must be positive",
                    "e.g. `:settle-tolerance 0.01` (radians or metres)",
                );
            }
        }
        for e in &s.expectations {
            match &e.body {
                Expect::Effect {
                    from,
                    object,
                    direction,
                    effect,
                    trials,
                    at_least,
                    ..
                } => {
                    self.known("config", from, &configs);
                    self.graspable(s, object, &objects);
                    let v = direction.node.map(|x| x.get());
                    let norm2: f64 = v.iter().map(|x| x * x).sum();
                    if norm2.is_nan() || norm2 <= 1e-12 {
                        self.out_of_range(
                            direction,
                            "the direction is zero",
                            "give a direction in the object's frame, e.g. `(0.0 0.0 -1.0)`",
                        );
                    }
                    self.ground_formula(effect, d, &objects, "expected effect");
                    self.trials(trials);
                    self.rate(at_least);
                }
                Expect::Never {
                    from,
                    object,
                    effect,
                    directions,
                    ..
                } => {
                    self.known("config", from, &configs);
                    self.graspable(s, object, &objects);
                    self.ground_formula(effect, d, &objects, "expected effect");
                    if effect.literals.is_empty() {
                        self.report(
                            Problem::error(
                                "capel::check::expectation",
                                "`never` needs a change that must not happen",
                                e.name.span,
                            )
                            .label("`(and)` always happens or never")
                            .help("name the change, e.g. `:effect (jointOpen o2)`"),
                        );
                    }
                    self.trials(directions);
                }
                Expect::Plan {
                    task,
                    model,
                    trials,
                    at_least,
                    ..
                } => {
                    self.known("task", task, &tasks);
                    self.model_file(base, model);
                    self.trials(trials);
                    self.rate(at_least);
                }
                Expect::Snapshot { .. } => self.snapshot(&e.body),
            }
        }
    }

    /// A `plan` expectation's model file exists (relative to the scenario's directory).
    fn model_file(&mut self, base: &Path, model: &Spanned<String>) {
        let file = base.join(&model.node);
        if !file.is_file() {
            self.report(
                Problem::error(
                    "capel::check::expectation",
                    format!("model file `{}` not found", model.node),
                    model.span,
                )
                .label(format!("looked for {}", file.display()))
                .help("model paths are relative to the scenario file's directory"),
            );
        }
    }

    /// A `snapshot` expectation's strategy, K, experiences and tolerances.
    fn snapshot(&mut self, body: &Expect) {
        let Expect::Snapshot {
            strategy,
            k,
            experiences,
            tolerance,
            angle_tolerance,
            ..
        } = body
        else {
            return;
        };
        if !STRATEGIES.contains(&strategy.node.as_str()) || strategy.node == "rules" {
            self.report(
                Problem::error(
                    "capel::check::strategy",
                    format!("unknown strategy `{}`", strategy.node),
                    strategy.span,
                )
                .label("not a clustering strategy")
                .help(format!(
                    "use one of {}",
                    list(&STRATEGIES[..STRATEGIES.len() - 1])
                )),
            );
        }
        if k.node == 0 {
            self.out_of_range(k, "K must be at least 1", "the paper uses K = 5..12");
        }
        if let Some(n) = experiences
            && n.node == 0
        {
            self.out_of_range(
                n,
                "a snapshot needs experiences to learn from",
                "e.g. `:experiences 300`",
            );
        }
        for t in [tolerance, angle_tolerance].into_iter().flatten() {
            if t.node.get().is_nan() || t.node.get() < 0.0 {
                self.out_of_range(
                    t,
                    "a tolerance cannot be negative",
                    "e.g. `:tolerance 0.05`",
                );
            }
        }
    }

    fn known(&mut self, what: &str, name: &Ident, known: &[&str]) {
        if name.node.is_empty() || known.contains(&name.node.as_str()) {
            return;
        }
        let help = match closest(&name.node, known) {
            Some(c) => format!(
                "did you mean `{c}`? The scenario's {what}s are {}",
                list(known)
            ),
            None => format!("the scenario's {what}s are {}", list(known)),
        };
        self.report(
            Problem::error(
                "capel::check::expectation",
                format!("{what} `{}` is not defined", name.node),
                name.span,
            )
            .label(format!("unknown {what}"))
            .help(help)
            .replace_with(closest(&name.node, known)),
        );
    }

    fn graspable(&mut self, s: &Scenario, object: &Ident, objects: &[&str]) {
        match s.object(&object.node) {
            None => self.unknown_object(object, objects),
            Some(o) if !o.graspable => self.report(
                Problem::error(
                    "capel::check::expectation",
                    format!("object `{}` is not graspable", object.node),
                    object.span,
                )
                .label("the robot cannot act on it")
                .help("act on a `:graspable` object, or mark this one `:graspable`"),
            ),
            Some(_) => {}
        }
    }

    fn trials(&mut self, n: &Spanned<u64>) {
        if n.node == 0 {
            self.out_of_range(
                n,
                "an expectation needs at least one trial",
                "e.g. `:trials 10`",
            );
        }
    }

    fn rate(&mut self, r: &Spanned<Real>) {
        if !(0.0..=1.0).contains(&r.node.get()) {
            self.out_of_range(r, "`:at-least` is a rate in [0, 1]", "e.g. `:at-least 0.9`");
        }
    }

    fn out_of_range<T>(&mut self, at: &Spanned<T>, message: &str, help: &str) {
        self.report(
            Problem::error("capel::check::expectation", message.to_string(), at.span)
                .label("out of range")
                .help(help.to_string()),
        );
    }
}
