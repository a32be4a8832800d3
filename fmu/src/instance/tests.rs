//! The FMI layer on a model of its own, so that what it checks is tested
//! apart from SwingKnee's physics: exponential decay y(t) = y0 exp(-k t),
//! with a tunable rate k that must not be negative, an output y, an Integer
//! selector and a Boolean, stepped exactly in Co-Simulation; in Model
//! Exchange y is the continuous state, der(y) = -k y, and y - 1 the event
//! indicator.

use super::*;
use crate::state::State;
use crate::table::{model, Abilities};
use fmi_description::rows::{real, selector};
use fmi_description::{ModelSpec, StateSpec, Variability, VariableKind};

use Causality::{Local, Output, Parameter};
use Variability::{Continuous, Fixed, Tunable};

const VARIABLES: &[VariableSpec] = &[
    real(
        "k",
        0,
        Parameter,
        Tunable,
        None,
        Some(2.0),
        None,
        "decay rate (>= 0)",
    ),
    real(
        "y0",
        1,
        Parameter,
        Fixed,
        None,
        Some(1.5),
        None,
        "start value",
    ),
    real("y", 2, Output, Continuous, None, None, None, "the value"),
    real(
        "decay",
        3,
        Output,
        Continuous,
        None,
        None,
        None,
        "the decay rate k y",
    ),
    real("der(y)", 4, Local, Continuous, None, None, None, "-k y"),
    selector("mode", 0, 1, 2, "1 or 2"),
    VariableSpec {
        name: "flag",
        value_reference: 0,
        description: "a flag",
        causality: Parameter,
        variability: Fixed,
        initial: None,
        kind: VariableKind::Boolean { start: Some(false) },
    },
];

static DECAY: ModelSpec = model(
    "Decay",
    "Exponential decay",
    &[],
    VARIABLES,
    &[("y", &[]), ("decay", &[])],
    Abilities {
        tolerance: None,
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        directional_derivatives: false,
        states: &[StateSpec {
            state: "y",
            derivative: "der(y)",
            dependencies: &["y"],
        }],
        event_indicators: &["y"],
    },
);

/// The model's state: the value now.
#[derive(Debug, Clone, PartialEq)]
struct Decay {
    y: f64,
}

impl Model for Decay {
    type Fixed = ();
    const SPEC: &'static ModelSpec = &DECAY;
    fn guid() -> &'static str {
        "{decay}"
    }
    fn real_variable(vr: u32) -> Option<&'static VariableSpec> {
        DECAY.variable(BaseType::Real, vr)
    }
    fn fixed(_: &GaitTable) -> Result<(), String> {
        Ok(())
    }
    fn new(values: &Values) -> Self {
        Self { y: values.reals[1] }
    }
    fn parameters_changed(&mut self, values: &Values, _: &Experiment) -> Result<(), String> {
        match values.reals[0] {
            k if k >= 0.0 => Ok(()),
            k => Err(format!("k = {k} is invalid: must be >= 0")),
        }
    }
    fn start(&mut self, _: &(), values: &Values, _: &Experiment) -> Result<(), String> {
        self.y = values.reals[1];
        Ok(())
    }
    fn output(
        &self,
        _: &(),
        values: &Values,
        _: &Experiment,
        spec: &VariableSpec,
    ) -> Result<f64, String> {
        Ok(match spec.value_reference {
            2 => self.y,
            4 => -values.reals[0] * self.y,
            _ => values.reals[0] * self.y,
        })
    }
    fn continuous_states(&self, x: &mut [f64]) {
        x[0] = self.y;
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        self.y = x[0];
        Ok(())
    }
    fn derivatives(
        &self,
        _: &(),
        values: &Values,
        _: &Experiment,
        dx: &mut [f64],
    ) -> Result<(), String> {
        dx[0] = -values.reals[0] * self.y;
        Ok(())
    }
    fn event_indicators(
        &self,
        _: &(),
        _: &Values,
        _: &Experiment,
        z: &mut [f64],
    ) -> Result<(), String> {
        z[0] = self.y - 1.0;
        Ok(())
    }
    fn step(
        &mut self,
        _: &(),
        values: &mut Values,
        _: &Experiment,
        h: f64,
    ) -> Result<Vec<StepNote>, String> {
        let y = self.y * (-values.reals[0] * h).exp();
        if y < 1e-300 {
            return Err("y would underflow".into());
        }
        self.y = y;
        Ok(vec![])
    }
    fn write(&self, w: &mut Writer) {
        w.f64(self.y);
    }
    fn read(r: &mut Reader, _: &Values, _: &Experiment) -> Result<Self, String> {
        Ok(Self { y: r.f64()? })
    }
}

