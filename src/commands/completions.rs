//! `capel completions SHELL`: a completion script for the shell, on standard output.

use clap::CommandFactory;
use clap_complete::Shell;

/// Print a shell completion script.
#[derive(clap::Args)]
#[command(
    after_help = "Example: capel completions bash > ~/.local/share/bash-completion/completions/capel"
)]
pub struct Args {
    /// The shell: bash, elvish, fish, powershell or zsh.
    pub shell: Shell,
}

/// Writes the script.
pub fn run(args: &Args) -> miette::Result<()> {
    let mut cmd = super::Cli::command();
    let mut buf = Vec::new();
    clap_complete::generate(args.shell, &mut cmd, "capel", &mut buf);
    out!("{}", String::from_utf8_lossy(&buf));
    Ok(())
}
