//! The Spencer damper's unit tests: its Bingham asymptote, its force and
//! rates against the laws written out, its validation.

use super::*;

#[test]
fn the_asymptote_of_a_matched_damper_is_the_bingham_damper_it_matches() {
    let bingham = crate::MrDamper {
        c_o: 923.4,
        f_c: 42.97,
        f_o: -97.04,
    };
    let d = SpencerDamper::matching(&SpencerDamper::SPENCER_1997, &bingham, 0.21);
    let a = d.asymptote(0.21);
    assert!((a.c_o - 923.4).abs() < 1e-9 && (a.f_c - 42.97).abs() < 1e-9);
    assert!((a.f_o + 97.04).abs() < 1e-9, "{a:?}");
    assert_eq!((d.gamma, d.beta, d.a, d.n), (3.63e6, 3.63e6, 301.0, 2.0));
    assert!((d.c1 / d.c0 - 283.0 / 21.0).abs() < 1e-12);
    let x_full = crate::geometry::damper_length(&crate::LegParams::PAPER, 0.0);
    let knee = SpencerDamper::matching(
        &SpencerDamper::SPENCER_1997,
        &crate::MrDamper::TABLE_2,
        x_full,
    );
    for (a, b) in [
        (knee.c0, SpencerDamper::KNEE.c0),
        (knee.k0, SpencerDamper::KNEE.k0),
        (knee.c1, SpencerDamper::KNEE.c1),
        (knee.k1, SpencerDamper::KNEE.k1),
        (knee.x0, SpencerDamper::KNEE.x0),
        (knee.alpha, SpencerDamper::KNEE.alpha),
    ] {
        assert!((a - b).abs() <= 1e-13 * b.abs(), "{a} against {b}");
    }
    // Without an offset the accumulator is relaxed at the length, also
    // with no accumulator spring at all.
    for k1 in [SpencerDamper::SPENCER_1997.k1, 0.0] {
        let shape = SpencerDamper {
            k1,
            ..SpencerDamper::SPENCER_1997
        };
        let none = crate::MrDamper {
            f_o: 0.0,
            ..bingham
        };
        let d = SpencerDamper::matching(&shape, &none, 0.21);
        assert_eq!(d.asymptote(0.21).f_o, 0.0, "k1 = {k1}");
        assert!(d.validate().is_ok());
    }
    // Spencer's own damper: z_max = sqrt(301 / 7.26e6 m^-2) = 6.44 mm.
    assert!((SpencerDamper::SPENCER_1997.z_max() - 6.4390e-3).abs() < 1e-6);
}

#[test]
fn the_force_tends_to_the_asymptote_at_steady_stroke_rates() {
    // Held at a steady rate, d' and z settle: z at z_max, y' = x' - d'.
    let d = SpencerDamper::SPENCER_1997;
    let (v, x) = (0.1, 0.2);
    let mut s = DamperState::RELAXED;
    // k0 = 0 so that the branch's spring does not keep loading.
    let d = SpencerDamper { k0: 0.0, ..d };
    for _ in 0..200_000 {
        let r = d.force(x, v, s).rate;
        s.deflection += 1e-6 * r.deflection;
        s.hysteresis += 1e-6 * r.hysteresis;
    }
    let a = d.asymptote(x);
    let bingham = a.c_o * v + a.f_c + a.f_o;
    assert!((d.force(x, v, s).tension - bingham).abs() < 1e-6 * bingham.abs());
}

/// z' for exponents other than Spencer's 2 (which takes a shortcut),
/// against Bouc-Wen's law written out: at a reversal-free point (d' > 0,
/// z > 0) and one after a reversal (d' < 0, z > 0).
#[test]
fn the_hysteresis_rate_follows_bouc_wen_s_law_for_any_exponent() {
    for n in [1.0, 1.5, 3.0] {
        let d = SpencerDamper {
            n,
            ..SpencerDamper::SPENCER_1997
        };
        for (x_dot, z) in [(0.1, 2e-3), (-0.1, 2e-3), (0.05, -4e-3)] {
            let s = DamperState {
                deflection: 1e-3,
                hysteresis: z,
            };
            let f = d.force(0.2, x_dot, s);
            let v = f.rate.deflection;
            let expected = -d.gamma * v.abs() * z * z.abs().powf(n - 1.0)
                - d.beta * v * z.abs().powf(n)
                + d.a * v;
            assert!(
                (f.rate.hysteresis - expected).abs() <= 1e-12 * expected.abs(),
                "n = {n}, x' = {x_dot}, z = {z}: {} against {expected}",
                f.rate.hysteresis
            );
            // d' = x' - y', y' = (alpha z + c0 x' + k0 d) / (c0 + c1).
            let y_dot = (d.alpha * z + d.c0 * x_dot + d.k0 * 1e-3) / (d.c0 + d.c1);
            assert!((v - (x_dot - y_dot)).abs() < 1e-15);
        }
    }
}

