//! Creating, initialising, ending and freeing an FMI 3.0 instance.

use super::*;

/// FMI version.
#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// The arguments both fmi3Instantiate functions share.
struct Request {
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    logging_on: u8,
    environment: fmi3InstanceEnvironment,
    log_message: LogMessageCallback,
}

/// What both fmi3Instantiate functions do: the model by its instantiation token,
/// the gait table from `resourcePath` (a folder path in FMI 3.0), an instance for
/// `interface` (whose steps may return early when `early_return`); null, with the
/// reason logged, on any problem.
///
/// # Safety
/// The strings are null or NUL-terminated.
unsafe fn instantiate(
    interface: Interface,
    request: Request,
    (early_return, event_mode): (bool, bool),
    intermediate_update: IntermediateUpdateCallback,
) -> fmi3Instance {
    let Request {
        instance_name,
        token,
        resource_path,
        logging_on,
        environment,
        log_message,
    } = request;
    // SAFETY: the strings are null or NUL-terminated per the contract.
    let (name, token, resources) =
        unsafe { (string(instance_name), string(token), string(resource_path)) };
    let function = match interface {
        Interface::ModelExchange => "fmi3InstantiateModelExchange",
        Interface::CoSimulation => "fmi3InstantiateCoSimulation",
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        let model = token.as_deref().and_then(crate::registry::by_token);
        if let Some(m) = model.filter(|m| event_mode && m.spec.event_indicators.is_empty()) {
            Logger::fmi3(log_message, environment, &[], false).refusal(
                ERROR,
                &format!(
                    "{function}: eventModeUsed is true, but {} has no events, so no Event Mode (hasEventMode is false)",
                    m.spec.model_identifier
                ),
            );
            return None;
        }
        let logger = Logger::fmi3(
            log_message,
            environment,
            model.map_or(&[], |m| m.spec.log_categories),
            boolean(logging_on),
        );
        let known = || {
            crate::registry::MODELS
                .iter()
                .map(|m| {
                    format!(
                        "{} {}",
                        m.spec.model_identifier,
                        fmi_description::instantiation_token(m.spec)
                    )
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        let gait = || match resources.as_deref() {
            None | Some("") => Ok(None),
            Some(path) => crate::resources::gait_table_at(path).map(Some),
        };
        create(
            logger,
            function,
            name.as_deref(),
            model,
            interface,
            gait,
            || {
                format!(
                "instantiationToken {:?} is none of this binary's ({}): modelDescription.xml and binary from different builds?",
                token.as_deref().unwrap_or("(null)"),
                known()
            )
            },
        )
    }));
    match result {
        Ok(Some(mut instance)) => {
            instance.early_return = early_return;
            instance.event_mode = event_mode;
            instance.intermediate_update = intermediate_update.map(|f| (f, environment));
            Box::into_raw(instance) as fmi3Instance
        }
        _ => std::ptr::null_mut(),
    }
}

/// Creates a Model Exchange instance.
///
/// # Safety
/// Strings must be null or NUL-terminated.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: u8,
    logging_on: u8,
    instance_environment: fmi3InstanceEnvironment,
    log_message: LogMessageCallback,
) -> fmi3Instance {
    // SAFETY: the contract is `instantiate`'s.
    unsafe {
        instantiate(
            Interface::ModelExchange,
            Request {
                instance_name,
                token: instantiation_token,
                resource_path,
                logging_on,
                environment: instance_environment,
                log_message,
            },
            (false, false),
            None,
        )
    }
}

/// Creates a Co-Simulation instance. With `earlyReturnAllowed`, fmi3DoStep
/// returns early at the model's events (SwingKnee: the knee's first full
/// extension; mightReturnEarlyFromDoStep says which models may). With
/// `eventModeUsed` (models with events: hasEventMode), the instance leaves
/// Initialization Mode into Event Mode and an early return asks for Event Mode
/// (`eventHandlingNeeded`), where the importer reads the outputs at the event
/// before fmi3EnterStepMode.
///
/// # Safety
/// Strings must be null or NUL-terminated; `required_intermediate` points to
/// `n_required` value references.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: u8,
    logging_on: u8,
    event_mode_used: u8,
    early_return_allowed: u8,
    _required_intermediate: *const fmi3ValueReference,
    n_required: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: LogMessageCallback,
    intermediate_update: IntermediateUpdateCallback,
) -> fmi3Instance {
    // (Whether the model has events, and so Event Mode, is known once the
    // token names it: `instantiate` checks eventModeUsed against it.)
    let refusal = if n_required > 0 {
        Some(format!("{n_required} required intermediate variables, but no variable of this FMU can be read or set in an intermediate update (none has intermediateUpdate)"))
    } else {
        None
    };
    if let Some(why) = refusal {
        let logger = Logger::fmi3(log_message, instance_environment, &[], false);
        logger.refusal(ERROR, &format!("fmi3InstantiateCoSimulation: {why}"));
        return std::ptr::null_mut();
    }
    // SAFETY: the contract is `instantiate`'s.
    unsafe {
        instantiate(
            Interface::CoSimulation,
            Request {
                instance_name,
                token: instantiation_token,
                resource_path,
                logging_on,
                environment: instance_environment,
                log_message,
            },
            (boolean(early_return_allowed), boolean(event_mode_used)),
            intermediate_update,
        )
    }
}

