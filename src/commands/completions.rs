//! `capel completions SHELL`: a completion script for the shell, on standard output.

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

/// Writes the script for `cmd`, the whole command line.
pub fn run(args: &Args, mut cmd: clap::Command) -> miette::Result<()> {
    let mut buf = Vec::new();
    clap_complete::generate(args.shell, &mut cmd, "capel", &mut buf);
    out!("{}", String::from_utf8_lossy(&buf));
    Ok(())
}
