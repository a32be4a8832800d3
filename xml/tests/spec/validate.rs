//! `ModelSpec::validate` accepts the test table and rejects each kind of bad table with
//! the matching error.

use fmi_description::{
    BaseType, BaseUnitExponents, Causality, DefaultExperimentSpec, DisplayUnitSpec, EnumItemSpec,
    EnumerationTypeSpec, Initial, ModelSpec, SpecError, UnitSpec, Variability, VariableKind,
    VariableSpec,
};

use crate::support::{
    with_dependencies, with_extra_variable, with_types, with_units, with_variable, DAMPER_MODE,
    SPEC,
};

fn real(start: Option<f64>, min: Option<f64>, max: Option<f64>) -> VariableKind {
    VariableKind::Real {
        unit: None,
        display_unit: None,
        start,
        min,
        max,
    }
}

fn with_unit(
    name: &'static str,
    unit: Option<&'static str>,
    display_unit: Option<&'static str>,
) -> ModelSpec {
    with_variable(name, |v| {
        if let VariableKind::Real {
            unit: u,
            display_unit: d,
            ..
        } = &mut v.kind
        {
            *u = unit;
            *d = display_unit;
        }
    })
}

fn local(name: &'static str, value_reference: u32, kind: VariableKind) -> VariableSpec {
    VariableSpec {
        name,
        value_reference,
        description: "",
        causality: Causality::Local,
        variability: Variability::Discrete,
        initial: None,
        kind,
    }
}

fn item(name: &'static str, value: i32) -> EnumItemSpec {
    EnumItemSpec {
        name,
        value,
        description: "",
    }
}

fn check(spec: &ModelSpec, expected: SpecError) {
    assert_eq!(spec.validate(), Err(expected));
}

#[test]
fn the_test_table_is_valid() {
    assert_eq!(SPEC.validate(), Ok(()));
}

#[test]
fn model_identifier_must_be_a_c_identifier() {
    for id in ["swing-knee", "1knee", "", "knee angle"] {
        check(
            &ModelSpec {
                model_identifier: id,
                ..SPEC
            },
            SpecError::InvalidModelIdentifier(id),
        );
    }
    let ok = ModelSpec {
        model_identifier: "_Swing_Knee2",
        ..SPEC
    };
    assert_eq!(ok.validate(), Ok(()));
}

#[test]
fn there_must_be_variables() {
    check(
        &ModelSpec {
            variables: &[],
            output_dependencies: &[],
            ..SPEC
        },
        SpecError::NoVariables,
    );
}

#[test]
fn names_must_be_flat_and_unique() {
    check(
        &with_variable("damping", |v| v.name = "damp\ting"),
        SpecError::InvalidName("damp\ting"),
    );
    check(
        &with_variable("damping", |v| v.name = ""),
        SpecError::InvalidName(""),
    );
    check(
        &with_variable("brake", |v| v.name = "thigh_angle"),
        SpecError::DuplicateName("thigh_angle"),
    );
}

#[test]
fn value_references_must_be_unique_per_base_type() {
    check(
        &with_variable("inertia", |v| v.value_reference = 2),
        SpecError::DuplicateValueReference {
            base: BaseType::Real,
            value_reference: 2,
            first: "damping",
            second: "inertia",
        },
    );
    // Enumerations share the Integer value references.
    check(
        &with_variable("max_steps", |v| v.value_reference = 0),
        SpecError::DuplicateValueReference {
            base: BaseType::Integer,
            value_reference: 0,
            first: "damper_mode",
            second: "max_steps",
        },
    );
    // Across base types the same number is fine (the test table already has vr 0 three
    // times); a Boolean reusing a Real's number too.
    let ok = with_variable("at_stop", |v| v.value_reference = 7);
    assert_eq!(ok.validate(), Ok(()));
}

