//! FMI 3.0 `modelDescription.xml` from the same variable table as FMI 2.0's.
//!
//! One table, two standards: the FMU serves both from one binary, so the FMI 3.0
//! interface is derived from the table by fixed rules rather than declared again.
//!
//! # What changes from FMI 2.0
//! - **Value references** are unique over all variables in FMI 3.0 ("valueReference
//!   ... must be unique for all variables", section 2.4.7), where the table's are
//!   unique per base type (FMI 2.0). An FMI 3.0 value reference is the table's plus
//!   an offset per base type ([`value_reference`]): Float64 keep theirs (0 to 999),
//!   Int32 are 1000 + theirs, Boolean 2000 +, String 3000 +; [`table_reference`] is
//!   the inverse. A table with a value reference of 1000 or more is refused.
//! - **The independent variable** is required ("Exactly one variable of an FMU must
//!   be defined as independent"): a table without one gets `time` (Float64, s) at
//!   value reference [`TIME`].
//! - **Types**: Real is Float64 (its unit and display unit through a `<Float64Type>`
//!   per unit and display unit, named `rad.deg` or `s`), Integer is Int32, Boolean and String keep their
//!   names; a String's start value is a `<Start value=""/>` child. Enumerations are
//!   not written (this project's tables have none; a table with one is refused).
//! - **ModelStructure** lists unknowns by value reference: `Output`,
//!   `ContinuousStateDerivative` (in state-vector order), `InitialUnknown` and
//!   `EventIndicator` (the table's event indicator variables, in order). FMI 3.0's
//!   knowns include the tunable parameters and the independent variable, which
//!   FMI 2.0's do not: each dependency list gets them all added (a claimed
//!   dependency may be absent, a missing one would be wrong).
//! - **Type names** are `unit.` and the unit (`unit.rad.deg` with a display unit),
//!   never a variable's name, which FMI 3.0 forbids (a parameter may be called `s`).
//! - **The instantiation token** is the interface hash of the table with its own tag
//!   ([`crate::guid::instantiation_token`]): an FMI 2.0 GUID is never accepted as an
//!   FMI 3.0 token, nor the reverse.
//! - **Capabilities**: FMI 3.0's flags from the table's; Co-Simulation has no
//!   intermediate update, and a table with event indicators may return early from
//!   fmi3DoStep at its events (`mightReturnEarlyFromDoStep`) and has Event Mode
//!   (`hasEventMode`).

mod generate;
mod schema;
mod terminals;

pub use generate::{model_description, to_xml, FMI3_VERSION};
pub use schema::*;
pub use terminals::{terminals_and_icons, TerminalSpec};

use crate::attributes::BaseType;

/// The offset of the Int32 value references.
pub const INT32_OFFSET: u32 = 1000;
/// The offset of the Boolean value references.
pub const BOOLEAN_OFFSET: u32 = 2000;
/// The offset of the String value references.
pub const STRING_OFFSET: u32 = 3000;
/// The value reference of `time`, the independent variable added to a table without
/// one.
pub const TIME: u32 = 4000;

/// The FMI 3.0 value reference of the table's variable of base type `base` and value
/// reference `vr` (below 1000, which [`model_description`] checks).
pub const fn value_reference(base: BaseType, vr: u32) -> u32 {
    vr + match base {
        BaseType::Real => 0,
        BaseType::Integer => INT32_OFFSET,
        BaseType::Boolean => BOOLEAN_OFFSET,
        BaseType::String => STRING_OFFSET,
    }
}

/// The table's base type and value reference of the FMI 3.0 value reference `vr`,
/// or None for [`TIME`] and anything beyond.
pub const fn table_reference(vr: u32) -> Option<(BaseType, u32)> {
    match vr {
        0..INT32_OFFSET => Some((BaseType::Real, vr)),
        INT32_OFFSET..BOOLEAN_OFFSET => Some((BaseType::Integer, vr - INT32_OFFSET)),
        BOOLEAN_OFFSET..STRING_OFFSET => Some((BaseType::Boolean, vr - BOOLEAN_OFFSET)),
        STRING_OFFSET..TIME => Some((BaseType::String, vr - STRING_OFFSET)),
        _ => None,
    }
}
