//! Every name written in a file, with what it names: the table hover, definition,
//! rename and completion look things up in. Built from the (partial) AST.

use crate::syntax::Span;
use crate::syntax::ast::{Atom, Conjunction, Domain, Expect, File, Ident, Model, Scenario, Term};

/// What a name refers to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Sym {
    /// The file's own domain name, or the `:domain` a model or scenario names.
    Domain(String),
    /// A type or predicate (they share one namespace).
    Symbol(String),
    /// A domain action template.
    Template(String),
    /// A model's learned action, by index in the model.
    Action(String),
    /// `(action A) (rule ...)`: outcome `outcome` of rule `rule` (the default rule is
    /// `None`) of action `action`, by index.
    Outcome {
        action: usize,
        rule: Option<usize>,
        outcome: usize,
    },
    Object(String),
    Config(String),
    Task(String),
    /// A `(:models ...)` entry.
    Instance(String),
    /// A URDF link or joint of a model instance.
    Link {
        instance: String,
        name: String,
    },
    Joint {
        instance: String,
        name: String,
    },
    /// A file path written in quotes (a URDF, a model, experiences).
    Path(String),
    Expectation(String),
    Variable(String),
}

/// One name as written.
#[derive(Clone, Debug)]
pub struct Occurrence {
    pub span: Span,
    pub sym: Sym,
    /// Whether this is where the name is declared.
    pub decl: bool,
}

/// The names of one file, in file order.
#[derive(Clone, Debug, Default)]
pub struct Index {
    pub names: Vec<Occurrence>,
}

impl Index {
    pub fn of(file: &File) -> Self {
        let mut ix = Index::default();
        match file {
            File::Domain(d) => ix.domain(d),
            File::Model(m) => ix.model(m),
            File::Scenario(s) => ix.scenario(s),
        }
        ix.names.sort_by_key(|o| (o.span.start, o.span.end));
        ix
    }

    /// The innermost name at byte `at` (its end counts, so a cursor right after a
    /// name finds it).
    pub fn at(&self, at: usize) -> Option<&Occurrence> {
        self.names
            .iter()
            .filter(|o| o.span.start <= at && at <= o.span.end)
            .min_by_key(|o| o.span.len())
    }

