//! Files in and out. Output is atomic (a temporary file beside the target, then a
//! rename) and keeps an existing file's mode, or takes the umask's for a new one; input
//! is read up to [`MAX_READ`] bytes. `-` is standard input or output.

use std::io::{Read, Write};
use std::path::Path;

use crate::syntax::{Diagnostics, Problem, Span};

/// The largest file read: 256 MiB.
pub const MAX_READ: u64 = 256 << 20;

/// Whether `path` stands for standard input or output.
pub fn is_std(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Reads a text file (`-`: standard input) of at most [`MAX_READ`] bytes, as a
/// diagnostic when it cannot be read, is larger or is not UTF-8.
pub fn read_text(path: &Path) -> Result<String, Diagnostics> {
    let fail = |what: String, help: &str| -> Diagnostics {
        Problem::error("capel::io", what, Span::default())
            .help(help)
            .into()
    };
    let mut bytes = Vec::new();
    let read = if is_std(path) {
        std::io::stdin()
            .lock()
            .take(MAX_READ + 1)
            .read_to_end(&mut bytes)
    } else {
        std::fs::File::open(path).and_then(|f| f.take(MAX_READ + 1).read_to_end(&mut bytes))
    };
    read.map_err(|e| {
        fail(
            format!("cannot read `{}`: {e}", path.display()),
            "check the path and the file's permissions",
        )
    })?;
    if bytes.len() as u64 > MAX_READ {
        return Err(Problem::error(
            "capel::io::too-large",
            format!("`{}` is larger than {} MiB", path.display(), MAX_READ >> 20),
            Span::default(),
        )
        .help("capel reads text files of at most 256 MiB; split the data or pass a regular file")
        .into());
    }
    String::from_utf8(bytes).map_err(|e| {
        fail(
            format!("`{}` is not UTF-8 text: {e}", path.display()),
            "capel's files are UTF-8 text",
        )
    })
}

/// Writes `bytes` to `path` so that readers see either the old file or the whole new one,
/// never a half-written file. An existing file keeps its permissions; a new one gets
/// the umask's.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let old = std::fs::metadata(path).ok().map(|m| m.permissions());
    let mut tmp = builder().tempfile_in(dir)?;
    if let Some(p) = old {
        tmp.as_file().set_permissions(p)?;
    }
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// A temporary-file builder whose files get the umask's mode (created with `O_CREAT`
/// and mode 0666, as any new file), not tempfile's 0600.
fn builder() -> tempfile::Builder<'static, 'static> {
    let mut b = tempfile::Builder::new();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        b.permissions(std::fs::Permissions::from_mode(0o666));
    }
    b
}

/// Writes `bytes` to `path` atomically, or to standard output for `-` (a closed pipe
/// ends the output quietly).
pub fn write_output(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if !is_std(path) {
        return write_atomic(path, bytes);
    }
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => r,
    }
}
