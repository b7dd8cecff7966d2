//! What the verbs share besides their flags: diagnostics without a span, atomic output
//! files that never replace an input, model names from output paths, and the domain of
//! experiences.

use std::path::Path;

use capel::syntax::{Diagnostics, Problem, Span, reads_as_name};

/// A diagnostic without a span: a problem with the command line or a whole file.
pub(crate) fn problem(code: &'static str, message: String, help: &str) -> Diagnostics {
    Problem::error(code, message, Span::default())
        .help(help)
        .into()
}

/// Writes an output file atomically (`-`: standard output), as a diagnostic on failure.
pub(crate) fn write_file(path: &Path, text: &str) -> Result<(), Diagnostics> {
    capel::io::write_output(path, text.as_bytes()).map_err(|e| {
        problem(
            "capel::io::write",
            format!("cannot write `{}`: {e}", path.display()),
            "check that the directory exists and is writable",
        )
    })
}

/// Refuses an output path that names one of the inputs (the output would replace it).
pub(crate) fn distinct_output(output: &Path, inputs: &[&Path]) -> Result<(), Diagnostics> {
    if capel::io::is_std(output) {
        return Ok(());
    }
    let same = |a: &Path, b: &Path| match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    };
    match inputs
        .iter()
        .find(|i| !capel::io::is_std(i) && same(output, i))
    {
        Some(i) => Err(problem(
            "capel::args::output-is-input",
            format!(
                "the output `{}` is the input `{}`",
                output.display(),
                i.display()
            ),
            "write the result to another file: `-o` must not name an input",
        )),
        None => Ok(()),
    }
}

/// The model name an output file's stem gives (`latches.rules` -> `latches`), or
/// `fallback` when the stem cannot name a model.
pub(crate) fn model_name(output: &Path, fallback: &str) -> String {
    output
        .file_stem()
        .and_then(|s| s.to_str())
        .filter(|s| reads_as_name(s))
        .unwrap_or(fallback)
        .to_string()
}

/// The domain of experiences: `--domain` when given, else the only one found near the
/// data (see [`capel::load::find_only_domain`]).
pub(crate) fn data_domain(
    domain: Option<&Path>,
    data: &Path,
) -> Result<capel::syntax::ast::Domain, Diagnostics> {
    match domain {
        Some(d) => capel::load::load_domain(d),
        None => capel::load::find_only_domain(data),
    }
}
