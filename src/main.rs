//! The `capel` command line: parses arguments, installs the miette report hook and runs
//! the verb (each verb's arguments and work live in [`commands`], private to the binary).

use clap::Parser;

mod commands;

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
