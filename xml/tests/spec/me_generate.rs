//! The model description of a Model Exchange table ([`ME_SPEC`]): `<ModelExchange>`,
//! `numberOfEventIndicators`, the `derivative` attributes, `<Derivatives>` and the
//! states in `<InitialUnknowns>`; and that a Co-Simulation-only table ([`SPEC`]) writes
//! none of it. The expected values come from the table as the standard reads it
//! (indices counted in `support`), not from the generator's output.

use fmi_description::schema::Unknown;
use fmi_description::{from_xml, model_description, to_xml, FmiModelDescription, ModelSpec};

use crate::support::{index, me_flags, me_index, me_with_variable, ME_CAPS, ME_SPEC, SPEC};

fn generated(spec: &ModelSpec) -> FmiModelDescription {
    model_description(spec).expect("the table is valid")
}

fn xml(spec: &ModelSpec) -> String {
    to_xml(&generated(spec)).expect("serialises")
}

/// The start tag of the first element `name` in `text`, attributes included.
fn start_tag<'a>(text: &'a str, name: &str) -> &'a str {
    let start = text
        .find(&format!("<{name} "))
        .unwrap_or_else(|| panic!("no <{name}> in\n{text}"));
    let len = text[start..].find('>').expect("tag ends");
    &text[start..=start + len]
}

fn unknown(index: u32, dependencies: Option<&[u32]>) -> Unknown {
    Unknown {
        index,
        dependencies: dependencies.map(<[u32]>::to_vec),
        dependencies_kind: None,
    }
}

#[test]
fn parsing_the_written_xml_gives_back_the_same_description() {
    let original = generated(&ME_SPEC);
    let parsed = from_xml(&to_xml(&original).expect("serialises")).expect("parses");
    assert_eq!(parsed, original);
}

#[test]
fn model_exchange_has_the_identifier_and_every_flag_of_the_table() {
    let text = xml(&ME_SPEC);
    let tag = start_tag(&text, "ModelExchange");
    assert!(tag.contains(" modelIdentifier=\"SwingKneeTest\""), "{tag}");
    let mut caps = ME_CAPS;
    for (attribute, value) in me_flags(&mut caps) {
        assert!(
            tag.contains(&format!(" {attribute}=\"{value}\"")),
            "{attribute} should be {value}: {tag}"
        );
    }
    // fmi2ModelDescription.xsd: ModelExchange comes before CoSimulation.
    assert!(text.find("<ModelExchange ") < text.find("<CoSimulation "));
}

#[test]
fn each_model_exchange_flag_reaches_its_own_attribute() {
    // Flipping one flag flips exactly the attribute it stands for: no flag is written
    // to another attribute or taken from the Co-Simulation capabilities.
    for flipped in 0..7 {
        let mut caps = ME_CAPS;
        {
            let flags = me_flags(&mut caps);
            *flags[flipped].1 = !*flags[flipped].1;
        }
        let spec = ModelSpec {
            model_exchange: Some(caps),
            ..*ME_SPEC
        };
        let text = xml(&spec);
        let tag = start_tag(&text, "ModelExchange");
        for (attribute, value) in me_flags(&mut caps) {
            assert!(
                tag.contains(&format!(" {attribute}=\"{value}\"")),
                "flag {flipped} flipped: {attribute} should be {value}: {tag}"
            );
        }
    }
}

#[test]
fn number_of_event_indicators_is_the_table_s() {
    let text = xml(&ME_SPEC);
    assert!(
        start_tag(&text, "fmiModelDescription").contains(" numberOfEventIndicators=\"1\""),
        "{}",
        start_tag(&text, "fmiModelDescription")
    );
    let three = ModelSpec {
        event_indicators: &["x", "v", "knee_velocity"],
        ..*ME_SPEC
    };
    assert_eq!(generated(&three).number_of_event_indicators, Some(3));
}

