//! The driver tested as a user runs it (the `swingknee` binary, its files
//! and its messages) and through its library: one test binary (one link of
//! the driver instead of twelve), a module per concern. Run one module with
//! a filter, e.g. `cargo test -p swingknee-driver --test cli study_paths`.

mod common;

mod bad_input;
mod controlled;
mod data_path;
mod end_to_end;
mod explore;
mod fmu_vs_model;
mod gait_cli;
mod gait_fit;
mod reference_solution;
mod rescore;
mod seed_agreement;
mod spencer;
mod study_paths;
mod study_report;
