//! The mixture fit against its reference and its guarantees.

use super::mm::{RATIO_FLOOR, effective_floor};
use super::newton::cholesky;
use super::pattern::{low_bits, ones};
use super::*;
use crate::rules::score::NOISE_FLOOR;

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
fn identifiable(pats: &[Pattern], k: usize, p_min: f64, floor: f64, fit: &(Vec<f64>, f64)) -> bool {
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
    let (pe, ne) = fit_mixture_reference(&pats, 2, 0.01, NOISE_FLOOR);
    assert!((pc[0] - pe[0]).abs() < 1e-9 && (pc[1] - pe[1]).abs() < 1e-9 && (nc - ne).abs() < 1e-9);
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
    assert!(n >= NOISE_FLOOR && p[0] > 0.99, "{p:?} {n}");
}

/// An optimum on the boundary: exact here, while 300 EM steps are far off.
#[test]
fn boundary_optimum_is_exact_where_300_em_steps_are_far_off() {
    // Outcome 1 only explains examples outcome 0 explains too: its optimum is 0,
    // and EM shrinks it by about 1000/1001 per step.
    let floor = NOISE_FLOOR;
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
