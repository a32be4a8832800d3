//! The thigh motions' unit tests: the chain rule of scaling, exact rates,
//! the first non-finite input, knots and look-ahead, extrapolation.

use super::*;

struct Quadratic;
impl ThighMotion for Quadratic {
    fn at(&self, t: f64) -> ThighInputs {
        ThighInputs {
            angle: t * t,
            angular_velocity: 2.0 * t,
            angular_acceleration: 2.0,
            hip_acceleration_x: t,
            hip_acceleration_y: 1.0,
        }
    }
}

#[test]
fn scaling_is_consistent_with_the_chain_rule() {
    let s = Scaled::new(Quadratic, 0.8, 1.5).unwrap();
    let u = s.at(0.2);
    // theta = 0.8 (1.5 t)^2 = 1.8 t^2 -> 3.6 t, 3.6.
    assert!((u.angle - 1.8 * 0.04).abs() < 1e-15);
    assert!((u.angular_velocity - 3.6 * 0.2).abs() < 1e-15);
    assert!((u.angular_acceleration - 3.6).abs() < 1e-15);
    assert!((u.hip_acceleration_x - 2.25 * 0.3).abs() < 1e-15);
    assert!(Scaled::new(Quadratic, 0.0, 1.0).is_err());
    assert!(Scaled::new(Quadratic, 1.0, f64::NAN).is_err());
}

/// The first input that is not finite is named by its FMU variable;
/// finite inputs have none.
#[test]
fn the_first_non_finite_input_is_named() {
    let names = [
        "thigh_angle",
        "thigh_angular_velocity",
        "thigh_angular_acceleration",
        "hip_acceleration_x",
        "hip_acceleration_y",
    ];
    let u = Quadratic.at(0.3);
    assert_eq!(u.first_non_finite(), None);
    for (k, name) in names.iter().enumerate() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            // This field and every later one spoilt: this one is named.
            let mut v = fields(u);
            v[k..].fill(bad);
            let [angle, angular_velocity, angular_acceleration, hip_acceleration_x, hip_acceleration_y] =
                v;
            let spoilt = ThighInputs {
                angle,
                angular_velocity,
                angular_acceleration,
                hip_acceleration_x,
                hip_acceleration_y,
            };
            let (named, value) = spoilt.first_non_finite().expect("a non-finite input");
            assert_eq!(named, *name);
            assert!(value.is_nan() == bad.is_nan() && (bad.is_nan() || value == bad));
        }
    }
}

/// What a motion says about itself, as an integrator reads it through
/// a reference: a smooth one has no knots and may be looked ahead on;
/// Winter's splines have their interior knots; inputs extrapolated
/// about one communication point hold for that step only.
#[test]
fn knots_and_look_ahead_as_an_integrator_reads_them() {
    fn read<M: ThighMotion>(m: M, t: f64) -> (Option<f64>, bool) {
        (m.next_knot(t), m.looks_ahead())
    }
    assert_eq!(read(&Quadratic, 0.1), (None, true));
    let gait = crate::GaitTable::winter();
    let winter = gait.thigh().unwrap();
    let after = |t: f64| gait.time.iter().copied().find(|&k| k > t);
    assert_eq!(read(&winter, 0.1), (after(0.1), true));
    assert_eq!(read(&winter, 0.0), (Some(gait.time[1]), true));
    let last_interior = gait.time[gait.time.len() - 2];
    assert_eq!(read(&winter, last_interior).0, None);
    assert_eq!(winter.domain(), (0.0, gait.end_time()));
    // (Through a reference: the forwarding is what is read.)
    let extrapolated = ExtrapolatedInputs::default();
    assert_eq!(
        read::<&ExtrapolatedInputs>(&extrapolated, 0.1),
        (None, false)
    );
    // Eq. (7)'s angle is smooth: the knots are the hip data's.
    let fit = crate::HarmonicFit {
        p1: 0.1,
        p2: 0.3,
        p3: -0.2,
        w: 6.0,
        rms_residual: 0.0,
    };
    let measured = HarmonicThigh { fit, hip: &winter };
    assert_eq!(read(&measured, 0.1), (after(0.1), true));
    let held = HarmonicThigh {
        fit,
        hip: ExtrapolatedInputs::default(),
    };
    assert_eq!(read(&held, 0.1), (None, false));
    // Replayed 1.25 times faster: the knots come 1.25 times sooner.
    let faster = Scaled::new(&winter, 0.9, 1.25).unwrap();
    let (knot, ahead) = read(&faster, 0.1);
    assert_eq!(knot, after(0.125).map(|k| k / 1.25));
    assert!(ahead);
    let held = Scaled::new(ExtrapolatedInputs::default(), 0.9, 1.25).unwrap();
    assert_eq!(read(&held, 0.1), (None, false));
}

