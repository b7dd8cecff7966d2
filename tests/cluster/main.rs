//! CAPEL and its baselines: clustering in action and effect space, losses, final models.

#[path = "../support/mod.rs"]
mod support;

mod capel_keeps_opposite_directions;
mod capel_learn_is_deterministic;
mod capel_loss_never_rises;
mod capel_separates_latch_from_door;
mod capel_simul_hides_no_latch_opening;
mod capel_simul_keeps_latch_cones;
mod honest_final_models;
mod latches_learned_model_names_the_door;
