//! String variables (a file name parameter, say): written as `<String start=...>`,
//! read back, part of the GUID with their start value, and accepted by fmpy.

use fmi_description::rows::text_parameter;
use fmi_description::{from_xml, guid, model_description, to_xml, BaseType};

use crate::support::{with_extra_variable, SPEC};

#[test]
fn a_text_parameter_is_written_read_back_and_hashed() {
    let spec = with_extra_variable(text_parameter("gait_file", 0, "", "a file"));
    spec.validate().expect("valid");
    let description = model_description(&spec).unwrap();
    let text = to_xml(&description).unwrap();
    assert!(
        text.contains(r#"<ScalarVariable name="gait_file" valueReference="0" description="a file" causality="parameter" variability="fixed" initial="exact">"#),
        "{text}"
    );
    assert!(text.contains(r#"<String start=""/>"#), "{text}");
    assert_eq!(from_xml(&text).unwrap(), description);
    assert_eq!(
        spec.variable(BaseType::String, 0).map(|v| v.name),
        Some("gait_file")
    );
    let other = with_extra_variable(text_parameter("gait_file", 0, "swing.csv", "a file"));
    assert_ne!(guid(&other), guid(&spec), "the start value is interface");
    assert_ne!(guid(&spec), guid(&SPEC));
}
