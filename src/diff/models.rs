//! The model diff itself: actions matched by direction, rules by their references and
//! context, outcomes by the changes they make.

use std::collections::BTreeMap;
use std::fmt;

use super::assignment::assign;
use crate::syntax::ast::{
    Conjunction, LearnedAction, Literal, Model, OutcomeDecl, OutcomeEffect, RuleDecl, Term,
};
use crate::syntax::{Real, print_literal};

/// How different two numbers may be and still count as equal.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    /// Outcome probabilities.
    pub probability: f64,
    /// Directions, degrees.
    pub angle_deg: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            probability: 1e-4,
            angle_deg: 0.5,
        }
    }
}

/// What happened to an item from the first model to the second.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Change {
    /// Only in the second model (`+`).
    Added,
    /// Only in the first model (`-`).
    Removed,
    /// In both, with a different value (`~`).
    Changed,
}

impl Change {
    fn sigil(self) -> char {
        match self {
            Change::Added => '+',
            Change::Removed => '-',
            Change::Changed => '~',
        }
    }
}

/// One difference: where it is (`scope`, e.g. `c3 ~ c4 / rule (c3 ?x) ...`) and what.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// Added, removed or changed.
    pub kind: Change,
    /// Where: the matched actions, then the rule.
    pub scope: String,
    /// What differs, as printed.
    pub what: String,
}

/// Every difference between two models, in the order found; printed one per line.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelDiff {
    /// The differences.
    pub entries: Vec<Entry>,
}

impl ModelDiff {
    /// Whether the models are the same (within the tolerance).
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    fn push(&mut self, kind: Change, scope: &str, what: String) {
        self.entries.push(Entry {
            kind,
            scope: scope.to_string(),
            what,
        });
    }
}

impl fmt::Display for ModelDiff {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut last_scope: Option<&str> = None;
        for e in &self.entries {
            if last_scope != Some(e.scope.as_str()) {
                if !e.scope.is_empty() {
                    writeln!(f, "{}", e.scope)?;
                }
                last_scope = Some(&e.scope);
            }
            let indent = if e.scope.is_empty() { "" } else { "  " };
            writeln!(f, "{indent}{} {}", e.kind.sigil(), e.what)?;
        }
        Ok(())
    }
}

/// Compares model `a` with model `b`.
pub fn diff_models(a: &Model, b: &Model, tol: Tolerance) -> ModelDiff {
    let mut d = ModelDiff::default();
    header(&mut d, a, b);
    let pairs = match_actions(&a.actions, &b.actions);
    for (ia, ib) in pairs {
        match (ia.map(|i| &a.actions[i]), ib.map(|j| &b.actions[j])) {
            (Some(x), Some(y)) => action(&mut d, x, y, tol),
            (Some(x), None) => d.push(Change::Removed, "", format!("action {}", action_head(x))),
            (None, Some(y)) => d.push(Change::Added, "", format!("action {}", action_head(y))),
            (None, None) => {}
        }
    }
    d
}

