//! `capel learn DATA.jsonl [--domain DOMAIN] [--strategy S] [--k K] [--seed S] -o
//! MODEL.rules`: K learned actions, each a direction and an NID rule set (CAPEL or a
//! baseline), through [`crate::cluster::learn_model`].

use std::path::PathBuf;
use std::time::Instant;

use crate::cluster::{self, EffMode, FinalModels, LearnData, ModelName, Params, Strategy};
use crate::experience::read_examples;
use crate::logic::Symbols;
use crate::rules::learn::LearnParams;
use crate::syntax::ast::File;
use crate::syntax::{Diagnostics, print_checked};

use super::parse::{self, Alpha};
use super::{data_domain, distinct_output, model_name, problem, write_file};

/// Learn K actions (directions and NID rule sets) by clustering experiences (CAPEL).
#[derive(clap::Args)]
#[command(
    after_help = "Example: capel learn latches.jsonl --domain domains/furniture/domain.capel --k 9 --seed 1 -o latches.rules"
)]
pub struct Args {
    /// Experiences, one JSON object a line (`-`: standard input).
    pub data: PathBuf,
    /// The domain file, whose one action template c1..cK instantiate (otherwise the
    /// only domain found near the data, see README).
    #[arg(long)]
    pub domain: Option<PathBuf>,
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
    #[arg(long, default_value_t = crate::rules::DEFAULT_ALPHA)]
    pub alpha: f64,
    /// Weight of the multi-effect penalty (0 to 1e6).
    #[arg(long, default_value_t = 1.0)]
    pub beta: f64,
    /// The multi-effect penalty: `specialise` (default) or Eq. 6 as `printed`.
    #[arg(long, default_value = "specialise", value_parser = parse::eff)]
    pub eff: EffMode,
    /// Learn each action's printed rule set from the experiences whose nearest centroid
    /// it is (`nearest`, default: failures included) or from its cluster's members
    /// (`members`, Alg. 1 as written).
    #[arg(long = "final", default_value = "nearest", value_parser = parse::final_models)]
    pub final_models: FinalModels,
    /// The rule learner's alpha for the printed `nearest` rule sets: a number (default:
    /// `--alpha`) or `auto` (one alpha for all, by cross-validated held-out likelihood;
    /// see README "Final models" for why it is not the default).
    #[arg(long, value_parser = parse::alpha)]
    pub final_alpha: Option<Alpha>,
    /// Pseudo-count of a symmetric Dirichlet prior on every printed outcome
    /// distribution (0: maximum likelihood); README "Support that shows".
    #[arg(long, default_value_t = crate::cluster::DEFAULT_PRIOR)]
    pub prior: f64,
    /// What an outcome explains: `pasula` (its literals hold afterwards, also where they
    /// already held) or `changes` (it made them true; outcomes that cannot change
    /// anything in a state are no option there). README "Coverage semantics".
    #[arg(long, default_value = "changes", value_parser = parse::coverage)]
    pub coverage: crate::logic::Semantics,
    /// The rule file to write (`-`: standard output); its stem names the model.
    #[arg(short, long)]
    pub output: PathBuf,
}

impl Args {
    /// The clustering's settings, each number checked.
    fn params(&self) -> Result<Params, Diagnostics> {
        parse::weight("--alpha", self.alpha)?;
        parse::weight("--beta", self.beta)?;
        parse::weight("--prior", self.prior)?;
        parse::positive("--k", self.k as u64)?;
        if let Some(a) = self.final_alpha {
            parse::alpha_value("--final-alpha", a)?;
        }
        Ok(Params {
            k: self.k,
            seed: self.seed,
            beta: self.beta,
            eff: self.eff,
            final_models: self.final_models,
            final_alpha: self.final_alpha.map_or(Some(self.alpha), |f| f.0),
            prior: self.prior,
            learn: LearnParams {
                alpha: self.alpha,
                seed: self.seed,
                semantics: self.coverage,
                ..Default::default()
            },
            ..Default::default()
        })
    }
}

/// Runs `capel learn`, printing its timing to standard error.
pub fn run(args: &Args) -> miette::Result<()> {
    let start = Instant::now();
    let params = args.params()?;
    distinct_output(&args.output, &[&args.data])?;
    let domain = data_domain(args.domain.as_deref(), &args.data)?;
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
