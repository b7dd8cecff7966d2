//! capel: coupled learning of action parameters and relational forward models.
//!
//! The pipeline runs one way: text ([`syntax`]) -> checked domain ([`check`], [`load`]) ->
//! simulated experience ([`sim`], [`experience`]) -> clustering and rule learning
//! ([`cluster`], [`rules`]) -> printed models, plans ([`plan`]), exports ([`ppddl`],
//! [`libprada`]), plans executed in the simulator ([`execute`], above `plan` and `sim`),
//! evaluation ([`eval`]) and domain tests ([`expect`]). ARCHITECTURE.md draws the layers.

#![warn(missing_docs)]

pub mod check;
pub mod cluster;
pub mod diff;
pub mod direction;
pub mod eval;
pub mod execute;
pub mod expect;
pub mod experience;
pub mod format;
mod fx;
pub mod io;
pub mod libprada;
pub mod load;
pub mod logic;
pub mod lsp;
pub mod plan;
pub mod ppddl;
pub mod rules;
pub mod sim;
pub mod syntax;
pub mod urdf_inertia;
