//! The active-set Newton method on the simplex that [`super::fit_mixture_floor`] runs
//! (see the module docs of [`super`]), with its closed forms and dense linear algebra.

use super::mm::{even_start, mm_update};
use super::pattern::{MAX_OUTCOMES, Pattern, low_bits, ones};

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
pub(super) struct Problem {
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
    pub(super) fn new(patterns: &[Pattern], k: usize, p_min: f64, floor: f64) -> Self {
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
    pub(super) fn expand(&self, x: &[f64], k: usize) -> (Vec<f64>, f64) {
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
    pub(super) fn closed_form(&self) -> Option<Vec<f64>> {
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
    pub(super) fn solve(&self) -> Vec<f64> {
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
pub(super) fn cholesky(a: &[f64], m: usize, shift: f64, l: &mut [f64]) -> bool {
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