    /// Every occurrence of `sym`.
    pub fn all<'a>(&'a self, sym: &'a Sym) -> impl Iterator<Item = &'a Occurrence> + 'a {
        self.names.iter().filter(move |o| &o.sym == sym)
    }

    /// The declaration of `sym` in this file.
    pub fn decl<'a>(&'a self, sym: &'a Sym) -> Option<&'a Occurrence> {
        self.all(sym).find(|o| o.decl)
    }

    fn push(&mut self, name: &Ident, sym: Sym, decl: bool) {
        if name.span.is_empty() || name.node.is_empty() {
            return;
        }
        self.names.push(Occurrence {
            span: name.span,
            sym,
            decl,
        });
    }

    fn domain(&mut self, d: &Domain) {
        self.push(&d.name, Sym::Domain(d.name.node.clone()), true);
        for t in &d.types {
            self.push(t, Sym::Symbol(t.node.clone()), true);
        }
        for p in &d.predicates {
            self.push(&p.name, Sym::Symbol(p.name.node.clone()), true);
            for v in &p.params {
                self.push(v, Sym::Variable(v.node.clone()), true);
            }
        }
        for a in &d.actions {
            self.push(&a.name, Sym::Template(a.name.node.clone()), true);
        }
    }

    fn atom(&mut self, a: &Atom, head: fn(&str) -> Sym) {
        self.push(&a.predicate, head(&a.predicate.node), false);
        for t in &a.args {
            match t {
                Term::Var(v) => self.push(v, Sym::Variable(v.node.clone()), false),
                Term::Const(c) => self.push(c, Sym::Object(c.node.clone()), false),
            }
        }
    }

    fn conjunction(&mut self, c: &Conjunction) {
        for l in &c.literals {
            self.atom(&l.atom, |n| Sym::Symbol(n.to_string()));
        }
    }

    fn model(&mut self, m: &Model) {
        self.push(
            &m.header.domain,
            Sym::Domain(m.header.domain.node.clone()),
            false,
        );
        if let Some(data) = &m.header.data {
            self.push(data, Sym::Path(data.node.clone()), false);
        }
        for (ai, a) in m.actions.iter().enumerate() {
            self.push(&a.name, Sym::Action(a.name.node.clone()), true);
            if let Some(t) = &a.template {
                self.push(t, Sym::Template(t.node.clone()), false);
            }
            for (ri, r) in a.rules.iter().enumerate() {
                // A rule's action is the learned action, or a domain action in a
                // hand-written model.
                self.atom(&r.action, |n| Sym::Action(n.to_string()));
                for dr in &r.deictic {
                    self.push(&dr.var, Sym::Variable(dr.var.node.clone()), true);
                    self.conjunction(&dr.restriction);
                }
                self.conjunction(&r.context);
                for (oi, o) in r.outcomes.iter().enumerate() {
                    self.outcome(o, ai, Some(ri), oi);
                }
            }
            if let Some(d) = &a.default {
                for (oi, o) in d.outcomes.iter().enumerate() {
                    self.outcome(o, ai, None, oi);
                }
            }
        }
    }

    fn outcome(
        &mut self,
        o: &crate::syntax::ast::OutcomeDecl,
        action: usize,
        rule: Option<usize>,
        outcome: usize,
    ) {
        if !o.probability.span.is_empty() {
            self.names.push(Occurrence {
                span: o.probability.span,
                sym: Sym::Outcome {
                    action,
                    rule,
                    outcome,
                },
                decl: true,
            });
        }
        if let crate::syntax::ast::OutcomeEffect::Changes(c) = &o.effect {
            self.conjunction(c);
        }
    }

    fn scenario(&mut self, s: &Scenario) {
        self.push(&s.domain, Sym::Domain(s.domain.node.clone()), false);
        for m in &s.models {
            self.push(&m.name, Sym::Instance(m.name.node.clone()), true);
            self.push(&m.urdf, Sym::Path(m.urdf.node.clone()), false);
        }
        for o in &s.objects {
            self.push(&o.name, Sym::Object(o.name.node.clone()), true);
            self.push(&o.ty, Sym::Symbol(o.ty.node.clone()), false);
            self.push(&o.model, Sym::Instance(o.model.node.clone()), false);
            let instance = o.model.node.clone();
            self.push(
                &o.link,
                Sym::Link {
                    instance: instance.clone(),
                    name: o.link.node.clone(),
                },
                false,
            );
            if let Some(j) = &o.joint {
                self.push(
                    j,
                    Sym::Joint {
                        instance,
                        name: j.node.clone(),
                    },
                    false,
                );
            }
        }
        for r in &s.relations {
            self.atom(&r.atom, |n| Sym::Symbol(n.to_string()));
        }
        for l in &s.locks {
            self.push(&l.object, Sym::Object(l.object.node.clone()), false);
            self.conjunction(&l.condition);
        }
        for b in &s.blocks {
            self.push(&b.blocker, Sym::Object(b.blocker.node.clone()), false);
            self.push(&b.blocked, Sym::Object(b.blocked.node.clone()), false);
        }
        for c in &s.configs {
            self.push(&c.name, Sym::Config(c.name.node.clone()), true);
            for j in &c.joints {
                self.push(&j.object, Sym::Object(j.object.node.clone()), false);
            }
            for p in &c.poses {
                self.push(&p.object, Sym::Object(p.object.node.clone()), false);
            }
        }
        for t in &s.tasks {
            self.push(&t.name, Sym::Task(t.name.node.clone()), true);
            self.push(&t.from, Sym::Config(t.from.node.clone()), false);
            self.conjunction(&t.goal);
        }
        for e in &s.expectations {
            self.push(&e.name, Sym::Expectation(e.name.node.clone()), true);
            match &e.body {
                Expect::Effect {
                    from,
                    object,
                    effect,
                    ..
                }
                | Expect::Never {
                    from,
                    object,
                    effect,
                    ..
                } => {
                    self.push(from, Sym::Config(from.node.clone()), false);
                    self.push(object, Sym::Object(object.node.clone()), false);
                    self.conjunction(effect);
                }
                Expect::Plan { task, model, .. } => {
                    self.push(task, Sym::Task(task.node.clone()), false);
                    self.push(model, Sym::Path(model.node.clone()), false);
                }
                Expect::Snapshot { model, .. } => {
                    self.push(model, Sym::Path(model.node.clone()), false);
                }
            }
        }
    }
}
