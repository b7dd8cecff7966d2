//! Monotone MM sweeps (EM under Pasula semantics): the warm start and fallback of the
//! Newton solver, and the plain long-run reference the tests compare it with.

use super::pattern::{MAX_OUTCOMES, Pattern, low_bits, ones};

/// The noise floor with more than one choice set (see [`effective_floor`]).
pub(super) const RATIO_FLOOR: f64 = 1e-12;

/// The outcome count (`k`, at most [`MAX_OUTCOMES`]) and the effective noise floor
/// ([`effective_floor`] of `floor` clamped to [0, 1]) a fit works with, or, when there
/// is nothing to fit (no weight, or a floor of 1), the fit itself: everything to noise.
pub(super) fn fit_bounds(
    patterns: &[Pattern],
    k: usize,
    floor: f64,
) -> Result<(usize, f64), (Vec<f64>, f64)> {
    let k = k.min(MAX_OUTCOMES);
    let floor = floor.clamp(0.0, 1.0);
    let total: f64 = patterns.iter().map(|p| p.weight.max(0.0)).sum();
    if total <= 0.0 || floor >= 1.0 {
        return Err((vec![0.0; k], 1.0));
    }
    Ok((k, effective_floor(patterns, k, floor)))
}

/// A plainly correct long-run reference for tests: monotone MM from an interior start
/// until no probability moves by more than `1e-15` in a sweep (or after `10^7` sweeps).
/// Under Pasula semantics the sweep is EM; under change semantics it is Hunter's (2004)
/// MM for choice models (Jensen on each numerator, the tangent on each log-denominator);
/// both maximise their surrogate exactly over the cone `p_noise >= floor / (1 - floor)
/// sum_j p_j` (see `mm_update`). Slow, especially at optima on the boundary: not for
/// production.
pub fn fit_mixture_reference(
    patterns: &[Pattern],
    k: usize,
    p_min: f64,
    floor: f64,
) -> (Vec<f64>, f64) {
    /// Stop when no probability moves by more than this in a sweep, or after so many.
    const TOLERANCE: f64 = 1e-15;
    const MAX_SWEEPS: usize = 10_000_000;
    let (k, floor) = match fit_bounds(patterns, k, floor) {
        Ok(bounds) => bounds,
        Err(fit) => return fit,
    };
    let low = low_bits(k);
    let live: Vec<(u64, u64, f64)> = patterns
        .iter()
        .filter(|p| p.weight > 0.0)
        .map(|p| (p.mask & p.applicable & low, p.applicable & low, p.weight))
        .collect();
    let mut x = even_start(live.iter().map(|&(m, _, w)| (m, w)), k, floor);
    let (mut a, mut b, mut next) = (vec![0.0; k + 1], vec![0.0; k + 1], vec![0.0; k + 1]);
    for _ in 0..MAX_SWEEPS {
        a.fill(0.0);
        b.fill(0.0);
        for &(mask, options, w) in &live {
            let explained = ones(mask).map(|j| x[j]).sum::<f64>() + p_min * x[k];
            if mask == 0 {
                a[k] += w;
            } else if explained > 0.0 {
                let r = w / explained;
                ones(mask).for_each(|j| a[j] += r * x[j]);
                a[k] += r * p_min * x[k];
            }
            let r = w / (ones(options).map(|j| x[j]).sum::<f64>() + x[k]);
            ones(options).for_each(|j| b[j] += r);
            b[k] += r;
        }
        mm_update(&a, &b, floor, &mut next);
        let change = next
            .iter()
            .zip(&x)
            .fold(0.0_f64, |c, (p, q)| c.max((p - q).abs()));
        std::mem::swap(&mut x, &mut next);
        if change < TOLERANCE {
            break;
        }
    }
    let noise = x[k];
    x.truncate(k);
    (x, noise)
}

/// `floor`, raised to [`RATIO_FLOOR`] when the patterns have more than one choice set
/// (restricted to the outcomes that explain something). There `f` is a ratio, and if
/// noise may vanish its supremum can lie where all options of some example vanish too
/// (`0 / 0`: e.g. two choice sets that share only outcomes one of them wants at 0), so
/// that no maximum and no KKT point exists. With noise at least `1e-12` every
/// denominator is positive and the maximum exists; the probabilities and likelihood
/// move by amounts of that order.
pub(super) fn effective_floor(patterns: &[Pattern], k: usize, floor: f64) -> f64 {
    let low = low_bits(k);
    let live = || patterns.iter().filter(|p| p.weight > 0.0);
    let used = live().fold(0, |u, p| u | p.mask & p.applicable & low);
    let mut options = live().map(|p| p.applicable & used);
    let first = options.next();
    if options.any(|a| Some(a) != first) {
        floor.max(RATIO_FLOOR)
    } else {
        floor
    }
}

