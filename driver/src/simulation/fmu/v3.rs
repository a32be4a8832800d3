//! The FMI 3.0 calls of a swing, through the `fmi` crate: the interface read
//! from its FMI 3.0 model description (units through the variables' declared
//! types), the value references FMI 3.0's own. No saved state: the `fmi`
//! crate (0.8) leaves fmi3GetFMUState unbound, so each case resets and
//! initialises.

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::InstanceCS;
use fmi::fmi3::schema::AbstractVariableTrait;
use fmi::fmi3::schema::{Causality, TypeDefinition, Variable};
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use fmi::traits::FmiImport;

use super::{fmu_error, Declared};
use crate::DriverError;

/// The variables of the FMU's FMI 3.0 model description.
pub(super) fn declared(import: &Fmi3Import) -> Vec<Declared> {
    let description = import.model_description();
    let unit_of = |declared_type: Option<&str>| {
        let types = description.type_definitions.as_ref()?;
        types.type_definitions.iter().find_map(|t| match t {
            TypeDefinition::Float64(t) if Some(t.name.as_str()) == declared_type => t.unit.clone(),
            _ => None,
        })
    };
    description
        .model_variables
        .variables
        .iter()
        .map(|v| {
            let unit = match v {
                Variable::Float64(f) => unit_of(f.declared_type.as_deref()),
                _ => None,
            };
            let a: &dyn AbstractVariableTrait = match v {
                Variable::Float64(f) => f,
                Variable::Int32(i) => i,
                Variable::Boolean(b) => b,
                Variable::String(s) => s,
                Variable::Float32(f) => f,
                Variable::Int8(i) => i,
                Variable::UInt8(i) => i,
                Variable::Int16(i) => i,
                Variable::UInt16(i) => i,
                Variable::UInt32(i) => i,
                Variable::Int64(i) => i,
                Variable::UInt64(i) => i,
                Variable::Binary(b) => b,
                Variable::Clock(c) => c,
            };
            Declared {
                name: a.name().to_owned(),
                causality: causality(a.causality()),
                unit,
                value_reference: a.value_reference(),
            }
        })
        .collect()
}

/// The standard's spelling of `c`.
fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
        Causality::Dependent => "dependent",
        Causality::StructuralParameter => "structuralParameter",
    }
}

/// An FMI 3.0 Co-Simulation instance (no Event Mode, no early return).
pub(super) struct Instance {
    inner: InstanceCS,
}

impl Instance {
    pub(super) fn new(import: &Fmi3Import) -> Result<Self, String> {
        let inner = import
            .instantiate_cs("swingknee-driver", false, false, false, false, &[])
            .map_err(|e| e.to_string())?;
        Ok(Self { inner })
    }
    pub(super) fn reset(&mut self) -> Result<(), DriverError> {
        Common::reset(&mut self.inner).map_err(|e| fmu_error("fmi3Reset", e))?;
        Ok(())
    }
    pub(super) fn set_reals(&mut self, refs: &[u32], values: &[f64]) -> Result<(), DriverError> {
        self.inner
            .set_float64(refs, values)
            .map_err(|e| fmu_error("fmi3SetFloat64", e))?;
        Ok(())
    }
    pub(super) fn set_integers(&mut self, refs: &[u32], values: &[i32]) -> Result<(), DriverError> {
        self.inner
            .set_int32(refs, values)
            .map_err(|e| fmu_error("fmi3SetInt32", e))?;
        Ok(())
    }
    pub(super) fn initialize(&mut self) -> Result<(), DriverError> {
        Common::enter_initialization_mode(&mut self.inner, None, 0.0, None)
            .map_err(|e| fmu_error("fmi3EnterInitializationMode", e))?;
        Common::exit_initialization_mode(&mut self.inner)
            .map_err(|e| fmu_error("fmi3ExitInitializationMode", e))?;
        Ok(())
    }
    pub(super) fn do_step(&mut self, t: f64, h: f64) -> Result<(), DriverError> {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        self.inner
            .do_step(
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
            .map_err(|e| fmu_error("fmi3DoStep", e))?;
        Ok(())
    }
    pub(super) fn get_reals(&mut self, refs: &[u32], out: &mut [f64]) -> Result<(), DriverError> {
        self.inner
            .get_float64(refs, out)
            .map_err(|e| fmu_error("fmi3GetFloat64", e))?;
        Ok(())
    }
}
