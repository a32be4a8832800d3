//! `ModelSpec::validate` on Model Exchange tables: [`ME_SPEC`] is valid, each rule about
//! continuous states is refused with `SpecError::BadState` (its `why` naming the rule),
//! and the knowns of `Derivatives` and `Outputs` include the states and nothing else
//! that is computed.

use fmi_description::{
    Causality, ModelSpec, SpecError, StateSpec, Variability, VariableKind, VariableSpec,
};

use crate::support::{
    me_index, me_with_extra_variable, me_with_output_dependencies, me_with_states, ME_SPEC,
};

/// Asserts that `spec` is refused for state `state` by the rule whose explanation
/// contains `rule`.
fn refused(spec: &ModelSpec, state: &str, rule: &str) {
    match spec.validate() {
        Err(SpecError::BadState { state: s, why }) => {
            assert_eq!(s, state, "refused for another state ({why})");
            assert!(why.contains(rule), "refused by another rule: {why}");
        }
        other => panic!("expected BadState for {state:?} ({rule}), got {other:?}"),
    }
}

/// `spec` with the states changed by `edit`.
fn with_states(spec: ModelSpec, edit: impl FnOnce(&mut Vec<StateSpec>)) -> ModelSpec {
    let mut states = spec.states.to_vec();
    edit(&mut states);
    ModelSpec {
        states: states.leak(),
        ..spec
    }
}

/// A Real kind without attributes.
const REAL: VariableKind = VariableKind::Real {
    unit: None,
    display_unit: None,
    start: None,
    min: None,
    max: None,
};

/// [`ME_SPEC`] with a third state: a new local `q` of `variability` and `kind`, whose
/// derivative `der(q)` is a new continuous Real local. Valid exactly when `q` is a
/// continuous Real, so the refusals below are about `q` and nothing else.
fn with_third_state(variability: Variability, kind: VariableKind) -> ModelSpec {
    let local = |name, value_reference, variability, kind| VariableSpec {
        name,
        value_reference,
        description: "",
        causality: Causality::Local,
        variability,
        initial: None,
        kind,
    };
    let spec = me_with_extra_variable(local("q", 40, variability, kind));
    let mut variables = spec.variables.to_vec();
    variables.push(local("der(q)", 41, Variability::Continuous, REAL));
    let spec = ModelSpec {
        variables: variables.leak(),
        ..spec
    };
    with_states(spec, |s| {
        s.push(StateSpec {
            state: "q",
            derivative: "der(q)",
            dependencies: &[],
        })
    })
}

#[test]
fn the_model_exchange_table_is_valid() {
    assert_eq!(ME_SPEC.validate(), Ok(()));
    // The indices the other ME tests rely on.
    assert_eq!(ME_SPEC.index_of("x"), Some(me_index::X));
    assert_eq!(ME_SPEC.index_of("der(x)"), Some(me_index::DER_X));
    assert_eq!(ME_SPEC.index_of("v"), Some(me_index::V));
    assert_eq!(ME_SPEC.index_of("der(v)"), Some(me_index::DER_V));
}

/// The valid [`with_third_state`] table with its third state (`q`) changed by `edit`.
/// Changing `q` rather than `x` or `v` keeps the dependencies on `x` and `v` legal, so
/// that the state rule under test is the only one broken.
fn third(edit: impl FnOnce(&mut StateSpec)) -> ModelSpec {
    with_states(with_third_state(Variability::Continuous, REAL), |s| {
        edit(&mut s[2])
    })
}

#[test]
fn states_and_derivatives_must_be_variables() {
    refused(&third(|s| s.state = "nope"), "nope", "not a variable");
    refused(
        &third(|s| s.derivative = "der(nope)"),
        "q",
        "not a variable",
    );
}

#[test]
fn states_and_derivatives_must_be_continuous_reals_the_model_computes() {
    let rule = "continuous Reals with causality output or local";
    // Not computed by the model: a parameter, a calculated parameter, an input and
    // the independent variable, all Reals, the input and time even continuous.
    for name in ["damping", "damping_total", "thigh_angle", "time"] {
        refused(&third(|s| s.state = name), name, rule);
        refused(&third(|s| s.derivative = name), "q", rule);
    }
    // A Boolean output as a derivative.
    refused(&third(|s| s.derivative = "at_stop"), "q", rule);
    // A computed local that is a continuous Real is a state; discrete, or an Integer
    // (which cannot be continuous at all), it is not.
    assert_eq!(
        with_third_state(Variability::Continuous, REAL).validate(),
        Ok(())
    );
    refused(&with_third_state(Variability::Discrete, REAL), "q", rule);
    let integer = VariableKind::Integer {
        start: None,
        min: None,
        max: None,
    };
    refused(&with_third_state(Variability::Discrete, integer), "q", rule);
}

