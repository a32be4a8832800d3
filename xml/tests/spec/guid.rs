//! The GUID: pinned for the test table, sensitive to the interface, blind to prose.

use fmi_description::{guid, Causality, ModelSpec, VariableKind};

use crate::support::{
    me_flags, me_with_states, with_dependencies, with_types, with_units, with_variable,
    DAMPER_MODE, ME_CAPS, ME_SPEC, SPEC,
};

/// Computed once from the test table. It pins the canonical encoding: if this changes,
/// every FMU built from an unchanged table gets a new GUID, so change it only together
/// with `ENCODING_TAG`.
const PINNED: &str = "{8b5edf2d-7ddc-69d3-9a5e-bc9f74896845}";

#[test]
fn guid_of_the_test_table_is_pinned() {
    assert_eq!(guid(&SPEC), PINNED);
}

#[test]
fn guid_has_the_registry_format() {
    let g = guid(&SPEC);
    assert_eq!(g.len(), 38);
    assert!(g.starts_with('{') && g.ends_with('}'));
    let groups: Vec<usize> = g[1..37].split('-').map(str::len).collect();
    assert_eq!(groups, [8, 4, 4, 4, 12]);
    assert!(g[1..37]
        .chars()
        .all(|c| c == '-' || c.is_ascii_digit() || ('a'..='f').contains(&c)));
}

fn changes(what: &str, other: &ModelSpec) {
    assert_ne!(
        guid(other),
        guid(&SPEC),
        "changing {what} must change the GUID"
    );
}

fn keeps(what: &str, other: &ModelSpec) {
    assert_eq!(
        guid(other),
        guid(&SPEC),
        "changing {what} must not change the GUID"
    );
}

#[test]
fn interface_changes_change_the_guid() {
    changes("a name", &with_variable("damping", |v| v.name = "damping2"));
    changes(
        "a value reference",
        &with_variable("damping", |v| v.value_reference = 99),
    );
    changes(
        "a causality",
        &with_variable("internal_state", |v| v.causality = Causality::Output),
    );
    changes(
        "a variability",
        &with_variable("damping", |v| {
            v.variability = fmi_description::Variability::Fixed
        }),
    );
    changes(
        "an explicit initial",
        &with_variable("knee_velocity", |v| v.initial = None),
    );
    changes(
        "a start value",
        &with_variable("damping", |v| {
            v.kind = VariableKind::Real {
                unit: None,
                display_unit: None,
                start: Some(2.6),
                min: Some(0.0),
                max: Some(10.0),
            }
        }),
    );
    changes(
        "a unit",
        &with_variable("knee_torque", |v| {
            v.kind = VariableKind::Real {
                unit: Some("kg.m2"),
                display_unit: None,
                start: None,
                min: None,
                max: None,
            }
        }),
    );
    changes(
        "a unit definition",
        &with_units(|units| units[0].base.s = 2),
    );
    changes(
        "an enumeration item value",
        &with_types(vec![fmi_description::EnumerationTypeSpec {
            items: &[fmi_description::EnumItemSpec {
                name: "passive",
                value: 7,
                description: "Valve open",
            }],
            ..DAMPER_MODE
        }]),
    );
    changes(
        "a dependency",
        &with_dependencies(|deps| deps[1].1 = &["thigh_angle"]),
    );
    changes(
        "the model identifier",
        &ModelSpec {
            model_identifier: "Other",
            ..SPEC
        },
    );
    let mut caps = SPEC.capabilities;
    caps.can_get_and_set_fmu_state = true;
    changes(
        "a capability",
        &ModelSpec {
            capabilities: caps,
            ..SPEC
        },
    );
    changes(
        "a log category name",
        &ModelSpec {
            log_categories: &[("logEvents", "Log events")],
            ..SPEC
        },
    );
}

#[test]
fn prose_changes_keep_the_guid() {
    keeps(
        "a variable description",
        &with_variable("thigh_angle", |v| v.description = "Hip flexion angle"),
    );
    keeps(
        "the model description, name, author, version and tool",
        &ModelSpec {
            model_name: "Renamed",
            description: "Another text",
            author: "Someone else",
            version: "9.9.9",
            generation_tool: "another tool",
            ..SPEC
        },
    );
    keeps(
        "an item description",
        &with_types(vec![fmi_description::EnumerationTypeSpec {
            items: &[
                fmi_description::EnumItemSpec {
                    name: "passive",
                    value: 1,
                    description: "Open valve",
                },
                fmi_description::EnumItemSpec {
                    name: "active",
                    value: 2,
                    description: "",
                },
                fmi_description::EnumItemSpec {
                    name: "locked",
                    value: 3,
                    description: "",
                },
            ],
            ..DAMPER_MODE
        }]),
    );
    keeps(
        "log category descriptions",
        &ModelSpec {
            log_categories: &[("logEvents", ""), ("logStatusError", "Errors")],
            ..SPEC
        },
    );
    keeps(
        "the default experiment",
        &ModelSpec {
            default_experiment: fmi_description::DefaultExperimentSpec {
                stop_time: Some(5.0),
                ..SPEC.default_experiment
            },
            ..SPEC
        },
    );
}

