//! Matching: binding a rule's variables in an example (action arguments, then each
//! deictic reference to the one object its restriction picks out), testing conjunctions,
//! and testing whether an outcome explains the successor state.
//!
//! Two semantics of deictic references ([`Binding`]):
//!
//! - **ordered-unique** (capel's, [`bind`]): references are bound in order, each to the one
//!   object not yet bound (distinct from the action arguments and earlier references) that
//!   satisfies its own restriction; the context is tested afterwards and does not help
//!   to pick an object. A reference means "the object that ...", whatever the rest of the
//!   rule says, and every reference names a different object.
//! - **joint-unique** (libPRADA's, Lang's `calcSubstitutions_context`, [`bind_joint`]):
//!   the restrictions and the context form one conjunction; the rule applies when
//!   exactly one assignment of the deictic variables to objects other than the action
//!   arguments satisfies it. Two deictic variables may name the same object, and a
//!   context literal can make a reference unique that its restriction alone does not.
//!
//! capel learns, plans and prints with ordered-unique semantics: a reference is then
//! checkable on its own (the planner grounds it once per state, the learner keeps one
//! binding table per list of references), and a rule's meaning does not change when a
//! context literal is dropped. Joint-unique binding is there to score libPRADA's rules
//! as libPRADA reads them (`capel score --binding joint`).

use super::example::Example;
use super::literal::Lit;
use super::state::State;
use super::symbols::ObjId;
use crate::syntax::ast::Semantics;

/// How deictic references are bound (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Binding {
    /// Each reference in order, unique under its own restriction (capel's).
    #[default]
    Ordered,
    /// The one assignment of all deictic variables under which restrictions and context
    /// hold (libPRADA's).
    Joint,
}

impl Binding {
    /// The binding `--binding` names (`ordered`, `joint`).
    pub fn parse(s: &str) -> Option<Binding> {
        match s {
            "ordered" => Some(Binding::Ordered),
            "joint" => Some(Binding::Joint),
            _ => None,
        }
    }

    /// The name `--binding` takes.
    pub fn name(self) -> &'static str {
        match self {
            Binding::Ordered => "ordered",
            Binding::Joint => "joint",
        }
    }
}

/// Whether every literal holds in `state` under `sub`.
#[inline]
pub fn holds_all(lits: &[Lit], state: &State, sub: &[ObjId]) -> bool {
    lits.iter().all(|l| l.holds(state, sub))
}

/// The unique object, among `ex`'s objects not yet bound in `sub`, for which
/// `restriction` holds in the before-state with the new variable (index `sub.len()`)
/// bound to it. `None` when no object or several qualify. A positive literal on the new
/// variable names its candidates among the true atoms of its predicate; otherwise every
/// object is a candidate.
pub fn resolve_reference(restriction: &[Lit], ex: &Example, sub: &mut Vec<ObjId>) -> Option<ObjId> {
    let var = sub.len() as u8;
    // A positive literal on the new variable names its candidates among the true atoms
    // of its predicate; otherwise every object is a candidate.
    let anchor = restriction
        .iter()
        .find(|l| l.positive() && l.mentions_var(var));
    let mut found = None;
    // Whether object `o` is one more object the restriction holds for: `None` when it
    // is the second, which makes the reference ambiguous.
    let mut consider = |o: ObjId, sub: &mut Vec<ObjId>| -> Option<()> {
        if found == Some(o) || sub.contains(&o) {
            return Some(());
        }
        sub.push(o);
        let ok = holds_all(restriction, &ex.before, sub);
        sub.pop();
        if ok {
            if found.is_some() {
                return None;
            }
            found = Some(o);
        }
        Some(())
    };
    match anchor {
        // Its candidates are the objects the true atoms of its predicate give it (an
        // object may come from several atoms).
        Some(&l) => {
            for atom in ex.before.atoms_of(l.pred()) {
                if let Some(o) = anchor_object(l, atom, var, sub) {
                    consider(o, sub)?;
                }
            }
        }
        None => {
            for &o in &ex.objects {
                consider(o, sub)?;
            }
        }
    }
    found
}

/// The object `atom` gives the new variable `var` if it agrees with `l` on the bound
/// arguments.
fn anchor_object(l: Lit, atom: &super::atom::GroundAtom, var: u8, sub: &[ObjId]) -> Option<ObjId> {
    let mut obj = None;
    for (i, a) in l.args().enumerate() {
        let o = atom.arg(i)?;
        match a {
            super::literal::Arg::Var(v) if v == var => obj = Some(o),
            super::literal::Arg::Var(v) => {
                if sub.get(v as usize) != Some(&o) {
                    return None;
                }
            }
            super::literal::Arg::Obj(c) => {
                if c != o {
                    return None;
                }
            }
        }
    }
    obj
}

