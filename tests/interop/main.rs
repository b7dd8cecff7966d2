//! Third-party readers of capel's outputs: PPDDL judges and libPRADA's formats.

#[path = "../support/mod.rs"]
mod support;

mod libprada_interop;
mod ppddl_export_judges;
mod ppddl_export_parses;
