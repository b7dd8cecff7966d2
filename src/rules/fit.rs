//! Outcome probabilities of one rule: the maximum of the weighted log-likelihood
//! `f(p) = sum_i w_i log(P_i)`, `P_i = (sum_{j in mask_i} p_j + p_noise p_min) /
//! (sum_{j in applicable_i} p_j + p_noise)`, over `p_j >= 0`, `p_noise >= floor`,
//! `sum_j p_j + p_noise = 1` (see [`Pattern`]).
//!
//! **Reduction.** Outcomes that explain nothing get 0 (at every KKT point they are 0);
//! outcomes that explain the same examples and are options in the same choice sets
//! ("ties") are one variable whose mass they share equally (`f` sees only their sum;
//! monotone EM from an even split ends there too). Disjoint masks with one choice set
//! (Pasula semantics) have a closed form.
//!
//! **Solver.** Otherwise 4 monotone MM sweeps from an even split, then an active-set
//! Newton method on the simplex: Newton steps in the face of the free coordinates
//! (dense reduced Hessian, Jacobi-scaled Cholesky, shifted where not negative
//! definite), a coordinate that reaches its bound is fixed there, a bound one whose
//! multiplier has the wrong sign is released by a step towards its vertex. Steps pass
//! an Armijo test, or (concave case) keep ascending to their end, or are exact Newton
//! steps inside the self-concordance region. It stops on the KKT test: some multiplier
//! `l` has `|g_j - l| <= 1e-10 s_j` for every free coordinate and `g_j - l <= 1e-10 s_j`
//! for every coordinate at its bound (`g = grad f`, `s_j` the sum of the absolute terms
//! of `g_j`, i.e. the scale of its rounding error). If Newton has not passed after
//! `100 + 10 n` iterations for `n` variables (seen only with several choice sets and a
//! floor of at most `1e-9`, where optima span many scales), rounds of 50 monotone MM
//! sweeps, each followed by a fresh Newton attempt, run until it passes; a last cap
//! (10^6 sweeps) only guarantees termination.
//!
//! **Guarantees.** `f` is homogeneous of degree 0 in `(p, p_noise)`. Under Pasula
//! semantics (`applicable = !0`) every denominator is 1 and `f` is concave: the KKT
//! point is the global maximum. It is unique unless outcome columns are linearly
//! dependent on the optimal face; then the data do not determine the probabilities and
//! one maximiser is returned (deterministically). Under change semantics (at most one
//! outcome per mask) with `p_min = 0`, `f(exp theta) = sum_i w_i (theta_{j_i} -
//! logsumexp_{applicable_i} theta)` is a Luce choice model, concave in `theta = log p`:
//! again the global maximum. With `p_min > 0` each numerator `log(e^theta_j + p_min
//! e^theta_noise)` is convex in `theta` and `-log(denominator)` is convex in `p`, so `f`
//! is concave in neither parametrisation: the fit is a KKT point reached by monotone
//! ascent from an even split (the non-concave term has relative size `p_min p_noise /
//! p_j`, negligible unless `p_j` is that small). With several choice sets the noise
//! floor is at least `1e-12` (see [`effective_floor`]), without which a maximum need
//! not exist.
//!
//! An example that no outcome explains contributes `w log(p_noise p_min)`; `log p_min`
//! is a constant, so with `p_min = 0` the fit is the limit `p_min -> 0` (where
//! [`mixture_log_likelihood`] is `-inf`).

/// Outcomes of one rule are tracked as bits of a `u64`.
pub const MAX_OUTCOMES: usize = 64;

/// Relative tolerance of the KKT test (see the module docs).
const KKT_TOLERANCE: f64 = 1e-10;
/// MM sweeps before Newton: they put small coordinates on the right scale at once.
const WARM_SWEEPS: usize = 4;
/// Newton iterations before the MM fallback takes over, plus 10 per coordinate (each
/// iteration fixes or releases at most one bound).
const NEWTON_MAX_ITERATIONS: usize = 100;
/// Newton iterations of each retry in the fallback.
const NEWTON_RETRY_ITERATIONS: usize = 20;
/// MM sweeps between two Newton retries in the fallback.
const MM_SWEEPS: usize = 50;
/// Fallback rounds before giving up with the last point (only guarantees termination).
const FALLBACK_ROUNDS: usize = 20_000;
/// Sufficient increase of the Armijo line search, and its number of halvings.
const ARMIJO: f64 = 1e-4;
const LINE_SEARCH_STEPS: usize = 60;
/// Relative rounding level of `f`: a step whose predicted gain is below it is accepted
/// unless `f` falls by more (near the optimum `f` cannot resolve a Newton step).
const ROUNDING: f64 = 1e-13;
/// The noise floor with more than one choice set (see [`effective_floor`]).
const RATIO_FLOOR: f64 = 1e-12;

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

/// The maximum-likelihood probabilities of `k` outcomes and the noise outcome, noise at
/// least [`NOISE_FLOOR`](crate::rules::NOISE_FLOOR). With no weight at all, everything
/// goes to noise.
pub fn fit_mixture(patterns: &[Pattern], k: usize, p_min: f64) -> (Vec<f64>, f64) {
    fit_mixture_floor(patterns, k, p_min, crate::rules::NOISE_FLOOR)
}

/// [`fit_mixture`] with noise probability at least `floor`: the constrained maximum,
/// to the KKT test of the module docs.
pub fn fit_mixture_floor(
    patterns: &[Pattern],
    k: usize,
    p_min: f64,
    floor: f64,
) -> (Vec<f64>, f64) {
    let k = k.min(MAX_OUTCOMES);
    let floor = floor.clamp(0.0, 1.0);
    let total: f64 = patterns.iter().map(|p| p.weight.max(0.0)).sum();
    if total <= 0.0 || floor >= 1.0 {
        return (vec![0.0; k], 1.0);
    }
    let floor = effective_floor(patterns, k, floor);
    let problem = Problem::new(patterns, k, p_min, floor);
    let x = problem.closed_form().unwrap_or_else(|| problem.solve());
    problem.expand(&x, k)
}

