//! `capel man`: the manual page (roff) of capel or of one verb, on standard output.

/// Print the manual page (roff; `capel man | man -l -`).
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  capel man | man -l -\n  capel man learn > capel-learn.1")]
pub struct Args {
    /// A verb whose page to print (default: capel's own, listing every verb).
    pub command: Option<String>,
}

/// Renders the page.
pub fn run(args: &Args, mut cmd: clap::Command) -> miette::Result<()> {
    cmd.build();
    let page = match &args.command {
        None => cmd,
        Some(name) => cmd
            .find_subcommand(name)
            .cloned()
            .ok_or_else(|| {
                super::support::problem(
                    "capel::args::command",
                    format!("capel has no command `{name}`"),
                    "run `capel --help` for the list of commands",
                )
            })?
            .name(format!("capel-{name}")),
    };
    let mut buf = Vec::new();
    clap_mangen::Man::new(page)
        .render(&mut buf)
        .map_err(|e| miette::miette!("cannot render the manual page: {e}"))?;
    out!("{}", String::from_utf8_lossy(&buf));
    Ok(())
}
