//! The models this library serves: one line per model. One binary serves
//! them all, packaged as one FMU each (its own modelDescription.xml, from
//! its table); fmi2Instantiate picks the model by the GUID the master read
//! from that file, and `scripts/build-fmu` packages every model listed here.
//!
//! Adding a model: its table (`variables.rs`) and its equations (`mod.rs`,
//! a [`Model`]) in a module of its own, and a line in [`MODELS`]; a page of
//! documentation (`documentation.html`, [`Model::DOCUMENTATION`]) if it
//! needs more than the generated one.

use fmi_description::ModelSpec;
use swingknee_model::GaitTable;

use crate::gaitsource::GaitSource;
use crate::instance::Instance;
use crate::lifecycle::Interface;
use crate::model::Model;
use crate::slave::Slave;
use crate::swingcontroller::SwingController;
use crate::swingknee::SwingKnee;

/// Makes an instance for an interface with the built-in motions of a gait
/// table.
pub type Instantiate = fn(&GaitTable, Interface) -> Result<Box<dyn Slave>, String>;

/// A model as the C layer and the packager see it.
pub struct Entry {
    /// The variable table.
    pub spec: &'static ModelSpec,
    /// The GUID of its modelDescription.xml.
    pub guid: fn() -> &'static str,
    /// Its instances.
    pub instantiate: Instantiate,
    /// Its documentation page's template, if it has its own.
    pub documentation: Option<&'static str>,
    /// Its FMI 3.0 terminals.
    pub terminals: &'static [fmi_description::fmi3::TerminalSpec],
}

impl Entry {
    /// The entry of the model `M`.
    pub const fn of<M: Model>() -> Self {
        Self {
            spec: M::SPEC,
            guid: M::guid,
            instantiate: Instance::<M>::boxed,
            documentation: M::DOCUMENTATION,
            terminals: M::TERMINALS,
        }
    }
}

/// Every model, SwingKnee first.
pub static MODELS: [Entry; 3] = [
    Entry::of::<SwingKnee>(),
    Entry::of::<GaitSource>(),
    Entry::of::<SwingController>(),
];

/// The model whose GUID is `guid`.
pub fn by_guid(guid: &str) -> Option<&'static Entry> {
    MODELS.iter().find(|m| (m.guid)() == guid)
}

/// The model whose FMI 3.0 instantiation token is `token`.
pub fn by_token(token: &str) -> Option<&'static Entry> {
    static TOKENS: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
    let tokens = TOKENS.get_or_init(|| {
        MODELS
            .iter()
            .map(|m| fmi_description::instantiation_token(m.spec))
            .collect()
    });
    MODELS
        .iter()
        .zip(tokens)
        .find(|(_, t)| *t == token)
        .map(|(m, _)| m)
}

/// The model whose modelIdentifier is `identifier`.
pub fn by_identifier(identifier: &str) -> Option<&'static Entry> {
    MODELS
        .iter()
        .find(|m| m.spec.model_identifier == identifier)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{
        gaitsource::variables as gait, swingcontroller::variables as control,
        swingknee::variables as knee,
    };
    use fmi_description::{BaseType, VariableSpec};

    type RealLookup = fn(u32) -> Option<&'static VariableSpec>;

    #[test]
    fn every_table_is_valid_fmi_with_contiguous_references() {
        let tables: [(&ModelSpec, RealLookup, usize); 3] = [
            (&knee::MODEL, knee::real_variable, knee::N_REAL),
            (&gait::MODEL, gait::real_variable, gait::N_REAL),
            (&control::MODEL, control::real_variable, control::N_REAL),
        ];
        for (spec, real_variable, n_real) in tables {
            spec.validate().unwrap();
            for base in [BaseType::Real, BaseType::Integer, BaseType::Boolean] {
                let n = fmi_description::lookup::count(spec.variables, base) as u32;
                for vr in 0..n {
                    assert!(spec.variable(base, vr).is_some(), "{base:?} {vr} missing");
                }
            }
            for vr in 0..n_real as u32 {
                assert_eq!(real_variable(vr), spec.variable(BaseType::Real, vr));
            }
            assert!(real_variable(n_real as u32).is_none());
        }
    }

    #[test]
    fn guids_and_identifiers_are_distinct() {
        assert_ne!((MODELS[0].guid)(), (MODELS[1].guid)());
        assert_ne!((MODELS[1].guid)(), (MODELS[2].guid)());
        assert_eq!(
            by_identifier("GaitSource").unwrap().spec.model_name,
            "GaitSource"
        );
        assert!(by_guid("{not a guid}").is_none());
        for m in &MODELS {
            assert!(std::ptr::eq(by_guid((m.guid)()).unwrap(), m));
        }
    }

    /// The GUID fmi2Instantiate checks is the one the packaged
    /// modelDescription.xml carries, generated from the table.
    #[test]
    fn each_guid_is_its_model_descriptions() {
        for m in &MODELS {
            let description = fmi_description::model_description(m.spec).unwrap();
            assert_eq!((m.guid)(), description.guid, "{}", m.spec.model_name);
        }
    }
}
