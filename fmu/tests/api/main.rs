//! The FMU's C API tested from the outside, as a master calls it: one test
//! binary (one link instead of eleven), a module per concern. Run one module
//! with a filter, e.g. `cargo test -p swingknee-fmu --test api fuzz_sequences`.

mod common;

mod c_api;
mod commanded;
mod concurrency;
mod dependencies;
mod exchange;
mod fmi3;
mod fuzz_exchange;
mod fuzz_sequences;
mod gait_file;
mod gait_source;
mod golden_state;
mod integrator;
mod numerical_faults;
mod parameters;
mod spencer;
mod swing_controller;
