//! The `capel` command line: parses arguments, installs the miette report hook and runs
//! the verb (each verb's arguments and work live in [`commands`], private to the binary).

use clap::Parser;

mod commands;

/// mimalloc: the learner allocates many small, short-lived sets and maps (about a tenth
/// of CAPEL's time went to the system allocator).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use commands::{Cli, Exit};

fn main() -> Exit {
    miette::set_hook(Box::new(|_| {
        Box::new(
            miette::MietteHandlerOpts::new()
                .terminal_links(false)
                .context_lines(2)
                .build(),
        )
    }))
    .ok();
    Cli::parse().command.run()
}
