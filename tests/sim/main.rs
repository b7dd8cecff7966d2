//! The simulator: URDF cabinets in rapier, mechanisms, force-controlled actions, collection and rendering.

#[path = "../support/mod.rs"]
mod support;

mod box_blocks_door;
mod collect_is_deterministic;
mod collected_data_actuates_every_mechanism;
mod handle_unlocks_door;
mod kitchen_scene;
mod latch_needs_axis_alignment;
mod render_draws_the_scene;
mod settle_check_names_the_joint_and_the_torques;
