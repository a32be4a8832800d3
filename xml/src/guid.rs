//! The GUID: a SHA-256 fingerprint of the interface the table defines.
//!
//! FMI 2.0 calls `guid` a "Fingerprint of xml-file content to verify that xml-file and
//! C-functions are compatible to each other"; the environment passes it to
//! `fmi2Instantiate`, and the FMU compares it with [`guid`] of its own static table.
//!
//! # What is hashed
//! Everything an importer relies on when it calls the binary: the model identifier, the
//! capability flags, the log category names, every unit and display unit, every
//! enumeration type with its item names and values, every variable in order (name,
//! value reference, causality, variability, the `initial` in force, type, unit, display
//! unit, start, min, max, enumeration type) and the output dependencies; with Model
//! Exchange, its capability flags, the number of event indicators and the continuous
//! states (each state, its derivative and the derivative's dependencies). A table
//! without Model Exchange, states or event indicators encodes none of these, so its GUID
//! is the one it had before they existed.
//!
//! Not hashed, because changing them does not change how the binary must be called:
//! descriptions (of the model, variables, items and log categories), `modelName`,
//! author, version, generation tool and the default experiment. So fixing a typo in a
//! description keeps the GUID, while renaming a variable or moving a value reference
//! changes it.
//!
//! # Canonical encoding
//! The hash input is a byte string defined here and nowhere else, so that it is the same
//! on every platform and Rust version (unlike `Debug` output or `DefaultHasher`):
//! - it starts with [`ENCODING_TAG`];
//! - a string is its UTF-8 length as u32 little-endian, then its bytes;
//! - u32 and i32 are 4 bytes little-endian; an f64 is its IEEE-754 bits as 8 bytes
//!   little-endian; a bool is one byte 0 or 1;
//! - an `Option` is a byte 0 (`None`) or 1 followed by the value;
//! - a list is its length as u32 little-endian, then its elements;
//! - an FMI enumeration (causality, ...) is its attribute spelling as a string, so
//!   reordering Rust enum variants cannot change the GUID;
//! - each group starts with a string tag naming it ("unit", "variable", ...).
//!
//! Output dependencies are hashed in a canonical order (entries sorted by output name,
//! dependency names sorted), because their order in the table carries no meaning.
//!
//! The GUID is the first 16 bytes of the digest as lowercase hex in the
//! `{8-4-4-4-12}` form.

use sha2::{Digest, Sha256};

use crate::table::{ModelSpec, VariableKind, VariableSpec};

/// The first bytes of the hash input; bump the version when the encoding changes.
/// (It keeps the crate's first name, `swingknee-xml`: the tag is part of every
/// GUID, and renaming the crate does not change an interface.)
pub const ENCODING_TAG: &str = "swingknee-xml/guid/v1";

/// The GUID of the interface `spec` defines, e.g.
/// `{0123abcd-4567-89ef-0123-456789abcdef}`. Stable across runs and platforms; does not
/// validate `spec`.
pub fn guid(spec: &ModelSpec) -> String {
    fingerprint(ENCODING_TAG, spec, |_| {})
}

/// The first bytes of the hash input of an FMI 3.0 instantiation token.
pub const FMI3_ENCODING_TAG: &str = "swingknee-xml/instantiation-token/v1";

/// The FMI 3.0 `instantiationToken` of the interface `spec` defines: the same
/// canonical encoding as [`guid`] (the FMI 3.0 interface is derived from the table by
/// fixed rules, [`crate::fmi3`]) under its own tag, so that a GUID is never a token.
///
/// FMI 3.0 names the event indicators' variables where FMI 2.0 counts them, so the
/// token hashes their names too.
pub fn instantiation_token(spec: &ModelSpec) -> String {
    fingerprint(FMI3_ENCODING_TAG, spec, |enc| {
        enc.len(spec.event_indicators.len());
        spec.event_indicators.iter().for_each(|name| enc.str(name));
    })
}

