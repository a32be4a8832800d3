//! The FMI 3.0 calls of a swing, through the `fmi` crate: the interface read
//! from its FMI 3.0 model description (units through the variables' declared
//! types), the value references FMI 3.0's own. No saved state: the `fmi`
//! crate (0.8) leaves fmi3GetFMUState unbound, so each case resets and
//! initialises.

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::InstanceCS;
use fmi::fmi3::schema::{Causality, TypeDefinition, Variable};
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use fmi::traits::FmiImport;

use super::{fmu_error, Calls, Declared};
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
    let variables = &description.model_variables;
    variables
        .variables
        .iter()
        .zip(variables.iter_abstract())
        .map(|(v, a)| {
            let unit = match v {
                Variable::Float64(f) => unit_of(f.declared_type.as_deref()),
                _ => None,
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
}

impl Calls for Instance {
    fn reset(&mut self) -> Result<(), DriverError> {
        Common::reset(&mut self.inner).map_err(|e| fmu_error("fmi3Reset", e))?;
        Ok(())
    }
    fn set_reals(&mut self, refs: &[u32], values: &[f64]) -> Result<(), DriverError> {
        self.inner
            .set_float64(refs, values)
            .map_err(|e| fmu_error("fmi3SetFloat64", e))?;
        Ok(())
    }
    fn set_integers(&mut self, refs: &[u32], values: &[i32]) -> Result<(), DriverError> {
        self.inner
            .set_int32(refs, values)
            .map_err(|e| fmu_error("fmi3SetInt32", e))?;
        Ok(())
    }
    fn initialize(&mut self) -> Result<(), DriverError> {
        Common::enter_initialization_mode(&mut self.inner, None, 0.0, None)
            .map_err(|e| fmu_error("fmi3EnterInitializationMode", e))?;
        Common::exit_initialization_mode(&mut self.inner)
            .map_err(|e| fmu_error("fmi3ExitInitializationMode", e))?;
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), DriverError> {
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
    fn get_reals(&mut self, refs: &[u32], out: &mut [f64]) -> Result<(), DriverError> {
        self.inner
            .get_float64(refs, out)
            .map_err(|e| fmu_error("fmi3GetFloat64", e))?;
        Ok(())
    }
    fn save(&mut self) -> Result<bool, DriverError> {
        Ok(false)
    }
    fn restore(&mut self) -> Result<(), DriverError> {
        unreachable!("FMI 3.0 instances save no state")
    }
}
