//! Standard output for the verbs (through `outln!`/`out!`). A closed pipe (`capel diff
//! A B | head`) ends the output quietly and the verb keeps its usual exit status; any
//! other write error is remembered and turns the status into 2.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

static CLOSED: AtomicBool = AtomicBool::new(false);
static FAILED: AtomicBool = AtomicBool::new(false);

/// Writes `text` to standard output, unless it was closed.
pub fn write(text: &str) {
    if CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        CLOSED.store(true, Ordering::Relaxed);
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            FAILED.store(true, Ordering::Relaxed);
            eprintln!("capel: cannot write to standard output: {e}");
        }
    }
}

/// Whether writing to standard output failed other than by a closed pipe.
pub fn failed() -> bool {
    FAILED.load(Ordering::Relaxed)
}