#[test]
fn each_variable_is_used_once() {
    let rule = "used twice";
    // A state that is its own derivative.
    refused(&me_with_states(|s| s[0].derivative = "x"), "x", rule);
    // A state twice, a derivative twice, a derivative as a state.
    refused(&third(|s| s.state = "x"), "x", rule);
    refused(&third(|s| s.derivative = "der(x)"), "q", rule);
    refused(&third(|s| s.state = "der(v)"), "der(v)", rule);
    // A state that is also the derivative of another (der(x) = v as one variable):
    // this table wants a variable of its own for each derivative.
    refused(&me_with_states(|s| s[0].derivative = "v"), "v", rule);
}

#[test]
fn derivatives_must_be_in_scalar_variable_index_order() {
    // The state vector order must not depend on whether an importer reads it from
    // `Derivatives` or from the ScalarVariable order of the `derivative` attributes.
    refused(&me_with_states(|s| s.reverse()), "x", "index order");
    // Swapping only the derivatives breaks it too (der(v) = 18 before der(x) = 16).
    refused(
        &me_with_states(|s| {
            s[0].derivative = "der(v)";
            s[1].derivative = "der(x)";
        }),
        "v",
        "index order",
    );
}

#[test]
fn derivative_dependencies_must_be_existing_distinct_knowns() {
    let with_deps = |deps: &'static [&'static str]| me_with_states(|s| s[1].dependencies = deps);
    // Parameters, calculated parameters, derivatives, locals that are not states and
    // outputs that are not states are not knowns.
    for dependency in [
        "damping",
        "damping_total",
        "der(x)",
        "internal_state",
        "knee_angle",
    ] {
        assert_eq!(
            with_deps(vec![dependency].leak()).validate(),
            Err(SpecError::IllegalDependency {
                output: "der(v)",
                dependency,
            }),
        );
    }
    assert_eq!(
        with_deps(&["nope"]).validate(),
        Err(SpecError::UnknownDependency {
            output: "der(v)",
            dependency: "nope",
        }),
    );
    assert_eq!(
        with_deps(&["x", "x"]).validate(),
        Err(SpecError::DuplicateDependency {
            output: "der(v)",
            dependency: "x",
        }),
    );
    // Inputs (discrete ones too), both states and time are knowns.
    let knowns = with_deps(&["brake", "damper_mode", "thigh_angle", "time", "x", "v"]);
    assert_eq!(knowns.validate(), Ok(()));
    assert_eq!(with_deps(&[]).validate(), Ok(()));
}

#[test]
fn outputs_may_depend_on_states_and_only_because_they_are_states() {
    // ME_SPEC has x -> [x] and knee_velocity -> [v]; a state local works for any output.
    let on_state = me_with_output_dependencies("knee_angle", &["v", "x", "thigh_angle"]);
    assert_eq!(on_state.validate(), Ok(()));
    // The same dependency without the states is refused: v is then an ordinary local.
    let without_states = ModelSpec {
        states: &[],
        ..me_with_output_dependencies("knee_angle", &["v"])
    };
    assert_eq!(
        without_states.validate(),
        Err(SpecError::IllegalDependency {
            output: "knee_angle",
            dependency: "v",
        })
    );
    // A derivative is not a known of Outputs either.
    assert_eq!(
        me_with_output_dependencies("knee_angle", &["der(v)"]).validate(),
        Err(SpecError::IllegalDependency {
            output: "knee_angle",
            dependency: "der(v)",
        })
    );
}

#[test]
fn bad_states_explain_themselves() {
    let err = me_with_states(|s| s.reverse())
        .validate()
        .expect_err("invalid");
    let text = err.to_string();
    assert!(text.starts_with("continuous state \"x\": "), "{text}");
}

/// An event indicator names a continuous Real the model computes (an output
/// or a local), each once: a duplicate, the independent variable, an input,
/// a parameter, an Integer or an unknown name is refused by name.
#[test]
fn event_indicators_are_computed_continuous_reals_named_once() {
    let with = |names: &'static [&'static str]| ModelSpec {
        event_indicators: names,
        ..*ME_SPEC
    };
    assert!(with(&["x"]).validate().is_ok());
    for (names, bad) in [
        (&["x", "x"][..], "x"),
        (&["time"], "time"),
        (&["thigh_angle"], "thigh_angle"),
        (&["damping"], "damping"),
        (&["damper_mode"], "damper_mode"),
        (&["x", "no_such_variable"], "no_such_variable"),
    ] {
        match with(names).validate() {
            Err(SpecError::BadEventIndicator(name)) => assert_eq!(name, bad, "{names:?}"),
            other => panic!("{names:?}: expected BadEventIndicator({bad}), got {other:?}"),
        }
    }
}
