//! Experiences: what one executed action did, as JSON Lines, and their relational form
//! (interned [`crate::logic::Example`]s) for the rule learner.

mod jsonl;
mod record;
mod relational;

pub use jsonl::{
    Line, parse_experiences, read_experiences, stream_experiences, to_jsonl, write_experiences,
};
pub use record::{Experience, Termination, effect_counts, effect_text};
pub use relational::{Dataset, read_examples, to_example};
