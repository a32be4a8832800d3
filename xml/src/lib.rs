//! An FMI 2.0 or 3.0 `modelDescription.xml` from one `const` variable table, for any
//! model (this project's FMUs use it for SwingKnee and GaitSource).
//!
//! This crate owns everything about an FMU's XML interface:
//! - [`rows`] and [`units`]: builders of a table's rows and its SI units (rad with
//!   deg display units).
//! - [`lookup`]: compile-time lookups over a table (value references by name, counts,
//!   a row index), for the crate that declares it.
//! - [`table`]: the variable table ([`ModelSpec`] and friends), `const`-constructible so
//!   that the FMU crate declares its interface once, as a `static`, and uses the same
//!   table for `fmi2Get*`/`fmi2Set*` dispatch and for the XML. The two cannot drift.
//! - [`ModelSpec::validate`]: the FMI 2.0 rules a table must meet (unique names and value
//!   references, the causality/variability/initial tables and start-value rules of
//!   section 2.2.7, units, enumerations, `ModelStructure`), returning a [`SpecError`].
//! - [`guid()`]: a SHA-256 fingerprint of the interface over a canonical encoding, which
//!   the FMU recomputes at run time to check the GUID given to `fmi2Instantiate`.
//! - [`schema`]: serde structs mirroring `fmi2ModelDescription.xsd`;
//!   [`model_description`] builds one from a table, [`to_xml`] writes it and
//!   [`from_xml`] reads any FMI 2.0 model description back.
//! - [`fmi3`]: the FMI 3.0 description of the same table, derived by fixed rules
//!   (value references offset per type, `time`, ModelStructure by value reference),
//!   and [`instantiation_token`], its fingerprint.
//!
//! No XML is written by hand: the document is the serde serialisation of [`schema`].
//!
//! # Why serde + quick-xml and not the `fmi-schema` crate
//! `fmi-schema` (0.8, crates.io) reads and writes FMI 2.0 and 3.0 model descriptions,
//! but its FMI 2.0 side does not fit here: its `ScalarVariable` `<Real>` has no `unit`,
//! `displayUnit`, `min` or `max`; a `<ScalarVariable>` `<Enumeration>` is a bare variant
//! without `declaredType` or `start`, and its type definitions carry no enumeration
//! items — all things this FMU's XML needs. Its sibling `fmi-export`, which builds
//! descriptions from Rust declarations, targets FMI 3.0 only. It also builds on
//! `hard-xml` and owned `String`s, so it could only be the output format, not the
//! `static` table; the table, validation and GUID would have to be written anyway. A
//! serde mirror of the parts of the XSD this project uses is a few hundred lines of
//! plain structs with no such gaps, and quick-xml is the maintained serde XML backend.
//!
//! # Numbers
//! Reals are written so that they parse back to the same bits and are valid
//! `xs:double`s (see [`xsd::format_double`]); booleans as `true`/`false`. There is no
//! `generationDateAndTime`, so the same table always gives the same bytes.

#![forbid(unsafe_code)]

mod attributes;
mod codec;
pub mod fmi3;
mod generate;
mod guid;
pub mod lookup;
pub mod rows;
mod rules;
pub mod schema;
mod spec_error;
pub mod table;
pub mod units;
mod validate;
pub mod xsd;

pub use attributes::{BaseType, Causality, Initial, Variability};
pub use codec::{from_xml, to_xml, XmlError};
pub use generate::{model_description, FMI_VERSION};
pub use guid::{guid, instantiation_token, ENCODING_TAG, FMI3_ENCODING_TAG};
pub use schema::FmiModelDescription;
pub use spec_error::SpecError;
pub use table::{
    str_eq, BaseUnitExponents, CoSimulationCapabilities, DefaultExperimentSpec, DisplayUnitSpec,
    EnumItemSpec, EnumerationTypeSpec, ModelExchangeCapabilities, ModelSpec, StateSpec, UnitSpec,
    VariableKind, VariableSpec,
};