/// The digest of `tag`, the encoding of `spec` and what `more` adds, in the
/// `{8-4-4-4-12}` form.
fn fingerprint(tag: &str, spec: &ModelSpec, more: impl FnOnce(&mut Encoder)) -> String {
    let mut enc = Encoder(Sha256::new());
    enc.str(tag);
    encode_spec(&mut enc, spec);
    more(&mut enc);
    let digest = enc.0.finalize();
    let hex: String = digest[..16].iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// Feeds the canonical encoding into the hash.
struct Encoder(Sha256);

impl Encoder {
    fn bytes(&mut self, b: &[u8]) {
        self.0.update(b);
    }
    fn len(&mut self, n: usize) {
        // Tables are far below 4 Gi entries; saturate rather than wrap if one were not.
        self.u32(u32::try_from(n).unwrap_or(u32::MAX));
    }
    fn str(&mut self, s: &str) {
        self.len(s.len());
        self.bytes(s.as_bytes());
    }
    fn u32(&mut self, v: u32) {
        self.bytes(&v.to_le_bytes());
    }
    fn i32(&mut self, v: i32) {
        self.bytes(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.bytes(&v.to_bits().to_le_bytes());
    }
    fn bool(&mut self, v: bool) {
        self.bytes(&[u8::from(v)]);
    }
    fn opt<T>(&mut self, v: Option<T>, mut some: impl FnMut(&mut Self, T)) {
        match v {
            None => self.bytes(&[0]),
            Some(x) => {
                self.bytes(&[1]);
                some(self, x);
            }
        }
    }
}

fn encode_spec(enc: &mut Encoder, spec: &ModelSpec) {
    enc.str("modelIdentifier");
    enc.str(spec.model_identifier);

    let caps = &spec.capabilities;
    enc.str("capabilities");
    enc.bool(caps.needs_execution_tool);
    enc.bool(caps.can_handle_variable_communication_step_size);
    enc.bool(caps.can_interpolate_inputs);
    enc.u32(caps.max_output_derivative_order);
    enc.bool(caps.can_run_asynchronuously);
    enc.bool(caps.can_be_instantiated_only_once_per_process);
    enc.bool(caps.can_not_use_memory_management_functions);
    enc.bool(caps.can_get_and_set_fmu_state);
    enc.bool(caps.can_serialize_fmu_state);
    enc.bool(caps.provides_directional_derivative);

    // Model Exchange, its states and event indicators (a version 1 table, with none
    // of them, encodes as before: the tag and the fields are only written when used).
    if spec.model_exchange.is_some() || !spec.states.is_empty() || !spec.event_indicators.is_empty()
    {
        enc.str("modelExchange");
        enc.opt(spec.model_exchange, |enc, me| {
            enc.bool(me.needs_execution_tool);
            enc.bool(me.completed_integrator_step_not_needed);
            enc.bool(me.can_be_instantiated_only_once_per_process);
            enc.bool(me.can_not_use_memory_management_functions);
            enc.bool(me.can_get_and_set_fmu_state);
            enc.bool(me.can_serialize_fmu_state);
            enc.bool(me.provides_directional_derivative);
        });
        enc.len(spec.event_indicators.len());
        enc.len(spec.states.len());
        for s in spec.states {
            enc.str(s.state);
            enc.str(s.derivative);
            let mut deps = s.dependencies.to_vec();
            deps.sort_unstable();
            enc.len(deps.len());
            for dep in deps {
                enc.str(dep);
            }
        }
    }

    enc.str("logCategories");
    enc.len(spec.log_categories.len());
    for (name, _description) in spec.log_categories {
        enc.str(name);
    }

    enc.str("units");
    enc.len(spec.units.len());
    for unit in spec.units {
        enc.str("unit");
        enc.str(unit.name);
        let b = &unit.base;
        for exponent in [b.kg, b.m, b.s, b.a, b.k, b.mol, b.cd, b.rad] {
            enc.i32(exponent);
        }
        enc.f64(b.factor);
        enc.f64(b.offset);
        enc.len(unit.display_units.len());
        for du in unit.display_units {
            enc.str(du.name);
            enc.f64(du.factor);
            enc.f64(du.offset);
        }
    }

    enc.str("enumerationTypes");
    enc.len(spec.enumeration_types.len());
    for ty in spec.enumeration_types {
        enc.str("enumeration");
        enc.str(ty.name);
        enc.len(ty.items.len());
        for item in ty.items {
            enc.str(item.name);
            enc.i32(item.value);
        }
    }

    enc.str("variables");
    enc.len(spec.variables.len());
    for v in spec.variables {
        encode_variable(enc, v);
    }

    enc.str("outputDependencies");
    let mut entries: Vec<(&str, Vec<&str>)> = spec
        .output_dependencies
        .iter()
        .map(|(output, deps)| {
            let mut deps = deps.to_vec();
            deps.sort_unstable();
            (*output, deps)
        })
        .collect();
    entries.sort_unstable();
    enc.len(entries.len());
    for (output, deps) in entries {
        enc.str(output);
        enc.len(deps.len());
        for dep in deps {
            enc.str(dep);
        }
    }
}

fn encode_variable(enc: &mut Encoder, v: &VariableSpec) {
    enc.str("variable");
    enc.str(v.name);
    enc.u32(v.value_reference);
    enc.str(v.causality.as_str());
    enc.str(v.variability.as_str());
    enc.opt(v.effective_initial(), |e, i| e.str(i.as_str()));
    enc.str(v.kind.element_name());
    match v.kind {
        VariableKind::Real {
            unit,
            display_unit,
            start,
            min,
            max,
        } => {
            enc.opt(unit, Encoder::str);
            enc.opt(display_unit, Encoder::str);
            enc.opt(start, Encoder::f64);
            enc.opt(min, Encoder::f64);
            enc.opt(max, Encoder::f64);
        }
        VariableKind::Integer { start, min, max } => {
            enc.opt(start, Encoder::i32);
            enc.opt(min, Encoder::i32);
            enc.opt(max, Encoder::i32);
        }
        VariableKind::Boolean { start } => enc.opt(start, Encoder::bool),
        VariableKind::String { start } => enc.opt(start, Encoder::str),
        VariableKind::Enumeration { type_name, start } => {
            enc.str(type_name);
            enc.opt(start, Encoder::i32);
        }
    }
}
