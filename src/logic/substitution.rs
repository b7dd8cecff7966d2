//! Substitutions: variable `i` (binding order: action arguments, then deictic references)
//! maps to the `i`-th object.

use super::symbols::ObjId;

/// Objects by variable index (see the module docs).
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Substitution(pub Vec<ObjId>);

impl Substitution {
    /// The object variable `var` is bound to, if bound.
    pub fn get(&self, var: u8) -> Option<ObjId> {
        self.0.get(var as usize).copied()
    }

    /// The bound objects, by variable index.
    pub fn objects(&self) -> &[ObjId] {
        &self.0
    }

    /// How many variables are bound.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether no variable is bound.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The variable bound to `o`, if any (the first, should two share it).
    pub fn var_of(&self, o: ObjId) -> Option<u8> {
        self.0.iter().position(|&b| b == o).map(|i| i as u8)
    }
}
