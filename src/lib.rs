//! capel: coupled learning of action parameters and relational forward models.
//!
//! The pipeline runs one way: text ([`syntax`]) -> checked domain ([`check`]) ->
//! simulated experience ([`sim`], [`experience`]) -> clustering and rule learning
//! ([`cluster`], [`rules`]) -> printed models, plans ([`plan`]) and evaluation ([`eval`]).

pub mod check;
pub mod experience;
pub mod io;
pub mod sim;
pub mod syntax;
