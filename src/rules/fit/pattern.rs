//! The bottom of the mixture fit: the [`Pattern`]s a rule's covered examples sum into,
//! their log-likelihood, and the bit helpers over outcome masks.

/// Outcomes of one rule are tracked as bits of a `u64`.
pub const MAX_OUTCOMES: usize = 64;

/// The examples a rule covers, grouped by which of its outcomes explain them (bit `j`:
/// outcome `j`) and which are options in their before-states (`applicable`); the noise
/// outcome explains every example and is always an option. Under Pasula semantics every
/// outcome is an option everywhere (`applicable = !0`); under change semantics an
/// outcome is one only where all its literals are false, and the options renormalise:
/// `P = (sum_{j in mask} p_j + p_noise p_min) / (sum_{j in applicable} p_j + p_noise)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pattern {
    /// Bit `j`: outcome `j` explains the examples.
    pub mask: u64,
    /// Bit `j`: outcome `j` is an option in their before-states.
    pub applicable: u64,
    /// Their summed weight.
    pub weight: f64,
}

impl Pattern {
    /// Adds `weight` to the pattern `(mask, applicable)` of `patterns`, or appends it.
    pub fn accumulate(patterns: &mut Vec<Pattern>, mask: u64, applicable: u64, weight: f64) {
        match patterns
            .iter_mut()
            .find(|p| p.mask == mask && p.applicable == applicable)
        {
            Some(p) => p.weight += weight,
            None => patterns.push(Pattern {
                mask,
                applicable,
                weight: 0.0 + weight,
            }),
        }
    }

    /// A pattern in which every outcome is an option (Pasula semantics).
    pub fn new(mask: u64, weight: f64) -> Self {
        Pattern {
            mask,
            applicable: !0,
            weight,
        }
    }
}

/// The weighted log-likelihood of `patterns` under outcome probabilities `probs` and
/// noise probability `noise`: each pattern's numerator over its mask, denominator over
/// the outcomes `j < probs.len()` in `applicable` plus noise (mask bits outside
/// `applicable` are ignored: an outcome that is no option explains nothing).
pub fn mixture_log_likelihood(patterns: &[Pattern], probs: &[f64], noise: f64, p_min: f64) -> f64 {
    let low = low_bits(probs.len());
    let sum = |bits: u64| ones(bits).map(|j| probs[j]).sum::<f64>();
    patterns
        .iter()
        .filter(|p| p.weight > 0.0)
        .map(|pat| {
            let options = pat.applicable & low;
            let explained = sum(pat.mask & options) + noise * p_min;
            if explained > 0.0 {
                pat.weight * (explained / (sum(options) + noise)).ln()
            } else {
                f64::NEG_INFINITY
            }
        })
        .sum()
}

/// The bits below `k`.
pub(super) fn low_bits(k: usize) -> u64 {
    if k >= 64 { !0 } else { (1u64 << k) - 1 }
}

/// The indices of the set bits of `bits`, ascending.
pub(super) fn ones(mut bits: u64) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (bits != 0).then(|| {
            let j = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            j
        })
    })
}
