//! The experience record: one JSON object per line of a `*.jsonl` file.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// How an action ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Termination {
    /// The part moved at least the minimum speed and the action ran its course.
    Moved,
    /// The force reached its limit without the part moving.
    ForceLimit,
    /// The time limit ended the action.
    TimeLimit,
}

/// One experience. Required: `object`, `direction`, `before`, `after`. Everything else is
/// optional, and unknown fields are kept (in `extra`) and written back.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Experience {
    /// The scenario the experience was collected in.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenario: Option<String>,
    /// The collection's seed (with `index`, it seeds the experience's own generator).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dataset_seed: Option<u64>,
    /// The experience's index in its collection.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub index: Option<u64>,
    /// The relational action symbol; without it, the domain's single action template.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub action: Option<String>,
    /// The grasped object, e.g. `o3`.
    pub object: String,
    /// The commanded unit vector, in the grasped object's frame.
    pub direction: [f64; 3],
    /// The direction actually executed (after noise), in the same frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub executed_direction: Option<[f64; 3]>,
    /// True ground atoms before the action, e.g. `"(jointClosed o3)"`.
    pub before: Vec<String>,
    /// True ground atoms after the action.
    pub after: Vec<String>,
    /// Joint positions before the action, by object.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joints_before: Option<BTreeMap<String, f64>>,
    /// Joint positions after the action, by object.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joints_after: Option<BTreeMap<String, f64>>,
    /// Why the push ended.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub termination: Option<Termination>,
    /// Newtons.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_force: Option<f64>,
    /// Fields capel does not know, kept as they were.
    #[serde(flatten)]
    pub extra: BTreeMap<String, serde_json::Value>,
}

impl Experience {
    /// The relational effect as a conjunction, `(and (jointOpen o2) (not (jointClosed o2)))`:
    /// atoms that became true, then those that became false, each in sorted order;
    /// `(and)` for a void effect.
    pub fn effect_text(&self) -> String {
        effect_text(&self.before, &self.after)
    }
}

/// The change from `before` to `after` as a conjunction (see [`Experience::effect_text`]).
pub fn effect_text(before: &[String], after: &[String]) -> String {
    let mut added: Vec<&String> = after.iter().filter(|a| !before.contains(a)).collect();
    let mut removed: Vec<&String> = before.iter().filter(|a| !after.contains(a)).collect();
    added.sort();
    removed.sort();
    let mut t = String::from("(and");
    for a in added {
        t.push(' ');
        t.push_str(a);
    }
    for r in removed {
        t.push_str(" (not ");
        t.push_str(r);
        t.push(')');
    }
    t.push(')');
    t
}

/// How often each effect occurs, most frequent first (ties in text order).
pub fn effect_counts(experiences: &[Experience]) -> Vec<(String, usize)> {
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for e in experiences {
        *counts.entry(e.effect_text()).or_default() += 1;
    }
    let mut out: Vec<(String, usize)> = counts.into_iter().collect();
    out.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    out
}
