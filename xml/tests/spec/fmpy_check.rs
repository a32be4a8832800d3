//! Cross-check with an independent reader: fmpy validates the generated XML against the
//! FMI 2.0 XSD and its own variable-name and model-structure rules. It needs Python with
//! fmpy: the workspace's `.venv` (made by `scripts/test` before `cargo test`, from the
//! pinned requirements.txt), or the interpreter named by `FMPY_PYTHON`.

use std::process::Command;

use fmi_description::{model_description, to_xml};

use crate::support::SPEC;

/// `FMPY_PYTHON`, else the workspace's `.venv/bin/python`.
fn python() -> std::path::PathBuf {
    if let Some(p) = std::env::var_os("FMPY_PYTHON") {
        return p.into();
    }
    let venv = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../.venv/bin/python");
    assert!(
        venv.exists(),
        "{} is missing: run `bash scripts/test` (which makes it) or set FMPY_PYTHON to a Python with fmpy",
        venv.display()
    );
    venv
}

#[test]
fn fmpy_accepts_the_generated_xml() {
    let xml = to_xml(&model_description(&SPEC).expect("valid")).expect("serialises");
    let path = std::env::temp_dir().join("fmi-description-fmpy-check-modelDescription.xml");
    std::fs::write(&path, xml).expect("writes the XML");
    let script = "import sys\n\
        from fmpy.model_description import read_model_description\n\
        md = read_model_description(sys.argv[1], validate=True, \
        validate_variable_names=True, validate_model_structure=True)\n\
        print('fmpy', md.fmiVersion, md.guid, len(md.modelVariables), 'variables')\n";
    let out = Command::new(python())
        .arg("-c")
        .arg(script)
        .arg(&path)
        .output()
        .expect("runs python");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stdout}{stderr}");
    assert!(out.status.success(), "fmpy rejected the XML:\n{stderr}");
    let variables = SPEC.variables.len();
    assert!(
        stdout
            .trim_end()
            .ends_with(&format!("{variables} variables")),
        "fmpy read another number of variables than {variables}: {stdout}"
    );
}
