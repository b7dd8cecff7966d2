//! `capel learn DATA.jsonl [--domain DOMAIN] [--strategy S] [--k K] [--seed S] -o
//! MODEL.rules`: K learned actions, each a direction and an NID rule set (CAPEL or a
//! baseline), through [`capel::cluster::learn_model`].

use std::path::PathBuf;
use std::time::Instant;

use capel::cluster::{self, EffMode, LearnData, ModelName, Params, Strategy};
use capel::experience::read_examples;
use capel::logic::Symbols;
use capel::rules::learn::LearnParams;
use capel::syntax::ast::File;
use capel::syntax::{Diagnostics, print_checked};

use super::parse::{self};
use super::shared::{DomainArg, ModelArgs};
use super::support::{data_domain, distinct_output, model_name, problem, write_file};

/// Learn K actions (directions and NID rule sets) by clustering experiences (CAPEL).
#[derive(clap::Args)]
#[command(
    after_help = "Example: capel learn latches.jsonl --domain domains/furniture/domain.capel --k 9 --seed 1 -o latches.rules"
)]
pub struct Args {
    /// Experiences, one JSON object a line (`-`: standard input).
    pub data: PathBuf,
    #[command(flatten)]
    pub domain: DomainArg,
    /// capel-simul, act-eff, eff-act, action-only, effect-only or random.
    #[arg(long, default_value = "capel-simul", value_parser = parse::strategy)]
    pub strategy: Strategy,
    /// The number of actions to learn, from 1 to the number of experiences.
    #[arg(long, default_value_t = 9)]
    pub k: usize,
    /// Seed of the clustering's initialisation and the learner's random choices.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Weight of the literal-count penalty (0 to 1e6).
    #[arg(long, default_value_t = capel::rules::DEFAULT_ALPHA)]
    pub alpha: f64,
    /// Weight of the multi-effect penalty (0 to 1e6).
    #[arg(long, default_value_t = 1.0)]
    pub beta: f64,
    /// The multi-effect penalty: `specialise` (default) or Eq. 6 as `printed`.
    #[arg(long, default_value = "specialise", value_parser = parse::eff)]
    pub eff: EffMode,
    #[command(flatten)]
    pub model: ModelArgs,
    /// The rule file to write (`-`: standard output); its stem names the model.
    #[arg(short, long)]
    pub output: PathBuf,
}

impl Args {
    /// The clustering's settings, each number checked.
    fn params(&self) -> Result<Params, Diagnostics> {
        parse::weight("--alpha", self.alpha)?;
        parse::weight("--beta", self.beta)?;
        parse::positive("--k", self.k as u64)?;
        let mut params = Params {
            k: self.k,
            seed: self.seed,
            beta: self.beta,
            eff: self.eff,
            learn: LearnParams {
                alpha: self.alpha,
                seed: self.seed,
                ..Default::default()
            },
            ..Default::default()
        };
        self.model.apply(&mut params)?;
        Ok(params)
    }
}

/// Runs `capel learn`, printing its timing to standard error.
pub fn run(args: &Args) -> miette::Result<()> {
    let start = Instant::now();
    let params = args.params()?;
    distinct_output(&args.output, &[&args.data])?;
    let domain = data_domain(args.domain.path(), &args.data)?;
    let mut symbols = Symbols::from_domain(&domain).map_err(|e| {
        problem(
            "capel::learn::domain",
            e.to_string(),
            "check the domain with `capel check`",
        )
    })?;
    let data = read_examples(&args.data, &mut symbols)?;
    let directions: Vec<[f64; 3]> = data.experiences.iter().map(|e| e.direction).collect();
    let input = LearnData {
        domain: &domain,
        symbols: &symbols,
        examples: &data.examples,
        directions: &directions,
    };
    let name = model_name(&args.output, "learned");
    let source = args.data.display().to_string();
    let (model, c) = cluster::learn_model(
        &input,
        args.strategy,
        &params,
        ModelName {
            name: &name,
            data: Some(&source),
        },
    )?;
    let path = args.output.display().to_string();
    let text = print_checked(&File::Model(model), &path).map_err(Diagnostics::from)?;
    write_file(&args.output, &text)?;
    eprintln!(
        "learned {} actions ({}) in {:.2} s, {} iterations, loss {:.3} -> {path}",
        params.k,
        args.strategy.name(),
        start.elapsed().as_secs_f64(),
        c.iterations,
        c.loss.total()
    );
    Ok(())
}
