//! Table → model description → XML → model description, and the facts of the result.

use fmi_description::schema::{Unknown, VariableNamingConvention};
use fmi_description::{
    from_xml, guid, model_description, to_xml, Causality, FmiModelDescription, Initial, SpecError,
    Variability,
};

use crate::support::{index, with_variable, SPEC};

fn generated() -> FmiModelDescription {
    model_description(&SPEC).expect("the test table is valid")
}

fn xml() -> String {
    to_xml(&generated()).expect("serialises")
}

#[test]
fn parsing_the_written_xml_gives_back_the_same_description() {
    let original = generated();
    let text = to_xml(&original).expect("serialises");
    let parsed = from_xml(&text).expect("parses");
    assert_eq!(parsed, original);
}

#[test]
fn writing_is_reproducible() {
    assert_eq!(xml(), xml());
    assert!(!xml().contains("generationDateAndTime"));
}

#[test]
fn document_starts_with_the_declaration_and_is_indented() {
    let text = xml();
    assert!(
        text.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription "),
        "{}",
        &text[..80]
    );
    assert!(text.contains("\n  <CoSimulation "));
    assert!(text.contains("\n    <ScalarVariable name=\"time\""));
}

#[test]
fn elements_follow_the_xsd_sequence() {
    let text = xml();
    let order = [
        "<CoSimulation",
        "<UnitDefinitions>",
        "<TypeDefinitions>",
        "<LogCategories>",
        "<DefaultExperiment",
        "<ModelVariables>",
        "<ModelStructure>",
        "<Outputs>",
        "<InitialUnknowns>",
    ];
    let positions: Vec<usize> = order
        .iter()
        .map(|tag| text.find(tag).unwrap_or_else(|| panic!("{tag} missing")))
        .collect();
    assert!(positions.windows(2).all(|w| w[0] < w[1]), "{positions:?}");
}

#[test]
fn numbers_are_written_as_exact_xsd_doubles() {
    let text = xml();
    assert!(text.contains("min=\"1e-9\""), "inertia min");
    assert!(text.contains("factor=\"57.29577951308232\""), "deg factor");
    assert!(text.contains("stepSize=\"0.001\""));
    assert!(text.contains("start=\"false\""), "booleans as true/false");
    let parsed = from_xml(&text).expect("parses");
    let inertia = &parsed.model_variables.variables[5];
    assert_eq!(inertia.name, "inertia");
    assert_eq!(inertia.real.as_ref().and_then(|r| r.min), Some(1e-9));
}

#[test]
fn header_and_capabilities_come_from_the_table() {
    let desc = from_xml(&xml()).expect("parses");
    assert_eq!(desc.fmi_version, "2.0");
    assert_eq!(desc.model_name, "SwingKneeTest");
    assert_eq!(desc.guid, guid(&SPEC));
    assert_eq!(
        desc.variable_naming_convention,
        Some(VariableNamingConvention::Flat)
    );
    assert_eq!(desc.number_of_event_indicators, Some(0));
    assert!(desc.model_exchange.is_none());
    let cs = desc.co_simulation.expect("CoSimulation");
    assert_eq!(cs.model_identifier, "SwingKneeTest");
    assert_eq!(cs.can_handle_variable_communication_step_size, Some(true));
    assert_eq!(cs.can_not_use_memory_management_functions, Some(true));
    assert_eq!(cs.can_get_and_set_fmu_state, Some(false));
    assert_eq!(cs.max_output_derivative_order, Some(0));
    let de = desc.default_experiment.expect("DefaultExperiment");
    assert_eq!((de.start_time, de.stop_time), (Some(0.0), Some(1.2)));
    assert_eq!((de.tolerance, de.step_size), (None, Some(1e-3)));
    let categories = desc.log_categories.expect("LogCategories").categories;
    assert_eq!(categories[1].name, "logStatusError");
    assert_eq!(
        categories[1].description.as_deref(),
        Some("Log error messages")
    );
}

#[test]
fn units_and_enumeration_types_come_from_the_table() {
    let desc = from_xml(&xml()).expect("parses");
    let units = desc.unit_definitions.expect("UnitDefinitions").units;
    let names: Vec<&str> = units.iter().map(|u| u.name.as_str()).collect();
    assert_eq!(names, ["s", "rad", "rad/s", "N.m", "kg.m2"]);
    let torque = units[3].base_unit.as_ref().expect("BaseUnit");
    assert_eq!(
        (torque.kg, torque.m, torque.s),
        (Some(1), Some(2), Some(-2))
    );
    assert_eq!(
        (torque.a, torque.rad),
        (None, None),
        "zero exponents omitted"
    );
    assert_eq!(units[1].display_units[0].name, "deg");
    assert_eq!(units[1].display_units[0].factor, Some(57.29577951308232));

    let types = desc.type_definitions.expect("TypeDefinitions").simple_types;
    assert_eq!(types.len(), 1);
    assert_eq!(types[0].name, "DamperMode");
    let items = &types[0].enumeration.as_ref().expect("Enumeration").items;
    let items: Vec<(&str, i32)> = items.iter().map(|i| (i.name.as_str(), i.value)).collect();
    assert_eq!(items, [("passive", 1), ("active", 2), ("locked", 3)]);
}

