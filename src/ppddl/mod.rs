//! Export: a model as a PPDDL domain (`:probabilistic-effects`), and a planning task as
//! a PPDDL problem, for planners outside capel.
//!
//! The domain states capel's grounding semantics (`plan::Grounding`, `rules::Coverage`):
//! a learned action applies to a graspable object (`(graspable ?x)`, listed in the
//! problem); a rule covers a state when its variables name distinct objects
//! (`:equality`), each deictic reference picks out exactly one object and the context
//! holds; when no rule or more than one covers, capel's default rule predicts no change.
//! Two forms ([`PpddlForm`]):
//!
//! - [`PpddlForm::Actions`]: one action `ck(?x)` per learned action, each rule a
//!   conditional effect `(forall (?y) (when C (probabilistic ...)))` whose condition `C`
//!   is that this rule and no other covers; type literals are `(exists (?ty - T) (= ?v
//!   ?ty))`.
//! - [`PpddlForm::Rules`]: one action `ck-rN` per rule (`ck-rN-tJ` per typing of its
//!   variables: a positive type literal is the parameter's type), `C` as the
//!   precondition.
//!
//! Every effect is a top-level `(and ...)` over the outcomes that change something, with
//! decimal probabilities; the noise outcome and the rest of the probability mass are
//! "no change". Rules and actions that change nothing are not written (a comment names
//! them). A model of change semantics (`:coverage changes`) has one branch per pattern of
//! options its context leaves open, with the options' probabilities renormalised there
//! (`effects.rs`): the distribution capel's scorer and planners use.
//!
//! Files, each importing only those before it: `sexpr` (PPDDL text), `typing`,
//! `rule_view`, `overlap` (which rules cannot cover one state), `writer` (conditions),
//! `effects`, the two forms `learned_actions` and `rule_actions`, `domain`; `problem`.
//! The scenario-to-task step, which needs the simulator, is
//! `execute::scene_task`.

mod domain;
mod effects;
mod learned_actions;
mod overlap;
mod problem;
mod rule_actions;
mod rule_view;
mod sexpr;
mod typing;
mod writer;

pub use domain::{PpddlForm, ppddl_domain, ppddl_domain_name};
pub use problem::{PpddlTask, ppddl_problem};
pub use sexpr::{GRASPABLE, decimal};
