//! Creating, configuring, initialising, ending and freeing an instance.

use super::*;

/// Platform of the binary types.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// FMI version.
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// Creates an instance; null (with a logged reason) on any problem.
///
/// # Safety
/// Strings must be null or NUL-terminated; `functions` null or valid.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-null, and the master passes a valid callback struct.
    let callbacks = unsafe { *functions };
    // SAFETY: the strings are null or NUL-terminated per the contract.
    let (name, given_guid, location) = unsafe {
        (
            string(instance_name),
            string(fmu_guid),
            string(fmu_resource_location),
        )
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        let model = given_guid.as_deref().and_then(crate::registry::by_guid);
        let logger = Logger::new(
            callbacks.logger,
            callbacks.component_environment,
            name.as_deref()
                .unwrap_or(model.map_or("FMU", |m| m.spec.model_identifier)),
            model.map_or(&[], |m| m.spec.log_categories),
            logging_on != 0,
        );
        let Some(interface) = Interface::from_code(fmu_type) else {
            logger.refusal(ERROR, &format!(
                "fmi2Instantiate: fmuType = {fmu_type}: this FMU supports Model Exchange ({MODEL_EXCHANGE}) and Co-Simulation ({CO_SIMULATION})"
            ));
            return None;
        };
        let gait = || match location.as_deref() {
            None | Some("") => Ok(None),
            Some(url) => crate::resources::gait_table(url).map(Some),
        };
        create(
            logger,
            "fmi2Instantiate",
            name.as_deref(),
            model,
            interface,
            gait,
            || {
                let known: Vec<String> = crate::registry::MODELS
                    .iter()
                    .map(|m| format!("{} {}", m.spec.model_identifier, (m.guid)()))
                    .collect();
                format!(
                "GUID {:?} is none of this binary's ({}): modelDescription.xml and binary from different builds?",
                given_guid.as_deref().unwrap_or("(null)"),
                known.join(", ")
            )
            },
        )
    }));
    match result {
        Ok(Some(instance)) => Box::into_raw(instance) as fmi2Component,
        _ => std::ptr::null_mut(),
    }
}

/// What fmi2Instantiate and fmi3Instantiate* share once the logger exists and
/// the model is looked up: the instance name checked, the model found (else
/// `unknown_model` says why), the gait table read from the resources (`None`:
/// no resource location given, the built-in data), the instance made for
/// `interface`. None, with the reason logged under `function`'s name, on any
/// problem.
pub(super) fn create(
    logger: Logger,
    function: &str,
    name: Option<&str>,
    model: Option<&'static crate::registry::Entry>,
    interface: Interface,
    gait: impl FnOnce() -> Result<Option<GaitTable>, String>,
    unknown_model: impl FnOnce() -> String,
) -> Option<Box<Instance>> {
    let refuse = |message: String| {
        logger.refusal(ERROR, &format!("{function}: {message}"));
        None
    };
    if name.is_none_or(str::is_empty) {
        return refuse("instanceName must be a non-empty string".into());
    }
    let Some(model) = model else {
        return refuse(unknown_model());
    };
    let gait = match gait() {
        Ok(Some(gait)) => gait,
        Ok(None) => {
            logger.status(
                WARNING,
                &format!("{function}: no resource location given; using the Winter data built into the binary"),
            );
            GaitTable::winter()
        }
        Err(e) => return refuse(e),
    };
    match (model.instantiate)(&gait, interface) {
        Ok(slave) => Some(Box::new(Instance {
            logger,
            slave,
            strings: Vec::new(),
            early_return: false,
            event_mode: false,
            intermediate_update: None,
        })),
        Err(e) => refuse(e),
    }
}

/// Frees an instance.
///
/// # Safety
/// `c` is null or a live instance, not used after this call.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: the contract is `free`'s.
    unsafe { free(c) }
}

