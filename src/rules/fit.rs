//! Outcome probabilities: maximise the concave weighted log-likelihood
//! `sum_e w_e log(sum_{o covers e} p_o + p_noise * p_min)` over the simplex.
//! Closed form when no example is covered by two outcomes; EM otherwise.

/// Outcomes of one rule are tracked as bits of a `u64`.
pub const MAX_OUTCOMES: usize = 64;

const EM_MAX_ITERATIONS: usize = 300;
const EM_TOLERANCE: f64 = 1e-10;

/// The examples a rule covers, grouped by which of its outcomes explain them (bit `j`:
/// outcome `j`) and which are options in their before-states (`applicable`); the noise
/// outcome explains every example and is always an option. Under Pasula semantics every
/// outcome is an option everywhere (`applicable = !0`); under change semantics an
/// outcome is one only where all its literals are false, and the options renormalise:
/// `P = (sum_{j in mask} p_j + p_noise p_min) / (sum_{j in applicable} p_j + p_noise)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pattern {
    pub mask: u64,
    pub applicable: u64,
    pub weight: f64,
}

impl Pattern {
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
/// noise probability `noise`.
pub fn mixture_log_likelihood(patterns: &[Pattern], probs: &[f64], noise: f64, p_min: f64) -> f64 {
    let mut ll = 0.0;
    for pat in patterns {
        if pat.weight <= 0.0 {
            continue;
        }
        ll += pat.weight * pattern_probability(pat.mask, probs, noise, p_min).ln();
    }
    ll
}

#[inline]
fn pattern_probability(mask: u64, probs: &[f64], noise: f64, p_min: f64) -> f64 {
    let mut p = noise * p_min;
    let mut m = mask;
    while m != 0 {
        let j = m.trailing_zeros() as usize;
        p += probs.get(j).copied().unwrap_or(0.0);
        m &= m - 1;
    }
    p
}

/// The maximum-likelihood probabilities of `k` outcomes and the noise outcome, noise at
/// least [`NOISE_FLOOR`](crate::rules::NOISE_FLOOR). With no weight at all, everything
/// goes to noise.
pub fn fit_mixture(patterns: &[Pattern], k: usize, p_min: f64) -> (Vec<f64>, f64) {
    fit_mixture_floor(patterns, k, p_min, crate::rules::NOISE_FLOOR)
}

/// [`fit_mixture`] with noise probability at least `floor` (the constrained maximum).
pub fn fit_mixture_floor(
    patterns: &[Pattern],
    k: usize,
    p_min: f64,
    floor: f64,
) -> (Vec<f64>, f64) {
    let k = k.min(MAX_OUTCOMES);
    let floor = floor.clamp(0.0, 1.0);
    let total: f64 = patterns.iter().map(|p| p.weight.max(0.0)).sum();
    if total <= 0.0 {
        return (vec![0.0; k], 1.0);
    }
    let overlapping = patterns
        .iter()
        .any(|p| p.weight > 0.0 && p.mask.count_ones() > 1);
    if !overlapping && let Some(fit) = closed_form(patterns, k, p_min, total, floor) {
        return fit;
    }
    em(patterns, k, p_min, total, floor)
}

/// Lagrange conditions with disjoint outcomes: `p_noise = W_0 / (W (1 - k' p_min))` and
/// `p_j = W_j / W - p_noise p_min`, where `k'` counts outcomes with weight. When that
/// noise is below `floor`, noise is `floor` and `p_j = W_j / l - floor p_min` with
/// `l = (W - W_0) / (1 - floor + k' floor p_min)`.
fn closed_form(
    patterns: &[Pattern],
    k: usize,
    p_min: f64,
    total: f64,
    floor: f64,
) -> Option<(Vec<f64>, f64)> {
    let mut w = vec![0.0; k];
    let mut w0 = 0.0;
    for pat in patterns.iter().filter(|p| p.weight > 0.0) {
        if pat.mask == 0 {
            w0 += pat.weight;
        } else {
            w[pat.mask.trailing_zeros() as usize] += pat.weight;
        }
    }
    let used = w.iter().filter(|&&x| x > 0.0).count() as f64;
    let denom = 1.0 - used * p_min;
    if denom <= 0.0 {
        return None;
    }
    let mut noise = w0 / (total * denom);
    let mut scale = total;
    if noise < floor {
        noise = floor;
        let explained = total - w0;
        if explained <= 0.0 {
            return None;
        }
        scale = explained / (1.0 - floor + used * floor * p_min);
    }
    let mut probs = Vec::with_capacity(k);
    for &wj in &w {
        let p = if wj > 0.0 {
            wj / scale - noise * p_min
        } else {
            0.0
        };
        if p < 0.0 {
            return None;
        }
        probs.push(p);
    }
    Some((probs, noise))
}

/// Expectation-maximisation for mixture weights: monotone, and the objective is concave,
/// so it converges to the global maximum.
/// With a floor, a step whose noise falls below it fixes noise at the floor and shares
/// `1 - floor` among the outcomes in proportion to their EM update (the EM step of the
/// problem with noise fixed).
fn em(patterns: &[Pattern], k: usize, p_min: f64, total: f64, floor: f64) -> (Vec<f64>, f64) {
    let live: Vec<Pattern> = patterns
        .iter()
        .copied()
        .filter(|p| p.weight > 0.0)
        .collect();
    // Start from each example's weight split evenly over the outcomes that explain it.
    let mut probs = vec![0.0; k];
    let mut noise = 0.0;
    for pat in &live {
        let n = pat.mask.count_ones();
        if n == 0 {
            noise += pat.weight;
            continue;
        }
        let share = pat.weight / n as f64;
        let mut m = pat.mask;
        while m != 0 {
            probs[m.trailing_zeros() as usize] += share;
            m &= m - 1;
        }
    }
    for p in probs.iter_mut() {
        *p /= total;
    }
    noise /= total;
    if noise < floor {
        let rest: f64 = probs.iter().sum();
        if rest > 0.0 {
            probs.iter_mut().for_each(|p| *p *= (1.0 - floor) / rest);
        }
        noise = floor;
    }
    let mut next = vec![0.0; k];
    for _ in 0..EM_MAX_ITERATIONS {
        next.iter_mut().for_each(|x| *x = 0.0);
        let mut next_noise = 0.0;
        for pat in &live {
            let z = pattern_probability(pat.mask, &probs, noise, p_min);
            if z <= 0.0 {
                continue;
            }
            let r = pat.weight / z;
            let mut m = pat.mask;
            while m != 0 {
                let j = m.trailing_zeros() as usize;
                next[j] += r * probs[j];
                m &= m - 1;
            }
            next_noise += r * noise * p_min;
        }
        let outcomes: f64 = next.iter().sum::<f64>();
        let mut sum = outcomes + next_noise;
        if sum <= 0.0 {
            break;
        }
        let mut v = next_noise / sum;
        if v < floor && outcomes > 0.0 {
            sum = outcomes / (1.0 - floor);
            v = floor;
        }
        let mut change: f64 = 0.0;
        for j in 0..k {
            let p = next[j] / sum;
            change = change.max((p - probs[j]).abs());
            probs[j] = p;
        }
        change = change.max((v - noise).abs());
        noise = v;
        if change < EM_TOLERANCE {
            break;
        }
    }
    (probs, noise)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pat(mask: u64, weight: f64) -> Pattern {
        Pattern::new(mask, weight)
    }

    #[test]
    fn closed_form_is_the_weighted_fraction() {
        let (p, n) = fit_mixture_floor(&[pat(1, 3.0), pat(2, 1.0)], 2, 1e-6, 0.0);
        assert!((p[0] - 0.75).abs() < 1e-9 && (p[1] - 0.25).abs() < 1e-9 && n == 0.0);
        // With a floor the noise takes it and the rest shares what is left.
        let (p, n) = fit_mixture_floor(&[pat(1, 3.0), pat(2, 1.0)], 2, 1e-6, 0.01);
        assert!(
            (n - 0.01).abs() < 1e-12 && (p[0] - 0.75 * 0.99).abs() < 1e-6,
            "{p:?} {n}"
        );
        assert!((p.iter().sum::<f64>() + n - 1.0).abs() < 1e-12);
    }

    #[test]
    fn closed_form_agrees_with_em() {
        let pats = [pat(1, 5.0), pat(2, 2.0), pat(0, 1.0)];
        let (pc, nc) = fit_mixture(&pats, 2, 0.01);
        let (pe, ne) = em(&pats, 2, 0.01, 8.0, crate::rules::NOISE_FLOOR);
        assert!(
            (pc[0] - pe[0]).abs() < 1e-6 && (pc[1] - pe[1]).abs() < 1e-6 && (nc - ne).abs() < 1e-6
        );
        let sum = pc.iter().sum::<f64>() + nc;
        assert!((sum - 1.0).abs() < 1e-12);
    }

    #[test]
    fn overlap_gives_mass_to_the_shared_outcome() {
        // Outcome 0 explains everything; outcome 1 only a subset: all mass to 0.
        let (p, n) = fit_mixture_floor(&[pat(0b11, 4.0), pat(0b01, 4.0)], 2, 1e-6, 0.0);
        assert!(p[0] > 0.999 && p[1] < 1e-3 && n < 1e-6, "{p:?} {n}");
        let (p, n) = fit_mixture(&[pat(0b11, 4.0), pat(0b01, 4.0)], 2, 1e-6);
        assert!(n >= crate::rules::NOISE_FLOOR && p[0] > 0.99, "{p:?} {n}");
    }
}
