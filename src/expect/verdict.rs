//! What a run of one expectation found, for the report.

/// What became of one expectation.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Verdict {
    /// The scenario the expectation is in.
    pub scenario: String,
    /// The expectation's name.
    pub name: String,
    /// `effect`, `never`, `plan`, `snapshot` or `settle`.
    pub kind: String,
    /// Whether it held.
    pub passed: bool,
    /// Trials that did what was expected, out of `trials`.
    pub successes: u64,
    /// Trials run.
    pub trials: u64,
    /// What was required, e.g. `>= 0.90`, `never`, `equal to snapshots/x.rules`.
    pub required: String,
    /// What happened, with how often: effects for `effect`/`never`, the step sequences
    /// of `plan` trials.
    pub seen: Vec<(String, usize)>,
    /// Further lines: the diff of a snapshot, the joints of a settle check.
    pub detail: Vec<String>,
}

impl Verdict {
    /// `successes / trials`; 0 when nothing ran.
    pub fn rate(&self) -> f64 {
        if self.trials == 0 {
            0.0
        } else {
            self.successes as f64 / self.trials as f64
        }
    }
}
