//! Step two: AST -> canonical text, checked by reparsing.
//!
//! The printer is deterministic: reals at fixed precision (`Real`), one item per line,
//! and model files in canonical order (`canonical`: literals sorted, outcomes by
//! probability with noise last, rules by action and context, actions by name). Domains
//! and scenarios keep the author's order. Whole-line comments before an item are printed before it.

use std::fmt::Write as _;

use super::ast::*;
use super::canonical::{canonical, canonical_model};
use super::diagnostics::{Problem, source};
use super::inline::{atom, bound, conj, outcome_text, vec3};
use super::parse::parse_file;
use super::span::Span;

/// Prints any file in canonical form.
pub fn print_file(file: &File) -> String {
    let mut p = Printer::default();
    match file {
        File::Domain(d) => p.domain(d),
        File::Model(m) => p.model(&canonical_model(m)),
        File::Scenario(s) => p.scenario(s),
    }
    p.finish()
}

/// Prints a model in canonical form (see [`print_file`]).
pub fn print_model(model: &Model) -> String {
    let mut p = Printer::default();
    p.model(&canonical_model(model));
    p.finish()
}

/// Prints `file` and checks the printer against the parser: the output must parse back
/// to the canonical form of `file`. A mismatch is an internal error, reported as such.
#[expect(
    clippy::result_large_err,
    reason = "one result per file printed; the problem is reported as it is"
)]
pub fn print_checked(file: &File, path: &str) -> Result<String, Problem> {
    let text = print_file(file);
    let expected = canonical(file);
    match parse_file(&text, path) {
        Ok(back) if back == expected => Ok(text),
        Ok(_) => Err(internal(
            path,
            &text,
            "the printed form reads back as a different file",
        )),
        Err(d) => {
            let why = d
                .problems
                .first()
                .map(|p| p.message.clone())
                .unwrap_or_default();
            Err(internal(
                path,
                &text,
                &format!("the printed form does not parse: {why}"),
            ))
        }
    }
}

fn internal(path: &str, text: &str, why: &str) -> Problem {
    Problem::error(
        "capel::internal::printer",
        format!("internal error: {why}"),
        Span::new(0, 0),
    )
    .label("printed text")
    .help("this is a bug in capel's printer; please report it with the input file")
    .in_source(&source(&format!("{path} (printed)"), text))
}

// --- layout ----------------------------------------------------------------------------

#[derive(Default)]
struct Printer {
    lines: Vec<String>,
}

impl Printer {
    fn line(&mut self, indent: usize, text: impl AsRef<str>) {
        self.lines.push(format!("{:indent$}{}", "", text.as_ref()));
    }

    fn comments(&mut self, indent: usize, c: &Comments) {
        for text in &c.0 {
            if text.is_empty() {
                self.line(indent, ";");
            } else {
                self.line(indent, format!("; {text}"));
            }
        }
    }

    /// Closes the form opened on an earlier line.
    fn close(&mut self) {
        if let Some(last) = self.lines.last_mut() {
            last.push(')');
        }
    }

    /// Lines `first`, then the rest aligned under the first item's column.
    fn aligned(&mut self, indent: usize, head: &str, items: &[String]) {
        match items.split_first() {
            None => self.line(indent, format!("{head}()")),
            Some((first, rest)) => {
                self.line(indent, format!("{head}({first}"));
                let col = indent + head.len() + 1;
                for item in rest {
                    self.line(col, item);
                }
                self.close();
            }
        }
    }

    fn finish(self) -> String {
        let mut s = self.lines.join("\n");
        s.push('\n');
        s
    }

    // --- domain ---