#[test]
fn causality_and_variability_must_be_a_combination_of_the_standard() {
    check(
        &with_variable("damping", |v| v.variability = Variability::Continuous),
        SpecError::IllegalCombination {
            name: "damping",
            causality: Causality::Parameter,
            variability: Variability::Continuous,
        },
    );
    check(
        &with_variable("thigh_angle", |v| v.variability = Variability::Tunable),
        SpecError::IllegalCombination {
            name: "thigh_angle",
            causality: Causality::Input,
            variability: Variability::Tunable,
        },
    );
    check(
        &with_variable("time", |v| v.variability = Variability::Discrete),
        SpecError::IllegalCombination {
            name: "time",
            causality: Causality::Independent,
            variability: Variability::Discrete,
        },
    );
}

#[test]
fn only_reals_can_be_continuous() {
    check(
        &with_variable("at_stop", |v| v.variability = Variability::Continuous),
        SpecError::ContinuousNonReal("at_stop"),
    );
}

#[test]
fn initial_must_be_allowed_for_the_combination() {
    check(
        &with_variable("thigh_angle", |v| v.initial = Some(Initial::Exact)),
        SpecError::IllegalInitial {
            name: "thigh_angle",
            initial: Initial::Exact,
            causality: Causality::Input,
            variability: Variability::Continuous,
        },
    );
    check(
        &with_variable("damping", |v| v.initial = Some(Initial::Approx)),
        SpecError::IllegalInitial {
            name: "damping",
            initial: Initial::Approx,
            causality: Causality::Parameter,
            variability: Variability::Tunable,
        },
    );
    check(
        &with_variable("damping_total", |v| v.initial = Some(Initial::Exact)),
        SpecError::IllegalInitial {
            name: "damping_total",
            initial: Initial::Exact,
            causality: Causality::CalculatedParameter,
            variability: Variability::Fixed,
        },
    );
}

#[test]
fn start_is_required_for_inputs_and_exact_or_approx_variables() {
    check(
        &with_variable("thigh_angle", |v| v.kind = real(None, None, None)),
        SpecError::MissingStart("thigh_angle"),
    );
    check(
        &with_variable("brake", |v| v.kind = VariableKind::Boolean { start: None }),
        SpecError::MissingStart("brake"),
    );
    check(
        &with_variable("damping", |v| v.kind = real(None, None, None)),
        SpecError::MissingStart("damping"),
    );
    check(
        &with_variable("knee_velocity", |v| v.kind = real(None, None, None)),
        SpecError::MissingStart("knee_velocity"),
    );
}

#[test]
fn start_is_forbidden_for_calculated_and_independent_variables() {
    check(
        &with_variable("knee_torque", |v| v.kind = real(Some(0.0), None, None)),
        SpecError::ForbiddenStart("knee_torque"),
    );
    check(
        &with_variable("time", |v| v.kind = real(Some(0.0), None, None)),
        SpecError::ForbiddenStart("time"),
    );
    check(
        &with_variable("damping_total", |v| v.kind = real(Some(1.0), None, None)),
        SpecError::ForbiddenStart("damping_total"),
    );
}

#[test]
fn at_most_one_independent_variable() {
    check(
        &with_extra_variable(VariableSpec {
            causality: Causality::Independent,
            variability: Variability::Continuous,
            ..local("time2", 50, real(None, None, None))
        }),
        SpecError::MultipleIndependent {
            first: "time",
            second: "time2",
        },
    );
}

#[test]
fn reals_must_be_finite() {
    check(
        &with_variable("damping", |v| v.kind = real(Some(f64::NAN), None, None)),
        SpecError::NonFinite("start of \"damping\"".to_owned()),
    );
    check(
        &with_variable("damping", |v| {
            v.kind = real(Some(1.0), None, Some(f64::INFINITY))
        }),
        SpecError::NonFinite("max of \"damping\"".to_owned()),
    );
    check(
        &with_units(|units| units[0].base.factor = f64::INFINITY),
        SpecError::NonFinite("factor of unit \"s\"".to_owned()),
    );
    check(
        &ModelSpec {
            default_experiment: DefaultExperimentSpec {
                stop_time: Some(f64::NAN),
                ..SPEC.default_experiment
            },
            ..SPEC
        },
        SpecError::NonFinite("DefaultExperiment stopTime".to_owned()),
    );
}