/// Binds a rule's variables in `ex`: the action arguments (the rule's action symbol must
/// match), then every deictic reference in order. Returns `false` when a reference does
/// not pick out exactly one object; `sub` then holds a partial binding.
pub fn bind(refs: &[Vec<Lit>], ex: &Example, sub: &mut Vec<ObjId>) -> bool {
    sub.clear();
    sub.extend_from_slice(&ex.args);
    for r in refs {
        match resolve_reference(r, ex, sub) {
            Some(o) => sub.push(o),
            None => return false,
        }
    }
    true
}

/// Joint-unique binding: `sub` gets the action arguments and then the only assignment of
/// the `refs.len()` deictic variables to objects other than the action arguments (two
/// variables may share an object) under which every restriction and `context` hold in
/// the before-state. `false` when there is none or more than one.
pub fn bind_joint(refs: &[Vec<Lit>], context: &[Lit], ex: &Example, sub: &mut Vec<ObjId>) -> bool {
    sub.clear();
    sub.extend_from_slice(&ex.args);
    let arity = ex.args.len();
    // Literals by the last variable they need: each is tested as soon as it can be.
    let mut by_level: Vec<Vec<Lit>> = vec![Vec::new(); refs.len() + 1];
    for &l in refs.iter().flatten().chain(context) {
        let level = l
            .max_var()
            .map_or(0, |v| (v as usize + 1).saturating_sub(arity));
        match by_level.get_mut(level) {
            Some(ls) => ls.push(l),
            // A variable beyond the references is never bound.
            None => return false,
        }
    }
    if !holds_all(&by_level[0], &ex.before, sub) {
        return false;
    }
    let candidates: Vec<ObjId> = ex
        .objects
        .iter()
        .copied()
        .filter(|o| !ex.args.contains(o))
        .collect();
    let mut found: Option<Vec<ObjId>> = None;
    let mut count = 0;
    joint_search(&by_level, 1, &candidates, ex, sub, &mut found, &mut count);
    match (count, found) {
        (1, Some(f)) => {
            *sub = f;
            true
        }
        _ => false,
    }
}

fn joint_search(
    by_level: &[Vec<Lit>],
    level: usize,
    candidates: &[ObjId],
    ex: &Example,
    sub: &mut Vec<ObjId>,
    found: &mut Option<Vec<ObjId>>,
    count: &mut usize,
) {
    if level == by_level.len() {
        *count += 1;
        if *count == 1 {
            *found = Some(sub.clone());
        }
        return;
    }
    for &o in candidates {
        sub.push(o);
        if holds_all(&by_level[level], &ex.before, sub) {
            joint_search(by_level, level + 1, candidates, ex, sub, found, count);
        }
        sub.pop();
        if *count > 1 {
            return;
        }
    }
}

/// The two tests each [`Semantics`] defines (the enum itself is the syntax's, so that a
/// model file can name it).
impl Semantics {
    /// Whether the outcome `changes` turns `ex.before` into `ex.after` under `sub`.
    pub fn explains(self, changes: &[Lit], ex: &Example, sub: &[ObjId]) -> bool {
        match self {
            Semantics::Pasula => outcome_explains(changes, ex, sub),
            Semantics::Changes => outcome_makes_change(changes, ex, sub),
        }
    }

    /// Whether the outcome `changes` is an option in `before` under `sub`.
    pub fn applicable(self, changes: &[Lit], before: &State, sub: &[ObjId]) -> bool {
        match self {
            Semantics::Pasula => true,
            Semantics::Changes => changes.iter().all(|&l| {
                l.ground(sub)
                    .is_some_and(|a| before.holds(a) != l.positive())
            }),
        }
    }
}

/// Change semantics' test: every literal of `changes` was false in `ex.before` and holds
/// in `ex.after`, and no other atom changed.
pub fn outcome_makes_change(changes: &[Lit], ex: &Example, sub: &[ObjId]) -> bool {
    if changes.len() != ex.added.len() + ex.removed.len() {
        return false;
    }
    changes.iter().all(|&l| {
        l.ground(sub).is_some_and(|atom| {
            let after = ex.after.holds(atom);
            after == l.positive() && after != ex.before.holds(atom)
        })
    })
}

