//! Lifted literals: a possibly negated atom over rule variables (and, in hand-written
//! rules, constants), packed into one `u64` so rule contexts are sorted integer vectors.

use super::atom::GroundAtom;
use super::state::State;
use super::symbols::{MAX_ARITY, ObjId, PredId};

/// A literal's argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Arg {
    /// The rule's `i`-th variable in binding order.
    Var(u8),
    /// A constant object.
    Obj(ObjId),
}

const VAR_FLAG: u64 = 0x8000;
const NEG_BIT: u64 = 1 << 48;

/// Bits 49..63 predicate, bit 48 negation, then 16 bits per argument
/// (0 unused, `0x8000 | v` variable `v`, `o + 1` object `o`). Sorting orders literals by
/// predicate, then sign (positive first), then arguments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Lit(pub u64);

impl Lit {
    /// The literal `pred(args)`, negated unless `positive`; arguments past [`MAX_ARITY`]
    /// are ignored.
    pub fn new(positive: bool, pred: PredId, args: &[Arg]) -> Self {
        let mut bits = (pred.0 as u64) << 49;
        if !positive {
            bits |= NEG_BIT;
        }
        for (i, a) in args.iter().take(MAX_ARITY).enumerate() {
            let code = match *a {
                Arg::Var(v) => VAR_FLAG | v as u64,
                Arg::Obj(o) => o.0 as u64 + 1,
            };
            bits |= code << (32 - 16 * i);
        }
        Lit(bits)
    }

    /// A positive literal over variables only.
    pub fn vars(pred: PredId, vars: &[u8]) -> Self {
        let args: Vec<Arg> = vars.iter().map(|&v| Arg::Var(v)).collect();
        Lit::new(true, pred, &args)
    }

    /// The predicate.
    pub fn pred(self) -> PredId {
        PredId((self.0 >> 49) as u16)
    }

    /// False for a negated literal.
    pub fn positive(self) -> bool {
        self.0 & NEG_BIT == 0
    }

    /// The same atom with the other sign.
    pub fn negated(self) -> Lit {
        Lit(self.0 ^ NEG_BIT)
    }

    /// The same literal, positive: the atom it asserts or denies.
    pub fn atom(self) -> Lit {
        Lit(self.0 & !NEG_BIT)
    }

    /// The `i`-th argument, if the literal has one.
    pub fn arg(self, i: usize) -> Option<Arg> {
        if i >= MAX_ARITY {
            return None;
        }
        let code = (self.0 >> (32 - 16 * i)) & 0xFFFF;
        if code == 0 {
            None
        } else if code & VAR_FLAG != 0 {
            Some(Arg::Var((code & 0xFF) as u8))
        } else {
            Some(Arg::Obj(ObjId((code - 1) as u16)))
        }
    }

    /// The arguments, in order.
    pub fn args(self) -> impl Iterator<Item = Arg> {
        (0..MAX_ARITY).map_while(move |i| self.arg(i))
    }

    /// Whether variable `v` is one of its arguments.
    pub fn mentions_var(self, v: u8) -> bool {
        self.args().any(|a| a == Arg::Var(v))
    }

    /// The largest variable index used, if any.
    pub fn max_var(self) -> Option<u8> {
        self.args()
            .filter_map(|a| match a {
                Arg::Var(v) => Some(v),
                Arg::Obj(_) => None,
            })
            .max()
    }

    /// The literal with every variable renamed by `f` (`None` keeps it).
    pub fn map_vars(self, f: impl Fn(u8) -> u8) -> Lit {
        let args: Vec<Arg> = self
            .args()
            .map(|a| match a {
                Arg::Var(v) => Arg::Var(f(v)),
                other => other,
            })
            .collect();
        Lit::new(self.positive(), self.pred(), &args)
    }

    /// The ground atom under `sub`; `None` when a variable is unbound.
    #[inline]
    pub fn ground(self, sub: &[ObjId]) -> Option<GroundAtom> {
        let mut objs = [ObjId(0); MAX_ARITY];
        let mut n = 0;
        for a in self.args() {
            objs[n] = match a {
                Arg::Var(v) => *sub.get(v as usize)?,
                Arg::Obj(o) => o,
            };
            n += 1;
        }
        Some(GroundAtom::new(self.pred(), &objs[..n]))
    }

    /// Whether the literal holds in `state` (closed world) under `sub`; a literal with
    /// an unbound variable does not hold.
    #[inline]
    pub fn holds(self, state: &State, sub: &[ObjId]) -> bool {
        match self.ground(sub) {
            Some(atom) => state.holds(atom) == self.positive(),
            None => false,
        }
    }

    /// The literal that states `atom` (with its sign) in terms of `sub`'s variables;
    /// `None` when the atom mentions an object `sub` does not bind.
    pub fn lift(atom: GroundAtom, positive: bool, sub: &[ObjId]) -> Option<Lit> {
        let mut args = [Arg::Var(0); MAX_ARITY];
        let mut n = 0;
        for o in atom.args() {
            let v = sub.iter().position(|&b| b == o)?;
            args[n] = Arg::Var(v as u8);
            n += 1;
        }
        Some(Lit::new(positive, atom.pred(), &args[..n]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packs_sign_and_arguments() {
        let l = Lit::new(false, PredId(3), &[Arg::Var(1), Arg::Obj(ObjId(5))]);
        assert!(!l.positive());
        assert_eq!(l.pred(), PredId(3));
        assert_eq!(l.arg(0), Some(Arg::Var(1)));
        assert_eq!(l.arg(1), Some(Arg::Obj(ObjId(5))));
        assert_eq!(l.arg(2), None);
        assert!(l.negated().positive());
        assert_eq!(l.negated().negated(), l);
        assert!(Lit::vars(PredId(3), &[0]) < Lit::vars(PredId(3), &[0]).negated());
    }

    #[test]
    fn grounds_and_lifts() {
        let sub = [ObjId(4), ObjId(9)];
        let l = Lit::vars(PredId(2), &[1, 0]);
        let a = l.ground(&sub).unwrap();
        assert_eq!(a, GroundAtom::new(PredId(2), &[ObjId(9), ObjId(4)]));
        assert_eq!(Lit::lift(a, true, &sub), Some(l));
        assert_eq!(Lit::lift(a, true, &sub[..1]), None);
        let s = State::new(vec![a]);
        assert!(l.holds(&s, &sub));
        assert!(!l.negated().holds(&s, &sub));
        assert!(!Lit::vars(PredId(2), &[0, 2]).holds(&s, &sub));
    }
}
