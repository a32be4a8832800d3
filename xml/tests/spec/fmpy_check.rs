//! Cross-check with an independent reader: fmpy validates the generated XML against the
//! FMI 2.0 XSD and its own variable-name and model-structure rules. It needs Python with
//! fmpy: the workspace's `.venv` (made by `scripts/test` before `cargo test`, from the
//! pinned requirements.txt), or the interpreter named by `FMPY_PYTHON`.

use std::process::Command;

use fmi_description::{model_description, to_xml};

use crate::support::{ME_SPEC, SPEC};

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

/// The start of every check: fmpy reads the file `sys.argv[1]` as `md` with all its
/// validations on (the XSD, variable names, model structure).
const READ: &str = "import sys\n\
    from fmpy.model_description import read_model_description\n\
    md = read_model_description(sys.argv[1], validate=True, \
    validate_variable_names=True, validate_model_structure=True)\n";

/// Writes `xml` to a temporary file named after `name` (one per test: they run in
/// parallel), runs [`READ`] and then `script` on it, and returns what it printed. Panics
/// with fmpy's own message if fmpy refuses the file.
fn fmpy(name: &str, xml: &str, script: &str) -> String {
    let path = std::env::temp_dir().join(format!("fmi-description-fmpy-{name}.xml"));
    std::fs::write(&path, xml).expect("writes the XML");
    let out = Command::new(python())
        .arg("-c")
        .arg(format!("{READ}{script}"))
        .arg(&path)
        .output()
        .expect("runs python");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stdout}{stderr}");
    assert!(out.status.success(), "fmpy rejected the XML:\n{stderr}");
    stdout
}

#[test]
fn fmpy_accepts_the_generated_xml() {
    let xml = to_xml(&model_description(&SPEC).expect("valid")).expect("serialises");
    let stdout = fmpy(
        "check-modelDescription",
        &xml,
        "print('fmpy', md.fmiVersion, md.guid, len(md.modelVariables), 'variables')\n",
    );
    let variables = SPEC.variables.len();
    assert!(
        stdout
            .trim_end()
            .ends_with(&format!("{variables} variables")),
        "fmpy read another number of variables than {variables}: {stdout}"
    );
}

/// fmpy accepts the Model Exchange description and reads from it what the table says:
/// the interface, one event indicator, the two states with their derivatives and
/// dependencies, and the initial unknowns. fmpy's own check of `InitialUnknowns` is
/// skipped silently if it trips over anything, hence the explicit list here.
#[test]
fn fmpy_reads_the_model_exchange_interface() {
    let xml = to_xml(&model_description(&ME_SPEC).expect("valid")).expect("serialises");
    // fmpy 0.3 reads FMI 2.0's completedIntegratorStepNotNeeded="true" as
    // needsCompletedIntegratorStep = False (its `completedIntegratorStepNotNeeded`
    // field is only filled for other versions).
    let script = "me = md.modelExchange\n\
        print('me', me.modelIdentifier, me.needsCompletedIntegratorStep, \
        me.needsExecutionTool, me.canBeInstantiatedOnlyOncePerProcess, \
        me.canNotUseMemoryManagementFunctions, me.canGetAndSetFMUstate, \
        me.canSerializeFMUstate, me.providesDirectionalDerivative)\n\
        print('co-simulation', md.coSimulation is not None)\n\
        print('events', md.numberOfEventIndicators)\n\
        print('states', len(md.derivatives), md.numberOfContinuousStates)\n\
        for d in md.derivatives:\n    \
            print('state', d.variable.derivative.name, 'der', d.variable.name, 'deps', \
            ','.join(k.name for k in d.dependencies))\n\
        print('initial', ','.join(u.variable.name for u in md.initialUnknowns))\n";
    let stdout = fmpy("me-modelDescription", &xml, script);
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(
        lines,
        [
            "me SwingKneeTest False False False True True False False",
            "co-simulation True",
            "events 1",
            "states 2 2",
            "state x der der(x) deps v",
            "state v der der(v) deps time,thigh_angle,x,v",
            "initial damping_total,knee_velocity,knee_torque,at_stop,active_mode,der(x),v,der(v)",
        ]
    );
}
