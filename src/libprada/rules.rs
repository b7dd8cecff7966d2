//! libPRADA rule files to and from capel models (see the module docs of
//! [`crate::libprada`] for the binding semantics each direction keeps).

use std::fmt::Write as _;

use super::blocks::{Block, number, parse_blocks, write_block};
use super::error::LibpradaError;
use super::text::{PLit, var_char};
use crate::rules::var_name;
use crate::syntax::ast::{
    Atom, Comments, Conjunction, DefaultRuleDecl, DeicticRef, Domain, LearnedAction, Literal,
    Model, ModelHeader, OutcomeDecl, OutcomeEffect, RuleDecl, Term,
};
use crate::syntax::{Loc, Real, Spanned, canonical_model, parse_model, print_model};

fn lit_ast(l: &PLit, vars: &[String], line: usize) -> Result<Literal, LibpradaError> {
    let args = l
        .args
        .iter()
        .map(|a| {
            vars.iter()
                .position(|v| v == a)
                .map(|i| Term::var(&var_name(i)))
                .ok_or_else(|| {
                    LibpradaError::unsupported(
                        format!("line {line}: `{}` names the object `{a}`", l.write()),
                        "capel rules name no objects: use variables",
                    )
                })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let atom = Atom::new(&l.pred, args);
    Ok(if l.positive {
        Literal::pos(atom)
    } else {
        Literal::neg(atom)
    })
}

fn is_var(a: &str) -> bool {
    a.len() == 1 && a.chars().all(|c| c.is_ascii_uppercase())
}

/// Outcomes as capel writes them: libPRADA's probabilities kept as they are (they sum
/// to 1 only within libPRADA's printed precision, which `:strategy libprada` allows),
/// outcomes with the same changes merged (their probabilities add, as in the
/// likelihood). Returns the outcomes and a note when something was changed.
fn outcomes_ast(outs: &[(f64, Vec<Literal>)], noise: f64) -> (Vec<OutcomeDecl>, Option<String>) {
    let mut merged: Vec<(f64, Vec<Literal>)> = Vec::new();
    let mut note = None;
    for (p, lits) in outs {
        let mut key = lits.clone();
        key.sort();
        match merged.iter_mut().find(|(_, l)| *l == key) {
            Some(m) => {
                m.0 += p;
                note = Some("outcomes with the same changes merged".to_string());
            }
            None => merged.push((*p, key)),
        }
    }
    for p in merged.iter().map(|(p, _)| *p).chain([noise]) {
        if Real(p).quantized() != p {
            note = Some(format!(
                "probability {} rounds to {} in capel's 4 decimals",
                number(p),
                Real(p)
            ));
        }
    }
    let mut out: Vec<OutcomeDecl> = merged
        .into_iter()
        .map(|(p, l)| OutcomeDecl::new(p, OutcomeEffect::Changes(Conjunction::new(l))))
        .collect();
    out.push(OutcomeDecl::new(noise, OutcomeEffect::Noise));
    (out, note)
}

fn default_ast(b: &Block) -> DefaultRuleDecl {
    let no_change: f64 = b.outcomes.iter().map(|(p, _)| p).sum();
    let (outcomes, _) = outcomes_ast(&[(no_change, Vec::new())], b.noise);
    DefaultRuleDecl {
        outcomes,
        loc: Loc::default(),
    }
}

/// Reads a libPRADA rule file as a capel model over `domain`: one model action per
/// libPRADA action symbol, in the order of first appearance (or the actions and header
/// of the `# capel:` comments a file written by [`model_to_prada`] carries), every
/// action with libPRADA's default rule. Returns the model and notes on what the
/// conversion changed or cannot keep.
pub fn prada_to_model(
    text: &str,
    domain: &Domain,
    name: &str,
) -> Result<(Model, Vec<String>), LibpradaError> {
    let (blocks, skeleton) = parse_blocks(text)?;
    let mut notes = Vec::new();
    let mut model = model_skeleton(&skeleton, domain, name)?;
    let default = blocks.iter().find(|b| b.action.is_none()).map(default_ast);
    for (bi, b) in blocks.iter().enumerate() {
        let Some(action) = &b.action else { continue };
        let label = format!("rule {bi} (line {}, `{}`)", b.line, action.write());
        let rule = rule_ast(b, action, &label, &mut notes)?;
        match model
            .actions
            .iter_mut()
            .find(|a| a.name.node == action.pred)
        {
            Some(a) => a.rules.push(rule),
            None => model.actions.push(LearnedAction {
                name: Spanned::unspanned(action.pred.clone()),
                template: None,
                direction: None,
                experiences: None,
                rules: vec![rule],
                default: default.clone(),
                comments: Comments::default(),
                loc: Loc::default(),
            }),
        }
    }
    if skeleton.is_empty() {
        for a in &mut model.actions {
            if a.default.is_none() {
                a.default = default.clone();
            }
        }
    }
    Ok((canonical_model(&model), notes))
}

/// The model the rules go into: the one of the `# capel:` comments, or else an empty
/// model `name` over `domain` (strategy `libprada`).
fn model_skeleton(
    skeleton: &[String],
    domain: &Domain,
    name: &str,
) -> Result<Model, LibpradaError> {
    if skeleton.is_empty() {
        return Ok(Model {
            name: Spanned::unspanned(name.to_string()),
            header: ModelHeader {
                domain: domain.name.clone(),
                strategy: Some(Spanned::unspanned("libprada".to_string())),
                ..ModelHeader::default()
            },
            actions: Vec::new(),
            comments: Comments::default(),
            loc: Loc::default(),
        });
    }
    parse_model(&skeleton.join("\n"), "libPRADA `# capel:` comments").map_err(|e| {
        LibpradaError::unsupported(
            format!("the `# capel:` comments do not hold a model: {e}"),
            "remove the `# capel:` lines to read the file as plain libPRADA rules",
        )
    })
}

/// The capel rule of block `b` (its action `action`, `label` naming it in errors and
/// notes).
fn rule_ast(
    b: &Block,
    action: &PLit,
    label: &str,
    notes: &mut Vec<String>,
) -> Result<RuleDecl, LibpradaError> {
    let vars = rule_vars(b, action, label)?;
    let arity = action.args.len();
    let (refs, used) = deictic_refs(b, &vars, arity, label, notes);
    let mut deictic_ast = Vec::new();
    for (j, r) in refs.iter().enumerate() {
        let lits = r
            .iter()
            .map(|l| lit_ast(l, &vars, b.line))
            .collect::<Result<Vec<_>, _>>()?;
        deictic_ast.push(DeicticRef {
            var: Spanned::unspanned(var_name(arity + j)),
            restriction: Conjunction::new(lits),
            loc: Loc::default(),
        });
    }
    let context = b
        .context
        .iter()
        .zip(&used)
        .filter(|(_, u)| !**u)
        .map(|(l, _)| lit_ast(l, &vars, b.line))
        .collect::<Result<Vec<_>, _>>()?;
    let outs = b
        .outcomes
        .iter()
        .map(|(p, ls)| {
            ls.iter()
                .map(|l| lit_ast(l, &vars, b.line))
                .collect::<Result<Vec<_>, _>>()
                .map(|ls| (*p, ls))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (mut outcomes, note) = outcomes_ast(&outs, b.noise);
    if b.no_noise && b.noise == 0.0 {
        outcomes.retain(|o| !o.is_noise());
    }
    if let Some(n) = note {
        notes.push(format!("{label}: {n}"));
    }
    Ok(RuleDecl {
        name: None,
        action: Atom::new(
            &action.pred,
            (0..arity).map(|i| Term::var(&var_name(i))).collect(),
        ),
        deictic: deictic_ast,
        context: Conjunction::new(context),
        outcomes,
        comments: Comments::default(),
        loc: Loc::default(),
    })
}

/// The variables of block `b`'s rule: the action's arguments (distinct variables), then
/// the context's other variables in order of appearance.
fn rule_vars(b: &Block, action: &PLit, label: &str) -> Result<Vec<String>, LibpradaError> {
    if let Some(v) = action.args.iter().find(|a| !is_var(a)) {
        return Err(LibpradaError::unsupported(
            format!("{label}: the action argument `{v}` is not a variable"),
            "capel rules name no objects",
        ));
    }
    let mut vars: Vec<String> = Vec::new();
    for a in &action.args {
        if vars.contains(a) {
            return Err(LibpradaError::unsupported(
                format!("{label}: action argument `{a}` appears twice"),
                "give every action argument its own variable",
            ));
        }
        vars.push(a.clone());
    }
    for l in &b.context {
        for a in &l.args {
            if is_var(a) && !vars.contains(a) {
                vars.push(a.clone());
            }
        }
    }
    Ok(vars)
}

/// The restriction of each deictic variable of block `b` (`vars` after the `arity`
/// action arguments): the comment's split when it fits, else the literals that mention
/// it and bound variables only (with a note when there are several). Returns the
/// restrictions and which context literals they took.
fn deictic_refs<'b>(
    b: &'b Block,
    vars: &[String],
    arity: usize,
    label: &str,
    notes: &mut Vec<String>,
) -> (Vec<Vec<&'b PLit>>, Vec<bool>) {
    let deictic = vars.len() - arity;
    let mut refs: Vec<Vec<&PLit>> = Vec::new();
    let mut used = vec![false; b.context.len()];
    let fits = |split: &[usize]| {
        split.len() == deictic && split.iter().sum::<usize>() <= b.context.len() && {
            let mut at = 0;
            split.iter().enumerate().all(|(j, &k)| {
                let ok = b.context[at..at + k].iter().all(|l| {
                    l.args.iter().all(|a| {
                        vars.iter()
                            .position(|v| v == a)
                            .is_some_and(|p| p <= arity + j)
                    })
                });
                at += k;
                ok
            })
        }
    };
    match &b.split {
        Some(split) if fits(split) => {
            let mut at = 0;
            for &k in split {
                refs.push(b.context[at..at + k].iter().collect());
                used[at..at + k].iter_mut().for_each(|u| *u = true);
                at += k;
            }
        }
        _ => {
            for j in 0..deictic {
                let v = &vars[arity + j];
                let bound = &vars[..=arity + j];
                let mut r = Vec::new();
                for (li, l) in b.context.iter().enumerate() {
                    if !used[li] && l.args.contains(v) && l.args.iter().all(|a| bound.contains(a)) {
                        used[li] = true;
                        r.push(l);
                    }
                }
                refs.push(r);
            }
            if deictic > 1 {
                notes.push(format!(
                    "{label}: {deictic} deictic variables; libPRADA binds them jointly (and may bind two to one object), capel one after another to distinct objects, each by the literals that mention it and earlier variables: the converted rule can cover other examples"
                ));
            }
        }
    }
    (refs, used)
}

fn prada_lit(l: &Literal, vars: &[&str]) -> Result<PLit, LibpradaError> {
    let args = l
        .atom
        .args
        .iter()
        .map(|t| match t {
            Term::Var(v) => vars
                .iter()
                .position(|x| *x == v.node)
                .and_then(var_char)
                .map(|c| c.to_string())
                .ok_or_else(|| {
                    LibpradaError::unsupported(
                        format!("variable `?{}` is not one of the rule's first 6", v.node),
                        "libPRADA names at most 6 variables (X Y Z V W U)",
                    )
                }),
            Term::Const(c) => Err(LibpradaError::unsupported(
                format!("the rule names the object `{}`", c.node),
                "capel rules name no objects",
            )),
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(PLit {
        positive: l.positive,
        pred: l.atom.predicate.node.clone(),
        args,
    })
}

/// Ascending numbers as runs: `1, 2, 4-7, 9`.
fn ranges(numbers: &[usize]) -> String {
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for &n in numbers {
        match runs.last_mut() {
            Some((_, end)) if *end + 1 == n => *end = n,
            _ => runs.push((n, n)),
        }
    }
    runs.iter()
        .map(|&(a, b)| match b - a {
            0 => a.to_string(),
            1 => format!("{a}, {b}"),
            _ => format!("{a}-{b}"),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Writes a capel model as a libPRADA rule file: the default rule first (libPRADA has
/// one for all actions: the first action's), then every rule with its deictic
/// restrictions and context joined, and the model without its rules in `# capel:`
/// comments. Returns the text and notes on rules whose meaning differs under libPRADA.
pub fn model_to_prada(model: &Model) -> Result<(String, Vec<String>), LibpradaError> {
    let model = canonical_model(model);
    let mut notes = Vec::new();
    if model.header.semantics() == crate::logic::Semantics::Changes {
        notes.push(
            "the model has change semantics (`:coverage changes`); libPRADA scores and plans every rule file with Pasula semantics (an outcome also explains a state where its literals already held, and no outcome's probability is renormalised), so its probabilities mean something else there; capel reads the `# capel:` header back as change semantics"
                .to_string(),
        );
    }
    let mut skeleton = model.clone();
    for a in &mut skeleton.actions {
        a.rules.clear();
    }
    let total = 1 + model.actions.iter().map(|a| a.rules.len()).sum::<usize>();
    let mut s = String::new();
    let _ = writeln!(s, "#rules = {total}");
    for line in print_model(&skeleton).lines() {
        let _ = writeln!(s, "# capel: {line}");
    }
    let (nc, noise) = default_rule(&model, &mut notes);
    write_block(
        &mut s,
        0,
        total,
        "default()",
        &[],
        &[(nc, Vec::new())],
        noise,
    );
    let mut index = 1;
    // Rules whose deictic variables libPRADA binds differently, noted once together.
    let mut joint = Vec::new();
    for a in &model.actions {
        for r in &a.rules {
            if write_rule(&mut s, &a.name.node, r, index, total)? {
                joint.push(index);
            }
            index += 1;
        }
    }
    if !joint.is_empty() {
        let (what, they) = if joint.len() == 1 {
            ("rule", "it")
        } else {
            ("rules", "they")
        };
        notes.push(format!(
            "{what} {}: libPRADA binds deictic variables jointly by the whole context, capel each by its own restriction, so under libPRADA {they} can cover other examples",
            ranges(&joint)
        ));
    }
    Ok((s, notes))
}

/// libPRADA's one default rule, the first action's, as its no-change and noise
/// probabilities (a note when the actions' default rules differ).
fn default_rule(model: &Model, notes: &mut Vec<String>) -> (f64, f64) {
    let defaults: Vec<(f64, f64)> = model
        .actions
        .iter()
        .map(|a| {
            a.default.as_ref().map_or((1.0, 0.0), |d| {
                let noise: f64 = d
                    .outcomes
                    .iter()
                    .filter(|o| o.is_noise())
                    .map(|o| o.probability.node.get())
                    .sum();
                let nc: f64 = d
                    .outcomes
                    .iter()
                    .filter(|o| !o.is_noise())
                    .map(|o| o.probability.node.get())
                    .sum();
                (nc, noise)
            })
        })
        .collect();
    let (nc, noise) = defaults.first().copied().unwrap_or((1.0, 0.0));
    if defaults
        .iter()
        .any(|d| (d.0 - nc).abs() > 1e-9 || (d.1 - noise).abs() > 1e-9)
    {
        notes.push(format!(
            "the actions' default rules differ; libPRADA's one default rule is the first action's ({} no change, {} noise)",
            number(nc),
            number(noise)
        ));
    }
    (nc, noise)
}

/// Writes rule `r` of action `action` as block `index` of `total`, after a `# capel
/// rule:` comment with its restriction sizes and `no-noise` when it has no noise
/// outcome. Returns whether libPRADA binds its deictic variables differently (more than
/// one reference, or a context that mentions the one).
fn write_rule(
    s: &mut String,
    action: &str,
    r: &RuleDecl,
    index: usize,
    total: usize,
) -> Result<bool, LibpradaError> {
    let vars = r.bound_variables();
    let arity = r.action.args.len();
    if vars.len() > 6 {
        return Err(LibpradaError::unsupported(
            format!("a rule of `{action}` binds {} variables", vars.len()),
            "libPRADA names at most 6 variables (X Y Z V W U)",
        ));
    }
    let args: Vec<String> = (0..arity)
        .filter_map(var_char)
        .map(|c| c.to_string())
        .collect();
    let action = format!("{action}({})", args.join(" "));
    let mut context = Vec::new();
    let mut split = Vec::new();
    for d in &r.deictic {
        split.push(d.restriction.literals.len().to_string());
        for l in &d.restriction.literals {
            context.push(prada_lit(l, &vars)?);
        }
    }
    for l in &r.context.literals {
        context.push(prada_lit(l, &vars)?);
    }
    let deictic: Vec<&str> = vars[arity..].to_vec();
    let context_mentions = r.context.literals.iter().any(|l| {
        l.atom
            .args
            .iter()
            .any(|t| matches!(t, Term::Var(v) if deictic.contains(&v.node.as_str())))
    });
    let joint = r.deictic.len() > 1 || (r.deictic.len() == 1 && context_mentions);
    let mut outcomes = Vec::new();
    let mut noise = 0.0;
    let has_noise = r.outcomes.iter().any(OutcomeDecl::is_noise);
    for o in &r.outcomes {
        match &o.effect {
            OutcomeEffect::Noise => noise += o.probability.node.get(),
            OutcomeEffect::Changes(c) => outcomes.push((
                o.probability.node.get(),
                c.literals
                    .iter()
                    .map(|l| prada_lit(l, &vars))
                    .collect::<Result<Vec<_>, _>>()?,
            )),
        }
    }
    let mut marks = Vec::new();
    if !split.is_empty() {
        marks.push(format!("deictic {}", split.join(" ")));
    }
    if !has_noise {
        marks.push("no-noise".to_string());
    }
    if !marks.is_empty() {
        let _ = writeln!(s, "# capel rule: {}", marks.join(" "));
    }
    write_block(s, index, total, &action, &context, &outcomes, noise);
    Ok(joint)
}

#[cfg(test)]
mod tests {
    use super::ranges;

    #[test]
    fn numbers_print_as_runs() {
        assert_eq!(ranges(&[1, 2, 4, 5, 6, 7, 9]), "1, 2, 4-7, 9");
        assert_eq!(ranges(&[3]), "3");
        assert_eq!(ranges(&[]), "");
    }
}
