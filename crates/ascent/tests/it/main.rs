//! The integration tests of the crate, one module per subject, linked as one test binary
//! (`cargo test --test it`; one module: `cargo test --test it peg::`).

mod aborts;
mod aerodynamics;
mod attitude;
mod bad_input;
mod boosters;
mod common;
mod fuzz_regressions;
mod guidance_cycles;
mod imex_6dof;
mod j2_coast;
mod jezero;
mod liftoff;
mod linear_tangent;
mod module_graph;
mod montecarlo;
mod nesc_checkcases;
mod optimal_ascent;
mod orientation;
mod peg;
mod peg_off_path;
mod peg_predictor;
mod pitch_table;
mod plane_targeting;
mod properties;
mod seed_pinned;
mod seed_reference;
mod stage_throttle;
mod surface;
mod throttle_limits;
mod verification;
mod windows;