fn started() -> Instance<Decay> {
    let mut i = Instance::<Decay>::new(&GaitTable::winter(), Interface::CoSimulation).unwrap();
    i.experiment().setup(0.0, Some(10.0)).unwrap();
    i.experiment().state = State::InitializationMode;
    i.exit_initialization().unwrap();
    i
}

fn y(i: &Instance<Decay>) -> f64 {
    let mut out = [0.0];
    i.get_reals(&[2], &mut out).unwrap();
    out[0]
}

fn refused<T: std::fmt::Debug>(outcome: Outcome<T>, words: &str) {
    match outcome {
        Err(Failure::Error(m)) => assert!(m.contains(words), "{m:?} lacks {words:?}"),
        other => panic!("{other:?}: expected an Error containing {words:?}"),
    }
}

#[test]
fn the_start_values_are_the_tables() {
    let i = Instance::<Decay>::new(&GaitTable::winter(), Interface::CoSimulation).unwrap();
    assert_eq!(i.data().values.reals, [2.0, 1.5, 0.0, 0.0, 0.0]);
    assert_eq!(i.data().values.integers, [1]);
    assert_eq!(i.data().values.booleans, [false]);
    assert_eq!(i.data().experiment.state, State::Instantiated);
}

#[test]
fn steps_advance_the_time_and_the_model() {
    let mut i = started();
    assert_eq!(i.data().experiment.state, State::StepComplete);
    i.do_step(0.0, 0.25).unwrap();
    i.do_step(0.25, 0.25).unwrap();
    assert_eq!(i.data().experiment.time, 0.5);
    assert!((y(&i) - 1.5 * (-2.0f64 * 0.5).exp()).abs() < 1e-15);
    // Many references at once (past the on-stack buffer), in any order.
    let refs: Vec<u32> = (0..40).map(|k| [2, 0, 1][k % 3]).collect();
    let mut out = vec![0.0; refs.len()];
    i.get_reals(&refs, &mut out).unwrap();
    for (r, v) in refs.iter().zip(&out) {
        let expected = [2.0, 1.5, y(&i)][*r as usize];
        assert_eq!(*v, expected, "value reference {r}");
    }
}

#[test]
fn every_set_is_checked_and_all_or_nothing() {
    let mut i = started();
    let before = i.data().clone();
    refused(
        i.set_reals(&[0, 9], &[1.0, 1.0]),
        "unknown value reference 9",
    );
    refused(
        i.set_reals(&[0, 0], &[1.0, f64::NAN]),
        "k = NaN is not finite",
    );
    refused(
        i.set_reals(&[0, 1], &[1.0, 2.0]),
        "y0 (parameter fixed) cannot be set",
    );
    refused(
        i.set_reals(&[2], &[1.0]),
        "y (output continuous) cannot be set",
    );
    refused(i.set_reals(&[0], &[-1.0]), "k = -1 is invalid");
    refused(
        i.set_integers(&[0], &[2]),
        "mode (parameter fixed) cannot be set",
    );
    refused(
        i.set_booleans(&[0], &[true]),
        "flag (parameter fixed) cannot be set",
    );
    assert_eq!(*i.data(), before);
    i.set_reals(&[0], &[0.5]).unwrap();
    assert_eq!(i.data().values.reals[0], 0.5);
}

