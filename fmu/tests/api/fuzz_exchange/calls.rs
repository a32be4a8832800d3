//! The calls of a sequence, and the strategies that make them: hostile ones
//! (any call, any argument) and legal ones (plausible arguments, turned into
//! the call that moves the instance on when the state does not allow them).

use proptest::prelude::*;

use super::{Kind, Target};

/// A Real value, tagged with whether the FMU must accept it.
#[derive(Debug, Clone, Copy)]
pub enum Value {
    /// The start value scaled by 0.5 .. 2 (inputs: a swing's range).
    Plausible(f64),
    /// Exactly this plausible value.
    Exact(f64),
    /// Finite but maybe out of physical range.
    Odd(f64),
    NonFinite(f64),
}

impl Value {
    pub fn get(self, t: &Target, vr: u32) -> f64 {
        match self {
            Value::Plausible(k) if (t.kind)(vr) == Kind::Input => {
                let scale = [1.0, 6.0, 60.0, 10.0, 10.0][(vr as usize - 22).min(4)];
                (k - 1.25) * scale
            }
            Value::Plausible(k) => (t.start)(vr) * k,
            Value::Exact(v) | Value::Odd(v) | Value::NonFinite(v) => v,
        }
    }

    pub fn plausible(self) -> bool {
        matches!(self, Value::Plausible(_) | Value::Exact(_))
    }
}

fn odd() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(-1.0),
        Just(0.0),
        Just(1e300),
        Just(-1e300),
        Just(f64::MAX),
        Just(1e-300),
        Just(1e6),
        Just(-1e4)
    ]
}

fn non_finite() -> impl Strategy<Value = f64> {
    prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)]
}

fn value() -> impl Strategy<Value = Value> {
    prop_oneof![
        6 => (0.5f64..2.0).prop_map(Value::Plausible),
        2 => odd().prop_map(Value::Odd),
        1 => non_finite().prop_map(Value::NonFinite),
    ]
}

/// fmi2SetTime's argument.
#[derive(Debug, Clone, Copy)]
pub enum Time {
    /// The current time plus this (a plausible integrator step when small).
    Advance(f64),
    /// Before the start time.
    BeforeStart,
    Raw(f64),
}

/// A vector argument's length and pointer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Arity {
    Right,
    /// The right length plus this (saturating at 0).
    Off(i8),
    /// The right length, but a null pointer.
    Null,
}

/// fmi2SetContinuousStates' values.
#[derive(Debug, Clone, Copy)]
pub enum States {
    /// The states read back plus h times the derivatives.
    Euler(f64),
    /// Every element this value.
    Raw(f64),
}

#[derive(Debug, Clone)]
pub enum Call {
    SetDebugLogging {
        on: bool,
        bogus: bool,
    },
    SetupExperiment {
        start: f64,
        stop: Option<f64>,
    },
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    SetReal {
        changes: Vec<(u32, Value)>,
        null: bool,
    },
    SetInteger {
        changes: Vec<(u32, i32)>,
    },
    SetBoolean {
        changes: Vec<(u32, i32)>,
    },
    SetString {
        n: usize,
    },
    GetReal {
        refs: Vec<u32>,
        null: bool,
    },
    GetInteger {
        refs: Vec<u32>,
    },
    GetBoolean {
        n: usize,
    },
    GetFmuState {
        slot: usize,
        null: bool,
    },
    SetFmuState {
        slot: usize,
    },
    FreeFmuState {
        slot: usize,
    },
    Serialize {
        slot: usize,
        flip: Option<(usize, u8)>,
        into: usize,
    },
    DirectionalDerivative,
    SetTime(Time),
    SetStates(States, Arity),
    GetStates(Arity),
    GetIndicators(Arity),
    GetDerivatives(Arity),
    GetNominals(Arity),
    EnterEventMode,
    NewDiscreteStates {
        null: bool,
    },
    EnterContinuousTimeMode,
    Completed {
        null: u8,
    },
    /// A Co-Simulation function (0 .. 8: fmi2DoStep, fmi2CancelStep,
    /// fmi2SetRealInputDerivatives, fmi2GetRealOutputDerivatives, then
    /// fmi2Get{,Real,Integer,Boolean,String}Status).
    CoSimulation(u8),
}

fn arity() -> impl Strategy<Value = Arity> {
    prop_oneof![
        6 => Just(Arity::Right),
        1 => prop_oneof![Just(-1i8), Just(1), Just(3)].prop_map(Arity::Off),
        1 => Just(Arity::Null),
    ]
}

