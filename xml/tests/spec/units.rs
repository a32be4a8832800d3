//! The units of `fmi_description::units` against their names: each name is parsed
//! here into SI base exponents (N = kg.m/s2), independently of the const fns that
//! build the units, and each angle unit's display unit is the same name in degrees.

use std::f64::consts::PI;

use fmi_description::units::{self, display_unit};
use fmi_description::{BaseUnitExponents, UnitSpec};

const ALL: [UnitSpec; 14] = [
    units::RAD,
    units::RAD_PER_S,
    units::RAD_PER_S2,
    units::M,
    units::M_PER_S,
    units::M_PER_S2,
    units::S,
    units::KG,
    units::KG_M2,
    units::N,
    units::N_M,
    units::N_PER_M,
    units::N_S_PER_M,
    units::PER_RAD,
];

/// Exponents of (kg, m, s, rad) spelled by a unit name such as "N.s/m" or "rad/s2":
/// factors joined by '.', one optional '/' before the denominator, each factor a
/// symbol with an optional integer power; "1" is no factor.
fn parse(name: &str) -> [i32; 4] {
    let mut exponents = [0; 4];
    let (numerator, denominator) = name.split_once('/').unwrap_or((name, ""));
    for (part, sign) in [(numerator, 1), (denominator, -1)] {
        for factor in part.split('.').filter(|f| !f.is_empty() && *f != "1") {
            let digits = factor.trim_start_matches(|c: char| c.is_ascii_alphabetic());
            let symbol = &factor[..factor.len() - digits.len()];
            let power: i32 = if digits.is_empty() {
                1
            } else {
                digits.parse().unwrap()
            };
            let per_symbol = match symbol {
                "kg" => [1, 0, 0, 0],
                "m" => [0, 1, 0, 0],
                "s" => [0, 0, 1, 0],
                "rad" => [0, 0, 0, 1],
                "N" => [1, 1, -2, 0],
                other => panic!("unit symbol {other:?} of {name:?} is not known to this test"),
            };
            for (e, p) in exponents.iter_mut().zip(per_symbol) {
                *e += sign * power * p;
            }
        }
    }
    exponents
}

#[test]
fn each_unit_has_the_si_exponents_its_name_spells() {
    for unit in ALL {
        let base = unit.base;
        assert_eq!(
            [base.kg, base.m, base.s, base.rad],
            parse(unit.name),
            "{}",
            unit.name
        );
        let rest = BaseUnitExponents {
            kg: 0,
            m: 0,
            s: 0,
            rad: 0,
            ..base
        };
        assert_eq!(
            rest,
            BaseUnitExponents::ONE,
            "{}: only kg, m, s, rad",
            unit.name
        );
    }
}

#[test]
fn angle_units_display_in_degrees_and_the_others_have_no_display_unit() {
    for unit in ALL {
        let angle = parse(unit.name)[3] == 1;
        if angle {
            let [display] = unit.display_units else {
                panic!(
                    "{} has {} display units",
                    unit.name,
                    unit.display_units.len()
                );
            };
            assert_eq!(display.name, unit.name.replacen("rad", "deg", 1));
            // FMI 2.0: display value = factor * value + offset; pi rad is 180 deg.
            assert!(
                (display.factor * PI - 180.0).abs() < 1e-12,
                "{}",
                display.factor
            );
            assert_eq!(display.offset, 0.0);
            assert_eq!(display_unit(unit.name), Some(display.name));
        } else {
            assert!(unit.display_units.is_empty(), "{}", unit.name);
            assert_eq!(display_unit(unit.name), None, "{}", unit.name);
        }
    }
    for unknown in ["", "deg", "rad/s3", "rads"] {
        assert_eq!(display_unit(unknown), None, "{unknown:?}");
    }
}
