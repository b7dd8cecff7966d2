//! `capel fmt [--check | --write] FILE...`: the canonical form of each file.
//!
//! Without a flag the formatted text goes to standard output. `--check` lists the files
//! whose text would change and fails if there are any; `--write` rewrites them
//! atomically, keeping their mode. A file whose comments the printer could not keep is
//! not rewritten (see [`capel::format`]).

use std::path::PathBuf;

use capel::format::format_path;
use capel::syntax::Diagnostics;

use super::support::write_file;

/// Print files in canonical form.
#[derive(clap::Args)]
#[command(
    after_help = "Examples:\n  capel fmt domains/furniture/domain.capel\n  \
                        capel fmt --check domains/furniture/*.scenario\n  \
                        capel fmt --write model.rules\n\
                        Exit status: 0 done (with --check: nothing would change), 1 files would change, 2 an error."
)]
pub struct Args {
    /// Files to format (`-` reads standard input; not with `--write`).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// List the files that would change and exit 1 if there are any.
    #[arg(long, conflicts_with = "write")]
    pub check: bool,
    /// Rewrite the files in place (atomically, keeping their mode).
    #[arg(long)]
    pub write: bool,
}

/// Runs `capel fmt`; with `--check`, `Ok(false)` when a file would change.
pub fn run(args: &Args) -> miette::Result<bool> {
    let mut diags = Diagnostics::default();
    let mut changed = 0;
    for f in &args.files {
        let formatted = match format_path(f) {
            Ok(x) => x,
            Err(e) => {
                diags.extend(e);
                continue;
            }
        };
        changed += usize::from(formatted.changed);
        if args.check {
            if formatted.changed {
                outln!("would reformat {}", f.display());
            }
        } else if args.write {
            if formatted.changed {
                match write_file(f, &formatted.text) {
                    Ok(()) => eprintln!("reformatted {}", f.display()),
                    Err(e) => diags.extend(e),
                }
            }
        } else {
            out!("{}", formatted.text);
        }
    }
    diags.into_result(())?;
    Ok(!args.check || changed == 0)
}