fn header(d: &mut ModelDiff, a: &Model, b: &Model) {
    let (ha, hb) = (&a.header, &b.header);
    let name = |x: &Option<crate::syntax::ast::Ident>| {
        x.as_ref()
            .map(|i| i.node.clone())
            .unwrap_or_else(|| "-".into())
    };
    let int = |x: &Option<crate::syntax::Spanned<u64>>| {
        x.as_ref()
            .map(|i| i.node.to_string())
            .unwrap_or_else(|| "-".into())
    };
    let real = |x: &Option<crate::syntax::Spanned<Real>>| {
        x.as_ref()
            .map(|r| r.node.to_string())
            .unwrap_or_else(|| "-".into())
    };
    let fields = [
        (":domain", ha.domain.node.clone(), hb.domain.node.clone()),
        // By meaning: a model without `:coverage` is a Pasula model.
        (
            ":coverage",
            ha.semantics().name().to_string(),
            hb.semantics().name().to_string(),
        ),
        (":strategy", name(&ha.strategy), name(&hb.strategy)),
        (":k", int(&ha.k), int(&hb.k)),
        (":seed", int(&ha.seed), int(&hb.seed)),
        (":iterations", int(&ha.iterations), int(&hb.iterations)),
        (":alpha", real(&ha.alpha), real(&hb.alpha)),
        (":beta", real(&ha.beta), real(&hb.beta)),
        (":p-min", real(&ha.p_min), real(&hb.p_min)),
        (":eff", name(&ha.eff), name(&hb.eff)),
        (":loss", real(&ha.loss), real(&hb.loss)),
        (":loss-action", real(&ha.loss_action), real(&hb.loss_action)),
        (
            ":loss-likelihood",
            real(&ha.loss_likelihood),
            real(&hb.loss_likelihood),
        ),
        (
            ":loss-penalty",
            real(&ha.loss_penalty),
            real(&hb.loss_penalty),
        ),
        (":loss-eff", real(&ha.loss_eff), real(&hb.loss_eff)),
        (":final", name(&ha.final_models), name(&hb.final_models)),
        (":final-loss", real(&ha.final_loss), real(&hb.final_loss)),
        (
            ":final-loss-likelihood",
            real(&ha.final_loss_likelihood),
            real(&hb.final_loss_likelihood),
        ),
        (":final-alpha", real(&ha.final_alpha), real(&hb.final_alpha)),
        (":folds", int(&ha.folds), int(&hb.folds)),
        (
            ":validation-ll",
            real(&ha.validation_ll),
            real(&hb.validation_ll),
        ),
        (
            ":default-cost",
            name(&ha.default_cost),
            name(&hb.default_cost),
        ),
    ];
    for (key, x, y) in fields {
        if x != y {
            d.push(Change::Changed, "", format!("{key} {x} -> {y}"));
        }
    }
}

/// Pairs of action indices (a, b): directed actions by optimal assignment on angle,
/// the others by name. In the order of `a`, then the unmatched of `b`.
fn match_actions(a: &[LearnedAction], b: &[LearnedAction]) -> Vec<(Option<usize>, Option<usize>)> {
    let directed = |xs: &[LearnedAction]| -> Vec<usize> {
        (0..xs.len())
            .filter(|&i| xs[i].direction.is_some())
            .collect()
    };
    let (da, db) = (directed(a), directed(b));
    let mut to_b: Vec<Option<usize>> = vec![None; a.len()];
    let cost: Vec<Vec<f64>> = da
        .iter()
        .map(|&i| {
            db.iter()
                .map(|&j| angle_deg(direction(&a[i]), direction(&b[j])))
                .collect()
        })
        .collect();
    for (row, col) in assign(&cost).into_iter().enumerate() {
        if let Some(col) = col {
            to_b[da[row]] = Some(db[col]);
        }
    }
    for (i, x) in a.iter().enumerate() {
        if x.direction.is_none() {
            to_b[i] = b
                .iter()
                .position(|y| y.direction.is_none() && y.name.node == x.name.node);
        }
    }
    let mut pairs: Vec<(Option<usize>, Option<usize>)> = to_b
        .iter()
        .enumerate()
        .map(|(i, j)| (Some(i), *j))
        .collect();
    for j in 0..b.len() {
        if !to_b.contains(&Some(j)) {
            pairs.push((None, Some(j)));
        }
    }
    pairs
}

fn direction(a: &LearnedAction) -> [f64; 3] {
    a.direction
        .as_ref()
        .map(|d| d.node.map(|r| r.get()))
        .unwrap_or([0.0; 3])
}

