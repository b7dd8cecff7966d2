//! What an outcome's literals mean, as a model file names it (`:coverage`). The tests
//! themselves (`explains`, `applicable`) are in the relational core, `logic::matching`.

/// What an outcome's literals mean: when it explains an experience, and in which
/// states it is an option at all. A model records its semantics (`:coverage`).
///
/// - **Pasula** (Pasula et al. 2007, libPRADA): an outcome explains `(s, s')` when every
///   literal holds in `s'` and every atom that changed is one of its literals; a literal
///   that already held in `s` is satisfied vacuously, so "the box stops blocking"
///   explains a push of a box that blocked nothing. Every outcome is an option in every
///   state, and `P(s' | s) = sum_{o explains} p_o + p_noise p_min`.
/// - **Changes**: an outcome explains `(s, s')` only when every literal was false in `s`
///   and is true in `s'`, and nothing else changed: its literals are exactly the change.
///   The empty outcome explains exactly the experiences where nothing changed. An
///   outcome is an option in `s` only when all its literals are false there (elsewhere
///   it could change nothing), and the options renormalise:
///   `P(s' | s) = (sum_{o explains} p_o + p_noise p_min) / (sum_{o option in s} p_o + p_noise)`.
///   The learner's likelihood, the scorer, the sampler, the planners and the PPDDL
///   export all use this one distribution.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Semantics {
    /// Pasula et al.'s: an outcome explains what its literals make hold (the default).
    #[default]
    Pasula,
    /// An outcome's literals are exactly the change.
    Changes,
}

impl Semantics {
    /// Every semantics, in the order its names are listed in help texts.
    pub const ALL: [Semantics; 2] = [Semantics::Pasula, Semantics::Changes];

    /// The name a model file writes (`:coverage pasula`, `:coverage changes`).
    pub fn name(self) -> &'static str {
        match self {
            Semantics::Pasula => "pasula",
            Semantics::Changes => "changes",
        }
    }

    /// The semantics a model file's name stands for.
    pub fn from_name(name: &str) -> Option<Self> {
        Semantics::ALL.into_iter().find(|s| s.name() == name)
    }
}

impl std::fmt::Display for Semantics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
