//! The cross-validation behind [`super::auto`]: one action's examples dealt into folds
//! ([`AlphaSelection`]), the held-out log-likelihood of an `alpha`, and the threads that
//! score several alphas at once ([`Workers`]), each with caches of its own.

use std::sync::mpsc;

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use crate::logic::{ActionId, Example, Symbols};
use crate::rules::rule_set::DefaultRule;
use crate::rules::score::DefaultCost;

use super::bits::Bits;
use super::explain::Explanations;
use super::outcomes::Fits;
use super::params::{LearnParams, LearnReport};
use super::search;
use super::types::{Cand, positive};
use super::workspace::Workspace;

/// One action's examples dealt into folds, with the workspace every run shares: the
/// held-out likelihood of any alpha, then the rule set learned from all examples.
pub struct AlphaSelection<'a> {
    fits: Fits<'a>,
    explained: Explanations,
    w_all: Vec<f64>,
    action: ActionId,
    params: LearnParams,
    folds: Vec<Fold>,
}

/// One fold of the cross-validation.
struct Fold {
    /// The training examples.
    active: Bits,
    /// Their weights (0 for the held-out ones).
    weights: Vec<f64>,
    /// The held-out examples.
    held: Vec<usize>,
}

impl<'a> AlphaSelection<'a> {
    /// Deals `action`'s examples with positive weight into `folds` folds (none when
    /// fewer than two such examples).
    pub fn new(
        examples: &[&'a Example],
        weights: &[f64],
        action: ActionId,
        symbols: &Symbols,
        params: &LearnParams,
        folds: usize,
    ) -> Self {
        let ws = Workspace::of_action(examples, weights, action, symbols, params.score_params());
        let n = ws.n();
        let w_all = ws.w.clone();
        let mut order: Vec<usize> = (0..n).filter(|&i| w_all[i] > 0.0).collect();
        let k = folds.min(order.len());
        let mut sel = AlphaSelection {
            explained: Explanations::new(n),
            fits: Fits::new(ws),
            w_all,
            action,
            params: *params,
            folds: Vec::new(),
        };
        if k < 2 {
            return sel;
        }
        order.shuffle(&mut ChaCha8Rng::seed_from_u64(params.seed ^ 0x0a1f_a5e1));
        let mut fold_of = vec![usize::MAX; n];
        for (j, &i) in order.iter().enumerate() {
            fold_of[i] = j % k;
        }
        for f in 0..k {
            let mut active = positive(&sel.w_all);
            let mut w = sel.w_all.clone();
            let mut held = Vec::new();
            for i in 0..n {
                if fold_of[i] == f {
                    held.push(i);
                    w[i] = 0.0;
                    // Zero weight alone would still let held-out states decide overlaps.
                    active.clear(i);
                }
            }
            sel.folds.push(Fold {
                active,
                weights: w,
                held,
            });
        }
        sel
    }

    /// The number of folds (0: too few examples to cross-validate).
    pub fn folds(&self) -> usize {
        self.folds.len()
    }

    /// The held-out log-likelihood of `alpha` with the default rule's examples priced
    /// by `cost`, summed over the folds.
    pub fn held_out(&mut self, alpha: f64, cost: DefaultCost) -> f64 {
        let n = self.fits.ws.n();
        self.fits.ws.params.default_cost = cost;
        let mut total = 0.0;
        for fold in &self.folds {
            self.fits
                .ws
                .restart(fold.active.clone(), fold.weights.clone(), alpha);
            let found = search::run(&mut self.fits, &mut self.explained, &self.params);
            let mut covered = Bits::zeros(n);
            for c in &found.rules {
                covered.or_with(&c.cov);
            }
            let (default, _) = self.fits.ws.default_fit(&covered);
            let held = &fold.held;
            total += held_out_ll(
                &mut self.fits.ws,
                &found.rules,
                default,
                held,
                &self.w_all,
                self.action,
            );
        }
        total
    }

    /// The rule set learned from all examples with `alpha` and `cost`.
    pub fn learn(mut self, alpha: f64, cost: DefaultCost) -> LearnReport {
        self.fits.ws.params.default_cost = cost;
        self.fits
            .ws
            .restart(positive(&self.w_all), self.w_all, alpha);
        search::learn(
            &mut self.fits,
            &mut self.explained,
            self.action,
            &self.params,
        )
    }
}

/// The weighted log-likelihood of the `held` examples under the candidates (unique
/// coverage, else the default rule), each probability at least `p_min^2`.
fn held_out_ll(
    ws: &mut Workspace<'_>,
    rules: &[Cand],
    default: DefaultRule,
    held: &[usize],
    w: &[f64],
    action: ActionId,
) -> f64 {
    let p_min = ws.params.p_min;
    let covs: Vec<Bits> = rules
        .iter()
        .map(|c| ws.coverage_all(c.t, &c.context))
        .collect();
    let built: Vec<_> = rules.iter().map(|c| c.to_rule(action, ws.arity)).collect();
    let mut ll = 0.0;
    for &i in held {
        if w[i] <= 0.0 {
            continue;
        }
        let mut hit = None;
        let mut count = 0;
        for (j, cov) in covs.iter().enumerate() {
            if cov.get(i) {
                count += 1;
                hit = Some(j);
            }
        }
        let ex = ws.exs[i];
        let lik = match (count, hit) {
            (1, Some(j)) => {
                let sub = ws.table(rules[j].t).sub(i);
                built[j].likelihood(ex, sub, p_min, ws.params.semantics)
            }
            _ => default.likelihood(ex, p_min),
        };
        ll += w[i] * lik.max(p_min * p_min).ln();
    }
    ll
}

/// One [`AlphaSelection`] per rule set, scored together.
pub(super) struct Selections<'a> {
    pub(super) sels: Vec<AlphaSelection<'a>>,
}

