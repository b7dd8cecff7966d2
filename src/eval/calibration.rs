//! Calibration: the model's predicted probability of each case's change against what the
//! simulator did, over the centroid test's executions, summarised as the Brier score and
//! the expected calibration error over [`BINS`] equal-width bins.
//!
//! The prediction for executing `ck(o)` in state `s` and a case "atom `a` becomes `v`":
//! the belief certain of `s` is moved through ground action `ck(o)` exactly as the
//! planner does ([`Belief::step`]), and the prediction is the probability that `a` has
//! value `v` afterwards. In a certain state that is the sum of the probabilities of the
//! uniquely covering rule instance's outcomes that set `a` to `v`; the noise outcome,
//! the rest of the outcomes and the default rule (no rule or more than one covers `s`)
//! count as no change, and an atom the model never mentions gets 0.

use serde::{Deserialize, Serialize};

use crate::logic::{State, parse_ground_atom};
use crate::plan::Planner;

/// Equal-width bins of predicted probability: bin `b` holds `[b/10, (b+1)/10)`, the last
/// also 1.0.
pub const BINS: usize = 10;

/// Sums over the (prediction, outcome) pairs that fall in one bin.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Bin {
    /// How many predictions fell in the bin.
    pub n: u64,
    /// Sum of the predicted probabilities.
    pub predicted: f64,
    /// How many of the changes happened.
    pub observed: u64,
}

/// The running sums of a calibration measurement; [`Calibration::add`] pools them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Calibration {
    /// The bins, by predicted probability.
    pub bins: [Bin; BINS],
    /// Sum of `(p - y)^2`.
    pub squared_error: f64,
}

impl Default for Calibration {
    fn default() -> Self {
        Calibration {
            bins: [Bin::default(); BINS],
            squared_error: 0.0,
        }
    }
}

/// The bin of probability `p` (clamped to [0, 1]).
pub fn bin_of(p: f64) -> usize {
    ((p.clamp(0.0, 1.0) * BINS as f64) as usize).min(BINS - 1)
}

impl Calibration {
    /// Records one prediction `p` of a change and whether it happened.
    pub fn push(&mut self, p: f64, happened: bool) {
        let p = p.clamp(0.0, 1.0);
        let y = f64::from(u8::from(happened));
        let b = &mut self.bins[bin_of(p)];
        b.n += 1;
        b.predicted += p;
        b.observed += u64::from(happened);
        self.squared_error += (p - y) * (p - y);
    }

    /// Pools another measurement into this one.
    pub fn add(&mut self, other: &Calibration) {
        for (b, o) in self.bins.iter_mut().zip(&other.bins) {
            b.n += o.n;
            b.predicted += o.predicted;
            b.observed += o.observed;
        }
        self.squared_error += other.squared_error;
    }

    /// How many pairs were recorded.
    pub fn n(&self) -> u64 {
        self.bins.iter().map(|b| b.n).sum()
    }

    /// Brier score: the mean of `(p - y)^2` (0 when empty).
    pub fn brier(&self) -> f64 {
        let n = self.n();
        if n == 0 {
            0.0
        } else {
            self.squared_error / n as f64
        }
    }

    /// Expected calibration error: `sum_b (n_b / N) |mean p_b - mean y_b|` over the
    /// non-empty bins (0 when empty).
    pub fn ece(&self) -> f64 {
        let n = self.n();
        if n == 0 {
            return 0.0;
        }
        self.bins
            .iter()
            .filter(|b| b.n > 0)
            .map(|b| (b.predicted - b.observed as f64).abs())
            .sum::<f64>()
            / n as f64
    }
}

/// The model's probability that executing ground action `action` of `planner` in
/// `state` makes `atom` (ground atom text) take value `becomes` (see the module docs).
pub fn predicted_change(
    planner: &mut Planner,
    state: &State,
    action: usize,
    atom: &str,
    becomes: bool,
) -> f64 {
    let Ok(ground) = parse_ground_atom(atom, &mut planner.symbols) else {
        return 0.0;
    };
    let before = state.holds(ground);
    let Some(index) = planner.grounding.find(ground) else {
        return f64::from(u8::from(before == becomes));
    };
    let Some(ga) = planner.grounding.actions.get(action) else {
        return f64::from(u8::from(before == becomes));
    };
    let after = planner.belief(state).step(ga);
    let q = after.0.get(index).copied().unwrap_or(0.0);
    if becomes { q } else { 1.0 - q }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_split_at_tenths_and_one_is_in_the_last() {
        assert_eq!(bin_of(0.0), 0);
        assert_eq!(bin_of(0.0999), 0);
        assert_eq!(bin_of(0.1), 1);
        assert_eq!(bin_of(0.95), 9);
        assert_eq!(bin_of(1.0), 9);
    }

    #[test]
    fn empty_measurement_scores_zero() {
        let c = Calibration::default();
        assert_eq!((c.n(), c.brier(), c.ece()), (0, 0.0, 0.0));
    }
}
