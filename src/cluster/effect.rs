//! Effect classes and the multi-effect penalty EFF (paper Eq. 6).
//!
//! Two experiences have the same effect when the same predicates change the same way on
//! objects of the same types: the class of a change is the sorted list of
//! `(sign, predicate, types of each argument)`, the types read from the before-state.
//! Pushing a box left or right is one class; opening latch1 and latch2 are two.

use std::collections::BTreeMap;

use crate::logic::{Example, GroundAtom, PredId};

/// The effect class of a non-void experience.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct EffectClass(Vec<(bool, PredId, Vec<Vec<PredId>>)>);

/// The class of `ex`'s change, `None` for a void effect. `types` are the type predicates.
pub fn effect_class(ex: &Example, types: &[PredId]) -> Option<EffectClass> {
    if ex.is_void() {
        return None;
    }
    let type_of = |o| -> Vec<PredId> {
        let mut ts: Vec<PredId> = types
            .iter()
            .copied()
            .filter(|&t| ex.before.holds(GroundAtom::new(t, &[o])))
            .collect();
        ts.sort_unstable();
        ts
    };
    let mut items: Vec<(bool, PredId, Vec<Vec<PredId>>)> = Vec::new();
    for (positive, atoms) in [(true, &ex.added), (false, &ex.removed)] {
        for a in atoms.iter() {
            items.push((positive, a.pred(), a.args().map(type_of).collect()));
        }
    }
    items.sort();
    Some(EffectClass(items))
}

/// Which form of EFF to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EffMode {
    /// `EFF = sum_{e non-void} (1 - p(Δe))`, with `p(Δe)` the fraction of the cluster's
    /// non-void experiences that share e's effect class: `n (1 - sum_j p_j^2)`, n times
    /// the Gini impurity of the cluster's effects. 0 when every effect is the same; it
    /// grows as the effects diversify. The penalty the paper means.
    Specialise,
    /// Eq. 6 as printed: `EFF = sum_{e non-void} p(Δe) = n sum_j p_j^2`. It grows as a
    /// cluster specialises, the opposite of the stated purpose; kept for comparison.
    Printed,
}

impl EffMode {
    /// The penalty's name on the command line and in run files.
    pub fn name(self) -> &'static str {
        match self {
            EffMode::Specialise => "specialise",
            EffMode::Printed => "printed",
        }
    }

    /// The penalty named `s` (`specialise`, also spelled `specialize`, or `printed`).
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "specialise" | "specialize" => Some(EffMode::Specialise),
            "printed" => Some(EffMode::Printed),
            _ => None,
        }
    }
}

/// The effect classes of one cluster's non-void experiences, with counts.
#[derive(Clone, Debug, Default)]
pub struct EffCounts {
    counts: BTreeMap<EffectClass, usize>,
    total: usize,
    sum_sq: f64,
}

impl EffCounts {
    /// Counts one more non-void experience of `class`.
    pub fn add(&mut self, class: &EffectClass) {
        let c = self.counts.entry(class.clone()).or_insert(0);
        self.sum_sq += (2 * *c + 1) as f64;
        *c += 1;
        self.total += 1;
    }

    /// EFF of the counted experiences under `mode`.
    pub fn value(&self, mode: EffMode) -> f64 {
        eff_value(self.total as f64, self.sum_sq, mode)
    }

    /// EFF after adding one experience of `class` (`None`: void, no change).
    pub fn value_with(&self, class: Option<&EffectClass>, mode: EffMode) -> f64 {
        match class {
            None => self.value(mode),
            Some(c) => {
                let n = self.counts.get(c).copied().unwrap_or(0) as f64;
                eff_value(self.total as f64 + 1.0, self.sum_sq + 2.0 * n + 1.0, mode)
            }
        }
    }

    /// EFF after removing one experience of `class`, which must be counted here.
    pub fn value_without(&self, class: Option<&EffectClass>, mode: EffMode) -> f64 {
        match class {
            None => self.value(mode),
            Some(c) => {
                let n = self.counts.get(c).copied().unwrap_or(0) as f64;
                if n < 1.0 {
                    return self.value(mode);
                }
                eff_value(self.total as f64 - 1.0, self.sum_sq - 2.0 * n + 1.0, mode)
            }
        }
    }
}

/// EFF from the number `n` of non-void experiences and `sum_sq = sum_j n_j^2`.
fn eff_value(n: f64, sum_sq: f64, mode: EffMode) -> f64 {
    if n <= 0.0 {
        return 0.0;
    }
    match mode {
        EffMode::Specialise => n - sum_sq / n,
        EffMode::Printed => sum_sq / n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn class(i: u16) -> EffectClass {
        EffectClass(vec![(true, PredId(i), vec![])])
    }

    #[test]
    fn specialise_is_zero_for_one_effect_and_grows_with_diversity() {
        let mut one = EffCounts::default();
        for _ in 0..6 {
            one.add(&class(1));
        }
        assert_eq!(one.value(EffMode::Specialise), 0.0);
        assert_eq!(one.value(EffMode::Printed), 6.0);
        let mut mixed = EffCounts::default();
        for i in 0..6 {
            mixed.add(&class(i % 3));
        }
        // n (1 - sum p^2) = 6 (1 - 3/9) = 4; printed: 6 * 1/3 = 2.
        assert!((mixed.value(EffMode::Specialise) - 4.0).abs() < 1e-12);
        assert!((mixed.value(EffMode::Printed) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn incremental_values_match_recounting() {
        let mut c = EffCounts::default();
        for i in [1, 1, 2, 3, 1] {
            c.add(&class(i));
        }
        for mode in [EffMode::Specialise, EffMode::Printed] {
            let mut plus = c.clone();
            plus.add(&class(2));
            assert!((c.value_with(Some(&class(2)), mode) - plus.value(mode)).abs() < 1e-12);
            let mut minus = EffCounts::default();
            for i in [1, 2, 3, 1] {
                minus.add(&class(i));
            }
            assert!((c.value_without(Some(&class(1)), mode) - minus.value(mode)).abs() < 1e-12);
        }
    }
}