#[test]
fn variables_keep_order_value_references_and_attributes() {
    let desc = from_xml(&xml()).expect("parses");
    let vars = &desc.model_variables.variables;
    assert_eq!(vars.len(), SPEC.variables.len());
    for (parsed, spec) in vars.iter().zip(SPEC.variables) {
        assert_eq!(parsed.name, spec.name);
        assert_eq!(
            parsed.value_reference, spec.value_reference,
            "{}",
            spec.name
        );
        assert_eq!(parsed.causality, Some(spec.causality));
        assert_eq!(parsed.variability, Some(spec.variability));
        assert_eq!(parsed.initial, spec.effective_initial(), "{}", spec.name);
    }
    let thigh = &vars[index::THIGH_ANGLE as usize - 1];
    assert_eq!(thigh.initial, None, "inputs have no initial");
    assert_eq!(
        thigh.description.as_deref(),
        Some("Thigh angle from the vertical, flexion positive")
    );
    let real = thigh.real.as_ref().expect("Real");
    assert_eq!(real.unit.as_deref(), Some("rad"));
    assert_eq!(real.display_unit.as_deref(), Some("deg"));
    assert_eq!(
        (real.start, real.min, real.max),
        (Some(0.0), Some(-1.5), Some(1.5))
    );

    let damping = &vars[index::DAMPING as usize - 1];
    assert_eq!(
        damping.initial,
        Some(Initial::Exact),
        "parameter default written out"
    );
    assert_eq!(damping.variability, Some(Variability::Tunable));
    assert_eq!(damping.description, None, "empty description omitted");

    let steps = vars[index::MAX_STEPS as usize - 1]
        .integer
        .as_ref()
        .expect("Integer");
    assert_eq!(
        (steps.start, steps.min, steps.max),
        (Some(100), Some(1), Some(1000))
    );

    let mode = &vars[index::DAMPER_MODE as usize - 1];
    let mode = mode.enumeration.as_ref().expect("Enumeration");
    assert_eq!(
        (mode.declared_type.as_str(), mode.start),
        ("DamperMode", Some(1))
    );

    let at_stop = &vars[index::AT_STOP as usize - 1];
    assert_eq!(at_stop.causality, Some(Causality::Output));
    assert_eq!(at_stop.initial, Some(Initial::Calculated));
    assert_eq!(at_stop.boolean.as_ref().and_then(|b| b.start), None);
    assert!(at_stop.real.is_none() && at_stop.integer.is_none());
}

fn unknown(index: u32, dependencies: Option<&[u32]>) -> Unknown {
    Unknown {
        index,
        dependencies: dependencies.map(<[u32]>::to_vec),
        dependencies_kind: None,
    }
}

#[test]
fn outputs_list_every_output_with_its_input_dependencies() {
    use index::*;
    let desc = from_xml(&xml()).expect("parses");
    let outputs = desc.model_structure.outputs.expect("Outputs").unknowns;
    // Indices are ascending whatever the order in the table.
    assert_eq!(
        outputs,
        [
            unknown(KNEE_ANGLE, Some(&[THIGH_ANGLE])),
            unknown(KNEE_VELOCITY, Some(&[])),
            unknown(KNEE_TORQUE, Some(&[TIME, THIGH_ANGLE, DAMPER_MODE])),
            unknown(AT_STOP, Some(&[BRAKE])),
            unknown(ACTIVE_MODE, Some(&[DAMPER_MODE, BRAKE])),
        ]
    );
    for u in &outputs {
        let v = &desc.model_variables.variables[u.index as usize - 1];
        assert_eq!(v.causality, Some(Causality::Output), "{}", v.name);
    }
}

#[test]
fn initial_unknowns_are_calculated_outputs_and_calculated_parameters() {
    use index::*;
    let desc = from_xml(&xml()).expect("parses");
    let initial = desc
        .model_structure
        .initial_unknowns
        .expect("InitialUnknowns")
        .unknowns;
    // knee_angle (initial exact) is not an initial unknown. None carries
    // `dependencies`: absent means "depends on all Knowns", always true.
    assert_eq!(
        initial,
        [
            unknown(DAMPING_TOTAL, None),
            unknown(KNEE_VELOCITY, None),
            unknown(KNEE_TORQUE, None),
            unknown(AT_STOP, None),
            unknown(ACTIVE_MODE, None),
        ]
    );
    assert!(desc.model_structure.derivatives.is_none());
    assert!(xml().contains("<Unknown index=\"10\" dependencies=\"\"/>"));
    assert!(xml().contains("<Unknown index=\"10\"/>"));
}

#[test]
fn an_empty_dependency_list_survives_the_round_trip() {
    let text = xml();
    let parsed = from_xml(&text).expect("parses");
    let outputs = parsed.model_structure.outputs.expect("Outputs").unknowns;
    assert_eq!(outputs[1].index, index::KNEE_VELOCITY);
    assert_eq!(
        outputs[1].dependencies,
        Some(vec![]),
        "empty list, not absent"
    );
}

#[test]
fn model_description_refuses_an_invalid_table() {
    let bad = with_variable("thigh_angle", |v| v.initial = Some(Initial::Exact));
    assert!(matches!(
        model_description(&bad),
        Err(SpecError::IllegalInitial {
            name: "thigh_angle",
            ..
        })
    ));
}
