//! Units for a table: SI, angles in rad with deg display units. Each model
//! lists those it uses in its modelDescription.xml.

use crate::{str_eq, BaseUnitExponents, DisplayUnitSpec, UnitSpec};

const fn rad_base(rad: i32, s: i32) -> BaseUnitExponents {
    BaseUnitExponents {
        s,
        rad,
        ..BaseUnitExponents::ONE
    }
}

const fn si(kg: i32, m: i32, s: i32) -> BaseUnitExponents {
    BaseUnitExponents {
        kg,
        m,
        s,
        ..BaseUnitExponents::ONE
    }
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

const fn unit(name: &'static str, base: BaseUnitExponents) -> UnitSpec {
    UnitSpec {
        name,
        base,
        display_units: &[],
    }
}

/// An angle unit `name` = rad s^`s`, displayed in `display` (degrees).
macro_rules! angle {
    ($name:literal, $s:literal, $display:literal) => {
        UnitSpec {
            name: $name,
            base: rad_base(1, $s),
            display_units: &[DisplayUnitSpec {
                name: $display,
                factor: DEG,
                offset: 0.0,
            }],
        }
    };
}

/// rad, displayed in deg.
pub const RAD: UnitSpec = angle!("rad", 0, "deg");
/// rad/s, displayed in deg/s.
pub const RAD_PER_S: UnitSpec = angle!("rad/s", -1, "deg/s");
/// rad/s2, displayed in deg/s2.
pub const RAD_PER_S2: UnitSpec = angle!("rad/s2", -2, "deg/s2");
/// m.
pub const M: UnitSpec = unit("m", si(0, 1, 0));
/// m/s.
pub const M_PER_S: UnitSpec = unit("m/s", si(0, 1, -1));
/// m/s2.
pub const M_PER_S2: UnitSpec = unit("m/s2", si(0, 1, -2));
/// s.
pub const S: UnitSpec = unit("s", si(0, 0, 1));
/// kg.
pub const KG: UnitSpec = unit("kg", si(1, 0, 0));
/// kg.m2.
pub const KG_M2: UnitSpec = unit("kg.m2", si(1, 2, 0));
/// N.
pub const N: UnitSpec = unit("N", si(1, 1, -2));
/// N.m.
pub const N_M: UnitSpec = unit("N.m", si(1, 2, -2));
/// N/m.
pub const N_PER_M: UnitSpec = unit("N/m", si(1, 0, -2));
/// N.s/m.
pub const N_S_PER_M: UnitSpec = unit("N.s/m", si(1, 0, -1));

/// 1/rad (a gain per radian).
pub const PER_RAD: UnitSpec = unit_of_angle("1/rad");

const fn unit_of_angle(name: &'static str) -> UnitSpec {
    UnitSpec {
        name,
        base: rad_base(-1, 0),
        display_units: &[],
    }
}

/// The display unit of an angle unit, if `unit` is one.
pub const fn display_unit(unit: &str) -> Option<&'static str> {
    let units = [RAD, RAD_PER_S, RAD_PER_S2];
    let mut i = 0;
    while i < units.len() {
        if str_eq(units[i].name, unit) {
            return Some(units[i].display_units[0].name);
        }
        i += 1;
    }
    None
}