    fn domain(&mut self, d: &Domain) {
        self.comments(0, &d.comments);
        self.line(0, format!("(domain {}", d.name.node));
        if !d.types.is_empty() {
            let names: Vec<&str> = d.types.iter().map(|t| t.node.as_str()).collect();
            self.line(2, format!("(:types {})", names.join(" ")));
        }
        if !d.predicates.is_empty() {
            self.line(2, "(:predicates");
            for p in &d.predicates {
                self.comments(4, &p.comments);
                self.line(4, signature(&p.name.node, &p.params));
            }
            self.close();
        }
        for a in &d.actions {
            self.comments(2, &a.comments);
            self.line(
                2,
                format!(
                    "(:action {})",
                    signature(&a.name.node, &a.params).trim_matches(['(', ')'])
                ),
            );
        }
        self.close();
    }

    // --- model ---

    fn model(&mut self, m: &Model) {
        self.comments(0, &m.comments);
        self.line(0, format!("(model {}", m.name.node));
        let h = &m.header;
        self.line(2, format!(":domain {}", h.domain.node));
        if let Some(x) = &h.coverage {
            self.line(2, format!(":coverage {}", x.node));
        }
        if let Some(x) = &h.data {
            self.line(2, format!(":data \"{}\"", x.node));
        }
        let names = [(":strategy", &h.strategy), (":eff", &h.eff)];
        if let Some(x) = names[0].1 {
            self.line(2, format!("{} {}", names[0].0, x.node));
        }
        for (key, v) in [
            (":k", &h.k),
            (":seed", &h.seed),
            (":iterations", &h.iterations),
        ] {
            if let Some(x) = v {
                self.line(2, format!("{key} {}", x.node));
            }
        }
        for (key, v) in [
            (":alpha", &h.alpha),
            (":beta", &h.beta),
            (":p-min", &h.p_min),
        ] {
            if let Some(x) = v {
                self.line(2, format!("{key} {}", x.node));
            }
        }
        if let Some(x) = names[1].1 {
            self.line(2, format!("{} {}", names[1].0, x.node));
        }
        for (key, v) in [
            (":loss", &h.loss),
            (":loss-action", &h.loss_action),
            (":loss-likelihood", &h.loss_likelihood),
            (":loss-penalty", &h.loss_penalty),
            (":loss-eff", &h.loss_eff),
        ] {
            if let Some(x) = v {
                self.line(2, format!("{key} {}", x.node));
            }
        }
        if let Some(x) = &h.final_models {
            self.line(2, format!(":final {}", x.node));
        }
        for (key, v) in [
            (":final-loss", &h.final_loss),
            (":final-loss-likelihood", &h.final_loss_likelihood),
            (":final-alpha", &h.final_alpha),
        ] {
            if let Some(x) = v {
                self.line(2, format!("{key} {}", x.node));
            }
        }
        if let Some(x) = &h.folds {
            self.line(2, format!(":folds {}", x.node));
        }
        if let Some(x) = &h.validation_ll {
            self.line(2, format!(":validation-ll {}", x.node));
        }
        if let Some(x) = &h.default_cost {
            self.line(2, format!(":default-cost {}", x.node));
        }
        if let Some(x) = &h.prior {
            self.line(2, format!(":prior {}", x.node));
        }
        for a in &m.actions {
            self.action(a);
        }
        self.close();
    }

    fn action(&mut self, a: &LearnedAction) {
        self.comments(2, &a.comments);
        let mut head = format!("(action {}", a.name.node);
        if let Some(t) = &a.template {
            let _ = write!(head, " :template {}", t.node);
        }
        if let Some(d) = &a.direction {
            let _ = write!(head, " :direction {}", vec3(&d.node));
        }
        if let Some(n) = &a.experiences {
            let _ = write!(head, " :experiences {}", n.node);
        }
        self.line(2, head);
        for r in &a.rules {
            self.rule(r);
        }
        if let Some(d) = &a.default {
            let outcomes: Vec<String> = d.outcomes.iter().map(outcome_text).collect();
            self.line(4, format!("(default :outcomes ({}))", outcomes.join(" ")));
        }
        self.close();
    }