/// Any call, with any (often hostile) arguments.
fn call(t: &'static Target) -> impl Strategy<Value = Call> {
    let real_vr = prop_oneof![10 => 0..t.reals, 1 => t.reals..t.reals + 3, 1 => Just(u32::MAX)];
    let n_int = t.selectors.len() as u32;
    let int_vr = prop_oneof![8 => 0..n_int, 1 => n_int..n_int + 2];
    let int_val = prop_oneof![8 => 1i32..4, 1 => Just(0), 1 => Just(i32::MIN)];
    let time = prop_oneof![
        4 => prop_oneof![Just(1e-3), Just(0.0), Just(-1e-4), Just(5.0)].prop_map(Time::Advance),
        1 => Just(Time::BeforeStart),
        2 => prop_oneof![non_finite(), Just(1e300), Just(f64::MAX)].prop_map(Time::Raw),
    ];
    let states = prop_oneof![
        3 => prop_oneof![Just(1e-3), Just(1.0), Just(-1e-3)].prop_map(States::Euler),
        1 => odd().prop_map(States::Raw),
        2 => non_finite().prop_map(States::Raw),
    ];
    prop_oneof![
        1 => (any::<bool>(), prop::bool::weighted(0.3))
            .prop_map(|(on, bogus)| Call::SetDebugLogging { on, bogus }),
        1 => (prop_oneof![Just(0.0), Just(f64::NAN), Just(0.1)], prop::option::of(prop_oneof![Just(1.0), Just(-1.0)]))
            .prop_map(|(start, stop)| Call::SetupExperiment { start, stop }),
        2 => Just(Call::EnterInit),
        2 => Just(Call::ExitInit),
        1 => Just(Call::Terminate),
        1 => Just(Call::Reset),
        4 => (prop::collection::vec((real_vr.clone(), value()), 0..3), prop::bool::weighted(0.1))
            .prop_map(|(changes, null)| Call::SetReal { changes, null }),
        2 => prop::collection::vec((int_vr.clone(), int_val), 0..3).prop_map(|changes| Call::SetInteger { changes }),
        1 => prop::collection::vec((0u32..2, any::<i32>()), 0..2).prop_map(|changes| Call::SetBoolean { changes }),
        1 => (0usize..2).prop_map(|n| Call::SetString { n }),
        3 => (prop::collection::vec(real_vr, 0..6), prop::bool::weighted(0.1))
            .prop_map(|(refs, null)| Call::GetReal { refs, null }),
        1 => prop::collection::vec(int_vr, 0..3).prop_map(|refs| Call::GetInteger { refs }),
        1 => (0usize..3).prop_map(|n| Call::GetBoolean { n }),
        1 => (0usize..3, prop::bool::weighted(0.1)).prop_map(|(slot, null)| Call::GetFmuState { slot, null }),
        1 => (0usize..3).prop_map(|slot| Call::SetFmuState { slot }),
        1 => (0usize..3).prop_map(|slot| Call::FreeFmuState { slot }),
        1 => (0usize..3, prop::option::of((0usize..2000, 1u8..=255)), 0usize..3)
            .prop_map(|(slot, flip, into)| Call::Serialize { slot, flip, into }),
        1 => Just(Call::DirectionalDerivative),
        5 => time.prop_map(Call::SetTime),
        5 => (states, arity()).prop_map(|(x, a)| Call::SetStates(x, a)),
        2 => arity().prop_map(Call::GetStates),
        2 => arity().prop_map(Call::GetIndicators),
        3 => arity().prop_map(Call::GetDerivatives),
        1 => arity().prop_map(Call::GetNominals),
        2 => Just(Call::EnterEventMode),
        2 => prop::bool::weighted(0.2).prop_map(|null| Call::NewDiscreteStates { null }),
        2 => Just(Call::EnterContinuousTimeMode),
        2 => prop_oneof![4 => Just(0u8), 1 => Just(1u8), 1 => Just(2u8)].prop_map(|null| Call::Completed { null }),
        3 => (0u8..9).prop_map(Call::CoSimulation),
    ]
}

/// The Real value references of `t` settable somewhere, by kind.
fn settable(t: &'static Target, kinds: &[Kind]) -> Vec<u32> {
    (0..t.reals)
        .filter(|&r| kinds.contains(&(t.kind)(r)))
        .collect()
}