/// Frees an instance of either standard.
///
/// # Safety
/// `c` is null or a live instance, not used after this call.
pub(super) unsafe fn free(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(|| {
        // SAFETY: `c` came from Box::into_raw in an instantiate function and
        // is freed once.
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    });
}

fmi_function! {
    /// Switches log categories.
    ///
    /// # Safety
    /// `c` live; `categories` points to `n` C strings.
    fn fmi2SetDebugLogging(
        c,
        logging_on: fmi2Boolean,
        n: usize,
        categories: *const fmi2String,
    ) under state::ANY_BUT_FATAL => |i| {
        set_debug_logging(i, logging_on != 0, slice(categories, n, "categories")?)?;
        Ok(OK)
    }
}

/// Switches the named log categories (all, for none) on or off (FMI 2.0 and
/// 3.0 alike).
///
/// # Safety
/// Each pointer of `names` is null or NUL-terminated.
pub(super) unsafe fn set_debug_logging(
    i: &mut Instance,
    on: bool,
    names: &[*const c_char],
) -> Outcome {
    let mut list = Vec::with_capacity(names.len());
    for &p in names {
        // SAFETY: per the contract.
        let name = unsafe { string(p) };
        list.push(name.ok_or_else(|| Failure::Error("a category is a null pointer".into()))?);
    }
    i.logger
        .set_categories(on, &list)
        .map_err(|name| Failure::Error(format!("unknown log category {name:?}")))
}

fmi_function! {
    /// Start and stop time, and the tolerance, when defined, as the value of
    /// the model's `tolerance` parameter (SwingKnee's adaptive integrator;
    /// GaitSource has none). All or nothing.
    ///
    /// # Safety
    /// `c` live.
    fn fmi2SetupExperiment(
        c,
        tolerance_defined: fmi2Boolean,
        tolerance: fmi2Real,
        start_time: fmi2Real,
        stop_time_defined: fmi2Boolean,
        stop_time: fmi2Real,
    ) under state::BEFORE_INITIALIZATION => |i| {
        let tolerance = (tolerance_defined != 0).then_some(tolerance);
        let stop = (stop_time_defined != 0).then_some(stop_time);
        setup_experiment(i, tolerance, start_time, stop)?;
        Ok(OK)
    }
}

/// The start and stop time, and the tolerance when defined, set all or
/// nothing (fmi2SetupExperiment; part of fmi3EnterInitializationMode).
pub(super) fn setup_experiment(
    i: &mut Instance,
    tolerance: Option<f64>,
    start_time: f64,
    stop: Option<f64>,
) -> Outcome {
    let mut experiment = *i.slave.experiment();
    experiment.setup(start_time, stop).map_err(Failure::Error)?;
    if let Some(tolerance) = tolerance {
        i.slave.set_tolerance(tolerance)?;
    }
    *i.slave.experiment() = experiment;
    Ok(())
}

fmi_function! {
    /// Enters initialization mode.
    ///
    /// # Safety
    /// `c` live.
    fn fmi2EnterInitializationMode(c) under state::BEFORE_INITIALIZATION => |i| {
        i.slave.experiment().state = State::InitializationMode;
        Ok(OK)
    }
}

fmi_function! {
    /// Leaves initialization mode: the simulation starts from the values set
    /// (SwingKnee: the swing starts from the start values).
    ///
    /// # Safety
    /// `c` live.
    fn fmi2ExitInitializationMode(c) under state::INITIALIZATION => |i| {
        i.slave.exit_initialization()?;
        Ok(OK)
    }
}

fmi_function! {
    /// Ends the simulation.
    ///
    /// # Safety
    /// `c` live.
    fn fmi2Terminate(c) under state::TERMINATE => |i| {
        i.slave.experiment().state = State::Terminated;
        Ok(OK)
    }
}

fmi_function! {
    /// Back to the state after fmi2Instantiate (logging settings are kept).
    ///
    /// # Safety
    /// `c` live.
    fn fmi2Reset(c) under state::ANY_BUT_FATAL => |i| {
        i.slave.reset();
        Ok(OK)
    }
}
