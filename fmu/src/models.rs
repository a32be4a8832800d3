//! The models this library serves. One binary serves both: packaged as
//! SwingKnee.fmu and as GaitSource.fmu (each with its own
//! modelDescription.xml), it picks the model in fmi2Instantiate by the GUID
//! the master read from that file.

use swingknee_model::GaitTable;
use swingknee_xml::ModelSpec;

use crate::gaitsource::{self, GaitSource};
use crate::slave::Slave;
use crate::swingknee::{self, SwingKnee};

/// A model: its table, its GUID and how to make an instance.
pub struct Model {
    /// The variable table.
    pub spec: &'static ModelSpec,
    /// The GUID of its modelDescription.xml.
    pub guid: fn() -> &'static str,
    /// An instance with the built-in motions of a gait table.
    pub instantiate: fn(&GaitTable) -> Result<Box<dyn Slave>, String>,
}

/// Every model, SwingKnee first.
pub static MODELS: [Model; 2] = [
    Model {
        spec: &swingknee::variables::MODEL,
        guid: swingknee::guid,
        instantiate: |gait| Ok(Box::new(SwingKnee::new(gait)?)),
    },
    Model {
        spec: &gaitsource::variables::MODEL,
        guid: gaitsource::guid,
        instantiate: |gait| Ok(Box::new(GaitSource::new(gait)?)),
    },
];

/// The model whose GUID is `guid`.
pub fn by_guid(guid: &str) -> Option<&'static Model> {
    MODELS.iter().find(|m| (m.guid)() == guid)
}

/// The model whose modelIdentifier is `identifier`.
pub fn by_identifier(identifier: &str) -> Option<&'static Model> {
    MODELS
        .iter()
        .find(|m| m.spec.model_identifier == identifier)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{gaitsource::variables as gait, swingknee::variables as knee};
    use swingknee_xml::{BaseType, VariableSpec};

    type RealLookup = fn(u32) -> Option<&'static VariableSpec>;

    #[test]
    fn every_table_is_valid_fmi_with_contiguous_references() {
        let tables: [(&ModelSpec, RealLookup, usize); 2] = [
            (&knee::MODEL, knee::real_variable, knee::N_REAL),
            (&gait::MODEL, gait::real_variable, gait::N_REAL),
        ];
        for (spec, real_variable, n_real) in tables {
            spec.validate().unwrap();
            for base in [BaseType::Real, BaseType::Integer, BaseType::Boolean] {
                let n = crate::table::count(spec.variables, base) as u32;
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
        assert_eq!(
            by_identifier("GaitSource").unwrap().spec.model_name,
            "GaitSource"
        );
        assert!(by_guid("{not a guid}").is_none());
        for m in &MODELS {
            assert!(std::ptr::eq(by_guid((m.guid)()).unwrap(), m));
        }
    }
}
