//! Ground atoms packed into one `u64` (predicate and up to three objects), so states are
//! sorted integer vectors and comparison is a single instruction.

use super::error::LogicError;
use super::symbols::{MAX_ARITY, ObjId, PredId, Symbols};

/// `(pred o1 o2 o3)`: bits 48..63 hold the predicate, then 16 bits per argument
/// (object id + 1; 0 marks an unused slot).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GroundAtom(pub u64);

impl GroundAtom {
    /// `args.len()` must not exceed [`MAX_ARITY`]; extra arguments are ignored.
    pub fn new(pred: PredId, args: &[ObjId]) -> Self {
        let mut bits = (pred.0 as u64) << 48;
        for (i, a) in args.iter().take(MAX_ARITY).enumerate() {
            bits |= ((a.0 as u64) + 1) << (32 - 16 * i);
        }
        GroundAtom(bits)
    }

    /// The predicate.
    pub fn pred(self) -> PredId {
        PredId((self.0 >> 48) as u16)
    }

    /// The `i`-th argument, if the atom has one.
    pub fn arg(self, i: usize) -> Option<ObjId> {
        if i >= MAX_ARITY {
            return None;
        }
        let raw = ((self.0 >> (32 - 16 * i)) & 0xFFFF) as u16;
        raw.checked_sub(1).map(ObjId)
    }

    /// The arguments, in order.
    pub fn args(self) -> impl Iterator<Item = ObjId> {
        (0..MAX_ARITY).map_while(move |i| self.arg(i))
    }

    /// How many arguments it has.
    pub fn arity(self) -> usize {
        self.args().count()
    }

    /// Whether `o` is one of its arguments.
    pub fn mentions(self, o: ObjId) -> bool {
        self.args().any(|a| a == o)
    }

    /// `(jointClosed o3)`.
    pub fn display(self, symbols: &Symbols) -> String {
        let mut s = format!("({}", symbols.predicate_name(self.pred()));
        for a in self.args() {
            s.push(' ');
            s.push_str(symbols.object_name(a));
        }
        s.push(')');
        s
    }
}

/// Reads `(pred o1 ...)` (a bare `pred` for a nullary atom is also accepted), checking
/// the predicate against the symbol table and interning the objects.
pub fn parse_ground_atom(text: &str, symbols: &mut Symbols) -> Result<GroundAtom, LogicError> {
    let bad = || LogicError::BadAtom {
        text: text.to_string(),
    };
    let trimmed = text.trim();
    let inner = match trimmed.strip_prefix('(') {
        Some(rest) => rest.strip_suffix(')').ok_or_else(bad)?,
        None => trimmed,
    };
    if inner.contains(['(', ')', '?']) {
        return Err(bad());
    }
    let mut words = inner.split_whitespace();
    let name = words.next().ok_or_else(bad)?;
    let pred = symbols
        .predicate(name)
        .ok_or_else(|| LogicError::UnknownPredicate {
            name: name.to_string(),
        })?;
    let mut args = Vec::with_capacity(MAX_ARITY);
    for w in words {
        args.push(symbols.intern_object(w)?);
    }
    let expected = symbols.arity(pred);
    if args.len() != expected {
        return Err(LogicError::Arity {
            name: name.to_string(),
            expected,
            found: args.len(),
        });
    }
    Ok(GroundAtom::new(pred, &args))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packs_and_unpacks() {
        let a = GroundAtom::new(PredId(7), &[ObjId(0), ObjId(41)]);
        assert_eq!(a.pred(), PredId(7));
        assert_eq!(a.arg(0), Some(ObjId(0)));
        assert_eq!(a.arg(1), Some(ObjId(41)));
        assert_eq!(a.arg(2), None);
        assert_eq!(a.arity(), 2);
    }

    #[test]
    fn parses_text_atoms() {
        let mut s = Symbols::new();
        s.add_predicate("jointClosed", 1).unwrap();
        s.add_predicate("on", 2).unwrap();
        let a = parse_ground_atom(" (jointClosed o3) ", &mut s).unwrap();
        assert_eq!(a.display(&s), "(jointClosed o3)");
        let b = parse_ground_atom("(on o1 o3)", &mut s).unwrap();
        assert_eq!(b.arg(1), a.arg(0));
        assert!(matches!(
            parse_ground_atom("(on o1)", &mut s),
            Err(LogicError::Arity { .. })
        ));
        assert!(matches!(
            parse_ground_atom("(foo o1)", &mut s),
            Err(LogicError::UnknownPredicate { .. })
        ));
        assert!(matches!(
            parse_ground_atom("(on (o1)", &mut s),
            Err(LogicError::BadAtom { .. })
        ));
        assert!(matches!(
            parse_ground_atom("()", &mut s),
            Err(LogicError::BadAtom { .. })
        ));
    }
}
