//! `capel convert IN -o OUT [--domain D] [--symbols S]`: between capel's files and
//! libPRADA's formats, the direction from IN's content (see [`capel::libprada`]):
//!
//! | IN | OUT |
//! |---|---|
//! | capel model (`.rules`) | libPRADA rules (`--symbols S`: also its `symbols.dat`) |
//! | libPRADA rules | capel model over `--domain D` (required) |
//! | capel experiences (`.jsonl`) | libPRADA state-action-state data (`--symbols S` with `--domain D`: also `symbols.dat`) |
//! | libPRADA data | capel experiences |
//! | capel domain (`.capel`) | libPRADA `symbols.dat` |
//! | libPRADA `symbols.dat` | capel domain named after OUT |
//!
//! What a conversion cannot keep exactly is printed as a note on standard error.

use std::path::{Path, PathBuf};

use capel::experience::{parse_experiences, to_jsonl};
use capel::libprada::{
    FileKind, detect, domain_to_symbols, experiences_to_sas, model_to_prada, prada_to_model,
    sas_to_experiences, symbols_to_domain,
};
use capel::load::{domain_of, load_domain, model_of, parse_text, read_text};
use capel::syntax::ast::{Domain, File};
use capel::syntax::{Diagnostics, Problem, Span, print_checked, source};

use super::shared::DomainArg;
use super::support::{model_name, write_file};

fn problem(code: &'static str, message: String, help: &str) -> miette::Report {
    miette::Report::new(Diagnostics::from(
        Problem::error(code, message, Span::default()).help(help),
    ))
}

/// Convert between capel files and libPRADA's formats.
///
/// Rules, experiences and symbols; the direction comes from the input's content.
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  \
    capel convert learned.rules -o learned.prada --symbols symbols.dat\n  \
    capel convert libprada.rules --domain push.capel -o push.rules\n  \
    capel convert data.dat -o push.jsonl")]
pub struct Args {
    /// The file to convert (its kind is detected from its content).
    pub input: PathBuf,
    /// The converted file (`-`: standard output).
    #[arg(short = 'o', long)]
    pub output: PathBuf,
    #[command(flatten)]
    pub domain: DomainArg,
    /// Also write libPRADA's `symbols.dat` here (capel model or experiences in).
    #[arg(long)]
    pub symbols: Option<PathBuf>,
}

fn write(path: &Path, text: &str) -> miette::Result<()> {
    write_file(path, text)?;
    if !capel::io::is_std(path) {
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

fn stem(path: &Path) -> String {
    model_name(path, "converted")
}

fn notes(notes: &[String]) {
    for n in notes {
        eprintln!("note: {n}");
    }
}

/// The domain's action templates with their arities, as `symbols.dat` lists them.
fn domain_actions(d: &Domain) -> Vec<(String, usize)> {
    d.actions
        .iter()
        .map(|a| (a.name.node.clone(), a.arity()))
        .collect()
}

fn need_domain(domain: Option<&Path>, what: &str) -> miette::Result<Domain> {
    match domain {
        Some(d) => Ok(load_domain(d)?),
        None => Err(problem(
            "capel::convert::domain",
            format!("{what} needs a capel domain"),
            "pass `--domain DOMAIN.capel` (a libPRADA `symbols.dat` converts to one: `capel convert symbols.dat -o push.capel`)",
        )),
    }
}

/// Runs `capel convert`.
pub fn run(args: &Args) -> miette::Result<()> {
    let (input, out, domain, symbols) = (
        args.input.as_path(),
        args.output.as_path(),
        args.domain.path(),
        args.symbols.as_deref(),
    );
    super::support::distinct_output(out, &[input])?;
    let text = read_text(input)?;
    let kind = detect(&text).ok_or_else(|| {
        problem(
            "capel::convert::kind",
            format!(
                "`{}` is neither a capel nor a libPRADA file",
                input.display()
            ),
            "convert a capel model, domain or experiences, or libPRADA rules, data or symbols",
        )
    })?;
    match kind {
        FileKind::CapelModel => {
            let explicit = domain.map(load_domain).transpose()?;
            let (m, d) = model_of(parse_text(input, text)?, explicit.as_ref())?;
            let (prada, n) = model_to_prada(&m)?;
            notes(&n);
            write(out, &prada)?;
            if let Some(s) = symbols {
                let arity = d.actions.first().map_or(1, |a| a.arity());
                let actions: Vec<(String, usize)> = m
                    .actions
                    .iter()
                    .map(|a| {
                        let n = d.action(&a.name.node).map_or(arity, |t| t.arity());
                        (a.name.node.clone(), n)
                    })
                    .collect();
                write(s, &domain_to_symbols(&d, &actions))?;
            }
        }
        FileKind::PradaRules => {
            let d = need_domain(domain, "reading libPRADA rules")?;
            let (m, n) = prada_to_model(&text, &d, &stem(out))?;
            notes(&n);
            let path = out.display().to_string();
            let file = File::Model(m);
            let printed = print_checked(&file, &path).map_err(Diagnostics::from)?;
            let diags = capel::check::check_file(&file, Some(&d), out, &source(&path, &printed));
            diags.into_result(())?;
            write(out, &printed)?;
        }
        FileKind::CapelExperiences => {
            // Everything that can fail on the input comes before the first write.
            let d = match symbols {
                Some(_) => Some(need_domain(
                    domain,
                    "writing `symbols.dat` for experiences",
                )?),
                None => domain.map(load_domain).transpose()?,
            };
            let template = d
                .as_ref()
                .and_then(|d| d.actions.first())
                .map_or("push".to_string(), |a| a.name.node.clone());
            let symbols_out = symbols
                .zip(d.as_ref())
                .map(|(s, d)| (s, domain_to_symbols(d, &domain_actions(d))));
            let (exps, _) = parse_experiences(&text, &input.display().to_string())?;
            let exps: Vec<_> = exps.into_iter().map(|(e, _)| e).collect();
            write(out, &experiences_to_sas(&exps, &template)?)?;
            if let Some((s, text)) = symbols_out {
                write(s, &text)?;
            }
        }
        FileKind::PradaExperiences => {
            let exps = sas_to_experiences(&text)?;
            let jsonl = to_jsonl(&exps).map_err(|e| {
                problem(
                    "capel::convert::json",
                    format!("cannot write experiences as JSON: {e}"),
                    "report this as a bug",
                )
            })?;
            write(out, &jsonl)?;
        }
        FileKind::CapelDomain => {
            let d = domain_of(parse_text(input, text)?)?;
            write(out, &domain_to_symbols(&d, &domain_actions(&d)))?;
        }
        FileKind::PradaSymbols => {
            let d = symbols_to_domain(&text, &stem(out))?;
            let path = out.display().to_string();
            let printed = print_checked(&File::Domain(d), &path).map_err(Diagnostics::from)?;
            write(out, &printed)?;
        }
    }
    Ok(())
}
