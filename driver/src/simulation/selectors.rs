//! The FMU's integer selectors as numbers, named once: the values of the
//! `damper`, `force_convention` and `thigh_source` enumerations of
//! SwingKnee's modelDescription.xml, which the driver sets before each
//! swing and the explorer reports.

use swingknee_model::ForceConvention;

use crate::simulation::case::{DamperKind, ThighChoice};

/// `damper`: the MR damper.
pub const DAMPER_MR: i32 = 1;
/// `damper`: the hydraulic damper.
pub const DAMPER_HYDRAULIC: i32 = 2;
/// `damper`: the Spencer (modified Bouc-Wen) MR damper.
pub const DAMPER_SPENCER: i32 = 3;
/// `force_convention`: damping always dissipates.
pub const CONVENTION_PHYSICAL: i32 = 1;
/// `force_convention`: the paper's Eq. (3)-(5) as printed.
pub const CONVENTION_PAPER_LITERAL: i32 = 2;
/// `thigh_source`: the thigh motion through the FMU's inputs.
pub const THIGH_INPUTS: i32 = 1;
/// `thigh_source`: the built-in Winter data.
pub const THIGH_WINTER: i32 = 2;
/// `thigh_source`: the built-in Eq. (7) fit.
pub const THIGH_HARMONIC: i32 = 3;

/// The `damper` value of `kind`.
pub fn damper(kind: DamperKind) -> i32 {
    match kind {
        DamperKind::Mr => DAMPER_MR,
        DamperKind::Hydraulic => DAMPER_HYDRAULIC,
    }
}

/// The `force_convention` value of `convention`.
pub fn convention(convention: ForceConvention) -> i32 {
    match convention {
        ForceConvention::Physical => CONVENTION_PHYSICAL,
        ForceConvention::PaperLiteral => CONVENTION_PAPER_LITERAL,
    }
}

/// The `thigh_source` value of `thigh`.
pub fn thigh_source(thigh: &ThighChoice) -> i32 {
    match thigh {
        ThighChoice::Table(_) => THIGH_INPUTS,
        ThighChoice::Winter { .. } => THIGH_WINTER,
        ThighChoice::Harmonic { .. } => THIGH_HARMONIC,
    }
}
