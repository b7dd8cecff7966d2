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
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenario: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dataset_seed: Option<u64>,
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
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joints_before: Option<BTreeMap<String, f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joints_after: Option<BTreeMap<String, f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub termination: Option<Termination>,
    /// Newtons.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_force: Option<f64>,
    /// Fields capel does not know, kept as they were.
    #[serde(flatten)]
    pub extra: BTreeMap<String, serde_json::Value>,
}