#[test]
fn before_initialization_fixed_parameters_and_every_type_may_be_set() {
    let mut i = Instance::<Decay>::new(&GaitTable::winter(), Interface::CoSimulation).unwrap();
    refused(
        i.set_integers(&[0], &[3]),
        "mode = 3 is invalid: must be from 1 to 2",
    );
    i.set_reals(&[1], &[3.0]).unwrap();
    i.set_integers(&[0], &[2]).unwrap();
    i.set_booleans(&[0], &[true]).unwrap();
    let (mut ints, mut bools) = ([0], [0]);
    i.get_integers(&[0], &mut ints).unwrap();
    i.get_booleans(&[0], &mut bools).unwrap();
    assert_eq!((ints, bools), ([2], [1]));
    refused(i.get_integers(&[1], &mut ints), "unknown value reference 1");
    refused(
        i.get_booleans(&[5], &mut bools),
        "unknown value reference 5",
    );
    i.experiment().state = State::InitializationMode;
    i.exit_initialization().unwrap();
    assert_eq!(y(&i), 3.0);
}

#[test]
fn a_refused_step_is_a_discard_that_changes_nothing() {
    let mut i = started();
    match i.do_step(0.0, 5000.0) {
        Err(Failure::Error(m)) => assert!(m.contains("past the stop time"), "{m}"),
        other => panic!("{other:?}"),
    }
    i.experiment().setup(0.0, None).unwrap();
    let before_long = i.data().clone();
    match i.do_step(0.0, 5000.0) {
        Err(Failure::Discard(m)) => assert!(m.contains("y would underflow"), "{m}"),
        other => panic!("{other:?}"),
    }
    assert_eq!(*i.data(), before_long);
    refused(i.do_step(0.1, 0.1), "currentCommunicationPoint = 0.1");
    refused(i.do_step(0.0, -0.1), "communicationStepSize = -0.1");
}

#[test]
fn states_are_restored_and_survive_serialization() {
    let mut i = started();
    i.do_step(0.0, 0.5).unwrap();
    let saved = i.save();
    let bytes = i.serialize(&saved).unwrap();
    i.do_step(0.5, 0.5).unwrap();
    let later = y(&i);
    i.restore(&saved).unwrap();
    assert_eq!(i.data().experiment.time, 0.5);
    i.do_step(0.5, 0.5).unwrap();
    assert_eq!(y(&i), later);
    let mut other = Instance::<Decay>::new(&GaitTable::winter(), Interface::CoSimulation).unwrap();
    let read = other.deserialize(&bytes).unwrap();
    other.restore(&read).unwrap();
    assert_eq!(other.data().experiment.time, 0.5);
    assert_eq!(y(&other), 1.5 * (-1.0f64).exp());
    let foreign = Saved::of(&0u8);
    refused(i.restore(&foreign), "saved by an instance of another model");
}

#[test]
fn output_derivatives_and_input_derivatives_are_refused_when_the_model_has_none() {
    let mut i = started();
    refused(
        i.get_output_derivatives(&[2], &[1], &mut [0.0]),
        "maxOutputDerivativeOrder is 0",
    );
    refused(i.set_input_derivatives(&[(2, 1, 0.0)]), "not a Real input");
}

/// A model with providesDirectionalDerivative = false (the test model, as
/// GaitSource) refuses fmi2GetDirectionalDerivative, writing nothing: a
/// parameter is not a known, and with no knowns (all this model could
/// have, without inputs or states) the model itself refuses.
#[test]
fn directional_derivatives_are_refused_when_the_model_provides_none() {
    let i = started();
    let mut out = [7.0];
    refused(
        i.directional_derivative(&[2], &[0], &[1.0], &mut out),
        "is not a known",
    );
    refused(
        i.directional_derivative(&[2], &[], &[], &mut out),
        "providesDirectionalDerivative is false",
    );
    assert_eq!(out, [7.0]);
}

#[test]
fn an_output_that_overflows_is_refused_naming_the_parameters() {
    let mut i = Instance::<Decay>::new(&GaitTable::winter(), Interface::CoSimulation).unwrap();
    i.set_reals(&[0, 1], &[1e300, 1e300]).unwrap();
    i.experiment().state = State::InitializationMode;
    i.exit_initialization().unwrap();
    assert_eq!(y(&i), 1e300);
    let mut out = [0.0; 2];
    // (Decay has no inputs, so its parameters are the likely cause.)
    refused(
        i.get_reals(&[2, 3], &mut out),
        "output decay = inf is not finite at t = 0 (parameters out of range?)",
    );
    assert_eq!(out, [0.0; 2], "nothing written on a refusal");
}