/// A plainly correct long-run reference for tests: monotone MM from an interior start
/// until no probability moves by more than `1e-15` in a sweep (or after `10^7` sweeps).
/// Under Pasula semantics the sweep is EM; under change semantics it is Hunter's (2004)
/// MM for choice models (Jensen on each numerator, the tangent on each log-denominator);
/// both maximise their surrogate exactly over the cone `p_noise >= floor / (1 - floor)
/// sum_j p_j` (see [`mm_update`]). Slow, especially at optima on the boundary: not for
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
    let k = k.min(MAX_OUTCOMES);
    let floor = floor.clamp(0.0, 1.0);
    let total: f64 = patterns.iter().map(|p| p.weight.max(0.0)).sum();
    if total <= 0.0 || floor >= 1.0 {
        return (vec![0.0; k], 1.0);
    }
    let floor = effective_floor(patterns, k, floor);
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
fn effective_floor(patterns: &[Pattern], k: usize, floor: f64) -> f64 {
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

/// The bits below `k`.
fn low_bits(k: usize) -> u64 {
    if k >= 64 { !0 } else { (1u64 << k) - 1 }
}

/// The indices of the set bits of `bits`, ascending.
fn ones(mut bits: u64) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (bits != 0).then(|| {
            let j = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            j
        })
    })
}

