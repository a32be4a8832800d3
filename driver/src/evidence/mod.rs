//! The study's evidence, computed with nothing written: each damper's
//! robustness grid (`robustness`), the identifiability of its optimum
//! (`identifiability`), the error budget (`budget`), how the robustness
//! verdict moves with its thresholds (`thresholds`), the verdict itself
//! (`verdict`), the multi-start searches the Spencer damper and the
//! controllers are fitted by (`seeded`), and `analysis`, which runs them all
//! for the study.
//!
//! Imports `simulation`, `fitting`, `context` and `request`; never `report`,
//! `explore` or `commands`, which render and serve what it finds.

pub mod analysis;
pub mod budget;
pub mod control;
pub mod identifiability;
pub mod robustness;
pub mod seeded;
pub mod spencer;
pub mod thresholds;
pub mod verdict;
