//! `capel lsp` as an editor drives it: JSON-RPC over the binary's standard input and
//! output. Diagnostics equal `capel check --format json` on every shipped file and
//! fixture; every capability on the shipped files; a server that survives random
//! edits and bad messages.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests fail loudly"
)]

mod client;

mod diagnostics_match_capel_check;
mod features_on_shipped_files;
mod survives_random_edits_and_bad_messages;
