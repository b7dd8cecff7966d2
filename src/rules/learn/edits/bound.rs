//! A lower bound on the cheapest addition, so that CAPEL's assignment step prices
//! exactly only the clusters an experience could move to.
//!
//! Every addition's cost is concave in the added weight `w`: it is a constant minus
//! the maximum, over the edited rule's probabilities, of its members' log-likelihood
//! plus `w` times the added example's, and a maximum of functions affine in `w` is
//! convex. On `[0, 1]` (a weight is a `sim_action`) a concave function lies above its
//! chord: `cost(w) >= (1 - w) cost(0) + w cost(1)`. The two ends depend on the added
//! example only through what the edit sees of it (the rule it falls to, the outcomes
//! that explain it, its change, its coverage group), so each is computed once per
//! cluster and remembered. With uniform weights (`w = 1`) the bound is the price.
//!
//! The chord bounds the price the fit computes as long as each fit is the maximum it
//! is the maximum of: always under Pasula semantics and, with `p_min = 0`, under change
//! semantics (see [`crate::rules::fit`]); with a noise floor under change semantics a
//! fit is a KKT point, and the bound is a sound reading of what was priced to the
//! extent those points are the maxima. [`Indexed::cheapest_below`] therefore prunes
//! only with a margin.

use std::cell::OnceCell;

use crate::logic::Lit;

use super::{Cover, CoverageEdit, CoverageKind, Indexed, Key, Memo, Pool, mask_over, rule_key};
use super::{lifted_change, new_rule_outcomes};

/// What an edit's cost depends on, of the added example.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Chord {
    /// Refitting `rule` with a pattern `mask`.
    Refit { rule: usize, mask: Key },
    /// Giving `rule` an outcome for `change`, the example's pattern `mask`.
    NewOutcome {
        rule: usize,
        change: Vec<Lit>,
        mask: Key,
    },
    /// Coverage edit `edit` of coverage group `group` at literal weight `alpha` (as
    /// bits), for an example with this change and pattern under the edited rule.
    Coverage {
        group: usize,
        edit: usize,
        alpha: u64,
        change: Option<Vec<Lit>>,
        mask: Key,
    },
}

/// The costs at weight 0 and 1 of every [`Chord`] priced so far.
#[derive(Debug, Default)]
pub(super) struct Chords(Memo<Chord, (f64, f64)>);

impl Chords {
    /// The ends of `key`'s chord, computed by `cost` (at 0 and 1) the first time.
    fn ends(&self, key: Chord, cost: impl Fn(f64) -> f64) -> (f64, f64) {
        self.0.get_or(key, || (cost(0.0), cost(1.0)))
    }
}

/// The chord through `(0, c0)` and `(1, c1)` at `w` in `[0, 1]`.
fn chord((c0, c1): (f64, f64), w: f64) -> f64 {
    if w <= 0.0 {
        c0
    } else if w >= 1.0 {
        c1
    } else {
        (1.0 - w) * c0 + w * c1
    }
}

/// What [`Indexed::cheapest_below`]'s lower bound reads of an added experience, for
/// every weight at once: the ends of each chord, in the order the bound takes their
/// minimum. Equal experiences (before-state, arguments and after-state alike) have one
/// bound in a cluster, so CAPEL's assignment step computes it once per distinct
/// experience and reads it at each one's weight.
#[derive(Clone, Debug)]
pub enum Bound {
    /// Covered by the default rule: its price, then (unless several rules cover the
    /// experience) each coverage edit's chord.
    Default {
        /// Several rules cover the experience: the default rule's price is the bound.
        ambiguous: bool,
        /// The coverage edits' chords.
        edits: Vec<(f64, f64)>,
    },
    /// Covered by one rule: the chord of its refit, and of a new outcome when there is one.
    One {
        /// The refit's chord.
        refit: (f64, f64),
        /// The new outcome's chord.
        new_outcome: Option<(f64, f64)>,
    },
}