#[test]
fn start_must_lie_within_min_and_max() {
    check(
        &with_variable("damping", |v| {
            v.kind = real(Some(11.0), Some(0.0), Some(10.0))
        }),
        SpecError::StartOutOfRange {
            name: "damping",
            start: 11.0,
        },
    );
    check(
        &with_variable("damping", |v| v.kind = real(Some(-0.5), Some(0.0), None)),
        SpecError::StartOutOfRange {
            name: "damping",
            start: -0.5,
        },
    );
    check(
        &with_variable("max_steps", |v| {
            v.kind = VariableKind::Integer {
                start: Some(0),
                min: Some(1),
                max: Some(1000),
            }
        }),
        SpecError::StartOutOfRange {
            name: "max_steps",
            start: 0.0,
        },
    );
    check(
        &with_variable("damping", |v| {
            v.kind = real(Some(5.0), Some(10.0), Some(0.0))
        }),
        SpecError::MinAboveMax {
            name: "damping",
            min: 10.0,
            max: 0.0,
        },
    );
}

/// The bounds are inclusive (FMI 2.0 section 2.2.7: max >= start >= min): a start on
/// either bound, and a range of one value, are valid.
#[test]
fn a_start_on_a_bound_and_a_one_value_range_are_valid() {
    for (start, min, max) in [(0.0, 0.0, 10.0), (10.0, 0.0, 10.0), (3.0, 3.0, 3.0)] {
        let spec = with_variable("damping", |v| {
            v.kind = real(Some(start), Some(min), Some(max))
        });
        assert_eq!(spec.validate(), Ok(()), "start {start} in [{min}, {max}]");
    }
}

#[test]
fn units_must_be_defined_once_and_exist() {
    check(
        &with_units(|units| units[1].name = "s"),
        SpecError::DuplicateUnit("s"),
    );
    check(
        &with_units(|units| {
            units[1] = UnitSpec {
                display_units: &[
                    DisplayUnitSpec {
                        name: "deg",
                        factor: 57.29577951308232,
                        offset: 0.0,
                    },
                    DisplayUnitSpec {
                        name: "deg",
                        factor: 57.3,
                        offset: 0.0,
                    },
                ],
                ..units[1]
            }
        }),
        SpecError::DuplicateDisplayUnit {
            unit: "rad",
            display_unit: "deg",
        },
    );
    check(
        &with_unit("knee_torque", Some("Nm"), None),
        SpecError::UnknownUnit {
            variable: "knee_torque",
            unit: "Nm",
        },
    );
    check(
        &with_unit("knee_torque", None, Some("deg")),
        SpecError::DisplayUnitWithoutUnit("knee_torque"),
    );
    check(
        &with_unit("knee_torque", Some("N.m"), Some("deg")),
        SpecError::UnknownDisplayUnit {
            variable: "knee_torque",
            unit: "N.m",
            display_unit: "deg",
        },
    );
    // An unused unit is allowed.
    let ok = with_units(|units| {
        units.push(UnitSpec {
            name: "K",
            base: BaseUnitExponents {
                k: 1,
                ..BaseUnitExponents::ONE
            },
            display_units: &[],
        })
    });
    assert_eq!(ok.validate(), Ok(()));
}

