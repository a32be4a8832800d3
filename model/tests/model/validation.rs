//! Every field of a swing's configuration out of its physical range is
//! refused by `SwingConfig::validate` (and so by `Swing::new` and
//! `Swing::reconfigure`) with an error naming it and its value; the edge of
//! each range is accepted.

use swingknee_model::{Damper, HydraulicDamper, MrDamper, ShankState, Swing, SwingConfig};

type Spoil = fn(&mut SwingConfig, f64);

/// (name, spoil, a bad value, the edge value that is still valid)
const FIELDS: &[(&str, Spoil, f64, Option<f64>)] = &[
    ("l1", |c, v| c.leg.l1 = v, 0.0, None),
    ("m2", |c, v| c.leg.m2 = v, -1.0, None),
    ("a2", |c, v| c.leg.a2 = v, 0.0, None),
    ("I2", |c, v| c.leg.i2 = v, f64::NAN, None),
    ("s", |c, v| c.leg.s = v, -0.01, None),
    ("b", |c, v| c.leg.b = v, f64::INFINITY, None),
    ("g", |c, v| c.leg.g = v, -9.81, Some(0.0)),
    (
        "stop_stiffness",
        |c, v| c.stop.stiffness = v,
        -1.0,
        Some(0.0),
    ),
    (
        "stop_damping",
        |c, v| c.stop.damping = v,
        f64::NAN,
        Some(0.0),
    ),
    ("stop_lever_arm", |c, v| c.stop.lever_arm = v, 0.0, None),
    (
        "friction_velocity",
        |c, v| c.friction_velocity = v,
        0.0,
        None,
    ),
    (
        "friction_velocity",
        |c, v| c.friction_velocity = v,
        -1e-3,
        None,
    ),
    ("max_substep", |c, v| c.max_substep = v, 0.0, None),
    ("c_o", |c, v| mr(c).c_o = v, -1.0, Some(0.0)),
    ("f_c", |c, v| mr(c).f_c = v, -1.0, Some(0.0)),
    ("f_o", |c, v| mr(c).f_o = v, f64::NAN, Some(-1e3)),
    ("K", |c, v| hydraulic(c).k = v, -1.0, Some(0.0)),
    ("l_o", |c, v| hydraulic(c).l_o = v, -1.0, Some(0.0)),
    ("C", |c, v| hydraulic(c).c = v, f64::NAN, Some(0.0)),
];

fn mr(c: &mut SwingConfig) -> &mut MrDamper {
    if !matches!(c.damper, Damper::Mr(_)) {
        c.damper = Damper::Mr(MrDamper::TABLE_2);
    }
    match &mut c.damper {
        Damper::Mr(m) => m,
        _ => unreachable!(),
    }
}

fn hydraulic(c: &mut SwingConfig) -> &mut HydraulicDamper {
    if !matches!(c.damper, Damper::Hydraulic(_)) {
        c.damper = Damper::Hydraulic(HydraulicDamper::TABLE_2);
    }
    match &mut c.damper {
        Damper::Hydraulic(h) => h,
        _ => unreachable!(),
    }
}

#[test]
fn every_field_out_of_range_is_named() {
    let start = ShankState {
        t: 0.0,
        shank_angle: -0.8,
        shank_angular_velocity: 0.0,
        damper: Default::default(),
    };
    for &(name, spoil, bad, edge) in FIELDS {
        let mut config = SwingConfig::default();
        spoil(&mut config, bad);
        let message = config.validate().unwrap_err().to_string();
        assert!(
            message.starts_with(&format!("{name} = {bad} is invalid")),
            "{name} = {bad}: {message}"
        );
        assert!(Swing::new(config, start).is_err(), "{name}");
        let mut swing = Swing::new(SwingConfig::default(), start).unwrap();
        assert!(swing.reconfigure(config).is_err(), "{name}");
        assert_eq!(swing.config(), &SwingConfig::default(), "{name}: changed");
        if let Some(edge) = edge {
            spoil(&mut config, edge);
            assert_eq!(config.validate(), Ok(()), "{name} = {edge}");
        }
    }
}
