//! Parsing a model description written by someone else: the Modelica Reference-FMUs'
//! BouncingBall (tests/data/BouncingBall-FMI2.xml, BSD-2-Clause, provenance and licence
//! in the file).

use fmi_description::schema::DependenciesKind;
use fmi_description::{
    from_xml, to_xml, Causality, FmiModelDescription, Initial, Variability, XmlError,
};

const BOUNCING_BALL: &str = include_str!("../data/BouncingBall-FMI2.xml");

fn parsed() -> FmiModelDescription {
    from_xml(BOUNCING_BALL).expect("BouncingBall parses")
}

#[test]
fn header_and_interfaces() {
    let md = parsed();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, "BouncingBall");
    assert_eq!(md.guid, "{8c4e810f-3df3-4a00-8276-176fa3c9f003}");
    assert_eq!(md.number_of_event_indicators, Some(1));
    assert_eq!(md.variable_naming_convention, None, "absent means flat");

    let me = md.model_exchange.expect("ModelExchange");
    assert_eq!(me.model_identifier, "BouncingBall");
    assert_eq!(me.can_get_and_set_fmu_state, Some(true));
    assert_eq!(me.provides_directional_derivative, None);
    let cs = md.co_simulation.expect("CoSimulation");
    assert_eq!(cs.can_handle_variable_communication_step_size, Some(true));
    assert_eq!(cs.can_interpolate_inputs, None);
    let files = cs.source_files.expect("SourceFiles").files;
    assert_eq!(files.len(), 1);
    assert_eq!(files[0].name, "all.c");
}

#[test]
fn units_types_and_experiment() {
    let md = parsed();
    let units = md.unit_definitions.expect("UnitDefinitions").units;
    assert_eq!(units.len(), 3);
    assert_eq!(units[2].name, "m/s2");
    let base = units[2].base_unit.as_ref().expect("BaseUnit");
    assert_eq!((base.m, base.s, base.kg), (Some(1), Some(-2), None));

    let types = md.type_definitions.expect("TypeDefinitions").simple_types;
    assert_eq!(types[0].name, "Position");
    let position = types[0].real.as_ref().expect("Real type");
    assert_eq!(position.quantity.as_deref(), Some("Position"));
    assert_eq!(position.unit.as_deref(), Some("m"));

    let de = md.default_experiment.expect("DefaultExperiment");
    assert_eq!(de.stop_time, Some(3.0));
    assert_eq!(de.step_size, Some(1e-3), "stepSize=\"1e-3\"");
}

#[test]
fn variables() {
    let md = parsed();
    let vars = &md.model_variables.variables;
    assert_eq!(vars.len(), 7);

    let g = &vars[4];
    assert_eq!((g.name.as_str(), g.value_reference), ("g", 5));
    assert_eq!(g.causality, Some(Causality::Parameter));
    assert_eq!(g.variability, Some(Variability::Fixed));
    assert_eq!(g.initial, Some(Initial::Exact));
    assert_eq!(g.real.as_ref().and_then(|r| r.start), Some(-9.81));

    let e = vars[5].real.as_ref().expect("Real");
    assert_eq!((e.start, e.min, e.max), (Some(0.7), Some(0.5), Some(1.0)));

    let v = vars[2].real.as_ref().expect("Real");
    assert_eq!(v.reinit, Some(true));
    assert_eq!(v.declared_type.as_deref(), Some("Velocity"));
    assert_eq!(vars[3].real.as_ref().and_then(|r| r.derivative), Some(3));

    let v_min = &vars[6];
    assert_eq!(v_min.causality, None, "absent means local");
    assert_eq!(v_min.variability, Some(Variability::Constant));
}

#[test]
fn model_structure() {
    let ms = parsed().model_structure;
    let indices = |list: Option<fmi_description::schema::UnknownList>| -> Vec<u32> {
        list.expect("list")
            .unknowns
            .iter()
            .map(|u| u.index)
            .collect()
    };
    assert_eq!(indices(ms.outputs.clone()), [1, 3]);
    assert_eq!(
        ms.outputs.as_ref().expect("Outputs").unknowns[0].dependencies,
        None
    );
    assert_eq!(indices(ms.derivatives.clone()), [2, 4]);
    let initial = ms.initial_unknowns.expect("InitialUnknowns").unknowns;
    assert_eq!(initial[1].index, 4);
    assert_eq!(initial[1].dependencies, Some(vec![5]));
    assert_eq!(
        initial[1].dependencies_kind,
        Some(vec![DependenciesKind::Constant])
    );
}

#[test]
fn a_parsed_file_survives_writing_and_reading_again() {
    let md = parsed();
    let again = from_xml(&to_xml(&md).expect("serialises")).expect("parses");
    assert_eq!(again, md);
}

#[test]
fn unknown_elements_and_attributes_are_ignored() {
    let extended = BOUNCING_BALL
        .replace(
            "numberOfEventIndicators=\"1\">",
            "numberOfEventIndicators=\"1\" vendorExtension=\"yes\">",
        )
        .replace(
            "  <ModelVariables>",
            "  <VendorAnnotations>\n    <Tool name=\"SomeTool\"><Setting deep=\"1\"/></Tool>\n  </VendorAnnotations>\n  <ModelVariables>",
        )
        .replace(
            "<Real start=\"0.7\" min=\"0.5\" max=\"1\"/>",
            "<Real start=\"0.7\" min=\"0.5\" max=\"1\" futureAttribute=\"x\"/>\n      <Annotations><Tool name=\"SomeTool\"/></Annotations>",
        );
    assert_ne!(extended, BOUNCING_BALL, "the replacements applied");
    assert!(extended.contains("<VendorAnnotations>") && extended.contains("<Annotations>"));
    assert_eq!(from_xml(&extended).expect("still parses"), parsed());
}

#[test]
fn other_fmi_versions_are_refused() {
    let fmi3 = BOUNCING_BALL.replace("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"");
    assert!(matches!(
        from_xml(&fmi3),
        Err(XmlError::UnsupportedFmiVersion(v)) if v == "3.0"
    ));
}

#[test]
fn malformed_or_incomplete_text_is_an_error() {
    assert!(matches!(
        from_xml("<fmiModelDescription fmiVersion=\"2.0\""),
        Err(XmlError::Deserialize(_))
    ));
    let no_guid = BOUNCING_BALL.replace("guid=\"{8c4e810f-3df3-4a00-8276-176fa3c9f003}\"", "");
    assert!(matches!(from_xml(&no_guid), Err(XmlError::Deserialize(_))));
}