/// A Decay instance for Model Exchange, initialized: in Event Mode.
fn exchange() -> Instance<Decay> {
    let mut i = Instance::<Decay>::new(&GaitTable::winter(), Interface::ModelExchange).unwrap();
    i.experiment().state = State::InitializationMode;
    i.exit_initialization().unwrap();
    i
}

#[test]
fn model_exchange_integrates_the_models_derivatives_and_finds_its_event() {
    let mut i = exchange();
    assert_eq!(i.data().experiment.state, State::EventMode);
    assert_eq!(i.new_discrete_states().unwrap(), EventUpdate::default());
    i.enter_continuous_time_mode().unwrap();
    assert_eq!(i.data().experiment.state, State::ContinuousTimeMode);
    // Forward Euler at 1e-4 to t = 0.5: y0 exp(-k t) to first order; the
    // indicator y - 1 changes sign at ln(1.5) / 2 = 0.2027 s.
    let (h, mut x, mut dx, mut z) = (1e-4, [0.0], [0.0], [0.0]);
    let mut crossing = None;
    i.get_continuous_states(&mut x).unwrap();
    for k in 0..5000 {
        i.get_derivatives(&mut dx).unwrap();
        x[0] += h * dx[0];
        i.set_time((k + 1) as f64 * h).unwrap();
        i.set_continuous_states(&x).unwrap();
        assert_eq!(i.completed_integrator_step().unwrap(), StepEnd::default());
        i.get_event_indicators(&mut z).unwrap();
        if z[0] <= 0.0 && crossing.is_none() {
            crossing = Some((k + 1) as f64 * h);
        }
    }
    let exact = 1.5 * (-1.0f64).exp();
    assert!((x[0] - exact).abs() < 1e-4, "{} vs {exact}", x[0]);
    let mut out = [0.0; 2];
    i.get_reals(&[2, 4], &mut out).unwrap();
    assert_eq!(out, [x[0], -2.0 * x[0]], "y and der(y) read as Reals");
    let t = crossing.expect("the indicator changed sign");
    assert!((t - 1.5f64.ln() / 2.0).abs() < 2e-4, "{t}");
}

#[test]
fn model_exchange_checks_lengths_finiteness_modes_and_the_interface() {
    let mut i = exchange();
    refused(
        i.get_derivatives(&mut [0.0; 2]),
        "nx = 2, but the model has 1",
    );
    refused(
        i.get_event_indicators(&mut []),
        "ni = 0, but the model has 1",
    );
    refused(
        i.set_continuous_states(&[f64::INFINITY]),
        "x[0] (y) = inf is not finite",
    );
    refused(i.set_time(f64::NAN), "time = NaN must be finite");
    refused(i.set_time(-1.0), ">= startTime = 0");
    // A state whose derivative overflows: Discard, so that the integrator
    // can retry with a smaller step; nothing is written.
    i.set_continuous_states(&[f64::MAX]).unwrap();
    let mut dx = [7.0];
    match i.get_derivatives(&mut dx) {
        Err(Failure::Discard(m)) => assert!(m.contains("der(y) = -inf is not finite"), "{m}"),
        other => panic!("{other:?}"),
    }
    assert_eq!(dx, [7.0]);
    let mut nominal = [0.0];
    i.get_nominals(&mut nominal).unwrap();
    assert_eq!(nominal, [1.0]);
    // The other interface's functions, both ways.
    refused(i.do_step(0.0, 0.1), "a Co-Simulation function");
    refused(
        i.set_input_derivatives(&[(2, 1, 0.0)]),
        "a Co-Simulation function",
    );
    let mut cs = started();
    refused(
        cs.get_continuous_states(&mut [0.0]),
        "a Model Exchange function",
    );
    refused(cs.enter_event_mode(), "a Model Exchange function");
    let saved = cs.save();
    refused(i.restore(&saved), "saved by a Co-Simulation instance");
    // Reset keeps the interface.
    i.reset();
    assert_eq!(i.data().experiment.interface, Interface::ModelExchange);
}