    fn rule(&mut self, r: &super::ast::RuleDecl) {
        self.comments(4, &r.comments);
        match &r.name {
            Some(n) => self.line(4, format!("(rule {}", n.node)),
            None => self.line(4, "(rule"),
        }
        self.line(6, format!(":action {}", atom(&r.action)));
        if !r.deictic.is_empty() {
            let refs: Vec<String> = r
                .deictic
                .iter()
                .map(|d| format!("(?{} {})", d.var.node, conj(&d.restriction)))
                .collect();
            self.aligned(6, ":deictic ", &refs);
        }
        self.line(6, format!(":context {}", conj(&r.context)));
        let outcomes: Vec<String> = r.outcomes.iter().map(outcome_text).collect();
        self.aligned(6, ":outcomes ", &outcomes);
        self.close();
    }

    // --- scenario ---

    fn scenario(&mut self, s: &Scenario) {
        self.comments(0, &s.comments);
        self.line(0, format!("(scenario {}", s.name.node));
        self.line(2, format!(":domain {}", s.domain.node));
        self.section(":models", &s.models, |m| {
            let mut t = format!(
                "({} \"{}\" :at {} :yaw-deg {}",
                m.name.node,
                m.urdf.node,
                vec3(&m.at.node),
                m.yaw_deg.node
            );
            if m.free {
                t.push_str(" :free");
            }
            t.push(')');
            (&m.comments, t)
        });
        self.section(":objects", &s.objects, |o| (&o.comments, object_text(o)));
        self.section(":relations", &s.relations, |r| (&r.comments, atom(&r.atom)));
        self.section(":locks", &s.locks, |l| {
            (
                &l.comments,
                format!("(lock {} :while {})", l.object.node, conj(&l.condition)),
            )
        });
        self.section(":blocks", &s.blocks, |b| {
            let [lo, hi] = &b.region.node;
            (
                &b.comments,
                format!(
                    "(block {} :blocks {} :region ({} {}))",
                    b.blocker.node,
                    b.blocked.node,
                    vec3(lo),
                    vec3(hi)
                ),
            )
        });
        self.section(":configs", &s.configs, |c| (&c.comments, config_text(c)));
        if let Some(c) = &s.collect {
            self.comments(2, &c.comments);
            self.line(2, collect_text(c));
        }
        self.section(":tasks", &s.tasks, |t| {
            (
                &t.comments,
                format!(
                    "(task {} :from {} :goal {} :max-actions {})",
                    t.name.node,
                    t.from.node,
                    conj(&t.goal),
                    t.max_actions.node
                ),
            )
        });
        self.section(":expect", &s.expectations, |e| {
            (&e.comments, expectation(e))
        });
        self.close();
    }

    fn section<T>(
        &mut self,
        head: &str,
        items: &[T],
        mut show: impl FnMut(&T) -> (&Comments, String),
    ) {
        if items.is_empty() {
            return;
        }
        self.line(2, format!("({head}"));
        for item in items {
            let (comments, text) = show(item);
            self.comments(4, comments);
            self.line(4, text);
        }
        self.close();
    }
}

fn signature(name: &str, params: &[super::ast::Ident]) -> String {
    let mut s = format!("({name}");
    for p in params {
        let _ = write!(s, " ?{}", p.node);
    }
    s.push(')');
    s
}

