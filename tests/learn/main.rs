//! The NID rule learner: ground truth recovered, scores, determinism and the edit engine.

#[path = "../support/mod.rs"]
mod support;

mod edit_prices_match_refitting;
mod explain_budget_keeps_the_model;
mod fits_reach_their_optimum;
mod learn_rules_is_deterministic;
mod learner_follows_part_relations;
mod learner_noise_floor;
mod learner_recovers_ground_truth;
mod outcome_induction_paths_agree;
mod sampled_data_scores_as_drawn;
mod score_agrees_with_nid_score;
mod search_never_lowers_score;
mod weights_change_fitted_probabilities;