#[test]
fn enumeration_types_must_be_well_formed_and_exist() {
    check(
        &with_types(vec![DAMPER_MODE, DAMPER_MODE]),
        SpecError::DuplicateType("DamperMode"),
    );
    check(
        &with_types(vec![
            DAMPER_MODE,
            EnumerationTypeSpec {
                name: "brake",
                items: DAMPER_MODE.items,
            },
        ]),
        SpecError::TypeNameIsVariableName("brake"),
    );
    check(
        &with_types(vec![EnumerationTypeSpec {
            items: &[],
            ..DAMPER_MODE
        }]),
        SpecError::EmptyEnumeration("DamperMode"),
    );
    let repeated_value: &'static [EnumItemSpec] = vec![item("a", 1), item("b", 1)].leak();
    check(
        &with_types(vec![EnumerationTypeSpec {
            items: repeated_value,
            ..DAMPER_MODE
        }]),
        SpecError::DuplicateItem {
            type_name: "DamperMode",
            item: "b",
        },
    );
    let repeated_name: &'static [EnumItemSpec] = vec![item("a", 1), item("a", 2)].leak();
    check(
        &with_types(vec![EnumerationTypeSpec {
            items: repeated_name,
            ..DAMPER_MODE
        }]),
        SpecError::DuplicateItem {
            type_name: "DamperMode",
            item: "a",
        },
    );
    check(
        &with_variable("active_mode", |v| {
            v.kind = VariableKind::Enumeration {
                type_name: "Mode",
                start: None,
            }
        }),
        SpecError::UnknownEnumerationType {
            variable: "active_mode",
            type_name: "Mode",
        },
    );
    check(
        &with_variable("damper_mode", |v| {
            v.kind = VariableKind::Enumeration {
                type_name: "DamperMode",
                start: Some(4),
            }
        }),
        SpecError::StartNotAnItem {
            variable: "damper_mode",
            type_name: "DamperMode",
            start: 4,
        },
    );
}

#[test]
fn log_categories_must_be_unique() {
    check(
        &ModelSpec {
            log_categories: &[("logEvents", "a"), ("logEvents", "b")],
            ..SPEC
        },
        SpecError::DuplicateLogCategory("logEvents"),
    );
}

#[test]
fn every_output_needs_exactly_one_dependency_entry() {
    check(
        &with_dependencies(|deps| deps.push(("thigh_angle", &[]))),
        SpecError::NotAnOutput("thigh_angle"),
    );
    check(
        &with_dependencies(|deps| deps.push(("no_such_output", &[]))),
        SpecError::NotAnOutput("no_such_output"),
    );
    check(
        &with_dependencies(|deps| deps.push(("knee_velocity", &[]))),
        SpecError::DuplicateOutputEntry("knee_velocity"),
    );
    check(
        &with_dependencies(|deps| deps.retain(|(name, _)| *name != "knee_torque")),
        SpecError::MissingOutputDependencies("knee_torque"),
    );
}

#[test]
fn dependencies_must_be_existing_distinct_knowns() {
    check(
        &with_dependencies(|deps| deps[1].1 = &["thigh_angel"]),
        SpecError::UnknownDependency {
            output: "knee_velocity",
            dependency: "thigh_angel",
        },
    );
    check(
        &with_dependencies(|deps| deps[1].1 = &["brake", "brake"]),
        SpecError::DuplicateDependency {
            output: "knee_velocity",
            dependency: "brake",
        },
    );
    // Parameters, calculated parameters, locals and outputs are not knowns at
    // Communication Points; inputs and the independent variable are.
    for dependency in ["damping", "damping_total", "internal_state", "knee_angle"] {
        let deps: &'static [&'static str] = vec![dependency].leak();
        check(
            &with_dependencies(|d| d[0].1 = deps),
            SpecError::IllegalDependency {
                output: "knee_angle",
                dependency,
            },
        );
    }
    let ok = with_dependencies(|d| d[1].1 = &["time", "brake"]);
    assert_eq!(ok.validate(), Ok(()));
}

#[test]
fn errors_explain_themselves() {
    let err = with_variable("damping", |v| v.variability = Variability::Continuous)
        .validate()
        .expect_err("invalid");
    assert_eq!(
        err.to_string(),
        "variable \"damping\": causality parameter with variability continuous is not allowed"
    );
}
