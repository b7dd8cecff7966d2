//! The tables a report is made of: statistics per scenario, strategy and K, the
//! centroid test case by case, pooled calibration; the plots draw them.

use crate::cluster::Strategy;

use super::calibration::Calibration;

pub(super) fn strategy_rank(s: &str) -> usize {
    Strategy::ALL
        .iter()
        .position(|x| x.name() == s)
        .unwrap_or(Strategy::ALL.len())
}

/// Mean and standard error of one quantity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stat {
    pub mean: f64,
    pub se: f64,
}

/// The runs of one scenario x strategy x K, summarised.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// The scenario's name.
    pub scenario: String,
    /// The strategy's name.
    pub strategy: String,
    /// The number of actions K.
    pub k: usize,
    /// How many runs (datasets x initialisations) the summary pools.
    pub runs: usize,
    /// loss, centroid, distribution, planning.
    pub stats: [Stat; 4],
    /// Brier score and expected calibration error of the runs.
    pub calibration: [Stat; 2],
}

/// The K of the paper's Fig. 4 (centroids in the latch scenario at K = 9).
pub const FIG4_K: usize = 9;

/// Fig. 4 for one scenario: every case of the centroid test (rows) against every
/// strategy (columns), the fraction of the runs at K = [`FIG4_K`] whose centroids
/// caused it.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseTable {
    pub scenario: String,
    pub strategies: Vec<String>,
    /// Runs per strategy.
    pub runs: Vec<usize>,
    pub cases: Vec<String>,
    /// `means[case][strategy]`.
    pub means: Vec<Vec<f64>>,
}

/// The calibration of one strategy's runs on one scenario, pooled.
#[derive(Clone, Debug, PartialEq)]
pub struct Pooled {
    /// The strategy's name.
    pub strategy: String,
    /// How many runs were pooled.
    pub runs: usize,
    /// Their pooled calibration.
    pub calibration: Calibration,
}
