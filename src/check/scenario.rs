//! Scenario checks: object types, URDF files, links and joints, mechanisms, configurations
//! and tasks against the scenario's own names.

use std::path::Path;

use super::binding::{self, BoundObject, ScenarioBinding, UrdfModel};
use super::checker::Checker;
use super::words::list;
use crate::syntax::Problem;
use crate::syntax::ast::{CollectPlan, Conjunction, Domain, Ident, Literal, Scenario};
use crate::syntax::closest;

impl Checker {
    pub(super) fn scenario(&mut self, s: &Scenario, d: &Domain, path: &Path) {
        let base = path.parent().unwrap_or(Path::new("."));
        self.unique("model", s.models.iter().map(|m| &m.name));
        self.unique("object", s.objects.iter().map(|o| &o.name));
        self.unique("config", s.configs.iter().map(|c| &c.name));
        self.unique("task", s.tasks.iter().map(|t| &t.name));

        let models = binding::read_models(s, base);
        for m in &models {
            if let Err(p) = m {
                self.report(p.clone());
            }
        }
        // What needs the joint of an object that has none: one report per object.
        let mut jointless = Jointless::default();
        let bound = self.objects(s, d, &models, &mut jointless);

        let objects: Vec<&str> = s.objects.iter().map(|o| o.name.node.as_str()).collect();
        let relations = Conjunction::new(
            s.relations
                .iter()
                .map(|r| Literal::pos(r.atom.clone()))
                .collect(),
        );
        self.ground_formula(&relations, d, &objects, "relation");
        self.expectations(s, d, path);
        self.locks_and_blocks(s, d, &objects, &mut jointless);
        self.configs(s, &objects, &mut jointless);
        self.tasks(s, d, &objects);
        if let Some(c) = &s.collect {
            self.collect_plan(c);
        }
        for (name, uses) in jointless.0 {
            self.no_joint(&name, &uses);
        }
        let models: Vec<_> = models.into_iter().filter_map(Result::ok).collect();
        if models.len() == s.models.len()
            && let Some(names) = binding::resolve_names(s, &bound)
        {
            let b = ScenarioBinding { models, ..names };
            self.mechanics(s, d, &b);
            self.binding = Some(b);
        }
    }

    /// Each object's type, and its binding to its model's URDF file (when it binds).
    fn objects(
        &mut self,
        s: &Scenario,
        d: &Domain,
        models: &[Result<UrdfModel, Problem>],
        jointless: &mut Jointless,
    ) -> Vec<BoundObject> {
        let mut bound = Vec::new();
        let types: Vec<&str> = d.types.iter().map(|t| t.node.as_str()).collect();
        let model_names: Vec<&str> = s.models.iter().map(|m| m.name.node.as_str()).collect();
        for o in &s.objects {
            if !types.contains(&o.ty.node.as_str()) {
                let help = match closest(&o.ty.node, &types) {
                    Some(t) => format!(
                        "did you mean `{t}`? Domain `{}` has types {}",
                        d.name.node,
                        list(&types)
                    ),
                    None => format!("domain `{}` has types {}", d.name.node, list(&types)),
                };
                self.report(
                    Problem::error(
                        "capel::check::undeclared-type",
                        format!("type `{}` is not declared", o.ty.node),
                        o.ty.span,
                    )
                    .label("not a type of the domain")
                    .help(help)
                    .replace_with(closest(&o.ty.node, &types)),
                );
            }
            let model = s
                .models
                .iter()
                .position(|m| m.name.node == o.model.node)
                .map(|i| (i, models[i].as_ref().ok()));
            match binding::bind_object(o, model, &model_names) {
                Ok(Some(b)) => bound.push(b),
                Ok(None) => {}
                Err(problems) => {
                    for p in problems {
                        self.report(p);
                    }
                }
            }
            if o.joint.is_none() && (o.closed.is_some() || o.open.is_some()) {
                jointless.need(&o.name, "its thresholds".to_string());
            }
        }

        bound
    }

    /// Locks name objects with joints and ground conditions; blocks name objects and a
    /// region whose first corner is below its second.
    fn locks_and_blocks(
        &mut self,
        s: &Scenario,
        d: &Domain,
        objects: &[&str],
        jointless: &mut Jointless,
    ) {
        let object = |name: &str| s.objects.iter().find(|o| o.name.node == name);
        for l in &s.locks {
            match object(&l.object.node) {
                None => self.unknown_object(&l.object, objects),
                Some(o) if o.joint.is_none() => jointless.need(&o.name, "a lock".to_string()),
                Some(_) => {}
            }
            self.ground_formula(&l.condition, d, objects, "lock condition");
        }
        for b in &s.blocks {
            for name in [&b.blocker, &b.blocked] {
                if object(&name.node).is_none() {
                    self.unknown_object(name, objects);
                }
            }
            let [lo, hi] = b.region.node;
            if (0..3).any(|i| lo[i].get() > hi[i].get()) {
                self.report(
                    Problem::error(
                        "capel::check::region",
                        "the region's first corner is not below its second",
                        b.region.span,
                    )
                    .label("empty region")
                    .help("write the corner with the smaller x, y and z first"),
                );
            }
        }
    }