#[test]
fn exactly_the_derivatives_carry_the_index_of_their_state() {
    let desc = from_xml(&xml(&ME_SPEC)).expect("parses");
    for v in &desc.model_variables.variables {
        let expected = match v.name.as_str() {
            "der(x)" => Some(me_index::X),
            "der(v)" => Some(me_index::V),
            _ => None,
        };
        let derivative = v.real.as_ref().and_then(|r| r.derivative);
        assert_eq!(derivative, expected, "derivative of {}", v.name);
    }
    let text = xml(&ME_SPEC);
    let der_v = &text[text.find("name=\"der(v)\"").expect("der(v)")..];
    assert!(
        start_tag(der_v, "Real").contains(" derivative=\"17\""),
        "{}",
        start_tag(der_v, "Real")
    );
}

#[test]
fn derivatives_list_the_derivatives_in_state_order_with_ascending_dependencies() {
    use index::{THIGH_ANGLE, TIME};
    use me_index::{DER_V, DER_X, V, X};
    let desc = from_xml(&xml(&ME_SPEC)).expect("parses");
    let derivatives = desc.model_structure.derivatives.expect("Derivatives");
    // der(v) is tabled as depending on x, v, thigh_angle, time.
    assert_eq!(
        derivatives.unknowns,
        [
            unknown(DER_X, Some(&[V])),
            unknown(DER_V, Some(&[TIME, THIGH_ANGLE, X, V])),
        ]
    );
    // XSD sequence: Outputs, Derivatives, InitialUnknowns.
    let text = xml(&ME_SPEC);
    let at = |tag: &str| text.find(tag).unwrap_or_else(|| panic!("{tag} missing"));
    assert!(at("<Outputs>") < at("<Derivatives>"));
    assert!(at("<Derivatives>") < at("<InitialUnknowns>"));
}

#[test]
fn outputs_may_list_states_as_dependencies() {
    use index::*;
    use me_index::{V, X};
    let desc = from_xml(&xml(&ME_SPEC)).expect("parses");
    let outputs = desc.model_structure.outputs.expect("Outputs").unknowns;
    assert_eq!(
        outputs,
        [
            unknown(KNEE_ANGLE, Some(&[THIGH_ANGLE])),
            unknown(KNEE_VELOCITY, Some(&[V])),
            unknown(KNEE_TORQUE, Some(&[TIME, THIGH_ANGLE, DAMPER_MODE])),
            unknown(AT_STOP, Some(&[BRAKE])),
            unknown(ACTIVE_MODE, Some(&[DAMPER_MODE, BRAKE])),
            unknown(X, Some(&[X])),
        ]
    );
}

#[test]
fn initial_unknowns_add_the_states_and_derivatives_that_are_not_exact() {
    use index::*;
    use me_index::{DER_V, DER_X, V};
    let initial = |spec: &ModelSpec| -> Vec<u32> {
        let desc = from_xml(&xml(spec)).expect("parses");
        let list = desc
            .model_structure
            .initial_unknowns
            .expect("InitialUnknowns");
        assert!(list.unknowns.iter().all(|u| u.dependencies.is_none()));
        list.unknowns.iter().map(|u| u.index).collect()
    };
    // SPEC's five, then der(x) and der(v) (calculated) and v (approx); not x (an
    // output with initial exact) nor internal_state (a calculated local, not a state).
    let cs = [
        DAMPING_TOTAL,
        KNEE_VELOCITY,
        KNEE_TORQUE,
        AT_STOP,
        ACTIVE_MODE,
    ];
    let mut expected = cs.to_vec();
    expected.extend([DER_X, V, DER_V]);
    assert_eq!(initial(&ME_SPEC), expected);
    // With v initial exact, v drops out.
    let exact = me_with_variable("v", |v| v.initial = Some(fmi_description::Initial::Exact));
    let mut expected = cs.to_vec();
    expected.extend([DER_X, DER_V]);
    assert_eq!(initial(&exact), expected);
}

#[test]
fn a_co_simulation_table_writes_no_model_exchange() {
    let text = xml(&SPEC);
    assert!(!text.contains("<ModelExchange"), "{text}");
    assert!(!text.contains("<Derivatives"), "{text}");
    assert!(!text.contains(" derivative="), "{text}");
    assert!(
        start_tag(&text, "fmiModelDescription").contains(" numberOfEventIndicators=\"0\""),
        "{}",
        start_tag(&text, "fmiModelDescription")
    );
}
