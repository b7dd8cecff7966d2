//! Rows summed into [`Pattern`]s (by mask, exactly and once per class where the weights
//! allow) and mixtures fitted to them, remembered by pattern ([`MixtureMemo`]): what
//! every trial of outcome induction evaluates.

use std::collections::BTreeMap;

use crate::logic::Lit;
use crate::rules::fit::{Pattern, fit_mixture_floor, mixture_log_likelihood};
use crate::rules::learn::types::FxMap;
use crate::rules::score::ScoreParams;

use super::rows::Row;

/// The fit of some outcomes on some patterns.
pub(super) struct Evaluated {
    /// The outcome probabilities.
    pub probs: Vec<f64>,
    /// The noise probability.
    pub noise: f64,
    /// The log-likelihood.
    pub ll: f64,
    /// The number of literals of the active outcomes.
    pub lits: f64,
}

/// Outcome probabilities and the noise probability.
type Mixture = (Vec<f64>, f64);

/// Fitted mixtures by their patterns (mask, weight bits): the fit is a function of the
/// patterns alone, and outcome induction meets the same patterns again and again (a
/// REMOVE or ADD that changes no example's mask, a coverage with the same groups).
#[derive(Default)]
pub(super) struct MixtureMemo {
    fits: FxMap<Vec<(u64, u64, u64)>, Mixture>,
}

impl MixtureMemo {
    /// [`fit_mixture_floor`] of `pats` with `k` outcomes, remembered. Outcomes in no
    /// pattern get probability 0 whatever `k` is, so the key leaves `k` out.
    fn fit(&mut self, pats: &[Pattern], k: usize, params: &ScoreParams) -> (Vec<f64>, f64) {
        let key: Vec<(u64, u64, u64)> = pats
            .iter()
            .map(|p| (p.mask, p.applicable, p.weight.to_bits()))
            .collect();
        let (probs, noise) = self.fits.entry(key).or_insert_with(|| {
            let width = pats
                .iter()
                .map(|p| 64 - p.mask.leading_zeros() as usize)
                .max()
                .unwrap_or(0);
            fit_mixture_floor(pats, width, params.p_min, params.noise_floor)
        });
        let mut out = probs.clone();
        out.resize(k, 0.0);
        (out, *noise)
    }
}

/// The rows' weights summed by mask (in row order), ordered by mask. Few distinct
/// masks: a linear scan beats a map.
fn patterns(rows: &[Row<'_>], masks: &[u64], active: u64) -> Vec<Pattern> {
    sum_by_mask(rows.iter().zip(masks).map(|(r, &m)| (m, r.weight)), active)
}

/// `(mask, weight)` pairs summed, in their order, by mask under `active`; ordered by
/// mask.
fn sum_by_mask(items: impl Iterator<Item = (u64, f64)>, active: u64) -> Vec<Pattern> {
    let mut agg: Vec<Pattern> = Vec::new();
    for (m, w) in items {
        let mask = m & active;
        match agg.iter_mut().find(|p| p.mask == mask) {
            Some(p) => p.weight += w,
            None => agg.push(Pattern {
                mask,
                applicable: !0,
                weight: 0.0 + w,
            }),
        }
    }
    agg.sort_unstable_by_key(|p| p.mask);
    agg
}

/// The patterns of one induction's rows. With positive integer weights whose total is
/// exact in a double, so that every sum is exact in any order, the rows are summed once
/// per distinct mask (`classes`, and per ADD union tried while the masks stay, by moving
/// the weight of the rows its column explains) and every pattern is summed from those
/// sums; otherwise row by row, in row order, as [`patterns`] does.
pub(super) struct Sums {
    classes: Option<Vec<Pattern>>,
    /// By union: the classes of the masks with the union's column added.
    with: BTreeMap<Vec<Lit>, Vec<Pattern>>,
}

impl Sums {
    /// The sums of `rows` with their `masks`, by class when the weights allow.
    pub fn new(rows: &[Row<'_>], masks: &[u64]) -> Self {
        const EXACT: f64 = (1u64 << f64::MANTISSA_DIGITS) as f64;
        let integral = rows
            .iter()
            .all(|r| r.weight > 0.0 && r.weight.fract() == 0.0)
            && rows.iter().map(|r| r.weight).sum::<f64>() < EXACT;
        Sums {
            classes: integral.then(|| patterns(rows, masks, !0)),
            with: BTreeMap::new(),
        }
    }

    /// After the masks changed: the classes again, and no union's.
    pub fn reclass(&mut self, rows: &[Row<'_>], masks: &[u64]) {
        if let Some(classes) = &mut self.classes {
            *classes = patterns(rows, masks, !0);
        }
        self.with.clear();
    }

    /// The patterns of `masks` under `active`.
    pub fn at(&self, rows: &[Row<'_>], masks: &[u64], active: u64) -> Vec<Pattern> {
        match &self.classes {
            Some(classes) => regroup(classes, active),
            None => patterns(rows, masks, active),
        }
    }

    /// The patterns under `active` of `masks` with outcome `j` (`union`, explaining the
    /// rows `col`) added.
    pub fn with_column(
        &mut self,
        rows: &[Row<'_>],
        masks: &[u64],
        union: &[Lit],
        col: &[u32],
        j: usize,
        active: u64,
    ) -> Vec<Pattern> {
        let Some(classes) = &self.classes else {
            let mut trial = masks.to_vec();
            for &k in col {
                trial[k as usize] |= 1 << j;
            }
            return patterns(rows, &trial, active);
        };
        let with = self.with.entry(union.to_vec()).or_insert_with(|| {
            // Outcome `j` is new, so the explained rows of each class form a class of
            // their own, with bit `j` set.
            let moved = sum_by_mask(
                col.iter()
                    .map(|&k| (masks[k as usize], rows[k as usize].weight)),
                !0,
            );
            let mut out: Vec<Pattern> = classes
                .iter()
                .filter_map(|c| {
                    let gone = moved
                        .binary_search_by_key(&c.mask, |m| m.mask)
                        .map_or(0.0, |m| moved[m].weight);
                    (c.weight > gone).then_some(Pattern {
                        mask: c.mask,
                        applicable: !0,
                        weight: c.weight - gone,
                    })
                })
                .collect();
            out.extend(moved.iter().map(|m| Pattern {
                mask: m.mask | 1 << j,
                applicable: !0,
                weight: m.weight,
            }));
            out.sort_unstable_by_key(|p| p.mask);
            out
        });
        regroup(with, active)
    }
}

/// Classes summed by their masks under `active`, ordered by mask.
fn regroup(classes: &[Pattern], active: u64) -> Vec<Pattern> {
    sum_by_mask(classes.iter().map(|c| (c.mask, c.weight)), active)
}

/// The fitted probabilities and noise of the active outcomes on patterns `pats`, their
/// log-likelihood and their number of literals.
pub(super) fn evaluate_patterns(
    pats: Vec<Pattern>,
    active: u64,
    outcomes: &[Vec<Lit>],
    params: &ScoreParams,
    memo: &mut MixtureMemo,
) -> Evaluated {
    let (probs, noise) = memo.fit(&pats, outcomes.len(), params);
    let ll = mixture_log_likelihood(&pats, &probs, noise, params.p_min);
    let lits: usize = outcomes
        .iter()
        .enumerate()
        .filter(|&(j, _)| active >> j & 1 == 1)
        .map(|(_, o)| o.len())
        .sum();
    Evaluated {
        probs,
        noise,
        ll,
        lits: lits as f64,
    }
}
