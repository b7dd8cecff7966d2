//! Planning with learned and hand-written models (PRADA), in belief and in the simulator.

#[path = "../support/mod.rs"]
mod support;

mod latches_plan_through_part_relations;
mod live_grounding_is_bit_identical;
mod plans_execute_in_simulation;
mod prada_plans_box_handle;
mod relevance_and_bounded_search;
