//! The model against independent expectations (analytic solutions,
//! conservation laws, a reference solver's data, the paper's figures): one
//! test binary, a module per concern. Run one module with a filter, e.g.
//! `cargo test -p swingknee-model --test model reference`.

mod common;

mod controller;
mod convergence;
mod energy;
mod field;
mod loads;
mod metrics;
mod physics;
mod reference;
mod spencer;
mod tolerance;
mod validation;