/// The tension's partials against central differences of the tension
/// (linear in each argument: exact to rounding), and the springs'
/// energy at a point.
#[test]
fn the_tension_gradient_and_the_stored_energy_are_the_force_s() {
    let d = SpencerDamper::KNEE;
    let (x, v) = (0.19, 0.08);
    let s = DamperState {
        deflection: 2e-3,
        hysteresis: -1e-3,
    };
    let t = |x: f64, v: f64, dd: f64, z: f64| {
        d.force(
            x,
            v,
            DamperState {
                deflection: dd,
                hysteresis: z,
            },
        )
        .tension
    };
    let h = 1e-4;
    let (dd, z) = (s.deflection, s.hysteresis);
    let differences = [
        (t(x + h, v, dd, z) - t(x - h, v, dd, z)) / (2.0 * h),
        (t(x, v + h, dd, z) - t(x, v - h, dd, z)) / (2.0 * h),
        (t(x, v, dd + h, z) - t(x, v, dd - h, z)) / (2.0 * h),
        (t(x, v, dd, z + h) - t(x, v, dd, z - h)) / (2.0 * h),
    ];
    for (i, (g, diff)) in d.tension_gradient().iter().zip(differences).enumerate() {
        assert!(
            (g - diff).abs() <= 1e-7 * diff.abs().max(1.0),
            "{i}: {g} against {diff}"
        );
    }
    let e = x - d.x0;
    let expected = 0.5 * d.k0 * 4e-6 + 0.5 * d.k1 * e * e;
    assert!((d.stored_energy(x, s) - expected).abs() <= 1e-12 * expected);
}

/// The internal modes' rate bound, and the fixed-step RK4 substep it
/// sets: 2.5 over the shank's damping rate plus the internal rate at
/// the stroke rate of a 20 rad/s knee at the largest moment arm.
#[test]
fn the_internal_rate_bounds_the_rk4_substep() {
    let d = SpencerDamper::SPENCER_1997;
    let z_max = (301.0f64 / 7.26e6).sqrt();
    let by_hand = 2.0 * 7.26e6 * 0.1 * z_max + (301.0 * 14000.0 + 4690.0) / 30400.0;
    assert!((d.internal_rate(0.1) - by_hand).abs() <= 1e-9 * by_hand);
    let leg = crate::LegParams::PAPER;
    let config = crate::SwingConfig {
        damper: crate::Damper::Spencer(d),
        stop: crate::ExtensionStop {
            enabled: false,
            ..crate::ExtensionStop::DEFAULT
        },
        ..crate::SwingConfig::default()
    };
    let r = leg.s * leg.b / (leg.b - leg.s);
    let c_inf = d.c0 * d.c1 / (d.c0 + d.c1);
    let lambda = c_inf * r * r / leg.inertia_about_knee() + d.internal_rate(20.0 * r);
    let expected = 2.5 / lambda;
    let got = config.effective_substep();
    assert!(
        (got - expected).abs() <= 1e-12 * expected,
        "{got} against {expected}"
    );
}

#[test]
fn a_state_that_is_not_finite_is_refused_by_name() {
    let bad = [
        (f64::NAN, 0.0, "damper_deflection"),
        (0.0, f64::INFINITY, "damper_hysteresis"),
    ];
    for (deflection, hysteresis, name) in bad {
        let start = crate::ShankState {
            damper: DamperState {
                deflection,
                hysteresis,
            },
            ..crate::GaitTable::winter().toe_off_state()
        };
        let config = crate::SwingConfig {
            damper: crate::Damper::Spencer(SpencerDamper::KNEE),
            ..crate::SwingConfig::default()
        };
        let message = crate::Swing::new(config, start).unwrap_err().to_string();
        assert!(message.starts_with(name), "{message}");
    }
}

#[test]
fn bad_parameters_are_refused_by_name() {
    let good = SpencerDamper::SPENCER_1997;
    assert!(good.validate().is_ok());
    // One shape parameter 0 is a Bouc-Wen element still; both 0 with
    // A = 0 is none (z stays 0): both valid.
    for fine in [
        SpencerDamper { gamma: 0.0, ..good },
        SpencerDamper {
            gamma: 0.0,
            beta: 0.0,
            a: 0.0,
            ..good
        },
    ] {
        assert!(fine.validate().is_ok(), "{fine:?}");
    }
    let cases = [
        (SpencerDamper { c0: 0.0, ..good }, "spencer_c0"),
        (SpencerDamper { c1: -1.0, ..good }, "spencer_c1"),
        (
            SpencerDamper {
                k0: f64::NAN,
                ..good
            },
            "spencer_k0",
        ),
        (
            SpencerDamper {
                alpha: -1.0,
                ..good
            },
            "spencer_alpha",
        ),
        (SpencerDamper { n: 0.5, ..good }, "spencer_n"),
        (SpencerDamper { n: 11.0, ..good }, "spencer_n"),
        (SpencerDamper { a: 1e13, ..good }, "spencer_A"),
        (
            SpencerDamper {
                gamma: 0.0,
                beta: 0.0,
                ..good
            },
            "spencer_gamma",
        ),
        (SpencerDamper { x0: 1e3, ..good }, "spencer_x0"),
    ];
    for (d, name) in cases {
        let message = d.validate().expect_err(name).to_string();
        assert!(message.starts_with(name), "{message}");
    }
}