/// The interior start of the iterations over `n_outcomes` outcomes and noise (the last
/// coordinate), from `(mask, weight)` terms: half of each weight split evenly over its
/// mask (noise for an empty mask), half uniform over the outcomes in some mask and
/// noise; noise raised to `floor` if needed.
pub(super) fn even_start(
    numer: impl Iterator<Item = (u64, f64)>,
    n_outcomes: usize,
    floor: f64,
) -> Vec<f64> {
    let mut x = vec![0.0; n_outcomes + 1];
    let mut used = 0;
    for (mask, w) in numer {
        used |= mask;
        let bits = mask.count_ones();
        if bits == 0 {
            x[n_outcomes] += w;
        } else {
            ones(mask).for_each(|j| x[j] += w / f64::from(bits));
        }
    }
    let total: f64 = x.iter().sum();
    let uniform = 1.0 / f64::from(used.count_ones() + 1);
    for (j, v) in x.iter_mut().enumerate() {
        if j == n_outcomes || used >> j & 1 == 1 {
            *v = 0.5 * *v / total + 0.5 * uniform;
        }
    }
    if x[n_outcomes] < floor {
        let scale = (1.0 - floor) / (1.0 - x[n_outcomes]);
        x.iter_mut().for_each(|v| *v *= scale);
        x[n_outcomes] = floor;
    }
    x
}

/// The exact maximiser, over the cone `x_n >= rho sum_{j<n} x_j` (`x_n` the last
/// coordinate, `rho = floor / (1 - floor)`), of the separable MM surrogate
/// `sum_j a_j log x_j - b_j x_j`, normalised to sum 1, into `out`. Lagrange: `x_j =
/// a_j / (b_j + rho mu)`, `x_n = a_n / (b_n - mu)`, `mu >= 0`; when the constraint
/// binds, noise is `floor` exactly and `mu` solves `x_n = rho sum_j x_j` (see
/// [`solve_multiplier`]). When all `b_j` are equal (EM) the proportions do not depend on
/// `mu`: the outcomes share `1 - floor` in proportion to `a_j`.
pub(super) fn mm_update(a: &[f64], b: &[f64], floor: f64, out: &mut [f64]) {
    let n = a.len() - 1;
    let rho = floor / (1.0 - floor);
    let fill = |out: &mut [f64], mu: f64| {
        for (j, v) in out[..n].iter_mut().enumerate() {
            *v = if a[j] > 0.0 {
                a[j] / (b[j] + rho * mu)
            } else {
                0.0
            };
        }
        out[..n].iter().sum::<f64>()
    };
    let mut explained = fill(out, 0.0);
    let free_noise = if a[n] > 0.0 { a[n] / b[n] } else { 0.0 };
    let noise = if free_noise >= rho * explained {
        let sum = explained + free_noise;
        if sum > 0.0 { free_noise / sum } else { 1.0 }
    } else {
        if a[n] <= 0.0 {
            explained = fill(out, b[n]);
        } else if (0..n).any(|j| a[j] > 0.0 && b[j] != b[n]) {
            explained = fill(out, solve_multiplier(a, b, rho));
        }
        floor
    };
    let scale = if explained > 0.0 {
        (1.0 - noise) / explained
    } else {
        0.0
    };
    out[..n].iter_mut().for_each(|v| *v *= scale);
    out[n] = noise;
}

/// The root in `(0, b_n)` of the increasing `phi(mu) = a_n / (b_n - mu) - rho sum_j a_j /
/// (b_j + rho mu)` (negative at 0, `+inf` at `b_n`) for [`mm_update`]: Newton steps
/// inside a shrinking bracket, bisection when a step leaves it.
fn solve_multiplier(a: &[f64], b: &[f64], rho: f64) -> f64 {
    let n = a.len() - 1;
    let (mut lo, mut hi, mut mu) = (0.0, b[n], 0.0);
    for _ in 0..200 {
        let (mut phi, mut slope) = (a[n] / (b[n] - mu), a[n] / (b[n] - mu).powi(2));
        for j in (0..n).filter(|&j| a[j] > 0.0) {
            let d = b[j] + rho * mu;
            phi -= rho * a[j] / d;
            slope += rho * rho * a[j] / (d * d);
        }
        if phi < 0.0 {
            lo = mu
        } else {
            hi = mu
        }
        let step = mu - phi / slope;
        let next = if step > lo && step < hi {
            step
        } else {
            0.5 * (lo + hi)
        };
        if next == mu || phi == 0.0 || hi <= lo {
            break;
        }
        mu = next;
    }
    mu
}