/// A call with plausible arguments, of an importer on the legal path.
fn legal_call(t: &'static Target) -> impl Strategy<Value = Call> {
    let plausible = (0.5f64..2.0).prop_map(Value::Plausible);
    let observed = (0..t.reals).collect::<Vec<_>>();
    let h = prop_oneof![3 => Just(1e-3), 1 => 1e-5f64..1e-3];
    // Inputs (in every state but Terminated), or tunable parameters
    // (which make the importer enter Event Mode first) where the model has
    // any; else its fixed parameters.
    let mut changing = settable(t, &[Kind::Input, Kind::Tunable]);
    if changing.is_empty() {
        changing = settable(t, &[Kind::Fixed]);
    }
    prop_oneof![
        10 => h.clone().prop_map(|h| Call::SetTime(Time::Advance(h))),
        14 => h.prop_map(|h| Call::SetStates(States::Euler(h), Arity::Right)),
        5 => Just(Call::GetDerivatives(Arity::Right)),
        3 => Just(Call::GetIndicators(Arity::Right)),
        2 => Just(Call::GetStates(Arity::Right)),
        1 => Just(Call::GetNominals(Arity::Right)),
        10 => Just(Call::Completed { null: 0 }),
        1 => Just(Call::EnterEventMode),
        2 => Just(Call::NewDiscreteStates { null: false }),
        1 => prop::collection::vec((prop::sample::select(changing), plausible), 1..3)
            .prop_map(|changes| Call::SetReal { changes, null: false }),
        3 => prop::collection::vec(prop::sample::select(observed), 1..8)
            .prop_map(|refs| Call::GetReal { refs, null: false }),
        1 => (0usize..3).prop_map(|slot| Call::GetFmuState { slot, null: false }),
        1 => (0usize..3).prop_map(|slot| Call::SetFmuState { slot }),
        1 => (0usize..3, 0usize..3).prop_map(|(slot, into)| Call::Serialize { slot, flip: None, into }),
        1 => Just(Call::DirectionalDerivative),
    ]
}

/// One position of a sequence: a legal call or, with `hostile`, any call.
#[derive(Debug, Clone)]
pub struct Step {
    pub hostile: bool,
    pub legal: Call,
    pub any: Call,
}

/// A legal initialization: a setup, plausible parameters and selectors
/// (SwingKnee, a third of the time: started with the knee about to reach
/// full extension, so that the event indicator changes sign within a few
/// steps), fmi2EnterInitializationMode and fmi2ExitInitializationMode.
fn prefix(t: &'static Target) -> impl Strategy<Value = Vec<Call>> {
    let start = prop_oneof![3 => Just(0.0), 1 => -0.5f64..0.5];
    let stop = prop::option::weighted(0.5, Just(1.0));
    let fixed = settable(t, &[Kind::Fixed, Kind::Tunable]);
    let sets = prop::collection::vec(
        (
            prop::sample::select(fixed),
            (0.5f64..2.0).prop_map(Value::Plausible),
        ),
        0..3,
    )
    .prop_map(|changes| Call::SetReal {
        changes,
        null: false,
    });
    // Every selector but SwingKnee's thigh_derivatives (which with
    // thigh_source = inputs ME refuses; the hostile calls try it).
    let n = t.selectors.len().min(3);
    let selector = (0..n as u32).prop_flat_map(move |r| (Just(r), 1..=t.selectors[r as usize]));
    let selectors =
        prop::collection::vec(selector, 0..3).prop_map(|changes| Call::SetInteger { changes });
    let near_stop = prop::bool::weighted(if t.nx > 0 { 0.33 } else { 0.0 });
    (start, stop, sets, selectors, near_stop).prop_map(|(start, stop, sets, selectors, near)| {
        let mut calls = vec![Call::SetupExperiment { start, stop }, selectors, sets];
        if near {
            // thigh from the inputs at 0, knee 0.002 rad flexed, extending
            // at 2 rad/s: knee_angle reaches 0 after about 1 ms.
            calls.push(Call::SetInteger {
                changes: vec![(2, 1)],
            });
            calls.push(Call::SetReal {
                changes: vec![
                    (22, Value::Exact(0.0)),
                    (18, Value::Exact(-0.002)),
                    (19, Value::Exact(2.0)),
                ],
                null: false,
            });
        }
        calls.extend([Call::EnterInit, Call::ExitInit]);
        calls
    })
}

/// A sequence: mostly with a legal initialization, then 20 to 100 calls,
/// about one in ten hostile; and whether the instance has a logger.
pub fn sequence(t: &'static Target) -> impl Strategy<Value = (Vec<Call>, Vec<Step>, bool)> {
    let step =
        (prop::bool::weighted(0.1), legal_call(t), call(t)).prop_map(|(hostile, legal, any)| {
            Step {
                hostile,
                legal,
                any,
            }
        });
    (
        prop_oneof![9 => prefix(t), 1 => Just(Vec::new())],
        prop::collection::vec(step, 20..100),
        prop::bool::weighted(0.8),
    )
}