/// The interior start of the iterations over `n_outcomes` outcomes and noise (the last
/// coordinate), from `(mask, weight)` terms: half of each weight split evenly over its
/// mask (noise for an empty mask), half uniform over the outcomes in some mask and
/// noise; noise raised to `floor` if needed.
fn even_start(numer: impl Iterator<Item = (u64, f64)>, n_outcomes: usize, floor: f64) -> Vec<f64> {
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
fn mm_update(a: &[f64], b: &[f64], floor: f64, out: &mut [f64]) {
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

/// `sum_{g in bits} x_g + noise x_noise`, weighted: one log term of the objective.
struct Term {
    bits: u64,
    noise: f64,
    weight: f64,
}

impl Term {
    /// The term's linear form at `x` (noise is the last coordinate).
    fn value(&self, x: &[f64]) -> f64 {
        ones(self.bits).map(|g| x[g]).sum::<f64>() + self.noise * x[x.len() - 1]
    }

    /// Calls `f(i, coefficient)` for every coordinate in the linear form.
    fn for_each(&self, n: usize, mut f: impl FnMut(usize, f64)) {
        ones(self.bits).for_each(|g| f(g, 1.0));
        if self.noise != 0.0 {
            f(n - 1, self.noise);
        }
    }
}

/// Adds `weight` to the term with these `bits`, or appends one.
fn merge(terms: &mut Vec<Term>, bits: u64, weight: f64) {
    match terms.iter_mut().find(|t| t.bits == bits) {
        Some(t) => t.weight += weight,
        None => terms.push(Term {
            bits,
            noise: 1.0,
            weight,
        }),
    }
}

/// What the KKT test asks for next.
enum Status {
    Converged,
    /// The free coordinates are not yet stationary: a Newton step.
    Step,
    /// Stationary in the face, but this bound coordinate wants to grow.
    Release(usize),
}

/// Scratch space of the iterations, carved from one buffer: gradient, its scale (sum
/// of its absolute terms), search direction, trial point, Hessian (row-major), and the
/// reduced system (right-hand side, Jacobi scaling, matrix, Cholesky factor). An MM
/// sweep keeps its `a` and `b` in `grad` and `scale`.
struct Work<'a> {
    grad: &'a mut [f64],
    scale: &'a mut [f64],
    dir: &'a mut [f64],
    trial: &'a mut [f64],
    rhs: &'a mut [f64],
    jacobi: &'a mut [f64],
    hess: &'a mut [f64],
    reduced: &'a mut [f64],
    factor: &'a mut [f64],
}

impl<'a> Work<'a> {
    /// The buffer length for `n` coordinates.
    fn size(n: usize) -> usize {
        6 * n + 3 * n * n
    }

    /// The scratch space for `n` coordinates, from a buffer of [`Work::size`].
    fn new(buf: &'a mut [f64], n: usize) -> Self {
        let (grad, buf) = buf.split_at_mut(n);
        let (scale, buf) = buf.split_at_mut(n);
        let (dir, buf) = buf.split_at_mut(n);
        let (trial, buf) = buf.split_at_mut(n);
        let (rhs, buf) = buf.split_at_mut(n);
        let (jacobi, buf) = buf.split_at_mut(n);
        let (hess, buf) = buf.split_at_mut(n * n);
        let (reduced, factor) = buf.split_at_mut(n * n);
        Work {
            grad,
            scale,
            dir,
            trial,
            rhs,
            jacobi,
            hess,
            reduced,
            factor,
        }
    }
}

/// The reduced problem: `f(x) = sum_numer w log(N(x)) - sum_denom w log(D(x))` over
/// variables `x` = merged outcome groups, then noise; `x >= lower`, `sum x = 1`.
struct Problem {
    numer: Vec<Term>,
    denom: Vec<Term>,
    /// The outcomes (bits) of each group.
    groups: Vec<u64>,
    p_min: f64,
    floor: f64,
    total: f64,
    min_weight: f64,
}

impl Problem {
    /// Merges equal masks and equal choice sets, drops the outcomes that explain nothing
    /// and merges outcomes with identical columns (see the module docs).
    fn new(patterns: &[Pattern], k: usize, p_min: f64, floor: f64) -> Self {
        let low = low_bits(k);
        let live = || patterns.iter().filter(|p| p.weight > 0.0);
        let mut numer = Vec::with_capacity(patterns.len());
        live().for_each(|p| merge(&mut numer, p.mask & p.applicable & low, p.weight));
        let used = numer.iter().fold(0, |u, t| u | t.bits);
        let mut denom = Vec::with_capacity(patterns.len());
        live().for_each(|p| merge(&mut denom, p.applicable & used, p.weight));
        // An outcome's column: the terms it is in, as bits.
        let words = (numer.len() + denom.len()).div_ceil(64);
        let mut columns = vec![0u64; k * words];
        for (u, t) in numer.iter().chain(&denom).enumerate() {
            ones(t.bits).for_each(|j| columns[j * words + u / 64] |= 1 << (u % 64));
        }
        let column = |j: usize| &columns[j * words..(j + 1) * words];
        let mut groups: Vec<u64> = Vec::with_capacity(k);
        let mut group_of = [0; MAX_OUTCOMES];
        for j in ones(used) {
            let same = |g: &u64| column(g.trailing_zeros() as usize) == column(j);
            group_of[j] = groups.iter().position(same).unwrap_or(groups.len());
            match groups.get_mut(group_of[j]) {
                Some(g) => *g |= 1 << j,
                None => groups.push(1 << j),
            }
        }
        for t in numer.iter_mut().filter(|t| t.bits != 0) {
            t.noise = p_min;
        }
        for t in numer.iter_mut().chain(&mut denom) {
            t.bits = ones(t.bits).fold(0, |acc, j| acc | 1 << group_of[j]);
        }
        Problem {
            total: numer.iter().map(|t| t.weight).sum(),
            min_weight: numer.iter().map(|t| t.weight).fold(f64::INFINITY, f64::min),
            numer,
            denom,
            groups,
            p_min,
            floor,
        }
    }

    /// The lower bound of coordinate `i`: `floor` for noise, 0 for the outcomes.
    fn lower(&self, i: usize) -> f64 {
        if i == self.groups.len() {
            self.floor
        } else {
            0.0
        }
    }

    /// The fitted outcome probabilities (each group's mass split evenly) and noise.
    fn expand(&self, x: &[f64], k: usize) -> (Vec<f64>, f64) {
        let mut probs = vec![0.0; k];
        for (&g, &v) in self.groups.iter().zip(x) {
            ones(g).for_each(|j| probs[j] = v / f64::from(g.count_ones()));
        }
        (probs, x[self.groups.len()])
    }

    /// Disjoint masks and one choice set (Pasula semantics) have closed-form Lagrange
    /// conditions: `p_noise = W_0 / (W (1 - k p_min))`, `p_j = W_j / W - p_noise p_min`
    /// (`k` outcomes with weight, `W_0` the unexplained weight). `f` is concave, so if
    /// that noise is below `floor` the floor binds at the constrained maximum: noise
    /// `floor`, `p_j = W_j / l - floor p_min` with `l = (W - W_0) / (1 - floor + k floor
    /// p_min)`. `None` if some `p_j` would be negative (then it is at 0).
    fn closed_form(&self) -> Option<Vec<f64>> {
        if self.denom.len() != 1 || self.numer.iter().any(|t| t.bits.count_ones() > 1) {
            return None;
        }
        let k = self.groups.len();
        let mut x = vec![0.0; k + 1];
        for t in &self.numer {
            let i = if t.bits == 0 {
                k
            } else {
                t.bits.trailing_zeros() as usize
            };
            x[i] += t.weight;
        }
        let (total, w0) = (self.total, x[k]);
        let spread = k as f64 * self.p_min;
        let mut noise = w0 / (total * (1.0 - spread));
        let mut scale = total;
        if noise < self.floor {
            noise = self.floor;
            scale = (total - w0) / (1.0 - self.floor + spread * self.floor);
        }
        for v in &mut x[..k] {
            *v = *v / scale - noise * self.p_min;
        }
        x[k] = noise;
        (spread < 1.0 && x[..k].iter().all(|&v| v >= 0.0)).then_some(x)
    }

    /// `f(x)`, `-inf` where an example has probability 0.
    fn objective(&self, x: &[f64]) -> f64 {
        let mut f = 0.0;
        for t in &self.numer {
            let v = t.value(x);
            if v <= 0.0 {
                return f64::NEG_INFINITY;
            }
            f += t.weight * v.ln();
        }
        (self.denom.iter()).fold(f, |f, t| f - t.weight * t.value(x).ln())
    }

    /// The gradient of `f` at `x` and its scale.
    fn gradient(&self, x: &[f64], grad: &mut [f64], scale: &mut [f64]) {
        let n = x.len();
        grad.fill(0.0);
        scale.fill(0.0);
        for (terms, sign) in [(&self.numer, 1.0), (&self.denom, -1.0)] {
            for t in terms {
                let r = t.weight / t.value(x);
                t.for_each(n, |i, a| {
                    grad[i] += sign * r * a;
                    scale[i] += r * a;
                });
            }
        }
    }

    /// The Hessian of `f` at `x`, into `w`, up to multiples of `11'` (which vanish in
    /// every feasible direction): one choice set containing everything (Pasula
    /// semantics) contributes nothing.
    fn hessian(&self, x: &[f64], w: &mut Work) {
        let n = x.len();
        w.hess.fill(0.0);
        let denom: &[Term] = if self.denom.len() > 1 {
            &self.denom
        } else {
            &[]
        };
        for (terms, sign) in [(&self.numer[..], 1.0), (denom, -1.0)] {
            for t in terms {
                let v = t.value(x);
                let q = -sign * t.weight / (v * v);
                t.for_each(n, |i, a| {
                    t.for_each(n, |j, b| w.hess[i * n + j] += q * a * b)
                });
            }
        }
    }

    /// One MM sweep (EM under Pasula semantics) from `x`, see [`mm_update`].
    fn mm_step(&self, x: &mut [f64], w: &mut Work) {
        let n = x.len();
        w.grad.fill(0.0);
        w.scale.fill(0.0);
        for t in &self.numer {
            let v = t.value(x);
            if v > 0.0 {
                let r = t.weight / v;
                t.for_each(n, |i, c| w.grad[i] += r * c * x[i]);
            }
        }
        for t in &self.denom {
            let r = t.weight / t.value(x);
            t.for_each(n, |i, c| w.scale[i] += r * c);
        }
        mm_update(w.grad, w.scale, self.floor, w.trial);
        x.copy_from_slice(w.trial);
    }

    /// [`WARM_SWEEPS`] MM sweeps from an even split, then Newton; if that has not passed
    /// the KKT test after [`NEWTON_MAX_ITERATIONS`] `+ 10 n`, rounds of [`MM_SWEEPS`]
    /// monotone MM sweeps, each followed by a short Newton retry, until it passes.
    fn solve(&self) -> Vec<f64> {
        let n = self.groups.len() + 1;
        let numer = self.numer.iter().map(|t| (t.bits, t.weight));
        let mut x = even_start(numer, n - 1, self.floor);
        let mut buf = vec![0.0; Work::size(n)];
        let mut w = Work::new(&mut buf, n);
        for _ in 0..WARM_SWEEPS {
            self.mm_step(&mut x, &mut w);
        }
        if self.newton(&mut x, &mut w, NEWTON_MAX_ITERATIONS + 10 * n) {
            return x;
        }
        for _ in 0..FALLBACK_ROUNDS {
            for _ in 0..MM_SWEEPS {
                self.mm_step(&mut x, &mut w);
            }
            if self.newton(&mut x, &mut w, NEWTON_RETRY_ITERATIONS) {
                break;
            }
        }
        x
    }

    /// At most `iterations` active-set Newton iterations from `x`; `true` once `x`
    /// passes the KKT test, `false` if out of iterations or no ascent step is found.
    fn newton(&self, x: &mut [f64], w: &mut Work, iterations: usize) -> bool {
        let (mut f, mut fresh) = (None, false);
        for _ in 0..iterations {
            if !fresh {
                self.gradient(x, w.grad, w.scale);
            }
            let status = self.status(x, w);
            if !matches!(status, Status::Converged) {
                self.hessian(x, w);
            }
            let (t0, exact) = match status {
                Status::Converged => return true,
                Status::Step => match self.newton_direction(x, w) {
                    Some(exact) => (1.0, exact),
                    None => return false,
                },
                Status::Release(j) => (self.vertex_direction(x, w, j), false),
            };
            let slope: f64 = w.dir.iter().zip(w.grad.iter()).map(|(a, b)| a * b).sum();
            let trusted = exact && self.denom.len() == 1 && slope <= self.min_weight / 16.0;
            let step = (slope > 0.0).then(|| self.line_search(x, w, (t0, trusted), &mut f, slope));
            match step.flatten() {
                Some(gradient) => fresh = gradient,
                None => return false,
            }
        }
        false
    }

    /// The KKT test: the multipliers `l` that fit every free coordinate, `[lo, hi]`,
    /// must be non-empty, and no bound coordinate may exceed `hi`.
    fn status(&self, x: &[f64], w: &Work) -> Status {
        let (g, s) = (&w.grad, &w.scale);
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for i in (0..x.len()).filter(|&i| x[i] > self.lower(i)) {
            lo = lo.max(g[i] - KKT_TOLERANCE * s[i]);
            hi = hi.min(g[i] + KKT_TOLERANCE * s[i]);
        }
        if lo > hi {
            return Status::Step;
        }
        let mut release = Status::Converged;
        let mut worst = 0.0;
        for i in (0..x.len()).filter(|&i| x[i] <= self.lower(i)) {
            let excess = (g[i] - KKT_TOLERANCE * s[i] - hi) / s[i];
            if excess > worst {
                (worst, release) = (excess, Status::Release(i));
            }
        }
        release
    }

    /// The Newton direction in the face of the free coordinates, keeping `sum x = 1`:
    /// the free coordinate `r` with most room is eliminated (`d_r = -sum_i d_i`) and
    /// the reduced system `-(Z'HZ) y = Z'g` solved by [`solve_positive`]; whether that
    /// needed no shift (an exact Newton step).
    fn newton_direction(&self, x: &[f64], w: &mut Work) -> Option<bool> {
        let n = x.len();
        let room = |i: usize| x[i] - self.lower(i);
        let free = (0..n).filter(|&i| room(i) > 0.0);
        let r = free.max_by(|&i, &j| room(i).total_cmp(&room(j)))?;
        let mut idx = [0; MAX_OUTCOMES + 1];
        let mut m = 0;
        for i in (0..n).filter(|&i| i != r && room(i) > 0.0) {
            idx[m] = i;
            m += 1;
        }
        let idx = &idx[..m];
        let h = |i: usize, j: usize| w.hess[i * n + j];
        for (p, &i) in idx.iter().enumerate() {
            w.rhs[p] = w.grad[i] - w.grad[r];
            for (q, &j) in idx.iter().enumerate() {
                w.reduced[p * m + q] = -(h(i, j) - h(i, r) - h(r, j) + h(r, r));
            }
        }
        let (a, l) = (&mut w.reduced[..m * m], &mut w.factor[..m * m]);
        let exact = solve_positive(a, &mut w.rhs[..m], &mut w.jacobi[..m], l)?;
        w.dir.fill(0.0);
        for (&i, &v) in idx.iter().zip(w.rhs.iter()) {
            w.dir[i] = v;
            w.dir[r] -= v;
        }
        Some(exact)
    }

    /// The direction that releases bound coordinate `j`: towards the vertex where `j`
    /// has all the free mass; returns the one-dimensional Newton step as first trial.
    fn vertex_direction(&self, x: &[f64], w: &mut Work, j: usize) -> f64 {
        let n = x.len();
        for (i, d) in w.dir.iter_mut().enumerate() {
            *d = self.lower(i) - x[i];
        }
        w.dir[j] += 1.0 - self.floor;
        let slope: f64 = w.dir.iter().zip(w.grad.iter()).map(|(a, b)| a * b).sum();
        let mut curvature = 0.0;
        for (i, a) in w.dir.iter().enumerate() {
            let row = &w.hess[i * n..(i + 1) * n];
            curvature += a * row
                .iter()
                .zip(w.dir.iter())
                .map(|(h, b)| h * b)
                .sum::<f64>();
        }
        if curvature < 0.0 {
            (slope / -curvature).min(1.0)
        } else {
            1.0
        }
    }

    /// Backtracking along `w.dir` from `t0`, clipped where the first coordinate reaches
    /// its bound (which is then set exactly); moves `x`, with `f` its value (`None`: not
    /// evaluated), and says whether `w.grad` is the gradient there. A step is taken if
    /// it passes the Armijo test, or, in the concave case, if `f` still increases along
    /// `w.dir` at its end (then it increased all the way). A `trusted` step is an exact
    /// Newton step of the concave case with decrement `slope / min_weight < 1/16`:
    /// `-f / min_weight` is self-concordant, so the full step stays in the domain and
    /// passes the Armijo test (Boyd & Vandenberghe 2004, 9.6.4); it is taken at once.
    fn line_search(
        &self,
        x: &mut [f64],
        w: &mut Work,
        (t0, trusted): (f64, bool),
        f: &mut Option<f64>,
        slope: f64,
    ) -> Option<bool> {
        let (mut t_max, mut block) = (f64::INFINITY, None);
        for (i, &v) in w.dir.iter().enumerate() {
            let room = x[i] - self.lower(i);
            if v < 0.0 && room < -v * t_max {
                (t_max, block) = (room / -v, Some(i));
            }
        }
        let concave = self.denom.len() == 1;
        let mut t = t0.min(t_max);
        for _ in 0..LINE_SEARCH_STEPS {
            for (i, v) in w.trial.iter_mut().enumerate() {
                *v = (x[i] + t * w.dir[i]).max(self.lower(i));
            }
            if let Some(i) = block.filter(|_| t == t_max) {
                w.trial[i] = self.lower(i);
            }
            self.renormalise(w.trial);
            let accept = if trusted && t == 1.0 {
                Some((None, false))
            } else if concave && self.ascending(w) {
                Some((None, true))
            } else {
                let f0 = *f.get_or_insert_with(|| self.objective(x));
                let ft = self.objective(w.trial);
                let level = ROUNDING * (f0.abs() + self.total);
                let gain = ft >= f0 + ARMIJO * t * slope;
                (gain || (t * slope <= level && ft >= f0 - level)).then_some((Some(ft), false))
            };
            if let Some((ft, gradient)) = accept {
                *f = ft;
                x.copy_from_slice(w.trial);
                return Some(gradient);
            }
            t *= 0.5;
        }
        None
    }

    /// Whether `f` increases along `w.dir` at `w.trial` (its gradient, into `w.grad`).
    fn ascending(&self, w: &mut Work) -> bool {
        self.gradient(w.trial, w.grad, w.scale);
        let slope: f64 = w.dir.iter().zip(w.grad.iter()).map(|(a, b)| a * b).sum();
        slope >= 0.0 && self.numer.iter().all(|t| t.value(w.trial) > 0.0)
    }

    /// Puts the rounding error of `sum x = 1` on the free coordinate with most room.
    fn renormalise(&self, x: &mut [f64]) {
        let sum: f64 = x.iter().sum();
        let room = |i: usize| x[i] - self.lower(i);
        if let Some(r) = (0..x.len()).max_by(|&i, &j| room(i).total_cmp(&room(j))) {
            x[r] += 1.0 - sum;
        }
    }
}

/// Solves `a y = b` in place (`y` into `b`) for a symmetric `a` (row-major, overwritten)
/// that should be positive definite: Jacobi scaling (into `s`), then Cholesky (into
/// `l`) with a growing diagonal shift while it fails (not positive definite, or
/// singular), so that `b'y > 0`. Whether no shift was needed; `None` only if even huge
/// shifts fail (non-finite input).
fn solve_positive(a: &mut [f64], b: &mut [f64], s: &mut [f64], l: &mut [f64]) -> Option<bool> {
    let m = b.len();
    for (i, v) in s.iter_mut().enumerate() {
        let d = a[i * m + i].abs();
        *v = if d > 0.0 { 1.0 / d.sqrt() } else { 1.0 };
    }
    for i in 0..m {
        b[i] *= s[i];
        for j in 0..m {
            a[i * m + j] *= s[i] * s[j];
        }
    }
    let mut shift = 0.0;
    for _ in 0..40 {
        if cholesky(a, m, shift, l) {
            cholesky_solve(l, m, b);
            b.iter_mut().zip(s.iter()).for_each(|(v, w)| *v *= w);
            return Some(shift == 0.0);
        }
        shift = if shift == 0.0 { 1e-10 } else { shift * 100.0 };
    }
    None
}

/// The lower Cholesky factor `L` of `a + shift I` (`m x m`, row-major) into `l`, with
/// the reciprocals of its diagonal on the diagonal; `false` if a pivot is not clearly
/// positive (relative to the unit diagonal after scaling).
fn cholesky(a: &[f64], m: usize, shift: f64, l: &mut [f64]) -> bool {
    for i in 0..m {
        for j in 0..=i {
            let dot: f64 = (0..j).map(|p| l[i * m + p] * l[j * m + p]).sum();
            let v = a[i * m + j] - dot;
            if i == j {
                let v = v + shift;
                if v.is_nan() || v <= 1e-12 {
                    return false;
                }
                l[i * m + i] = 1.0 / v.sqrt();
            } else {
                l[i * m + j] = v * l[j * m + j];
            }
        }
    }
    true
}

/// Solves `L L' z = b` in place by forward and back substitution (`l` from
/// [`cholesky`]).
fn cholesky_solve(l: &[f64], m: usize, b: &mut [f64]) {
    for i in 0..m {
        let dot: f64 = (0..i).map(|p| l[i * m + p] * b[p]).sum();
        b[i] = (b[i] - dot) * l[i * m + i];
    }
    for i in (0..m).rev() {
        let dot: f64 = (i + 1..m).map(|p| l[p * m + i] * b[p]).sum();
        b[i] = (b[i] - dot) * l[i * m + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A Pasula-semantics pattern.
    fn pat(mask: u64, weight: f64) -> Pattern {
        Pattern::new(mask, weight)
    }

    /// A change-semantics pattern.
    fn opt(mask: u64, applicable: u64, weight: f64) -> Pattern {
        Pattern {
            mask,
            applicable,
            weight,
        }
    }

    /// A tiny seeded xorshift generator.
    struct Rng(u64);

    impl Rng {
        /// The next state.
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }

        /// Below `n`.
        fn below(&mut self, n: u64) -> u64 {
            self.next() % n
        }

        /// A count-like or a fractional weight.
        fn weight(&mut self) -> f64 {
            if self.below(2) == 0 {
                (1 + self.below(30)) as f64
            } else {
                (self.next() >> 11) as f64 / (1u64 << 53) as f64 * 10.0 + 1e-3
            }
        }

        /// `k` (up to 20 in one case out of ten) and a pattern count up to 40.
        fn size(&mut self, case: usize) -> (usize, usize) {
            let k = if case.is_multiple_of(10) {
                14 + self.below(7)
            } else {
                1 + self.below(13)
            };
            (k as usize, 1 + self.below(40) as usize)
        }

        /// One of `values`.
        fn pick(&mut self, values: &[f64]) -> f64 {
            values[self.below(values.len() as u64) as usize]
        }
    }

    /// Random Pasula patterns over `k` outcomes.
    fn pasula(rng: &mut Rng, k: usize, n: usize) -> Vec<Pattern> {
        let density = 1 + rng.below(4);
        (0..n)
            .map(|_| {
                let mut mask = 0;
                for j in 0..k {
                    if rng.below(8) < density {
                        mask |= 1 << j;
                    }
                }
                if rng.below(10) == 0 {
                    mask = 0;
                }
                pat(mask, rng.weight())
            })
            .collect()
    }

    /// Random change-semantics patterns: a few before-state kinds (choice sets, usually
    /// with the empty outcome 0), each example explained by one option or by noise.
    fn change(rng: &mut Rng, k: usize, n: usize) -> Vec<Pattern> {
        let kinds: Vec<u64> = (0..1 + rng.below(4))
            .map(|_| {
                let set = rng.next() & low_bits(k);
                if rng.below(5) == 0 { set } else { set | 1 }
            })
            .collect();
        (0..n)
            .map(|_| {
                let options = kinds[rng.below(kinds.len() as u64) as usize];
                let count = u64::from(options.count_ones());
                let mask = match rng.below(count + 1) {
                    0 => 0,
                    i => ones(options).nth(i as usize - 1).map_or(0, |j| 1 << j),
                };
                // Bits above `k` do not matter.
                opt(mask, options | !low_bits(k) & rng.next(), rng.weight())
            })
            .collect()
    }

    /// The log-likelihood without the constant `log p_min` of unexplained examples.
    fn objective(pats: &[Pattern], probs: &[f64], noise: f64, p_min: f64) -> f64 {
        let low = low_bits(probs.len());
        let sum = |bits: u64| ones(bits).map(|j| probs[j]).sum::<f64>();
        (pats.iter().filter(|p| p.weight > 0.0))
            .map(|p| {
                let options = p.applicable & low;
                let mask = p.mask & options;
                let c = if mask == 0 { 1.0 } else { p_min };
                p.weight * ((sum(mask) + c * noise) / (sum(options) + noise)).ln()
            })
            .sum()
    }

    /// Gradient, its scale and Hessian of [`objective`] over the `k` outcomes and noise,
    /// from the raw patterns (independently of the solver).
    fn raw_derivatives(
        pats: &[Pattern],
        k: usize,
        p_min: f64,
        (probs, noise): &(Vec<f64>, f64),
    ) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (low, n) = (low_bits(k), k + 1);
        let (mut g, mut s, mut h) = (vec![0.0; n], vec![0.0; n], vec![0.0; n * n]);
        for p in pats.iter().filter(|p| p.weight > 0.0) {
            let options = p.applicable & low;
            let mask = p.mask & options;
            let c = if mask == 0 { 1.0 } else { p_min };
            let num = ones(mask).map(|j| probs[j]).sum::<f64>() + c * noise;
            let den = ones(options).map(|j| probs[j]).sum::<f64>() + noise;
            let coef = |j: usize| match j == k {
                true => (c, 1.0),
                false => (
                    f64::from(mask >> j & 1 == 1),
                    f64::from(options >> j & 1 == 1),
                ),
            };
            for i in 0..n {
                let (ai, di) = coef(i);
                g[i] += p.weight * (ai / num - di / den);
                s[i] += p.weight * (ai / num + di / den);
                for j in 0..n {
                    let (aj, dj) = coef(j);
                    h[i * n + j] += p.weight * (di * dj / (den * den) - ai * aj / (num * num));
                }
            }
        }
        (g, s, h)
    }

    /// The KKT test on the raw outcomes with relative tolerance 1e-8 (coordinates up
    /// to `zero` above their bound count as at it), plus feasibility.
    fn kkt(
        pats: &[Pattern],
        k: usize,
        p_min: f64,
        floor: f64,
        zero: f64,
        fit: &(Vec<f64>, f64),
    ) -> bool {
        let floor = effective_floor(pats, k, floor);
        let (probs, noise) = fit;
        let (g, s, _) = raw_derivatives(pats, k, p_min, fit);
        let at_bound = |j: usize| {
            if j == k {
                *noise <= floor + zero
            } else {
                probs[j] <= zero
            }
        };
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for j in 0..=k {
            lo = lo.max(g[j] - 1e-8 * s[j]);
            if !at_bound(j) {
                hi = hi.min(g[j] + 1e-8 * s[j]);
            }
        }
        let feasible = probs.iter().all(|&p| p >= 0.0) && *noise >= floor;
        let sum = probs.iter().sum::<f64>() + noise;
        lo <= hi && feasible && (sum - 1.0).abs() < 1e-12
    }

    /// Whether the data determine the fit: the Hessian on the optimal face (free
    /// outcomes, bound ones with zero reduced gradient, one outcome per group of
    /// identical columns) is negative definite, curvature measured against its natural
    /// size `s_j^2 / W`.
    fn identifiable(
        pats: &[Pattern],
        k: usize,
        p_min: f64,
        floor: f64,
        fit: &(Vec<f64>, f64),
    ) -> bool {
        let floor = effective_floor(pats, k, floor);
        let (probs, noise) = fit;
        let live: Vec<&Pattern> = pats.iter().filter(|p| p.weight > 0.0).collect();
        let column = |j: usize| -> Vec<(bool, bool)> {
            let bit = |bits: u64| bits >> j & 1 == 1;
            live.iter()
                .map(|p| (bit(p.mask & p.applicable), bit(p.applicable)))
                .collect()
        };
        let n = k + 1;
        let (g, s, h) = raw_derivatives(pats, k, p_min, fit);
        let x = |j: usize| if j == k { *noise } else { probs[j] };
        let free = |j: usize| {
            if j == k {
                *noise > floor
            } else {
                probs[j] > 0.0
            }
        };
        let free_count = (0..n).filter(|&j| free(j)).count() as f64;
        let lambda = (0..n).filter(|&j| free(j)).map(|j| g[j]).sum::<f64>() / free_count;
        let mut face: Vec<usize> = Vec::new();
        for j in 0..n {
            let flat = (g[j] - lambda).abs() <= 1e-7 * s[j] && s[j] > 0.0;
            let twin = j < k && face.iter().any(|&i| i < k && column(i) == column(j));
            if (free(j) || flat) && !twin {
                face.push(j);
            }
        }
        let Some(&r) = face.iter().max_by(|&&a, &&b| x(a).total_cmp(&x(b))) else {
            return true;
        };
        let idx: Vec<usize> = face.into_iter().filter(|&i| i != r).collect();
        let m = idx.len();
        let total: f64 = live.iter().map(|p| p.weight).sum();
        let mut a = vec![0.0; m * m];
        for (p, &i) in idx.iter().enumerate() {
            for (q, &j) in idx.iter().enumerate() {
                let v = h[i * n + j] - h[i * n + r] - h[r * n + j] + h[r * n + r];
                a[p * m + q] = -v * total / (s[i] * s[j]);
            }
        }
        let mut l = vec![0.0; m * m];
        cholesky(&a, m, 0.0, &mut l) && (0..m).all(|i| l[i * m + i] < 1e3)
    }

    /// Production against the reference: the fit passes the KKT test and its likelihood
    /// is at least the reference's (to 1e-9 relative). Unless the ratio floor was
    /// needed (see [`effective_floor`]; the reference then approaches its `1e-12`
    /// scale sublinearly), the reference passes the KKT test as well and the
    /// likelihoods agree to 1e-9; where the data determine the probabilities, they
    /// agree to 1e-6.
    fn agree(pats: &[Pattern], k: usize, p_min: f64, floor: f64) -> Result<(), String> {
        let fit = fit_mixture_floor(pats, k, p_min, floor);
        let reference = fit_mixture_reference(pats, k, p_min, floor);
        let dp = (fit.0.iter().zip(&reference.0))
            .map(|(a, b)| (a - b).abs())
            .fold((fit.1 - reference.1).abs(), f64::max);
        let lf = objective(pats, &fit.0, fit.1, p_min);
        let lr = objective(pats, &reference.0, reference.1, p_min);
        let tol = 1e-9 * lf.abs().max(1.0);
        let regularised = effective_floor(pats, k, floor) > floor;
        let checks = [
            ("kkt", kkt(pats, k, p_min, floor, 0.0, &fit)),
            ("below the reference", lf >= lr - tol),
            (
                "reference",
                regularised || kkt(pats, k, p_min, floor, 1e-9, &reference),
            ),
            ("likelihood", regularised || (lf - lr).abs() <= tol),
            (
                "probabilities",
                dp <= 1e-6 || !identifiable(pats, k, p_min, floor, &fit),
            ),
        ];
        match checks.iter().find(|c| !c.1) {
            None => Ok(()),
            Some((what, _)) => Err(format!(
                "{what}: k {k} p_min {p_min} floor {floor} dp {dp:e} ll {lf} {lr}\n{pats:?}\n{fit:?}\n{reference:?}"
            )),
        }
    }

    /// Disjoint masks: the weighted fractions, the floor shared out.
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

    /// The closed form (and its floor handling) is the reference's maximum.
    #[test]
    fn closed_form_agrees_with_the_reference() {
        let pats = [pat(1, 5.0), pat(2, 2.0), pat(0, 1.0)];
        let (pc, nc) = fit_mixture(&pats, 2, 0.01);
        let (pe, ne) = fit_mixture_reference(&pats, 2, 0.01, crate::rules::NOISE_FLOOR);
        assert!(
            (pc[0] - pe[0]).abs() < 1e-9 && (pc[1] - pe[1]).abs() < 1e-9 && (nc - ne).abs() < 1e-9
        );
        let sum = pc.iter().sum::<f64>() + nc;
        assert!((sum - 1.0).abs() < 1e-12);
        // The floor binding, and an outcome too light to keep (no closed form).
        for floor in [0.0, 0.3, 0.9] {
            agree(&pats, 2, 0.01, floor).unwrap();
            agree(&[pat(1, 5.0), pat(2, 1e-9)], 2, 0.01, floor).unwrap();
        }
    }

    /// An outcome that explains a superset takes all the mass.
    #[test]
    fn overlap_gives_mass_to_the_shared_outcome() {
        // Outcome 0 explains everything; outcome 1 only a subset: all mass to 0.
        let (p, n) = fit_mixture_floor(&[pat(0b11, 4.0), pat(0b01, 4.0)], 2, 1e-6, 0.0);
        assert!(p[0] > 0.999 && p[1] < 1e-3 && n < 1e-6, "{p:?} {n}");
        let (p, n) = fit_mixture(&[pat(0b11, 4.0), pat(0b01, 4.0)], 2, 1e-6);
        assert!(n >= crate::rules::NOISE_FLOOR && p[0] > 0.99, "{p:?} {n}");
    }

    /// An optimum on the boundary: exact here, while 300 EM steps are far off.
    #[test]
    fn boundary_optimum_is_exact_where_300_em_steps_are_far_off() {
        // Outcome 1 only explains examples outcome 0 explains too: its optimum is 0,
        // and EM shrinks it by about 1000/1001 per step.
        let floor = crate::rules::NOISE_FLOOR;
        let pats = [pat(0b11, 1000.0), pat(0b01, 1.0)];
        let (p, n) = fit_mixture(&pats, 2, 1e-6);
        assert_eq!((p[1], n), (0.0, floor));
        assert!((p[0] - (1.0 - floor)).abs() < 1e-12, "{p:?}");
        let mut q = [0.5 * (1.0 - floor); 2];
        for _ in 0..300 {
            let shared = 1000.0 / (q[0] + q[1]);
            let a = [shared * q[0] + 1.0, shared * q[1]];
            q = [a[0] / 1001.0 * (1.0 - floor), a[1] / 1001.0 * (1.0 - floor)];
        }
        assert!(q[1] > 0.3, "{q:?}");
        agree(&pats, 2, 1e-6, floor).unwrap();
    }

    /// A binding floor is met exactly, in both semantics.
    #[test]
    fn floor_binds_exactly() {
        // Everything explained: noise wants 0 and sits at the floor.
        let pats = [pat(0b011, 3.0), pat(0b110, 2.0), pat(0b100, 1.0)];
        for floor in [1e-3, 0.2, 0.7] {
            let fit = fit_mixture_floor(&pats, 3, 1e-6, floor);
            assert_eq!(fit.1, floor);
            agree(&pats, 3, 1e-6, floor).unwrap();
        }
        // Change semantics: the floor constrains the choice model.
        let pats = [
            opt(0b01, 0b11, 3.0),
            opt(0b10, 0b11, 1.0),
            opt(0b01, 0b01, 2.0),
        ];
        let fit = fit_mixture_floor(&pats, 2, 1e-6, 0.1);
        assert_eq!(fit.1, 0.1);
        agree(&pats, 2, 1e-6, 0.1).unwrap();
    }

    /// Outcomes with identical columns share their mass equally.
    #[test]
    fn ties_split_evenly() {
        let pats = [pat(0b0110, 3.0), pat(0b1001, 1.0), pat(0b1111, 2.0)];
        let (p, _) = fit_mixture(&pats, 4, 1e-6);
        assert!(p[1] == p[2] && p[0] == p[3] && p[1] > 0.0, "{p:?}");
        agree(&pats, 4, 1e-6, 1e-3).unwrap();
        let pats = [
            opt(0b10, 0b111, 3.0),
            opt(0b100, 0b111, 3.0),
            opt(0b1, 0b11, 1.0),
        ];
        agree(&pats, 3, 1e-6, 1e-3).unwrap();
    }

    /// Linearly dependent outcomes: a maximiser, with the reference's likelihood.
    #[test]
    fn dependent_outcomes_agree_in_likelihood() {
        // Five patterns, seven outcomes: the maximisers form a segment.
        let masks = [
            (0, 20.0),
            (42, 12.0),
            (7, 3.0),
            (104, 7.0),
            (112, 4.0),
            (76, 9.7),
        ];
        let pats: Vec<Pattern> = masks.iter().map(|&(m, w)| pat(m, w)).collect();
        let fit = fit_mixture_floor(&pats, 7, 0.0, 0.6);
        assert!(!identifiable(&pats, 7, 0.0, 0.6, &fit));
        agree(&pats, 7, 0.0, 0.6).unwrap();
    }

    /// Degenerate inputs: no weight, floor 1, a single outcome.
    #[test]
    fn single_outcome_and_no_weight() {
        assert_eq!(fit_mixture(&[], 3, 1e-6), (vec![0.0; 3], 1.0));
        assert_eq!(fit_mixture(&[pat(1, 0.0)], 1, 1e-6), (vec![0.0], 1.0));
        assert_eq!(
            fit_mixture_floor(&[pat(1, 2.0)], 1, 1e-6, 1.0),
            (vec![0.0], 1.0)
        );
        let (p, n) = fit_mixture_floor(&[pat(1, 2.0)], 1, 1e-6, 0.0);
        assert!(p[0] == 1.0 && n == 0.0, "{p:?} {n}");
        for floor in [0.0, 1e-3] {
            agree(&[pat(1, 2.0), pat(0, 1.0)], 1, 1e-6, floor).unwrap();
            agree(&[opt(1, 1, 2.0), opt(0, 1, 1.0)], 1, 0.0, floor).unwrap();
        }
    }

    /// Two choice sets sharing the empty outcome: each state's success rate.
    #[test]
    fn choice_sets_renormalise() {
        // Outcome 0 (no change) is an option everywhere, outcome 1 only in state A,
        // outcome 2 only in state B: each state's success rate is a ratio of the fit.
        let pats = [
            opt(0b010, 0b011, 3.0),
            opt(0b001, 0b011, 1.0),
            opt(0b100, 0b101, 1.0),
            opt(0b001, 0b101, 4.0),
        ];
        let rates = |(p, n): &(Vec<f64>, f64)| [p[1] / (p[0] + p[1] + n), p[2] / (p[0] + p[2] + n)];
        let exact = fit_mixture_floor(&pats, 3, 0.0, 0.0);
        let r = rates(&exact);
        assert!(
            (r[0] - 0.75).abs() < 1e-10 && (r[1] - 0.2).abs() < 1e-10,
            "{exact:?}"
        );
        assert_eq!(exact.1, RATIO_FLOOR);
        let ll = mixture_log_likelihood(&pats, &exact.0, exact.1, 0.0);
        let want = 3.0 * 0.75f64.ln() + 0.25f64.ln() + 0.2f64.ln() + 4.0 * 0.8f64.ln();
        assert!((ll - want).abs() < 1e-9, "{ll} {want}");
        // Noise takes its floor from every choice set, a little more from the smaller.
        let noisy = fit_mixture(&pats, 3, 1e-6);
        let r = rates(&noisy);
        assert!(
            (r[0] - 0.75).abs() < 5e-3 && (r[1] - 0.2).abs() < 5e-3,
            "{noisy:?}"
        );
        for (p_min, floor) in [(0.0, 0.0), (1e-6, 1e-3), (1e-2, 0.1)] {
            agree(&pats, 3, p_min, floor).unwrap();
        }
    }

    /// A ratio model whose supremum is at `0 / 0` gets the ratio floor.
    #[test]
    fn ratio_floor_gives_a_maximum() {
        // Only noise can happen in the first choice set, and the second wants noise at
        // 0: without a floor the supremum is at 0 / 0.
        let pats = [opt(0, 0b011, 4.0), opt(0b100, 0b111, 1.0)];
        let (p, n) = fit_mixture_floor(&pats, 3, 1e-6, 0.0);
        assert_eq!((p[0], p[1], n), (0.0, 0.0, RATIO_FLOOR));
        let ll = mixture_log_likelihood(&pats, &p, n, 1e-6);
        assert!((ll - 4.0 * 1e-6f64.ln()).abs() < 1e-9, "{ll}");
        agree(&pats, 3, 1e-6, 0.0).unwrap();
    }

    /// The same input gives bit-identical output.
    #[test]
    fn fits_are_deterministic() {
        let mut rng = Rng(7);
        for case in 0..20 {
            let (k, n) = rng.size(case);
            let pats = change(&mut rng, k, n);
            let a = fit_mixture(&pats, k, 1e-6);
            let b = fit_mixture(&pats, k, 1e-6);
            assert!(
                a.0.iter()
                    .zip(&b.0)
                    .all(|(x, y)| x.to_bits() == y.to_bits())
            );
            assert_eq!(a.1.to_bits(), b.1.to_bits());
        }
    }

    /// Generated Pasula inputs: KKT and agreement with the reference.
    #[test]
    fn generated_pasula_fits_are_exact() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for case in 0..300 {
            let (k, n) = rng.size(case);
            let pats = pasula(&mut rng, k, n);
            let p_min = rng.pick(&[1e-6, 1e-10, 0.0, 1e-2]);
            let floor = rng.pick(&[1e-3, 0.0, 0.1, 0.6]);
            if let Err(e) = agree(&pats, k, p_min, floor) {
                panic!("case {case}: {e}");
            }
        }
    }

    /// Generated change-semantics inputs: KKT and agreement with the reference.
    #[test]
    fn generated_change_fits_are_exact() {
        // Floor 0 mostly needs the ratio floor, where the reference is slow: a few.
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        for case in 0..300 {
            let (k, n) = rng.size(case);
            let pats = change(&mut rng, k, n);
            let p_min = rng.pick(&[1e-6, 1e-10, 0.0, 1e-2]);
            let floor = rng.pick(&[1e-3, 1e-3, 0.1, 0.6]);
            let floor = if case % 50 == 7 { 0.0 } else { floor };
            if let Err(e) = agree(&pats, k, p_min, floor) {
                panic!("case {case}: {e}");
            }
        }
    }
}
