//! Rendering: the tables and JSON of fits, metrics and grids (`tables`),
//! the result files of fits and grids (`files`), the figures (`figures`,
//! drawn by the swingknee-plots crate), the parameter spread over swings
//! (`strides`), and the study's Markdown report (`markdown`, with its
//! evidence sections in `sections`).
//!
//! Imports the layers it renders (`simulation`, `fitting`, `evidence`) and
//! `output`; never `explore` or `commands`.

pub mod control;
pub mod figures;
pub mod files;
pub mod markdown;
pub mod sections;
pub mod spencer;
pub mod strides;
pub mod tables;
