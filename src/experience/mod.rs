//! Experiences: what one executed action did, as JSON Lines.

mod record;

pub use record::{Experience, Termination};
