//! `capel urdf-inertia FILE.urdf... [--write]`: compare every link's `<inertial>` with the
//! inertia of its collision geometry (see [`capel::urdf_inertia`]); exit 1 on a mismatch.
//! `--write` rewrites the files with the computed values instead.

use std::path::PathBuf;

use capel::io::read_text;
use capel::urdf_inertia::{check, rewrite};

use super::support::write_file;

/// Check URDF inertias against the collision geometry.
///
/// Exit 1 on a mismatch; `--write` rewrites them instead.
#[derive(clap::Args)]
#[command(after_help = "Example: capel urdf-inertia urdf/*.urdf\n\
                        Exit status: 0 all match (or rewritten), 1 a mismatch, 2 an error.")]
pub struct Args {
    /// The URDF files.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Rewrite every link's `<inertial>` from its collision geometry (keeping the mode).
    #[arg(long)]
    pub write: bool,
}

/// Checks or rewrites the files; `Ok(false)` on a mismatch.
pub fn run(args: &Args) -> miette::Result<bool> {
    let mut ok = true;
    for f in &args.files {
        if args.write {
            let text = read_text(f)?;
            let new = rewrite(f, &text)?;
            if new != text {
                write_file(f, &new)?;
                outln!("rewrote {}", f.display());
            } else {
                outln!("ok {}", f.display());
            }
            continue;
        }
        let bad = check(f)?;
        if bad.is_empty() {
            outln!("ok {}", f.display());
        }
        for m in &bad {
            ok = false;
            outln!("{}: link `{}`: {}", f.display(), m.link, m.what);
        }
    }
    Ok(ok)
}