/// Whether the outcome whose changes are `changes` turns `ex.before` into `ex.after`
/// under `sub` (Pasula semantics): every change holds afterwards and every atom that
/// changed is one of them.
pub fn outcome_explains(changes: &[Lit], ex: &Example, sub: &[ObjId]) -> bool {
    let mut explained = 0;
    for &l in changes {
        let Some(atom) = l.ground(sub) else {
            return false;
        };
        let after = ex.after.holds(atom);
        if after != l.positive() {
            return false;
        }
        if after != ex.before.holds(atom) {
            explained += 1;
        }
    }
    // Literals in one outcome name distinct atoms, so counting suffices.
    explained == ex.added.len() + ex.removed.len()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::{ActionId, GroundAtom, ObjId, PredId, State};

    const PLANE: PredId = PredId(0);
    const BLOCKED: PredId = PredId(1);
    const BLOCKING: PredId = PredId(9);

    fn ex(atoms: &[(PredId, u16)], after: &[(PredId, u16)]) -> Example {
        let s = |a: &[(PredId, u16)]| {
            State::new(
                a.iter()
                    .map(|&(p, o)| GroundAtom::new(p, &[ObjId(o)]))
                    .collect(),
            )
        };
        Example::new(ActionId(0), vec![ObjId(0)], s(atoms), s(after))
    }

    #[test]
    fn a_reference_must_pick_out_exactly_one_object() {
        let restriction = [Lit::vars(PLANE, &[1]), Lit::vars(BLOCKED, &[1])];
        let one = ex(&[(PLANE, 1), (BLOCKED, 1), (PLANE, 2)], &[]);
        let mut sub = Vec::new();
        assert!(bind(&[restriction.to_vec()], &one, &mut sub));
        assert_eq!(sub, vec![ObjId(0), ObjId(1)]);
        let two = ex(&[(PLANE, 1), (BLOCKED, 1), (PLANE, 2), (BLOCKED, 2)], &[]);
        assert!(!bind(&[restriction.to_vec()], &two, &mut sub));
        let none = ex(&[(PLANE, 1), (PLANE, 2)], &[]);
        assert!(!bind(&[restriction.to_vec()], &none, &mut sub));
    }

    #[test]
    fn a_reference_skips_objects_already_bound() {
        // Object 0 (the action argument) is a blocked plane too, but it is bound.
        let e = ex(&[(PLANE, 0), (BLOCKED, 0), (PLANE, 1), (BLOCKED, 1)], &[]);
        let mut sub = Vec::new();
        assert!(bind(
            &[vec![Lit::vars(PLANE, &[1]), Lit::vars(BLOCKED, &[1])]],
            &e,
            &mut sub
        ));
        assert_eq!(sub[1], ObjId(1));
    }

    #[test]
    fn a_binary_anchor_finds_the_same_object_as_a_scan() {
        const ON: PredId = PredId(2);
        let on = |a: u16, b: u16| GroundAtom::new(ON, &[ObjId(a), ObjId(b)]);
        let before = State::new(vec![
            on(1, 0),
            on(2, 0),
            on(3, 1),
            GroundAtom::new(BLOCKED, &[ObjId(2)]),
        ]);
        let e = Example::new(ActionId(0), vec![ObjId(0)], before.clone(), before);
        let on_x = Lit::new(
            true,
            ON,
            &[
                super::super::literal::Arg::Var(1),
                super::super::literal::Arg::Var(0),
            ],
        );
        let mut sub = vec![ObjId(0)];
        assert_eq!(
            resolve_reference(&[on_x], &e, &mut sub),
            None,
            "two objects are on x"
        );
        let restriction = [on_x, Lit::vars(BLOCKED, &[1])];
        assert_eq!(
            resolve_reference(&restriction, &e, &mut sub),
            Some(ObjId(2))
        );
        // The same restriction without a positive anchor scans every object.
        let negated = [
            on_x.negated(),
            Lit::vars(BLOCKED, &[1]).negated(),
            Lit::vars(PLANE, &[1]).negated(),
        ];
        assert_eq!(resolve_reference(&negated, &e, &mut sub), Some(ObjId(3)));
        assert_eq!(sub, vec![ObjId(0)]);
    }

    #[test]
    fn ordered_and_joint_binding_differ() {
        const BALL: PredId = PredId(2);
        // x = o0 is the action argument; o1 is a blocked plane, o2 a plane, o3 a ball.
        let e = ex(&[(PLANE, 1), (BLOCKED, 1), (PLANE, 2), (BALL, 3)], &[]);
        let mut sub = Vec::new();
        // `(?y (plane ?y))` with context `(blocked ?y)`: ordered-unique needs the
        // restriction alone to pick one plane (two qualify); joint-unique takes the one
        // assignment under which restriction and context hold.
        let refs = [vec![Lit::vars(PLANE, &[1])]];
        let context = [Lit::vars(BLOCKED, &[1])];
        assert!(!bind(&refs, &e, &mut sub));
        assert!(bind_joint(&refs, &context, &e, &mut sub));
        assert_eq!(sub, vec![ObjId(0), ObjId(1)]);
        // Two references to a ball: ordered-unique names two different objects (there
        // is one ball, so the second fails); joint-unique lets both name the same ball.
        let balls = [vec![Lit::vars(BALL, &[1])], vec![Lit::vars(BALL, &[2])]];
        assert!(!bind(&balls, &e, &mut sub));
        assert!(bind_joint(&balls, &[], &e, &mut sub));
        assert_eq!(sub, vec![ObjId(0), ObjId(3), ObjId(3)]);
        // Where each restriction is unique on its own, both agree.
        let one = [vec![Lit::vars(PLANE, &[1]), Lit::vars(BLOCKED, &[1])]];
        assert!(bind(&one, &e, &mut sub));
        let ordered = sub.clone();
        assert!(bind_joint(&one, &[], &e, &mut sub));
        assert_eq!(sub, ordered);
    }

    #[test]
    fn an_outcome_explains_exactly_the_change() {
        let e = ex(&[(PLANE, 0), (BLOCKED, 0)], &[(PLANE, 0)]);
        let sub = [ObjId(0)];
        let unblock = [Lit::vars(BLOCKED, &[0]).negated()];
        assert!(outcome_explains(&unblock, &e, &sub));
        assert!(
            !outcome_explains(&[], &e, &sub),
            "no-change misses the change"
        );
        // A change that already held is explained by an outcome that asserts it.
        let e2 = ex(&[(PLANE, 0)], &[(PLANE, 0)]);
        assert!(outcome_explains(&unblock, &e2, &sub));
        assert!(outcome_explains(&[], &e2, &sub));
        assert!(!outcome_explains(&[Lit::vars(BLOCKED, &[0])], &e2, &sub));
    }

    #[test]
    fn a_push_on_a_free_box_does_not_count_for_unblocking_under_change_semantics() {
        // o0 is the box, o1 the door. "The box stops blocking the door":
        let unblock = [
            Lit::vars(BLOCKED, &[1]).negated(),
            Lit::vars(BLOCKING, &[0]).negated(),
        ];
        let sub = [ObjId(0), ObjId(1)];
        // A blocked push that freed the box counts under both semantics.
        let freed = ex(&[(BLOCKING, 0), (BLOCKED, 1)], &[]);
        for sem in Semantics::ALL {
            assert!(sem.explains(&unblock, &freed, &sub), "{sem}");
            assert!(sem.applicable(&unblock, &freed.before, &sub), "{sem}");
            assert!(!sem.explains(&[], &freed, &sub), "{sem}");
        }
        // A push on a free box changes nothing: Pasula semantics counts it as a success
        // of the unblocking outcome (both literals already hold), change semantics does
        // not, and there the outcome is not even an option.
        let free = ex(&[(PLANE, 1)], &[(PLANE, 1)]);
        assert!(Semantics::Pasula.explains(&unblock, &free, &sub));
        assert!(Semantics::Pasula.applicable(&unblock, &free.before, &sub));
        assert!(!Semantics::Changes.explains(&unblock, &free, &sub));
        assert!(!Semantics::Changes.applicable(&unblock, &free.before, &sub));
        // The empty outcome explains exactly the experiences where nothing changed.
        assert!(Semantics::Changes.explains(&[], &free, &sub));
        assert!(Semantics::Changes.applicable(&[], &free.before, &sub));
        // Half a change: the box stops blocking, the door stays marked blocked.
        let half = ex(&[(BLOCKING, 0), (BLOCKED, 1)], &[(BLOCKED, 1)]);
        for sem in Semantics::ALL {
            assert!(!sem.explains(&unblock, &half, &sub), "{sem}");
        }
        assert!(Semantics::Changes.explains(&unblock[1..], &half, &sub));
        assert_eq!(Semantics::from_name("changes"), Some(Semantics::Changes));
        assert_eq!(Semantics::from_name("pasula"), Some(Semantics::Pasula));
        assert_eq!(Semantics::from_name("strips"), None);
    }
}