    /// A configuration sets the joints of objects that have one and the poses of free
    /// objects.
    fn configs(&mut self, s: &Scenario, objects: &[&str], jointless: &mut Jointless) {
        let object = |name: &str| s.objects.iter().find(|o| o.name.node == name);
        for c in &s.configs {
            for j in &c.joints {
                match object(&j.object.node) {
                    None => self.unknown_object(&j.object, objects),
                    Some(o) if o.joint.is_none() => {
                        jointless.need(&o.name, format!("its value in config `{}`", c.name.node))
                    }
                    Some(_) => {}
                }
            }
            for p in &c.poses {
                match object(&p.object.node) {
                    None => self.unknown_object(&p.object, objects),
                    Some(o) => {
                        let free = s
                            .models
                            .iter()
                            .any(|m| m.name.node == o.model.node && m.free);
                        if !free {
                            self.report(
                                Problem::error("capel::check::pose", format!("object `{}` is not free to be placed", p.object.node), p.object.span)
                                    .label("part of an articulation")
                                    .help("only objects of a `:free` model (a box) take a position; set joints with `:joints`"),
                            );
                        }
                    }
                }
            }
        }
    }

    /// A task starts from a known configuration, allows at least one action and has a
    /// ground goal.
    fn tasks(&mut self, s: &Scenario, d: &Domain, objects: &[&str]) {
        let config_names: Vec<&str> = s.configs.iter().map(|c| c.name.node.as_str()).collect();
        for t in &s.tasks {
            if !t.from.node.is_empty() && s.config(&t.from.node).is_none() {
                let help = match closest(&t.from.node, &config_names) {
                    Some(c) => format!(
                        "did you mean `{c}`? The configs are {}",
                        list(&config_names)
                    ),
                    None => format!("the scenario's configs are {}", list(&config_names)),
                };
                self.report(
                    Problem::error(
                        "capel::check::unknown-config",
                        format!("config `{}` is not defined", t.from.node),
                        t.from.span,
                    )
                    .label("unknown config")
                    .help(help)
                    .replace_with(closest(&t.from.node, &config_names)),
                );
            }
            if t.max_actions.node == 0 {
                self.report(
                    Problem::error(
                        "capel::check::task",
                        "a task needs at least one action",
                        t.max_actions.span,
                    )
                    .label("zero actions")
                    .help("use `:max-actions 5`, the paper's limit"),
                );
            }
            self.ground_formula(&t.goal, d, objects, "goal");
        }
    }

    /// The collection plan's counts and ranges (its action limits: [`Checker::action_limits`]).
    fn collect_plan(&mut self, c: &CollectPlan) {
        if let Some(n) = &c.experiences
            && n.node == 0
        {
            self.report(
                Problem::error(
                    "capel::check::collect",
                    "the collection plan collects no experiences",
                    n.span,
                )
                .label("zero")
                .help("collect at least one experience (the paper uses 500 and 1000)"),
            );
        }
        self.action_limits(c);
        if let Some(x) = &c.chain
            && !(0.0..1.0).contains(&x.node.get())
        {
            self.report(
                Problem::error(
                    "capel::check::collect",
                    "`:chain` must be a probability below 1",
                    x.span,
                )
                .label("not in [0, 1)")
                .help("0 starts every experience from a configuration; 0.5 continues half of them from the previous one's end"),
            );
        }
        if let Some(x) = &c.noise_deg
            && !(0.0..=180.0).contains(&x.node.get())
        {
            self.report(
                Problem::error(
                    "capel::check::collect",
                    "`:noise-deg` must be between 0 and 180 degrees",
                    x.span,
                )
                .label("out of range")
                .help("the paper uses 10 degrees; 0 turns the noise off"),
            );
        }
    }

    /// One report for an object without `:joint` that `uses` need.
    fn no_joint(&mut self, name: &Ident, uses: &[String]) {
        let shown: Vec<&str> = uses.iter().take(3).map(String::as_str).collect();
        let more = match uses.len().saturating_sub(shown.len()) {
            0 => String::new(),
            n => format!(" and {n} more"),
        };
        self.report(
            Problem::error(
                "capel::check::no-joint",
                format!("object `{}` has no joint", name.node),
                name.span,
            )
            .label("no `:joint`")
            .help(format!(
                "{}{more} need one: give the object `:joint NAME` (the URDF joint that moves its link)",
                shown.join(", ")
            )),
        );
    }
}

/// Objects without a joint and what needs one, in the order first seen.
#[derive(Default)]
struct Jointless(Vec<(Ident, Vec<String>)>);

impl Jointless {
    fn need(&mut self, object: &Ident, what: String) {
        match self.0.iter_mut().find(|(o, _)| o.node == object.node) {
            Some((_, uses)) => uses.push(what),
            None => self.0.push((object.clone(), vec![what])),
        }
    }
}
