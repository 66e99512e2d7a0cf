//! The integration tests of the crate, one module per subject, linked as one test binary
//! (`cargo test --test it`; one module: `cargo test --test it peg::`).

mod accuracy;
mod common;
mod cross_check;
mod errors_and_stats;
mod events;
mod imex;
mod order;
mod quadrature;
mod scipy_reference;
mod stiff;
