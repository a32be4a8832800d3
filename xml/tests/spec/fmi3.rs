//! The FMI 3.0 model description of a table (`fmi_description::fmi3`): value
//! references by the offset rule, the independent variable, the type elements,
//! `<ModelStructure>` by value reference, the capability flags, the instantiation
//! token; and the tables FMI 3.0 generation refuses. Expected values come from the
//! test table as the rules of the module read it, not from the generator.

use fmi_description::fmi3::{
    self, model_description, table_reference, value_reference, Fmi3ModelDescription, Unknown3,
    Variable, TIME,
};
use fmi_description::{guid, instantiation_token, BaseType, ModelSpec, SpecError, VariableKind};

use crate::support::{ME_SPEC, SPEC};

/// [`ME_SPEC`] without its enumerations (FMI 3.0 generation refuses them): the
/// enumeration variables, their type and the dependencies on them removed.
fn fmi3_table() -> ModelSpec {
    let enumerations: Vec<&str> = ME_SPEC
        .variables
        .iter()
        .filter(|v| matches!(v.kind, VariableKind::Enumeration { .. }))
        .map(|v| v.name)
        .collect();
    let variables: Vec<_> = ME_SPEC
        .variables
        .iter()
        .filter(|v| !enumerations.contains(&v.name))
        .copied()
        .collect();
    let output_dependencies: Vec<(&'static str, &'static [&'static str])> = ME_SPEC
        .output_dependencies
        .iter()
        .filter(|(output, _)| !enumerations.contains(output))
        .map(|&(output, deps)| {
            let kept: Vec<&'static str> = deps
                .iter()
                .copied()
                .filter(|d| !enumerations.contains(d))
                .collect();
            (output, &*kept.leak())
        })
        .collect();
    ModelSpec {
        enumeration_types: &[],
        variables: variables.leak(),
        output_dependencies: output_dependencies.leak(),
        ..*ME_SPEC
    }
}

fn generated(spec: &ModelSpec) -> Fmi3ModelDescription {
    let desc = model_description(spec).expect("the table fits FMI 3.0");
    types_are_unique_and_used(&desc);
    desc
}

/// Every `<Float64Type>` has its own name and is some Float64's declared type,
/// and every declared type is one of them.
fn types_are_unique_and_used(desc: &Fmi3ModelDescription) {
    let types: Vec<&str> = desc
        .type_definitions
        .iter()
        .flat_map(|t| &t.float64_types)
        .map(|t| t.name.as_str())
        .collect();
    let declared: Vec<&str> = desc
        .model_variables
        .variables
        .iter()
        .filter_map(|v| match v {
            Variable::Float64(f) => f.declared_type.as_deref(),
            _ => None,
        })
        .collect();
    for (k, t) in types.iter().enumerate() {
        assert!(!types[..k].contains(t), "type {t} twice");
        assert!(declared.contains(t), "type {t} declared by no variable");
    }
    for d in &declared {
        assert!(types.contains(d), "declared type {d} is not defined");
    }
}

/// The FMI 3.0 value reference of the table's variable called `name`.
fn vr3(spec: &ModelSpec, name: &str) -> u32 {
    let v = spec.by_name(name).unwrap();
    value_reference(v.kind.base_type(), v.value_reference)
}

#[test]
fn the_offsets_keep_each_type_apart_and_invert() {
    for (base, vr, expected) in [
        (BaseType::Real, 7, 7),
        (BaseType::Integer, 7, 1007),
        (BaseType::Boolean, 7, 2007),
        (BaseType::String, 7, 3007),
    ] {
        assert_eq!(value_reference(base, vr), expected);
        assert_eq!(table_reference(expected), Some((base, vr)));
    }
    assert_eq!(table_reference(TIME), None);
    assert_eq!(table_reference(u32::MAX), None);
}

#[test]
fn every_variable_keeps_its_name_and_attributes_under_its_fmi3_reference() {
    let spec = fmi3_table();
    let desc = generated(&spec);
    // The table has its own independent variable, so nothing is added.
    assert_eq!(desc.model_variables.variables.len(), spec.variables.len());
    for (v, written) in spec.variables.iter().zip(&desc.model_variables.variables) {
        let common = written.common();
        assert_eq!(common.name, v.name);
        assert_eq!(common.value_reference, vr3(&spec, v.name));
        assert_eq!(common.causality, Some(v.causality));
        assert_eq!(common.variability, Some(v.variability));
        assert_eq!(common.initial, v.effective_initial(), "{}", v.name);
        let element = match written {
            Variable::Float64(_) => BaseType::Real,
            Variable::Int32(_) => BaseType::Integer,
            Variable::Boolean(_) => BaseType::Boolean,
            Variable::String(_) => BaseType::String,
        };
        assert_eq!(element, v.kind.base_type(), "{}", v.name);
        // A Real's unit and display unit through its declared type.
        if let (
            Variable::Float64(f),
            VariableKind::Real {
                unit, display_unit, ..
            },
        ) = (written, v.kind)
        {
            assert_eq!(f.declared_type.is_some(), unit.is_some(), "{}", v.name);
            if let (Some(unit), Some(declared)) = (unit, &f.declared_type) {
                let types = &desc.type_definitions.as_ref().unwrap().float64_types;
                let t = types.iter().find(|t| &t.name == declared).unwrap();
                assert_eq!(
                    (t.unit.as_str(), t.display_unit.as_deref()),
                    (unit, display_unit)
                );
            }
        }
    }
    let mut refs: Vec<u32> = desc
        .model_variables
        .variables
        .iter()
        .map(|v| v.common().value_reference)
        .collect();
    refs.sort_unstable();
    refs.dedup();
    assert_eq!(
        refs.len(),
        spec.variables.len(),
        "value references are unique"
    );
}

#[test]
fn a_table_without_an_independent_variable_gets_time() {
    let spec = fmi3_table();
    let without: Vec<_> = spec
        .variables
        .iter()
        .filter(|v| v.name != "time")
        .copied()
        .collect();
    let deps: Vec<(&'static str, &'static [&'static str])> = spec
        .output_dependencies
        .iter()
        .map(|&(o, d)| {
            let kept: Vec<&'static str> = d.iter().copied().filter(|n| *n != "time").collect();
            (o, &*kept.leak())
        })
        .collect();
    let states: Vec<_> = spec
        .states
        .iter()
        .map(|s| {
            let kept: Vec<&'static str> = s
                .dependencies
                .iter()
                .copied()
                .filter(|n| *n != "time")
                .collect();
            fmi_description::StateSpec {
                dependencies: kept.leak(),
                ..*s
            }
        })
        .collect();
    let spec = ModelSpec {
        variables: without.leak(),
        output_dependencies: deps.leak(),
        states: states.leak(),
        ..spec
    };
    let desc = generated(&spec);
    let Variable::Float64(time) = &desc.model_variables.variables[0] else {
        panic!("time first, a Float64");
    };
    assert_eq!(time.common.name, "time");
    assert_eq!(time.common.value_reference, TIME);
    assert_eq!(
        time.common.causality,
        Some(fmi_description::Causality::Independent)
    );
    assert_eq!(
        (time.declared_type.as_deref(), time.start),
        (Some("unit.s"), None)
    );
    // ... and the outputs depend on it.
    assert!(desc.model_structure.outputs.iter().all(|u| u
        .dependencies
        .as_ref()
        .unwrap()
        .contains(&TIME)));
    // A variable of that name that is not the independent one is refused.
    let clash = ModelSpec {
        variables: Box::leak(
            spec.variables
                .iter()
                .map(|v| fmi_description::VariableSpec {
                    name: if v.name == "damping" { "time" } else { v.name },
                    ..*v
                })
                .collect::<Vec<_>>()
                .into_boxed_slice(),
        ),
        ..spec
    };
    assert_eq!(
        model_description(&clash),
        Err(SpecError::DuplicateName("time"))
    );
}

#[test]
fn model_structure_lists_the_unknowns_by_fmi3_reference() {
    let spec = fmi3_table();
    let desc = generated(&spec);
    let s = &desc.model_structure;
    // FMI 3.0's knowns add the tunable parameters and the independent
    // variable (here the table's `time`) to FMI 2.0's.
    let tunables: Vec<&str> = spec
        .variables
        .iter()
        .filter(|v| {
            v.causality == fmi_description::Causality::Parameter
                && v.variability == fmi_description::Variability::Tunable
        })
        .map(|v| v.name)
        .collect();
    assert!(
        !tunables.is_empty(),
        "the test table has tunable parameters"
    );
    let refs = |names: &[&str]| -> Vec<u32> {
        let mut r: Vec<u32> = names
            .iter()
            .chain(&tunables)
            .chain(&["time"])
            .map(|n| vr3(&spec, n))
            .collect();
        r.sort_unstable();
        r.dedup();
        r
    };
    let outputs: Vec<u32> = s.outputs.iter().map(|u| u.value_reference).collect();
    let expected: Vec<u32> = spec
        .variables
        .iter()
        .filter(|v| v.causality == fmi_description::Causality::Output)
        .map(|v| vr3(&spec, v.name))
        .collect();
    assert_eq!(outputs, expected);
    for u in &s.outputs {
        let name = spec
            .variables
            .iter()
            .find(|v| vr3(&spec, v.name) == u.value_reference)
            .unwrap()
            .name;
        let deps = spec.dependencies_of(name).unwrap();
        assert_eq!(u.dependencies.as_deref(), Some(&refs(deps)[..]), "{name}");
    }
    // The state derivatives in state order, with their dependencies; each
    // derivative names its state by value reference.
    let derivatives: Vec<Unknown3> = spec
        .states
        .iter()
        .map(|st| Unknown3 {
            value_reference: vr3(&spec, st.derivative),
            dependencies: Some(refs(st.dependencies)),
        })
        .collect();
    assert_eq!(s.continuous_state_derivatives, derivatives);
    for st in spec.states {
        let written = desc
            .model_variables
            .variables
            .iter()
            .find(|v| v.common().name == st.derivative)
            .unwrap();
        let Variable::Float64(d) = written else {
            panic!("a Float64 derivative")
        };
        assert_eq!(d.derivative, Some(vr3(&spec, st.state)));
    }
    assert_eq!(
        s.event_indicators,
        vec![Unknown3 {
            value_reference: vr3(&spec, "x"),
            dependencies: None
        }]
    );
    let initial: Vec<u32> = s
        .initial_unknowns
        .iter()
        .map(|u| u.value_reference)
        .collect();
    let expected: Vec<u32> = spec
        .variables
        .iter()
        .filter(|v| spec.is_initial_unknown(v))
        .map(|v| vr3(&spec, v.name))
        .collect();
    assert_eq!(initial, expected);
    assert!(s.initial_unknowns.iter().all(|u| u.dependencies.is_none()));
}

#[test]
fn the_xml_is_fmi3_with_every_variable_under_its_reference() {
    let spec = fmi3_table();
    let desc = generated(&spec);
    let text = fmi3::to_xml(&desc).unwrap();
    assert!(text.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription"));
    assert!(text.contains(" fmiVersion=\"3.0\""));
    assert!(text.contains(&format!(
        " instantiationToken=\"{}\"",
        instantiation_token(&spec)
    )));
    assert!(!text.contains(" guid="));
    assert!(!text.contains("<ScalarVariable"));
    assert!(text.contains("<Float64 name=\"x\""));
    let needed = !spec
        .model_exchange
        .unwrap()
        .completed_integrator_step_not_needed;
    assert!(text.contains(&format!(" needsCompletedIntegratorStep=\"{needed}\"")));
    // A table with events has Event Mode and may return early; one without
    // neither.
    assert!(!spec.event_indicators.is_empty());
    assert!(text.contains(" hasEventMode=\"true\""));
    assert!(text.contains(" mightReturnEarlyFromDoStep=\"true\" "));
    assert!(text.contains(" providesIntermediateUpdate=\"true\" "));
    assert!(text.contains(" canReturnEarlyAfterIntermediateUpdate=\"true\" "));
    let quiet = fmi3::to_xml(&generated(&ModelSpec {
        event_indicators: &[],
        ..spec
    }))
    .unwrap();
    assert!(
        quiet.contains(" hasEventMode=\"false\"")
            && quiet.contains(" mightReturnEarlyFromDoStep=\"false\" ")
    );
    for v in spec.variables {
        let element = match v.kind.base_type() {
            BaseType::Real => "Float64",
            BaseType::Integer => "Int32",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
        };
        let tag = format!(
            "<{element} name=\"{}\" valueReference=\"{}\"",
            v.name,
            vr3(&spec, v.name)
        );
        assert!(text.contains(&tag), "{tag}");
    }
    assert!(text.contains(&format!(
        "<EventIndicator valueReference=\"{}\"/>",
        vr3(&spec, "x")
    )));
}

#[test]
fn the_instantiation_token_is_not_the_guid_and_follows_the_event_indicators() {
    let spec = fmi3_table();
    assert_ne!(instantiation_token(&spec), guid(&spec));
    let renamed = ModelSpec {
        event_indicators: &["v"],
        ..spec
    };
    assert_ne!(instantiation_token(&renamed), instantiation_token(&spec));
    // FMI 2.0 counts the indicators only: its GUID does not change.
    assert_eq!(guid(&renamed), guid(&spec));
}

/// FMI 3.0: a type's name "must be different to all name attributes of
/// variables", whatever the variables are called (here a parameter `s`, the
/// name of the unit of seconds).
#[test]
fn no_type_is_named_as_a_variable() {
    let spec = fmi3_table();
    let renamed: Vec<_> = spec
        .variables
        .iter()
        .map(|v| fmi_description::VariableSpec {
            name: if v.name == "damping" { "s" } else { v.name },
            ..*v
        })
        .collect();
    let spec = ModelSpec {
        variables: renamed.leak(),
        ..spec
    };
    let desc = generated(&spec);
    let types = &desc.type_definitions.as_ref().unwrap().float64_types;
    assert!(types.iter().any(|t| t.unit == "s"));
    for t in types {
        assert!(
            spec.by_name(&t.name).is_none(),
            "type {} is a variable's name",
            t.name
        );
    }
    let clash: Vec<_> = spec
        .variables
        .iter()
        .map(|v| fmi_description::VariableSpec {
            name: if v.name == "s" { "unit.s" } else { v.name },
            ..*v
        })
        .collect();
    assert_eq!(
        model_description(&ModelSpec {
            variables: clash.leak(),
            ..spec
        }),
        Err(SpecError::DuplicateName("unit.s"))
    );
}

#[test]
fn tables_that_do_not_fit_fmi3_are_refused() {
    assert!(matches!(
        model_description(&SPEC),
        Err(SpecError::Fmi3Enumeration("damper_mode"))
    ));
    let spec = fmi3_table();
    let big: Vec<_> = spec
        .variables
        .iter()
        .map(|v| fmi_description::VariableSpec {
            value_reference: if v.name == "damping" {
                1000
            } else {
                v.value_reference
            },
            ..*v
        })
        .collect();
    assert_eq!(
        model_description(&ModelSpec {
            variables: big.leak(),
            ..spec
        }),
        Err(SpecError::Fmi3ValueReference {
            name: "damping",
            value_reference: 1000
        })
    );
}

#[test]
fn terminals_name_the_table_s_variables_as_bus_signals() {
    use fmi_description::fmi3::{terminals_and_icons, TerminalSpec};
    let spec = fmi3_table();
    let motion = TerminalSpec {
        name: "motion",
        description: "knee motion & speed",
        members: &[("knee_angle", "angle"), ("knee_velocity", "velocity")],
    };
    let text = terminals_and_icons(&spec, &[motion]).unwrap();
    assert!(text.starts_with(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiTerminalsAndIcons fmiVersion=\"3.0\">"
    ));
    assert!(text.contains(
        "<Terminal name=\"motion\" matchingRule=\"bus\" description=\"knee motion &amp; speed\">"
    ));
    assert!(text.contains("<TerminalMemberVariable variableName=\"knee_angle\" memberName=\"angle\" variableKind=\"signal\"/>"));
    assert!(text.contains("<TerminalMemberVariable variableName=\"knee_velocity\" memberName=\"velocity\" variableKind=\"signal\"/>"));
    // A member that is no variable, a member name twice, no members, a
    // terminal name twice: each refused, naming the terminal.
    let bad = |t: TerminalSpec, also: &[TerminalSpec]| {
        let mut all = vec![t];
        all.extend_from_slice(also);
        match terminals_and_icons(&spec, &all) {
            Err(fmi_description::XmlError::Spec(SpecError::BadTerminal(name))) => name,
            other => panic!("{other:?}"),
        }
    };
    let with = |members| TerminalSpec { members, ..motion };
    assert_eq!(bad(with(&[("nope", "x")]), &[]), "motion");
    assert_eq!(
        bad(with(&[("knee_angle", "a"), ("knee_velocity", "a")]), &[]),
        "motion"
    );
    assert_eq!(bad(with(&[]), &[]), "motion");
    assert_eq!(bad(motion, &[motion]), "motion");
}

/// A table's own independent variable keeps its unit or its lack of one: no
/// `unit.s` type is added for it (the added `time`'s type is for tables
/// without one).
#[test]
fn a_table_s_own_independent_variable_gets_no_added_type() {
    let spec = fmi3_table();
    let unitless: Vec<_> = spec
        .variables
        .iter()
        .map(|v| match v.kind {
            VariableKind::Real {
                start, min, max, ..
            } if v.name == "time" => fmi_description::VariableSpec {
                kind: VariableKind::Real {
                    unit: None,
                    display_unit: None,
                    start,
                    min,
                    max,
                },
                ..*v
            },
            _ => *v,
        })
        .collect();
    let spec = ModelSpec {
        variables: unitless.leak(),
        ..spec
    };
    assert!(spec.unit("s").is_some(), "the unit is defined");
    let desc = generated(&spec);
    let uses_s = spec.variables.iter().any(|v| {
        matches!(
            v.kind,
            VariableKind::Real {
                unit: Some("s"),
                ..
            }
        )
    });
    let has_s_type = desc
        .type_definitions
        .iter()
        .flat_map(|t| &t.float64_types)
        .any(|t| t.unit == "s");
    assert_eq!(has_s_type, uses_s);
}