/// Scheduled Execution is not offered (no `<ScheduledExecution>` in the model
/// description): always null, with the reason logged.
///
/// # Safety
/// None: no argument is read but the logger.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instance_name: fmi3String,
    _instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: u8,
    _logging_on: u8,
    instance_environment: fmi3InstanceEnvironment,
    log_message: LogMessageCallback,
    _clock_update: ClockUpdateCallback,
    _lock_preemption: PreemptionCallback,
    _unlock_preemption: PreemptionCallback,
) -> fmi3Instance {
    let logger = Logger::fmi3(log_message, instance_environment, &[], false);
    logger.refusal(
        ERROR,
        "fmi3InstantiateScheduledExecution: this FMU does not support Scheduled Execution (its clocks-free model has nothing to schedule)",
    );
    std::ptr::null_mut()
}

/// Frees an instance.
///
/// # Safety
/// `instance` is null or a live instance, not used after this call.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: the contract is fmi2FreeInstance's.
    unsafe { free(instance) }
}

fmi_function! {
    /// Switches log categories.
    ///
    /// # Safety
    /// `c` live; `categories` points to `n` C strings.
    fn fmi3SetDebugLogging(
        c,
        logging_on: u8,
        n: usize,
        categories: *const fmi3String,
    ) under state::ANY_BUT_FATAL => |i| {
        set_debug_logging(i, boolean(logging_on), slice(categories, n, "categories")?)?;
        Ok(OK)
    }
}

fmi_function! {
    /// fmi2SetupExperiment and fmi2EnterInitializationMode in one: the start
    /// and stop time, the tolerance when defined (the model's `tolerance`
    /// parameter); all or nothing.
    ///
    /// # Safety
    /// `c` live.
    fn fmi3EnterInitializationMode(
        c,
        tolerance_defined: u8,
        tolerance: fmi3Float64,
        start_time: fmi3Float64,
        stop_time_defined: u8,
        stop_time: fmi3Float64,
    ) under state::BEFORE_INITIALIZATION => |i| {
        let tolerance = boolean(tolerance_defined).then_some(tolerance);
        let stop = boolean(stop_time_defined).then_some(stop_time);
        setup_experiment(i, tolerance, start_time, stop)?;
        i.slave.experiment().state = State::InitializationMode;
        Ok(OK)
    }
}

fmi_function! {
    /// Leaves Initialization Mode: Step Mode (Co-Simulation), Event Mode
    /// (Model Exchange, and Co-Simulation with eventModeUsed).
    ///
    /// # Safety
    /// `c` live.
    fn fmi3ExitInitializationMode(c) under state::INITIALIZATION => |i| {
        i.slave.exit_initialization()?;
        if i.event_mode {
            i.slave.experiment().state = State::EventMode;
        }
        Ok(OK)
    }
}

fmi_function! {
    /// To Event Mode: Model Exchange from Continuous-Time Mode, Co-Simulation
    /// (with eventModeUsed) from Step Mode.
    ///
    /// # Safety
    /// `c` live.
    fn fmi3EnterEventMode(c) under state::ENTER_EVENT_MODE3 => |i| {
        match i.slave.experiment().interface {
            Interface::ModelExchange => i.slave.enter_event_mode()?,
            Interface::CoSimulation => {
                event_mode_used(i)?;
                i.slave.experiment().state = State::EventMode;
            }
        }
        Ok(OK)
    }
}

fmi_function! {
    /// Ends the simulation.
    ///
    /// # Safety
    /// `c` live.
    fn fmi3Terminate(c) under state::TERMINATE => |i| {
        i.slave.experiment().state = State::Terminated;
        Ok(OK)
    }
}

fmi_function! {
    /// Back to the state after instantiation (logging settings are kept).
    ///
    /// # Safety
    /// `c` live.
    fn fmi3Reset(c) under state::ANY_BUT_FATAL => |i| {
        i.slave.reset();
        Ok(OK)
    }
}

fmi_function! {
    /// Refused: the FMU has no structural parameters.
    ///
    /// # Safety
    /// `c` live.
    fn fmi3EnterConfigurationMode(c) under state::ANY_BUT_FATAL => |_| {
        Err(Failure::Error("this FMU has no structural parameters, so no Configuration Mode".into()))
    }
}

fmi_function! {
    /// Refused: there is no Configuration Mode to leave.
    ///
    /// # Safety
    /// `c` live.
    fn fmi3ExitConfigurationMode(c) under state::ANY_BUT_FATAL => |_| {
        Err(Failure::Error("this FMU has no structural parameters, so no Configuration Mode".into()))
    }
}
