//! # SwingKnee FMU: the FMI 2.0 Co-Simulation C API
//!
//! A `cdylib` with modelIdentifier `SwingKnee` that exports all 34 FMI 2.0
//! common and Co-Simulation functions over `swingknee-model`, which holds all
//! the physics. This crate owns the C boundary only:
//!
//! * [`variables`]: the variable table (value references, causality, units,
//!   start values), the single source of truth for get/set and for
//!   modelDescription.xml (written by `scripts/package` from the same table);
//! * `exports`: the C functions, each behind one guard (null check, state
//!   mask, `catch_unwind`, status mapping, logging);
//! * `instance`, `settings`: an instance's values, checked parameters and
//!   stepping; `state`: the FMI state machine; `snapshot`: the serialized FMU
//!   state format; `logger`, `resources`, `ffi`.
//!
//! No global mutable state: instances are independent and may be stepped in
//! parallel threads (one thread per instance at a time, as FMI requires).
#![deny(unsafe_op_in_unsafe_fn)]
#![allow(non_snake_case)]

pub mod exports;
pub mod ffi;
mod instance;
mod logger;
mod resources;
mod settings;
mod snapshot;
mod state;
pub mod variables;

pub use exports::guid;
