//! The arguments several verbs share, each declared once and flattened into the verbs'
//! [`clap::Args`] (`#[command(flatten)]`), so that one flag has one meaning and one help
//! text everywhere.

use std::path::{Path, PathBuf};

use capel::cluster::{FinalModels, Params};
use capel::logic::Semantics;
use capel::plan::PlannerKind;
use capel::syntax::Diagnostics;

use super::parse::{self, Alpha, Format};

/// `--domain`.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct DomainArg {
    /// The domain file. Without it, the domain a scenario or model names is found beside
    /// it (its directory, its ancestors, their `domains/*/` folders, then the current
    /// directory's); experiences take the only domain found there (docs/src/cli.md#how-the-domain-is-found).
    #[arg(long = "domain", value_name = "DOMAIN")]
    pub path: Option<PathBuf>,
}

impl DomainArg {
    /// The `--domain` file, if given.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }
}

/// `--format text|json`: the report on standard output.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct ReportArg {
    /// The report: `text`, for people (diagnostics go to standard error), or `json`, one
    /// JSON document on standard output.
    #[arg(long, value_enum, default_value_t)]
    pub format: Format,
}

impl ReportArg {
    /// Whether the report is JSON.
    pub fn json(&self) -> bool {
        self.format == Format::Json
    }
}

/// How CAPEL's printed models are learned: `--final`, `--final-alpha`, `--prior` and
/// `--coverage`, for the verbs that learn CAPEL models.
#[derive(clap::Args, Clone, Debug)]
pub struct ModelArgs {
    /// Learn each action's printed rule set from the experiences whose nearest centroid
    /// it is (`nearest`, default: failures included) or from its cluster's members
    /// (`members`, Alg. 1 as written).
    #[arg(long = "final", default_value = "nearest", value_parser = parse::final_models)]
    pub final_models: FinalModels,
    /// The rule learner's alpha for the printed `nearest` rule sets: a number (default:
    /// the clustering's alpha) or `auto` (one alpha for all, by cross-validated
    /// held-out likelihood; docs/src/capel.md#final-models says why it is not the default).
    #[arg(long, value_parser = parse::alpha)]
    pub final_alpha: Option<Alpha>,
    /// Pseudo-count of a symmetric Dirichlet prior on every printed outcome
    /// distribution, 0 to 1e6 (0: maximum likelihood). docs/src/learning.md#support-that-shows.
    #[arg(long, default_value_t = capel::cluster::DEFAULT_PRIOR)]
    pub prior: f64,
    /// What an outcome explains: `pasula` (its literals hold afterwards, also where they
    /// already held) or `changes` (it made them true; outcomes that cannot change
    /// anything in a state are no option there). docs/src/learning.md#coverage-semantics.
    #[arg(long, default_value = "changes", value_parser = parse::coverage)]
    pub coverage: Semantics,
}

impl ModelArgs {
    /// Checks the numbers and sets them in `params`, whose clustering alpha is
    /// `params.learn.alpha` (the default of `--final-alpha`).
    pub fn apply(&self, params: &mut Params) -> Result<(), Diagnostics> {
        parse::weight("--prior", self.prior)?;
        if let Some(a) = self.final_alpha {
            parse::alpha_value("--final-alpha", a)?;
        }
        params.final_models = self.final_models;
        params.final_alpha = self.final_alpha.map_or(Some(params.learn.alpha), |f| f.0);
        params.prior = self.prior;
        params.learn.semantics = self.coverage;
        Ok(())
    }
}

/// `--planner`: how each planning decision searches.
#[derive(clap::Args, Clone, Debug)]
pub struct PlannerArg {
    /// `prada` (PRADA over every ground action, the default by measurement), `relevant`
    /// (PRADA over the actions that can matter to the goal, then over all) or
    /// `expectimax` (depth-bounded expectimax over the relevant actions). docs/src/planning.md#planning-at-scale.
    #[arg(long, default_value = PlannerKind::default().name(), value_parser = parse::planner)]
    pub planner: PlannerKind,
}