#[test]
fn semantically_equal_tables_have_the_same_guid() {
    keeps(
        "an implicit initial written out",
        &with_variable("damping", |v| {
            v.initial = Some(fmi_description::Initial::Exact)
        }),
    );
    keeps(
        "the order of dependency entries and names",
        &with_dependencies(|deps| {
            deps.reverse();
            let torque = deps
                .iter_mut()
                .find(|(name, _)| *name == "knee_torque")
                .expect("entry");
            torque.1 = &["time", "thigh_angle", "damper_mode"];
        }),
    );
}

/// The Model Exchange fields are encoded only when used, so a Co-Simulation-only table
/// keeps the GUID it had before they existed: [`PINNED`] was computed before Model
/// Exchange was added to the table, and `SPEC` spells the new fields out as unused.
#[test]
fn unused_model_exchange_fields_keep_the_pinned_guid() {
    assert_eq!(
        guid(&ModelSpec {
            model_exchange: None,
            states: &[],
            event_indicators: &[],
            ..SPEC
        }),
        PINNED
    );
    // Each field alone, once used, is part of the interface.
    changes(
        "the event indicators alone",
        &ModelSpec {
            event_indicators: &["knee_velocity"],
            ..SPEC
        },
    );
    changes(
        "ModelExchange alone",
        &ModelSpec {
            model_exchange: Some(ME_CAPS),
            ..SPEC
        },
    );
    // The states alone, on ME_SPEC's variables (which SPEC does not have).
    let without_me = ModelSpec {
        model_exchange: None,
        states: &[],
        event_indicators: &[],
        ..*ME_SPEC
    };
    assert_ne!(
        guid(&ModelSpec {
            states: ME_SPEC.states,
            ..without_me
        }),
        guid(&without_me),
        "changing the states alone must change the GUID"
    );
    assert_ne!(guid(&ME_SPEC), guid(&without_me));
}

fn me_changes(what: &str, other: &ModelSpec) {
    assert_ne!(
        guid(other),
        guid(&ME_SPEC),
        "changing {what} must change the GUID"
    );
}

#[test]
fn model_exchange_changes_change_the_guid() {
    me_changes(
        "the dependencies of a derivative",
        &me_with_states(|s| s[0].dependencies = &["v", "x"]),
    );
    me_changes(
        "a dependency for another",
        &me_with_states(|s| s[0].dependencies = &["x"]),
    );
    me_changes(
        "the state vector order",
        // Not a valid table (derivatives out of index order), but the GUID does not
        // validate, and the order of fmi2GetContinuousStates is interface.
        &me_with_states(|s| s.reverse()),
    );
    me_changes(
        "which variable is a derivative",
        &me_with_states(|s| s[1].derivative = "internal_state"),
    );
    me_changes(
        "the event indicators",
        &ModelSpec {
            event_indicators: &["x", "v"],
            ..*ME_SPEC
        },
    );
    me_changes(
        "Model Exchange support",
        &ModelSpec {
            model_exchange: None,
            ..*ME_SPEC
        },
    );
    for flipped in 0..7 {
        let mut caps = ME_CAPS;
        let (attribute, flag) = me_flags(&mut caps).into_iter().nth(flipped).expect("flag");
        *flag = !*flag;
        me_changes(
            attribute,
            &ModelSpec {
                model_exchange: Some(caps),
                ..*ME_SPEC
            },
        );
    }
}

#[test]
fn the_order_of_a_derivative_s_dependencies_does_not_matter() {
    assert_eq!(
        guid(&me_with_states(
            |s| s[1].dependencies = &["time", "x", "thigh_angle", "v"]
        )),
        guid(&ME_SPEC)
    );
    assert_eq!(
        guid(&me_with_states(
            |s| s[1].dependencies = &["v", "x", "time", "thigh_angle"]
        )),
        guid(&ME_SPEC)
    );
}

#[test]
fn the_generated_description_carries_the_model_exchange_guid() {
    let desc = fmi_description::model_description(&ME_SPEC).expect("valid");
    assert_eq!(desc.guid, guid(&ME_SPEC));
    assert_ne!(desc.guid, PINNED);
}