/// `(KIND NAME PROPERTY...)`, properties in the order the AST documents them.
fn expectation(e: &Expectation) -> String {
    let mut t = format!("({} {}", e.body.kind(), e.name.node);
    let seed = |t: &mut String, s: &Option<super::span::Spanned<u64>>| {
        if let Some(s) = s {
            let _ = write!(t, " :seed {}", s.node);
        }
    };
    match &e.body {
        Expect::Effect {
            from,
            object,
            direction,
            effect,
            trials,
            at_least,
            seed: s,
        } => {
            let _ = write!(
                t,
                " :from {} :object {} :direction {} :effect {} :trials {} :at-least {}",
                from.node,
                object.node,
                vec3(&direction.node),
                conj(effect),
                trials.node,
                at_least.node
            );
            seed(&mut t, s);
        }
        Expect::Never {
            from,
            object,
            effect,
            directions,
            seed: s,
        } => {
            let _ = write!(
                t,
                " :from {} :object {} :effect {} :directions {}",
                from.node,
                object.node,
                conj(effect),
                directions.node
            );
            seed(&mut t, s);
        }
        Expect::Plan {
            task,
            model,
            trials,
            at_least,
            seed: s,
        } => {
            let _ = write!(
                t,
                " :task {} :model \"{}\" :trials {} :at-least {}",
                task.node, model.node, trials.node, at_least.node
            );
            seed(&mut t, s);
        }
        Expect::Snapshot {
            model,
            strategy,
            k,
            seed: s,
            experiences,
            tolerance,
            angle_tolerance,
        } => {
            let _ = write!(
                t,
                " :model \"{}\" :strategy {} :k {} :seed {}",
                model.node, strategy.node, k.node, s.node
            );
            if let Some(n) = experiences {
                let _ = write!(t, " :experiences {}", n.node);
            }
            if let Some(x) = tolerance {
                let _ = write!(t, " :tolerance {}", x.node);
            }
            if let Some(x) = angle_tolerance {
                let _ = write!(t, " :angle-tolerance {}", x.node);
            }
        }
    }
    t.push(')');
    t
}

/// An object of `:objects`, on one line.
fn object_text(o: &ObjectDecl) -> String {
    let mut t = format!(
        "({} {} :model {} :link {}",
        o.name.node, o.ty.node, o.model.node, o.link.node
    );
    if let Some(j) = &o.joint {
        let _ = write!(t, " :joint {}", j.node);
    }
    if let Some(b) = &o.closed {
        let _ = write!(t, " {}", bound(b.node, false));
    }
    if let Some(b) = &o.open {
        let _ = write!(t, " {}", bound(b.node, true));
    }
    if let Some(b) = &o.binding {
        let _ = write!(t, " :binding {}", b.node);
    }
    if o.graspable {
        t.push_str(" :graspable");
    }
    t.push(')');
    t
}

/// A configuration of `:configs`, on one line.
fn config_text(c: &Config) -> String {
    let mut t = format!("(config {}", c.name.node);
    if !c.joints.is_empty() {
        let js: Vec<String> = c
            .joints
            .iter()
            .map(|j| format!("({} {})", j.object.node, j.position.node))
            .collect();
        let _ = write!(t, " :joints ({})", js.join(" "));
    }
    if !c.poses.is_empty() {
        let ps: Vec<String> = c
            .poses
            .iter()
            .map(|p| format!("({} {})", p.object.node, vec3(&p.at.node)))
            .collect();
        let _ = write!(t, " :poses ({})", ps.join(" "));
    }
    if c.unsettled {
        t.push_str(" :unsettled");
    }
    if let Some(x) = &c.settle_tolerance {
        let _ = write!(t, " :settle-tolerance {}", x.node);
    }
    t.push(')');
    t
}

/// The `(:collect ...)` plan, on one line.
fn collect_text(c: &CollectPlan) -> String {
    let mut t = String::from("(:collect");
    for (key, v) in [(":experiences", &c.experiences), (":seed", &c.seed)] {
        if let Some(x) = v {
            let _ = write!(t, " {key} {}", x.node);
        }
    }
    for (key, v) in [
        (":noise-deg", &c.noise_deg),
        (":force-limit", &c.force_limit),
        (":force-rate", &c.force_rate),
        (":time-limit", &c.time_limit),
        (":min-speed", &c.min_speed),
        (":chain", &c.chain),
    ] {
        if let Some(x) = v {
            let _ = write!(t, " {key} {}", x.node);
        }
    }
    t.push(')');
    t
}