fn angle_deg(x: [f64; 3], y: [f64; 3]) -> f64 {
    let dot: f64 = (0..3).map(|i| x[i] * y[i]).sum();
    let nx: f64 = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let ny: f64 = y.iter().map(|v| v * v).sum::<f64>().sqrt();
    if nx == 0.0 || ny == 0.0 {
        return 180.0;
    }
    (dot / (nx * ny)).clamp(-1.0, 1.0).acos().to_degrees()
}

fn action_head(a: &LearnedAction) -> String {
    let mut s = a.name.node.clone();
    if let Some(d) = &a.direction {
        s.push_str(&format!(
            " :direction ({} {} {})",
            d.node[0], d.node[1], d.node[2]
        ));
    }
    s.push_str(&format!(
        " ({} rule{})",
        a.rules.len(),
        if a.rules.len() == 1 { "" } else { "s" }
    ));
    s
}

fn action(d: &mut ModelDiff, x: &LearnedAction, y: &LearnedAction, tol: Tolerance) {
    let scope = if x.name.node == y.name.node {
        format!("action {}", x.name.node)
    } else {
        format!("action {} ~ {}", x.name.node, y.name.node)
    };
    if x.direction.is_some() && y.direction.is_some() {
        let angle = angle_deg(direction(x), direction(y));
        if angle > tol.angle_deg {
            d.push(
                Change::Changed,
                &scope,
                format!("direction turned by {angle:.1} degrees"),
            );
        }
    }
    let count = |a: &LearnedAction| a.experiences.as_ref().map(|e| e.node);
    if count(x) != count(y) {
        let show = |c: Option<u64>| c.map_or("-".to_string(), |c| c.to_string());
        d.push(
            Change::Changed,
            &scope,
            format!(":experiences {} -> {}", show(count(x)), show(count(y))),
        );
    }
    let (ka, kb) = (keyed_rules(x), keyed_rules(y));
    for (key, ra) in &ka {
        match kb.get(key) {
            Some(rb) => outcomes(
                d,
                &format!("{scope} / rule {}", rule_label(ra)),
                &ra.outcomes,
                ra,
                &rb.outcomes,
                rb,
                tol,
            ),
            None => d.push(Change::Removed, &scope, format!("rule {}", rule_label(ra))),
        }
    }
    for (key, rb) in &kb {
        if !ka.contains_key(key) {
            d.push(Change::Added, &scope, format!("rule {}", rule_label(rb)));
        }
    }
    match (
        x.default.as_ref().map(|r| &r.outcomes),
        y.default.as_ref().map(|r| &r.outcomes),
    ) {
        (Some(oa), Some(ob)) => outcomes_plain(d, &format!("{scope} / default"), oa, ob, tol),
        (Some(_), None) => d.push(Change::Removed, &scope, "default rule".to_string()),
        (None, Some(_)) => d.push(Change::Added, &scope, "default rule".to_string()),
        (None, None) => {}
    }
}

fn keyed_rules(a: &LearnedAction) -> BTreeMap<String, &RuleDecl> {
    a.rules.iter().map(|r| (rule_key(r), r)).collect()
}

/// Variables of a rule renamed to `?v1, ?v2, ...` in binding order.
fn renaming(r: &RuleDecl) -> BTreeMap<String, String> {
    r.bound_variables()
        .into_iter()
        .enumerate()
        .map(|(i, v)| (v.to_string(), format!("v{}", i + 1)))
        .collect()
}

fn renamed_literal(l: &Literal, names: &BTreeMap<String, String>) -> String {
    let mut l = l.clone();
    for t in &mut l.atom.args {
        if let Term::Var(v) = t
            && let Some(n) = names.get(&v.node)
        {
            v.node = n.clone();
        }
    }
    print_literal(&l)
}

fn renamed_set(c: &Conjunction, names: &BTreeMap<String, String>) -> Vec<String> {
    let mut v: Vec<String> = c
        .literals
        .iter()
        .map(|l| renamed_literal(l, names))
        .collect();
    v.sort();
    v.dedup();
    v
}

