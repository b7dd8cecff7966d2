//! `capel urdf-inertia FILE.urdf... [--write]`: compare every link's `<inertial>` with the
//! inertia of its collision geometry (see [`crate::urdf_inertia`]); exit 1 on a mismatch.
//! `--write` rewrites the files with the computed values instead.

use std::path::PathBuf;

use crate::io::write_atomic;
use crate::urdf_inertia::{check, rewrite};

pub fn run(files: &[PathBuf], write: bool) -> miette::Result<bool> {
    let mut ok = true;
    for f in files {
        if write {
            let text = std::fs::read_to_string(f).map_err(|e| {
                miette::miette!(
                    help = "check the path",
                    "cannot read `{}`: {e}",
                    f.display()
                )
            })?;
            let new = rewrite(f, &text)?;
            if new != text {
                write_atomic(f, new.as_bytes()).map_err(|e| {
                    miette::miette!(
                        help = "check that the file is writable",
                        "cannot write `{}`: {e}",
                        f.display()
                    )
                })?;
                println!("rewrote {}", f.display());
            } else {
                println!("ok {}", f.display());
            }
            continue;
        }
        let bad = check(f)?;
        if bad.is_empty() {
            println!("ok {}", f.display());
        }
        for m in &bad {
            ok = false;
            println!("{}: link `{}`: {}", f.display(), m.link, m.what);
        }
    }
    Ok(ok)
}
