//! Argument values shared by several verbs: the words clap parses (`--strategy`,
//! `--format`, `--alpha auto`), and the range checks every number passes where it
//! enters, each failing as a `capel::args::range` diagnostic (exit 2).

use std::fmt::Display;

use capel::cluster::{EffMode, FinalModels, Strategy};
use capel::syntax::Diagnostics;

use super::support::problem;

/// How a verb reports on standard output.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// For people.
    #[default]
    Text,
    /// One JSON document.
    Json,
}

/// `--alpha auto` or a number.
#[derive(Clone, Copy, Debug)]
pub struct Alpha(pub Option<f64>);

pub(super) fn alpha(s: &str) -> Result<Alpha, String> {
    if s == "auto" {
        return Ok(Alpha(None));
    }
    s.parse::<f64>()
        .map(|a| Alpha(Some(a)))
        .map_err(|_| format!("`{s}` is neither `auto` nor a number"))
}

pub(super) fn strategy(s: &str) -> Result<Strategy, String> {
    Strategy::parse(s).ok_or_else(|| {
        let names: Vec<&str> = Strategy::ALL.iter().map(|x| x.name()).collect();
        format!("unknown strategy `{s}`; use one of {}", names.join(", "))
    })
}

pub(super) fn final_models(s: &str) -> Result<FinalModels, String> {
    FinalModels::parse(s)
        .ok_or_else(|| format!("unknown final models `{s}`; use `nearest` or `members`"))
}

pub(super) fn coverage(s: &str) -> Result<capel::logic::Semantics, String> {
    capel::logic::Semantics::from_name(s)
        .ok_or_else(|| format!("unknown coverage semantics `{s}`; use `pasula` or `changes`"))
}

pub(super) fn planner(s: &str) -> Result<capel::plan::PlannerKind, String> {
    capel::plan::PlannerKind::from_name(s)
        .ok_or_else(|| format!("unknown planner `{s}`; use `prada`, `relevant` or `expectimax`"))
}

pub(super) fn eff(s: &str) -> Result<EffMode, String> {
    EffMode::parse(s).ok_or_else(|| format!("unknown penalty `{s}`; use `specialise` or `printed`"))
}

/// The largest penalty weight (`--alpha`, `--beta`) accepted: beyond it every literal
/// costs more than any likelihood can pay and the printed model loses precision.
pub const MAX_WEIGHT: f64 = 1e6;

/// Fails with a `capel::args::range` diagnostic naming `flag` unless `ok`.
pub(crate) fn require(
    flag: &str,
    value: impl Display,
    ok: bool,
    must: &str,
) -> Result<(), Diagnostics> {
    if ok {
        return Ok(());
    }
    Err(problem(
        "capel::args::range",
        format!("`{flag} {value}` is out of range: it must be {must}"),
        &format!("pass `{flag}` {must}"),
    ))
}

/// A finite weight in `[0, MAX_WEIGHT]`.
pub(crate) fn weight(flag: &str, x: f64) -> Result<(), Diagnostics> {
    require(
        flag,
        x,
        x.is_finite() && (0.0..=MAX_WEIGHT).contains(&x),
        "a number from 0 to 1e6",
    )
}

/// A probability strictly between 0 and 1.
pub(crate) fn open_probability(flag: &str, x: f64) -> Result<(), Diagnostics> {
    require(
        flag,
        x,
        x > 0.0 && x < 1.0,
        "a number strictly between 0 and 1",
    )
}

/// A count of at least 1.
pub(crate) fn positive(flag: &str, n: u64) -> Result<(), Diagnostics> {
    require(flag, n, n >= 1, "at least 1")
}

/// `--alpha`: a weight, or `auto`.
pub(crate) fn alpha_value(flag: &str, a: Alpha) -> Result<(), Diagnostics> {
    a.0.map_or(Ok(()), |x| weight(flag, x))
}