impl Selections<'_> {
    pub(super) fn folds(&self) -> usize {
        self.sels
            .iter()
            .map(AlphaSelection::folds)
            .max()
            .unwrap_or(0)
    }

    /// The held-out log-likelihood of `alpha` and `cost`, summed over the sets.
    fn held_out(&mut self, alpha: f64, cost: DefaultCost) -> f64 {
        self.sels.iter_mut().map(|s| s.held_out(alpha, cost)).sum()
    }

    fn learn(self, alpha: f64, cost: DefaultCost) -> Vec<LearnReport> {
        self.sels
            .into_iter()
            .map(|s| s.learn(alpha, cost))
            .collect()
    }
}

/// What a worker of [`Workers`] is asked to do.
pub(super) enum Job {
    Folds,
    HeldOut(f64, DefaultCost),
    Learn(f64, DefaultCost),
}

/// What a worker answers.
pub(super) enum Done {
    Folds(usize),
    HeldOut(f64),
    Learned(Vec<LearnReport>),
    /// The job panicked, with this payload.
    Panicked(Box<dyn std::any::Any + Send>),
}

/// The cross-validation's threads. Each owns its [`Selections`] (their caches are not
/// shared between threads) and keeps it warm across the pairs it scores, taking the
/// next job when it is free; every value is a function of its pair alone (the caches
/// only remember), so the results do not depend on which thread scored what, nor on
/// their number. With one thread, everything runs on the caller's.
pub(super) enum Workers<'a> {
    Inline(Box<Selections<'a>>),
    Threads {
        /// Numbered jobs, taken by whichever thread is free.
        jobs: mpsc::Sender<(usize, Job)>,
        /// Numbered answers.
        done: mpsc::Receiver<(usize, Done)>,
    },
}

impl<'a> Workers<'a> {
    pub(super) fn start<'scope>(
        scope: &'scope std::thread::Scope<'scope, '_>,
        threads: usize,
        select: &'scope (dyn Fn() -> Selections<'a> + Sync),
    ) -> Self
    where
        'a: 'scope,
    {
        if threads <= 1 {
            return Workers::Inline(Box::new(select()));
        }
        let (jobs, inbox) = mpsc::channel::<(usize, Job)>();
        let (outbox, done) = mpsc::channel::<(usize, Done)>();
        let inbox = std::sync::Arc::new(std::sync::Mutex::new(inbox));
        for _ in 0..threads {
            let (inbox, outbox) = (inbox.clone(), outbox.clone());
            scope.spawn(move || {
                let mut sel = Some(select());
                loop {
                    let next = inbox
                        .lock()
                        .unwrap_or_else(std::sync::PoisonError::into_inner)
                        .recv();
                    let Ok((j, job)) = next else { return };
                    let Some(mut s) = sel.take() else { return };
                    let run = std::panic::AssertUnwindSafe(|| match job {
                        Job::Folds => {
                            let f = s.folds();
                            (Some(s), Done::Folds(f))
                        }
                        Job::HeldOut(a, c) => {
                            let v = s.held_out(a, c);
                            (Some(s), Done::HeldOut(v))
                        }
                        Job::Learn(a, c) => (None, Done::Learned(s.learn(a, c))),
                    });
                    let answer = match std::panic::catch_unwind(run) {
                        Ok((kept, answer)) => {
                            sel = kept;
                            answer
                        }
                        Err(panic) => Done::Panicked(panic),
                    };
                    if outbox.send((j, answer)).is_err() || sel.is_none() {
                        return;
                    }
                }
            });
        }
        Workers::Threads { jobs, done }
    }

    /// The answers to `jobs`, in their order; a job that panicked passes its panic on.
    fn run(&mut self, jobs: Vec<Job>) -> Vec<Done> {
        let Workers::Threads { jobs: to, done } = self else {
            return Vec::new();
        };
        let n = jobs.len();
        for job in jobs.into_iter().enumerate() {
            let _ = to.send(job);
        }
        let mut answers: Vec<Option<Done>> = (0..n).map(|_| None).collect();
        for _ in 0..n {
            match done.recv() {
                Ok((_, Done::Panicked(panic))) => std::panic::resume_unwind(panic),
                Ok((j, answer)) => answers[j] = Some(answer),
                Err(_) => break,
            }
        }
        answers.into_iter().flatten().collect()
    }

    /// The number of folds (the threads deal them alike).
    pub(super) fn folds(&mut self) -> usize {
        if let Workers::Inline(sel) = self {
            return sel.folds();
        }
        match self.run(vec![Job::Folds]).pop() {
            Some(Done::Folds(f)) => f,
            _ => 0,
        }
    }

    /// The held-out log-likelihood of every pair, in order.
    pub(super) fn held_out(&mut self, pairs: &[(f64, DefaultCost)]) -> Vec<f64> {
        if let Workers::Inline(sel) = self {
            return pairs.iter().map(|&(a, c)| sel.held_out(a, c)).collect();
        }
        let jobs = pairs.iter().map(|&(a, c)| Job::HeldOut(a, c)).collect();
        (self.run(jobs).into_iter())
            .map(|d| match d {
                Done::HeldOut(v) => v,
                _ => f64::NAN,
            })
            .collect()
    }

    /// The rule sets learned from all examples with `alpha` and `cost`.
    pub(super) fn learn(mut self, alpha: f64, cost: DefaultCost) -> Vec<LearnReport> {
        if let Workers::Inline(sel) = self {
            return sel.learn(alpha, cost);
        }
        match self.run(vec![Job::Learn(alpha, cost)]).pop() {
            Some(Done::Learned(reports)) => reports,
            _ => Vec::new(),
        }
    }
}
