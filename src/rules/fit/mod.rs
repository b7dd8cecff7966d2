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

mod mm;
mod newton;
mod pattern;
#[cfg(test)]
mod tests;

pub use mm::fit_mixture_reference;
pub use pattern::{MAX_OUTCOMES, Pattern, mixture_log_likelihood};

use super::score::NOISE_FLOOR;
use mm::fit_bounds;
use newton::Problem;

/// The maximum-likelihood probabilities of `k` outcomes and the noise outcome, noise at
/// least [`NOISE_FLOOR`]. With no weight at all, everything
/// goes to noise.
pub fn fit_mixture(patterns: &[Pattern], k: usize, p_min: f64) -> (Vec<f64>, f64) {
    fit_mixture_floor(patterns, k, p_min, NOISE_FLOOR)
}

/// [`fit_mixture`] with noise probability at least `floor`: the constrained maximum,
/// to the KKT test of the module docs.
pub fn fit_mixture_floor(
    patterns: &[Pattern],
    k: usize,
    p_min: f64,
    floor: f64,
) -> (Vec<f64>, f64) {
    let (k, floor) = match fit_bounds(patterns, k, floor) {
        Ok(bounds) => bounds,
        Err(fit) => return fit,
    };
    let problem = Problem::new(patterns, k, p_min, floor);
    let x = problem.closed_form().unwrap_or_else(|| problem.solve());
    problem.expand(&x, k)
}
