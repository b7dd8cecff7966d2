//! Closed-world relational states: the sorted set of true ground atoms; every atom not
//! listed is false.

use super::atom::GroundAtom;
use super::symbols::{ObjId, PredId};

/// The true ground atoms, sorted and without duplicates.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct State {
    atoms: Vec<GroundAtom>,
}

impl State {
    /// The state where exactly `atoms` hold (sorted and deduplicated here).
    pub fn new(mut atoms: Vec<GroundAtom>) -> Self {
        atoms.sort_unstable();
        atoms.dedup();
        State { atoms }
    }

    /// Whether `atom` is true (closed world: unlisted atoms are false).
    pub fn holds(&self, atom: GroundAtom) -> bool {
        self.atoms.binary_search(&atom).is_ok()
    }

    /// The true atoms, sorted.
    pub fn atoms(&self) -> &[GroundAtom] {
        &self.atoms
    }

    /// The true atoms of one predicate (contiguous, as atoms sort by predicate first).
    pub fn atoms_of(&self, pred: PredId) -> &[GroundAtom] {
        let lo = self.atoms.partition_point(|a| a.pred() < pred);
        let hi = lo + self.atoms[lo..].partition_point(|a| a.pred() == pred);
        &self.atoms[lo..hi]
    }

    /// How many atoms are true.
    pub fn len(&self) -> usize {
        self.atoms.len()
    }

    /// Whether no atom is true.
    pub fn is_empty(&self) -> bool {
        self.atoms.is_empty()
    }

    /// Every object some true atom mentions, sorted.
    pub fn objects(&self) -> Vec<ObjId> {
        let mut objs: Vec<ObjId> = self.atoms.iter().flat_map(|a| a.args()).collect();
        objs.sort_unstable();
        objs.dedup();
        objs
    }

    /// The state after deleting `del` and adding `add` (deletions first).
    pub fn apply(&self, add: &[GroundAtom], del: &[GroundAtom]) -> State {
        let mut atoms: Vec<GroundAtom> = self
            .atoms
            .iter()
            .copied()
            .filter(|a| !del.contains(a))
            .collect();
        atoms.extend_from_slice(add);
        State::new(atoms)
    }

    /// Atoms true here but not in `other` (both sorted, so a linear merge).
    pub fn minus(&self, other: &State) -> Vec<GroundAtom> {
        let mut out = Vec::new();
        let (mut i, mut j) = (0, 0);
        while i < self.atoms.len() {
            if j >= other.atoms.len() || self.atoms[i] < other.atoms[j] {
                out.push(self.atoms[i]);
                i += 1;
            } else if self.atoms[i] == other.atoms[j] {
                i += 1;
                j += 1;
            } else {
                j += 1;
            }
        }
        out
    }
}
