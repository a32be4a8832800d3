//! The lowest layer: the swing to study and its simulation. The gait data
//! (Winter's, a swing file, or a motion-capture trial's swings), the cases
//! (a damper, its parameters, the thigh motion), the FMU import and the
//! evaluator running one FMU instance per thread, and the study setting
//! that scores a case against the reference swing. Also the independent
//! alternatives the error budget swaps in (a Dormand-Prince reference, a
//! natural-spline thigh).
//!
//! Imports nothing of the driver but `output` and `error`.

pub mod case;
pub mod evaluator;
pub mod fmu;
pub mod gait;
pub mod natural_spline;
pub mod runner;
pub mod sample;
pub mod selectors;
pub mod study;
