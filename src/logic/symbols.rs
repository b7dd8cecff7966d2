//! Interned symbols: predicates (object types are unary predicates), objects and action
//! symbols become small integers once, when a domain or an experience is read.

use std::collections::HashMap;

use super::error::LogicError;
use crate::syntax::ast::Domain;

/// The largest predicate or action arity capel represents (packed atoms and literals
/// hold three arguments).
pub const MAX_ARITY: usize = 3;

/// Symbols are stored in 15 bits inside packed atoms and literals.
pub(crate) const MAX_SYMBOLS: usize = 0x7FFE;

/// A predicate (object types included), by declaration order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PredId(pub u16);

/// An object symbol of the relational layer (`o3`), by the order it was first interned;
/// the simulator's object is `sim::SceneObjectId`, an index into a scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ObjId(pub u16);

/// An action symbol, by declaration order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ActionId(pub u16);

#[derive(Clone, Debug)]
struct Named {
    name: String,
    arity: usize,
}

/// The id of an entry of a table of named symbols.
trait TableId: Copy {
    fn new(index: u16) -> Self;
    fn index(self) -> usize;
}

impl TableId for PredId {
    fn new(index: u16) -> Self {
        PredId(index)
    }
    fn index(self) -> usize {
        self.0 as usize
    }
}

impl TableId for ActionId {
    fn new(index: u16) -> Self {
        ActionId(index)
    }
    fn index(self) -> usize {
        self.0 as usize
    }
}

/// Declares `name` with `arity` in one table of named symbols (predicates or actions):
/// the existing id when the arity agrees, a new one otherwise.
fn declare<Id: TableId>(
    table: &mut Vec<Named>,
    index: &mut HashMap<String, Id>,
    name: &str,
    arity: usize,
    what: &'static str,
) -> Result<Id, LogicError> {
    if let Some(&id) = index.get(name) {
        let expected = table[id.index()].arity;
        if expected != arity {
            return Err(LogicError::Arity {
                name: name.to_string(),
                expected,
                found: arity,
            });
        }
        return Ok(id);
    }
    if arity > MAX_ARITY {
        return Err(LogicError::ArityLimit {
            name: name.to_string(),
            arity,
            max: MAX_ARITY,
        });
    }
    if table.len() >= MAX_SYMBOLS {
        return Err(LogicError::TooMany {
            what,
            max: MAX_SYMBOLS,
        });
    }
    let id = Id::new(table.len() as u16);
    table.push(Named {
        name: name.to_string(),
        arity,
    });
    index.insert(name.to_string(), id);
    Ok(id)
}

/// The symbol table of one learning problem.
#[derive(Clone, Debug, Default)]
pub struct Symbols {
    preds: Vec<Named>,
    pred_index: HashMap<String, PredId>,
    objects: Vec<String>,
    object_index: HashMap<String, ObjId>,
    actions: Vec<Named>,
    action_index: HashMap<String, ActionId>,
    /// The domain's object types are the first `types` predicates.
    types: usize,
}

impl Symbols {
    /// An empty table: no predicates, actions or objects.
    pub fn new() -> Self {
        Self::default()
    }

    /// Types (unary), predicates and action templates of a domain, in declaration order.
    pub fn from_domain(domain: &Domain) -> Result<Self, LogicError> {
        let mut symbols = Symbols::new();
        for t in &domain.types {
            symbols.add_predicate(&t.node, 1)?;
        }
        symbols.types = symbols.preds.len();
        for p in &domain.predicates {
            symbols.add_predicate(&p.name.node, p.arity())?;
        }
        for a in &domain.actions {
            symbols.add_action(&a.name.node, a.arity())?;
        }
        Ok(symbols)
    }

    /// Declares a predicate (idempotent when the arity agrees).
    pub fn add_predicate(&mut self, name: &str, arity: usize) -> Result<PredId, LogicError> {
        declare(
            &mut self.preds,
            &mut self.pred_index,
            name,
            arity,
            "predicates",
        )
    }

    /// Declares an action symbol (idempotent when the arity agrees).
    pub fn add_action(&mut self, name: &str, arity: usize) -> Result<ActionId, LogicError> {
        declare(
            &mut self.actions,
            &mut self.action_index,
            name,
            arity,
            "actions",
        )
    }

    /// The object named `name`, interned on first use.
    pub fn intern_object(&mut self, name: &str) -> Result<ObjId, LogicError> {
        if let Some(&id) = self.object_index.get(name) {
            return Ok(id);
        }
        if self.objects.len() >= MAX_SYMBOLS {
            return Err(LogicError::TooMany {
                what: "objects",
                max: MAX_SYMBOLS,
            });
        }
        let id = ObjId(self.objects.len() as u16);
        self.objects.push(name.to_string());
        self.object_index.insert(name.to_string(), id);
        Ok(id)
    }

    /// Whether `p` is one of the domain's object types (see [`Symbols::from_domain`]).
    pub fn is_type(&self, p: PredId) -> bool {
        usize::from(p.0) < self.types
    }

    /// The predicate called `name`.
    pub fn predicate(&self, name: &str) -> Option<PredId> {
        self.pred_index.get(name).copied()
    }

    /// The action called `name`.
    pub fn action(&self, name: &str) -> Option<ActionId> {
        self.action_index.get(name).copied()
    }

    /// The object called `name`, if interned.
    pub fn object(&self, name: &str) -> Option<ObjId> {
        self.object_index.get(name).copied()
    }

    /// A predicate's name (`?` for an id not in the table).
    pub fn predicate_name(&self, p: PredId) -> &str {
        self.preds
            .get(p.0 as usize)
            .map_or("?", |n| n.name.as_str())
    }

    /// A predicate's arity (0 for an id not in the table).
    pub fn arity(&self, p: PredId) -> usize {
        self.preds.get(p.0 as usize).map_or(0, |n| n.arity)
    }

    /// An action's name (`?` for an id not in the table).
    pub fn action_name(&self, a: ActionId) -> &str {
        self.actions
            .get(a.0 as usize)
            .map_or("?", |n| n.name.as_str())
    }

    /// An action's arity (0 for an id not in the table).
    pub fn action_arity(&self, a: ActionId) -> usize {
        self.actions.get(a.0 as usize).map_or(0, |n| n.arity)
    }

    /// An object's name (`?` for an id not in the table).
    pub fn object_name(&self, o: ObjId) -> &str {
        self.objects.get(o.0 as usize).map_or("?", String::as_str)
    }

    /// Every predicate with its arity, in declaration order.
    pub fn predicates(&self) -> impl Iterator<Item = (PredId, usize)> + '_ {
        self.preds
            .iter()
            .enumerate()
            .map(|(i, n)| (PredId(i as u16), n.arity))
    }

    /// Every action with its arity, in declaration order.
    pub fn actions(&self) -> impl Iterator<Item = (ActionId, usize)> + '_ {
        self.actions
            .iter()
            .enumerate()
            .map(|(i, n)| (ActionId(i as u16), n.arity))
    }

    /// How many objects are interned.
    pub fn object_count(&self) -> usize {
        self.objects.len()
    }
}
