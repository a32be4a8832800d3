//! The FMI 2.0 calls of a swing, through the `fmi` crate: the interface read
//! with `fmi-description` (which sees units), the instance with a saved FMU
//! state to restore per candidate.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, FmuState, InstanceCS};
use fmi::traits::FmiImport;

use super::{fmu_error, Calls, Declared};
use crate::DriverError;

/// The variables of the FMU's FMI 2.0 model description.
pub(super) fn declared(import: &Fmi2Import) -> Result<Vec<Declared>, String> {
    let xml_path = import.archive_path().join("modelDescription.xml");
    let text = std::fs::read_to_string(&xml_path).map_err(|e| e.to_string())?;
    let description = fmi_description::from_xml(&text).map_err(|e| e.to_string())?;
    Ok(description
        .model_variables
        .variables
        .into_iter()
        .map(|v| Declared {
            causality: v.causality.map_or("local", |c| c.as_str()),
            unit: v.real.and_then(|r| r.unit),
            value_reference: v.value_reference,
            name: v.name,
        })
        .collect())
}

/// An FMI 2.0 Co-Simulation instance and the state saved after
/// initialisation.
pub(super) struct Instance {
    inner: InstanceCS,
    saved: Option<FmuState>,
}

impl Instance {
    pub(super) fn new(import: &Fmi2Import) -> Result<Self, String> {
        let inner = import
            .instantiate_cs("swingknee-driver", false, false)
            .map_err(|e| e.to_string())?;
        Ok(Self { inner, saved: None })
    }
}

impl Calls for Instance {
    fn reset(&mut self) -> Result<(), DriverError> {
        self.saved = None;
        Common::reset(&mut self.inner).map_err(|e| fmu_error("fmi2Reset", e))?;
        Ok(())
    }
    fn set_reals(&mut self, refs: &[u32], values: &[f64]) -> Result<(), DriverError> {
        self.inner
            .set_real(refs, values)
            .map_err(|e| fmu_error("fmi2SetReal", e))?;
        Ok(())
    }
    fn set_integers(&mut self, refs: &[u32], values: &[i32]) -> Result<(), DriverError> {
        self.inner
            .set_integer(refs, values)
            .map_err(|e| fmu_error("fmi2SetInteger", e))?;
        Ok(())
    }
    fn initialize(&mut self) -> Result<(), DriverError> {
        self.inner
            .setup_experiment(None, 0.0, None)
            .map_err(|e| fmu_error("fmi2SetupExperiment", e))?;
        self.inner
            .enter_initialization_mode()
            .map_err(|e| fmu_error("fmi2EnterInitializationMode", e))?;
        self.inner
            .exit_initialization_mode()
            .map_err(|e| fmu_error("fmi2ExitInitializationMode", e))?;
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), DriverError> {
        self.inner
            .do_step(t, h, true)
            .map_err(|e| fmu_error("fmi2DoStep", e))?;
        Ok(())
    }
    fn get_reals(&mut self, refs: &[u32], out: &mut [f64]) -> Result<(), DriverError> {
        self.inner
            .get_real(refs, out)
            .map_err(|e| fmu_error("fmi2GetReal", e))?;
        Ok(())
    }
    fn save(&mut self) -> Result<bool, DriverError> {
        let state = self
            .inner
            .get_fmu_state()
            .map_err(|e| fmu_error("fmi2GetFMUstate", e))?;
        self.saved = Some(state);
        Ok(true)
    }
    fn restore(&mut self) -> Result<(), DriverError> {
        let state = self.saved.as_ref().expect("restore follows save");
        let status = self.inner.set_fmu_state(state);
        fmi::traits::FmiStatus::ok(status).map_err(|e| fmu_error("fmi2SetFMUstate", e))?;
        Ok(())
    }
}