fn rule_key(r: &RuleDecl) -> String {
    let names = renaming(r);
    let deictic: Vec<String> = r
        .deictic
        .iter()
        .map(|dr| {
            format!(
                "({} {})",
                names.get(&dr.var.node).cloned().unwrap_or_default(),
                renamed_set(&dr.restriction, &names).join(" ")
            )
        })
        .collect();
    // The action symbol is the enclosing action's own name, so only its arity counts.
    format!(
        "{}|{}|{}",
        r.action.args.len(),
        deictic.join(" "),
        renamed_set(&r.context, &names).join(" ")
    )
}

/// A rule as the diff names it, in its own file's variable names.
fn rule_label(r: &RuleDecl) -> String {
    let mut s = crate::syntax::print_atom(&r.action);
    if !r.deictic.is_empty() {
        let refs: Vec<String> = r
            .deictic
            .iter()
            .map(|dr| {
                format!(
                    "(?{} {})",
                    dr.var.node,
                    crate::syntax::print_conjunction(&dr.restriction)
                )
            })
            .collect();
        s.push_str(&format!(" :deictic ({})", refs.join(" ")));
    }
    s.push_str(&format!(
        " :context {}",
        crate::syntax::print_conjunction(&r.context)
    ));
    s
}

fn outcome_key(o: &OutcomeDecl, names: &BTreeMap<String, String>) -> String {
    match &o.effect {
        OutcomeEffect::Noise => "noise".to_string(),
        OutcomeEffect::Changes(c) => {
            format!("(and {})", renamed_set(c, names).join(" ")).replace("(and )", "(and)")
        }
    }
}

fn outcomes(
    d: &mut ModelDiff,
    scope: &str,
    oa: &[OutcomeDecl],
    ra: &RuleDecl,
    ob: &[OutcomeDecl],
    rb: &RuleDecl,
    tol: Tolerance,
) {
    let (na, nb) = (renaming(ra), renaming(rb));
    compare_outcomes(d, scope, oa, &na, ob, &nb, tol);
}

fn outcomes_plain(
    d: &mut ModelDiff,
    scope: &str,
    oa: &[OutcomeDecl],
    ob: &[OutcomeDecl],
    tol: Tolerance,
) {
    let none = BTreeMap::new();
    compare_outcomes(d, scope, oa, &none, ob, &none, tol);
}

fn compare_outcomes(
    d: &mut ModelDiff,
    scope: &str,
    oa: &[OutcomeDecl],
    na: &BTreeMap<String, String>,
    ob: &[OutcomeDecl],
    nb: &BTreeMap<String, String>,
    tol: Tolerance,
) {
    let keyed = |os: &[OutcomeDecl], names: &BTreeMap<String, String>| -> BTreeMap<String, f64> {
        os.iter()
            .map(|o| (outcome_key(o, names), o.probability.node.quantized()))
            .collect()
    };
    let (ka, kb) = (keyed(oa, na), keyed(ob, nb));
    let label = |o: &OutcomeDecl| match &o.effect {
        OutcomeEffect::Noise => "noise".to_string(),
        OutcomeEffect::Changes(c) => crate::syntax::print_conjunction(c),
    };
    for o in oa {
        let key = outcome_key(o, na);
        let pa = o.probability.node;
        match kb.get(&key) {
            Some(&pb) if (pa.quantized() - pb).abs() > tol.probability => {
                d.push(
                    Change::Changed,
                    scope,
                    format!("outcome {}: {} -> {}", label(o), pa, Real(pb)),
                );
            }
            Some(_) => {}
            None => d.push(
                Change::Removed,
                scope,
                format!("outcome ({} {})", pa, label(o)),
            ),
        }
    }
    for o in ob {
        if !ka.contains_key(&outcome_key(o, nb)) {
            d.push(
                Change::Added,
                scope,
                format!("outcome ({} {})", o.probability.node, label(o)),
            );
        }
    }
}
