//! The lookups and helpers the FMU uses on its table.

use fmi_description::{BaseType, Causality, Initial, Variability, VariableKind};

use crate::support::{index, SPEC};

#[test]
fn variable_is_looked_up_by_base_type_and_value_reference() {
    // Value reference 0 is used once per base type.
    let name = |base, vr| SPEC.variable(base, vr).map(|v| v.name);
    assert_eq!(name(BaseType::Real, 0), Some("time"));
    assert_eq!(
        name(BaseType::Integer, 0),
        Some("damper_mode"),
        "enumerations are Integer"
    );
    assert_eq!(name(BaseType::Boolean, 0), Some("brake"));
    assert_eq!(name(BaseType::Integer, 1), Some("max_steps"));
    assert_eq!(name(BaseType::Real, 42), None);
}

#[test]
fn by_name_and_index_of() {
    let v = SPEC.by_name("knee_torque").expect("exists");
    assert_eq!(v.value_reference, 7);
    assert!(SPEC.by_name("nope").is_none());
    assert_eq!(SPEC.index_of("time"), Some(index::TIME));
    assert_eq!(SPEC.index_of("active_mode"), Some(index::ACTIVE_MODE));
    assert_eq!(SPEC.index_of("nope"), None);
    assert_eq!(
        SPEC.unit("rad").map(|u| u.display_units[0].name),
        Some("deg")
    );
    assert_eq!(
        SPEC.enumeration_type("DamperMode").map(|t| t.items.len()),
        Some(3)
    );
    assert_eq!(SPEC.dependencies_of("at_stop"), Some(&["brake"][..]));
    assert_eq!(SPEC.dependencies_of("brake"), None);
}

#[test]
fn effective_initial_applies_the_defaults_of_the_standard() {
    let initial = |name| SPEC.by_name(name).expect("exists").effective_initial();
    assert_eq!(initial("damping"), Some(Initial::Exact), "parameter (A)");
    assert_eq!(
        initial("damping_total"),
        Some(Initial::Calculated),
        "calculatedParameter (B)"
    );
    assert_eq!(
        initial("knee_torque"),
        Some(Initial::Calculated),
        "output (C)"
    );
    assert_eq!(initial("knee_velocity"), Some(Initial::Approx), "explicit");
    assert_eq!(initial("thigh_angle"), None, "input (D)");
    assert_eq!(initial("time"), None, "independent (E)");
}

#[test]
fn enum_spellings_are_the_standards() {
    assert_eq!(
        Causality::CalculatedParameter.as_str(),
        "calculatedParameter"
    );
    assert_eq!(Causality::Independent.to_string(), "independent");
    assert_eq!(Variability::Tunable.as_str(), "tunable");
    assert_eq!(Initial::Approx.as_str(), "approx");
    assert_eq!(BaseType::Boolean.as_str(), "Boolean");
}

#[test]
fn kind_helpers() {
    let kind = |name| SPEC.by_name(name).expect("exists").kind;
    assert_eq!(kind("damper_mode").base_type(), BaseType::Integer);
    assert_eq!(kind("damper_mode").element_name(), "Enumeration");
    assert_eq!(kind("brake").base_type(), BaseType::Boolean);
    assert!(kind("brake").has_start());
    assert!(!kind("at_stop").has_start());
    assert!(matches!(kind("inertia"), VariableKind::Real { min: Some(m), .. } if m == 1e-9));
}

/// The `const` helpers the FMU's compile-time lookups are built from,
/// against the same answers found by iterating the test table.
#[test]
fn the_const_lookups_agree_with_a_search() {
    use fmi_description::lookup::{count, real_rows, vr_in};
    use fmi_description::str_eq;
    for (a, b, equal) in [
        ("knee", "knee", true),
        ("knee", "knees", false),
        ("knees", "knee", false),
        ("knee", "kneE", false),
        ("", "", true),
        ("a", "", false),
    ] {
        assert_eq!(str_eq(a, b), equal, "{a:?} vs {b:?}");
    }
    let table = SPEC.variables;
    for v in table {
        assert_eq!(vr_in(table, v.name), v.value_reference, "{}", v.name);
    }
    for base in [
        BaseType::Real,
        BaseType::Integer,
        BaseType::Boolean,
        BaseType::String,
    ] {
        let by_search = table.iter().filter(|v| v.kind.base_type() == base).count();
        assert_eq!(count(table, base), by_search, "{base:?}");
    }
    let rows: [usize; 16] = real_rows(table);
    for (vr, &row) in rows.iter().enumerate() {
        let by_search = table
            .iter()
            .position(|v| v.kind.base_type() == BaseType::Real && v.value_reference as usize == vr);
        assert_eq!(by_search.unwrap_or(usize::MAX), row, "Real {vr}");
    }
    assert!(rows.iter().filter(|&&r| r != usize::MAX).count() > 3);
}

/// An unknown name fails a `const` lookup with a message that says so (the
/// build error a table's user sees), not by reading past the table.
#[test]
#[should_panic(expected = "no variable of that name in the table")]
fn an_unknown_name_fails_the_const_lookup_by_name() {
    fmi_description::lookup::vr_in(SPEC.variables, "no_such_variable");
}
