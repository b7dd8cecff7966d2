//! Terms, atoms, literals and conjunctions: the logic every file kind shares.

use crate::syntax::span::{Loc, Span, Spanned};

/// A name as written: predicate, object, type, action, file name.
pub type Ident = Spanned<String>;

/// An argument: a variable `?x` (stored without the `?`) or a constant such as `o3`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Term {
    /// A variable, `?x` (the name without `?`).
    Var(Ident),
    /// An object constant, `o3`.
    Const(Ident),
}

impl Term {
    /// The variable `?name`, without a span.
    pub fn var(name: &str) -> Self {
        Term::Var(Spanned::unspanned(name.to_string()))
    }

    /// The constant `name`, without a span.
    pub fn constant(name: &str) -> Self {
        Term::Const(Spanned::unspanned(name.to_string()))
    }

    /// The name, variable or constant.
    pub fn ident(&self) -> &Ident {
        match self {
            Term::Var(v) | Term::Const(v) => v,
        }
    }

    /// Whether it is a variable.
    pub fn is_var(&self) -> bool {
        matches!(self, Term::Var(_))
    }
}

/// `(pred t1 t2 ...)`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Atom {
    /// The predicate's name.
    pub predicate: Ident,
    /// The arguments, in order.
    pub args: Vec<Term>,
    /// Where the whole `( ... )` was written.
    pub loc: Loc,
}

impl Atom {
    /// The atom `(predicate args...)`, without spans.
    pub fn new(predicate: &str, args: Vec<Term>) -> Self {
        Atom {
            predicate: Spanned::unspanned(predicate.to_string()),
            args,
            loc: Loc::default(),
        }
    }
}

/// An atom or its negation `(not (pred ...))`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Literal {
    /// False for `(not ...)`.
    pub positive: bool,
    /// The atom asserted or denied.
    pub atom: Atom,
}

impl Literal {
    /// The atom, asserted.
    pub fn pos(atom: Atom) -> Self {
        Literal {
            positive: true,
            atom,
        }
    }

    /// The atom, denied: `(not atom)`.
    pub fn neg(atom: Atom) -> Self {
        Literal {
            positive: false,
            atom,
        }
    }

    /// Where the atom was written (without the `(not` around it).
    pub fn span(&self) -> Span {
        self.atom.loc.0
    }
}

/// `(and l1 l2 ...)`; a lone literal is read as a conjunction of one.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Conjunction {
    /// The literals, in the order written.
    pub literals: Vec<Literal>,
    /// Where the whole `(and ...)` was written.
    pub loc: Loc,
}

impl Conjunction {
    /// The conjunction of `literals`, without a span.
    pub fn new(literals: Vec<Literal>) -> Self {
        Conjunction {
            literals,
            loc: Loc::default(),
        }
    }

    /// Whether it has no literals: `(and)`, which always holds.
    pub fn is_empty(&self) -> bool {
        self.literals.is_empty()
    }
}

impl PartialEq<Vec<Literal>> for Conjunction {
    fn eq(&self, other: &Vec<Literal>) -> bool {
        &self.literals == other
    }
}
