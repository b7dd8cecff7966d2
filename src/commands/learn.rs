//! `capel learn DATA.jsonl --domain DOMAIN [--strategy S] [--k K] [--seed S] -o MODEL.rules`:
//! K learned actions, each a direction and an NID rule set (CAPEL or a baseline).

use std::path::Path;
use std::time::Instant;

use crate::cluster::{self, Params, Strategy};
use crate::experience::read_examples;
use crate::io::write_atomic;
use crate::load::load_domain;
use crate::logic::Symbols;
use crate::syntax::ast::{File, Model};
use crate::syntax::{Diagnostics, Problem, Span, print_checked};

use super::learn_rules::valid_name;

#[derive(Clone, Debug)]
pub struct LearnArgs<'a> {
    pub data: &'a Path,
    pub domain: &'a Path,
    pub strategy: Strategy,
    pub params: Params,
    pub out: &'a Path,
}

fn problem(code: &'static str, message: String, help: &str) -> Diagnostics {
    Problem::error(code, message, Span::default())
        .help(help)
        .into()
}

/// Clusters the experiences and returns the model (not yet written) and the clustering.
pub fn learn_model(args: &LearnArgs<'_>) -> Result<(Model, cluster::Clustering), Diagnostics> {
    let domain = load_domain(args.domain)?;
    let mut symbols = Symbols::from_domain(&domain).map_err(|e| {
        problem(
            "capel::learn::domain",
            e.to_string(),
            "check the domain with `capel check`",
        )
    })?;
    let data = read_examples(args.data, &mut symbols)?;
    let directions: Vec<[f64; 3]> = data.experiences.iter().map(|e| e.direction).collect();
    let name = args
        .out
        .file_stem()
        .and_then(|s| s.to_str())
        .filter(|s| valid_name(s))
        .unwrap_or("learned");
    let (model, c) = cluster::learn_model(
        &domain,
        &symbols,
        &data.examples,
        &directions,
        args.strategy,
        &args.params,
        name,
        Some(&args.data.display().to_string()),
    )
    .map_err(|e| match e {
        cluster::LearnError::Empty => problem(
            "capel::learn::empty",
            format!("`{}` holds no experiences", args.data.display()),
            "collect some with `capel collect SCENARIO -o DATA.jsonl`",
        ),
        other => problem(
            "capel::learn::template",
            other.to_string(),
            "give the domain exactly one `(:action ...)`, the template the learned actions c1..cK instantiate",
        ),
    })?;
    Ok((model, c))
}

/// Runs `capel learn`, printing its timing to standard error.
pub fn run(args: &LearnArgs<'_>) -> miette::Result<()> {
    let start = Instant::now();
    let (model, c) = learn_model(args)?;
    let path = args.out.display().to_string();
    let text = print_checked(&File::Model(model), &path).map_err(Diagnostics::from)?;
    write_atomic(args.out, text.as_bytes()).map_err(|e| {
        miette::miette!(
            help = "check that the directory exists and is writable",
            "cannot write `{path}`: {e}"
        )
    })?;
    eprintln!(
        "learned {} actions ({}) in {:.2} s, {} iterations, loss {:.3} -> {path}",
        args.params.k,
        args.strategy.name(),
        start.elapsed().as_secs_f64(),
        c.iterations,
        c.loss.total()
    );
    Ok(())
}
