//! # SwingKnee FMU: the FMI 2.0 Co-Simulation and Model Exchange C API
//!
//! A `cdylib` that exports all 44 FMI 2.0 functions (the common ones,
//! Co-Simulation's and Model Exchange's) over `swingknee-model`, which holds
//! all the physics. It serves two models
//! from one binary, packaged as two FMUs: `SwingKnee` (the knee) and
//! `GaitSource` (the thigh and hip motion a gait model would give it);
//! fmi2Instantiate picks the model by GUID ([`registry`]). This crate owns the
//! C boundary only, in layers that import only downward:
//!
//! * `exports`: the C functions, each behind one guard (null check, state
//!   mask, `catch_unwind`, status mapping, logging with the function's
//!   name), over a [`slave::Slave`];
//! * [`instance`]: the FMI layer every model shares, generic over a
//!   [`model::Model`], over [`lifecycle`] (the state machine's state and the
//!   experiment's times) and [`values`] (the typed value store and the
//!   checks of a set); FMU states;
//! * [`swingknee`], [`gaitsource`]: each model's variable table (the single
//!   source of truth for its value references, get/set and
//!   modelDescription.xml, written by `scripts/package` from the same table)
//!   and its equations, as a [`model::Model`];
//! * shared by both: [`table`] (what every model description shares),
//!   `sources` (the built-in thigh motions), `user_gait` (a user's gait
//!   file in their place), `state` (the FMI state
//!   machine), `snapshot` (the serialized FMU state's frame), `logger`,
//!   `resources`, `ffi`.
//!
//! No global mutable state: instances are independent and may be stepped in
//! parallel threads (one thread per instance at a time, as FMI requires).
#![deny(unsafe_op_in_unsafe_fn)]
#![allow(non_snake_case)]

pub mod exports;
pub mod ffi;
pub mod ffi3;
pub mod gaitsource;
pub mod instance;
pub mod lifecycle;
mod logger;
pub mod model;
pub mod registry;
mod resources;
pub mod slave;
mod snapshot;
mod sources;
mod state;
pub mod swingcontroller;
pub mod swingknee;
pub mod table;
mod user_gait;
pub mod values;