impl Indexed<'_> {
    /// The cost of the cheapest of [`Indexed::additions`] of experience `e` (not a
    /// member) at weight `w` in `[0, 1]`, or `None` when its lower bound shows it costs
    /// at least `limit` (by a relative margin of `1e-9`). The cost is the one
    /// `additions` gives.
    pub fn cheapest_below(
        &self,
        e: usize,
        w: f64,
        edits: &[CoverageEdit],
        pool: Pool<'_>,
        alpha: f64,
        limit: f64,
    ) -> Option<f64> {
        let bound = self.bound(e, edits, pool, alpha);
        self.cheapest_below_bound(e, w, &bound, edits, pool, alpha, limit)
    }

    /// [`Indexed::cheapest_below`] with the bound of `e` (or of an experience equal to
    /// it) given: `bound` is [`Indexed::bound`]`(e, edits, pool, alpha)`.
    #[allow(
        clippy::too_many_arguments,
        reason = "cheapest_below's arguments and the bound it computes"
    )]
    pub fn cheapest_below_bound(
        &self,
        e: usize,
        w: f64,
        bound: &Bound,
        edits: &[CoverageEdit],
        pool: Pool<'_>,
        alpha: f64,
        limit: f64,
    ) -> Option<f64> {
        let floor = self.floor(bound, &pool.examples[e], w);
        if floor >= limit + 1e-9 * limit.abs().max(1.0) {
            return None;
        }
        let cover = self.coverages.cover(self.rule_set, e, pool);
        let cheapest = self
            .priced(cover, e, w, edits, pool, alpha)
            .iter()
            .map(|p| p.cost)
            .fold(f64::INFINITY, f64::min);
        Some(cheapest)
    }

    /// The chords of every addition of experience `e` (not a member), `edits` the
    /// coverage edits of its group.
    pub fn bound(&self, e: usize, edits: &[CoverageEdit], pool: Pool<'_>, alpha: f64) -> Bound {
        let cover = self.coverages.cover(self.rule_set, e, pool);
        self.chords_of(&cover, e, edits, pool, alpha)
    }

    /// A lower bound on every addition's cost of `ex` at `w` from its `bound`.
    fn floor(&self, bound: &Bound, ex: &crate::logic::Example, w: f64) -> f64 {
        match bound {
            Bound::One { refit, new_outcome } => {
                let floor = chord(*refit, w);
                match new_outcome {
                    Some(ends) => floor.min(chord(*ends, w)),
                    None => floor,
                }
            }
            Bound::Default { ambiguous, edits } => {
                let mut floor = self.default_cost(ex, w);
                if *ambiguous {
                    return floor;
                }
                for &ends in edits {
                    floor = floor.min(chord(ends, w));
                }
                floor
            }
        }
    }

    /// The chords of every addition of `e`, `cover` its coverage.
    fn chords_of(
        &self,
        cover: &Cover,
        e: usize,
        edits: &[CoverageEdit],
        pool: Pool<'_>,
        alpha: f64,
    ) -> Bound {
        let ex = &pool.examples[e];
        match cover {
            Cover::One { rule, sub, mask } => {
                let (rule, mask) = (*rule, *mask);
                let refit = self.chords.ends(Chord::Refit { rule, mask }, |w| {
                    self.refit_cost(rule, mask, w)
                });
                let new_outcome = self.new_outcome_change(rule, mask, sub, ex).map(|change| {
                    // Built on a miss only, once for both ends.
                    let base = OnceCell::new();
                    let base = || base.get_or_init(|| self.new_outcome_base(rule, &change, pool));
                    let key = Chord::NewOutcome {
                        rule,
                        change: change.clone(),
                        mask,
                    };
                    self.chords
                        .ends(key, |w| self.new_outcome_cost(rule, base(), mask, w))
                });
                Bound::One { refit, new_outcome }
            }
            Cover::Default { ambiguous } => {
                if *ambiguous {
                    return Bound::Default {
                        ambiguous: true,
                        edits: Vec::new(),
                    };
                }
                let group = pool.groups[e];
                let sem = self.rule_set.semantics;
                let mut chords = Vec::with_capacity(edits.len());
                for (i, edit) in edits.iter().enumerate() {
                    let reach = &edit.reach;
                    let (change, mask) = match &edit.kind {
                        CoverageKind::NewRule { .. } => {
                            let outcomes = new_rule_outcomes(reach, ex);
                            let mask = mask_over(&outcomes, ex, &reach.sub, sem);
                            (lifted_change(ex, &reach.sub), mask)
                        }
                        CoverageKind::DropLiterals { rule, .. } => {
                            (None, rule_key(rule, ex, &reach.sub, sem))
                        }
                    };
                    let key = Chord::Coverage {
                        group,
                        edit: i,
                        alpha: alpha.to_bits(),
                        change,
                        mask,
                    };
                    chords.push(
                        self.chords
                            .ends(key, |w| self.coverage_cost(edit, ex, w, pool, alpha)),
                    );
                }
                Bound::Default {
                    ambiguous: false,
                    edits: chords,
                }
            }
        }
    }
}
