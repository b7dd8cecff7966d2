//! `capel lsp`: the language server, on standard input and output (see [`capel::lsp`]).

/// Serve editors over the Language Server Protocol on standard input and output.
#[derive(clap::Args)]
#[command(
    after_help = "Started by an editor, not by hand: diagnostics as `capel check` reports them, \
                  formatting as `capel fmt`, hover, go to definition (into URDF files too), \
                  outline, completion, rename and quick fixes for domain, model and scenario \
                  files. See docs/src/editing.md#editing for the editor settings.\n\
                  Example: capel lsp\n\
                  Exit status: 0 the client said `exit` or closed the stream, 2 an error."
)]
pub struct Args {
    /// Accepted for clients that pass it (VS Code's language client does); standard
    /// input and output are the only transport.
    #[arg(long)]
    pub stdio: bool,
}

/// Runs the server until the client ends the session.
pub fn run(_args: &Args) -> miette::Result<()> {
    capel::lsp::serve_stdio().map_err(|e| miette::miette!("capel lsp: {e}"))
}
