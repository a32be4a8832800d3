//! Cross-check with an independent reader: fmpy validates the generated XML against the
//! FMI 2.0 XSD and its own model-structure rules. Ignored by default because it needs
//! Python with fmpy; run it with
//! `FMPY_PYTHON=/path/to/python cargo test -p swingknee-xml -- --ignored fmpy`.

use std::process::Command;

use swingknee_xml::{model_description, to_xml};

use crate::support::SPEC;

#[test]
#[ignore = "needs Python with fmpy (set FMPY_PYTHON)"]
fn fmpy_accepts_the_generated_xml() {
    let xml = to_xml(&model_description(&SPEC).expect("valid")).expect("serialises");
    let path = std::env::temp_dir().join("swingknee-xml-fmpy-check-modelDescription.xml");
    std::fs::write(&path, xml).expect("writes the XML");
    let python = std::env::var("FMPY_PYTHON").unwrap_or_else(|_| "python3".to_owned());
    let script = "import sys\n\
        from fmpy.model_description import read_model_description\n\
        md = read_model_description(sys.argv[1], validate=True, \
        validate_variable_names=True, validate_model_structure=True)\n\
        print('fmpy', md.fmiVersion, md.guid, len(md.modelVariables), 'variables')\n";
    let out = Command::new(python)
        .arg("-c")
        .arg(script)
        .arg(&path)
        .output()
        .expect("runs python");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stdout}{stderr}");
    assert!(out.status.success(), "fmpy rejected the XML:\n{stderr}");
}