/// Inputs extrapolated from one instant are each field's Taylor
/// polynomial `v + r dt + r2 dt^2 / 2` about it.
#[test]
fn extrapolated_inputs_are_second_order_polynomials() {
    let at_t0 = Quadratic.at(0.3);
    let inputs = |scale: f64| {
        let v = fields(at_t0).map(|x| scale * (x + 1.0));
        let [angle, angular_velocity, angular_acceleration, hip_acceleration_x, hip_acceleration_y] =
            v;
        ThighInputs {
            angle,
            angular_velocity,
            angular_acceleration,
            hip_acceleration_x,
            hip_acceleration_y,
        }
    };
    let m = ExtrapolatedInputs {
        at_t0,
        rate: inputs(3.0),
        rate2: inputs(-7.0),
        t0: 0.3,
    };
    for dt in [0.0, 1e-3, -2e-3, 0.05] {
        let got = fields(m.at(0.3 + dt));
        for (k, got) in got.iter().enumerate() {
            let (v, r, r2) = (fields(m.at_t0)[k], fields(m.rate)[k], fields(m.rate2)[k]);
            let want = v + r * dt + r2 * dt * dt / 2.0;
            assert!(
                (got - want).abs() < 1e-14,
                "dt {dt}, field {k}: {got} vs {want}"
            );
        }
    }
}

/// The fields of `u` as an array, for comparisons.
fn fields(u: ThighInputs) -> [f64; 5] {
    [
        u.angle,
        u.angular_velocity,
        u.angular_acceleration,
        u.hip_acceleration_x,
        u.hip_acceleration_y,
    ]
}

/// Central differences of `at` (first) and of `rates` (second) against
/// the exact rates, between the knots of Winter's samples.
fn check_rates(m: &impl ThighRates, label: &str) {
    let h = 1e-6;
    for t in [0.0213, 0.1071, 0.2005, 0.3333] {
        let [r1, r2] = m.rates(t);
        let d1 = fields(m.at(t + h))
            .iter()
            .zip(fields(m.at(t - h)))
            .map(|(p, q)| (p - q) / (2.0 * h))
            .collect::<Vec<_>>();
        let [p1, _] = m.rates(t + h);
        let [q1, _] = m.rates(t - h);
        let d2 = fields(p1)
            .iter()
            .zip(fields(q1))
            .map(|(p, q)| (p - q) / (2.0 * h))
            .collect::<Vec<_>>();
        for k in 0..5 {
            let (e1, e2) = (fields(r1)[k], fields(r2)[k]);
            assert!(
                (d1[k] - e1).abs() <= 1e-5 * e1.abs().max(1.0),
                "{label} t = {t}, field {k}: d/dt {} vs {e1}",
                d1[k]
            );
            assert!(
                (d2[k] - e2).abs() <= 1e-5 * e2.abs().max(1.0),
                "{label} t = {t}, field {k}: d2/dt2 {} vs {e2}",
                d2[k]
            );
        }
    }
}

#[test]
fn rates_are_the_derivatives_of_the_motion() {
    let gait = crate::GaitTable::winter();
    let winter = gait.thigh().unwrap();
    let harmonic = crate::winter_harmonic(&gait).unwrap();
    check_rates(&winter, "Winter");
    check_rates(&harmonic, "Eq. (7)");
    check_rates(&Scaled::new(&winter, 1.2, 1.1).unwrap(), "Winter scaled");
    check_rates(&Scaled::new(&harmonic, 0.8, 0.9).unwrap(), "Eq. (7) scaled");
}
