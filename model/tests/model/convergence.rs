//! Convergence of the integrator and of the smoothed friction.

use swingknee_model::{
    simulate, winter_harmonic, Damper, ExtensionStop, GaitTable, HarmonicThigh, Integrator,
    MrDamper, SwingConfig, ThighInputs, ThighMotion, Trajectory, DEFAULT_MAX_SUBSTEP,
};

fn run_every(
    config: SwingConfig,
    thigh: &impl ThighMotion,
    t_end: f64,
    output_step: f64,
) -> Trajectory {
    let gait = GaitTable::winter();
    simulate(&config, thigh, gait.toe_off_state(), t_end, output_step).unwrap()
}

fn run(config: SwingConfig, thigh: &impl ThighMotion, t_end: f64) -> Trajectory {
    run_every(config, thigh, t_end, 4e-3)
}

/// A hip that does not accelerate, so that every input is analytic.
struct StillHip;
impl ThighMotion for StillHip {
    fn at(&self, _t: f64) -> ThighInputs {
        ThighInputs::default()
    }
}

/// On an analytic thigh motion (Eq. (7), hip still) and a smooth damper,
/// halving the substep divides the error by about 2^4.
#[test]
fn rk4_is_fourth_order_on_smooth_input() {
    let thigh = HarmonicThigh {
        fit: winter_harmonic(&GaitTable::winter()).unwrap().fit,
        hip: StillHip,
    };
    let config = |h| SwingConfig {
        damper: Damper::Mr(MrDamper {
            c_o: 169.845,
            f_c: 0.0,
            f_o: -153.12,
        }),
        stop: ExtensionStop {
            enabled: false,
            ..ExtensionStop::default()
        },
        max_substep: h,
        integrator: Integrator::FixedRk4,
        ..SwingConfig::default()
    };
    let every = 3.2e-2;
    let reference = run_every(config(1e-4), &thigh, 0.256, every);
    let errors: Vec<f64> = [1.6e-2, 8e-3, 4e-3, 2e-3]
        .iter()
        .map(|&h| run_every(config(h), &thigh, 0.256, every).max_knee_difference(&reference))
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    println!("errors {errors:?} rad, observed orders {orders:.2?}");
    for order in &orders {
        assert!((3.6..4.6).contains(order), "observed order {order}");
    }
}

/// Fixed RK4's default substep on the real data (spline kinks, friction, stop impact)
/// against a 16 times finer one.
#[test]
fn default_substep_is_accurate_to_a_hundredth_of_a_degree() {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    for damper in [
        Damper::Mr(MrDamper::TABLE_2),
        Damper::Mr(MrDamper {
            c_o: 400.0,
            f_c: 40.0,
            f_o: -50.0,
        }),
    ] {
        let config = SwingConfig {
            damper,
            integrator: Integrator::FixedRk4,
            ..SwingConfig::default()
        };
        let fine = SwingConfig {
            max_substep: DEFAULT_MAX_SUBSTEP / 16.0,
            ..config
        };
        let error = run(config, &thigh, 0.386)
            .max_knee_difference(&run(fine, &thigh, 0.386))
            .to_degrees();
        println!("{damper:?}: default substep error {error:.2e} deg");
        assert!(error < 0.01, "{error} deg");
    }
}

/// The smoothed sgn converges: as the friction velocity scale shrinks tenfold
/// the trajectory moves less and less, and the default scale is within
/// 0.05 deg of the sharpest one tried.
#[test]
fn smoothed_friction_converges_as_it_sharpens() {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    let config = |v| SwingConfig {
        damper: Damper::Mr(MrDamper {
            c_o: 150.0,
            f_c: 60.0,
            f_o: -100.0,
        }),
        friction_velocity: v,
        max_substep: 2.5e-5,
        integrator: Integrator::FixedRk4,
        ..SwingConfig::default()
    };
    let scales = [1e-1, 1e-2, 1e-3, 1e-4, 1e-5];
    let runs: Vec<Trajectory> = scales
        .iter()
        .map(|&v| run(config(v), &thigh, 0.386))
        .collect();
    let steps: Vec<f64> = runs
        .windows(2)
        .map(|r| r[0].max_knee_difference(&r[1]).to_degrees())
        .collect();
    println!("knee-angle change per tenfold sharpening (deg): {steps:?}");
    for pair in steps.windows(2) {
        assert!(pair[1] < 0.5 * pair[0], "not converging: {steps:?}");
    }
    let default_vs_sharpest = runs[2].max_knee_difference(&runs[4]).to_degrees();
    println!("default scale (1e-3 m/s) vs 1e-5 m/s: {default_vs_sharpest:.3e} deg");
    assert!(default_vs_sharpest < 0.05);
}

/// Stiff dampers get a stable substep: with c_o = 1e6 N s/m (or f_c = 1e4 N)
/// the default run agrees with one at a 20 times smaller substep, in the knee
/// angle and in the damper force, where plain 0.5 ms substeps made the force
/// saw-tooth to 2e5 N (docs/reliability.md).
#[test]
fn stiff_dampers_stay_stable() {
    let gait = GaitTable::winter();
    let thigh = gait.thigh().unwrap();
    for damper in [
        Damper::Mr(MrDamper {
            c_o: 1e6,
            f_c: 2.0,
            f_o: -150.0,
        }),
        Damper::Mr(MrDamper {
            c_o: 1e6,
            f_c: 1e4,
            f_o: 0.0,
        }),
        Damper::Mr(MrDamper {
            c_o: 170.0,
            f_c: 1e4,
            f_o: -150.0,
        }),
    ] {
        let config = SwingConfig {
            damper,
            integrator: Integrator::FixedRk4,
            ..SwingConfig::default()
        };
        assert!(config.effective_substep() < config.max_substep);
        let fine = SwingConfig {
            max_substep: config.effective_substep() / 20.0,
            ..config
        };
        let (a, b) = (run(config, &thigh, 0.344), run(fine, &thigh, 0.344));
        let knee = a.max_knee_difference(&b).to_degrees();
        let force = a
            .samples
            .iter()
            .zip(&b.samples)
            .map(|(x, y)| (x.loads.damper_force - y.loads.damper_force).abs())
            .fold(0.0, f64::max);
        let peak = b
            .samples
            .iter()
            .map(|x| x.loads.damper_force.abs())
            .fold(0.0, f64::max);
        let shank = a
            .samples
            .iter()
            .map(|x| x.state.shank_angular_velocity.abs())
            .fold(0.0, f64::max);
        println!(
            "{damper:?}: substep {:.2e} s, knee diff {knee:.2e} deg, force diff {force:.2e} N of peak {peak:.0} N, max shank {shank:.2} rad/s",
            config.effective_substep()
        );
        assert!(knee < 0.01, "{knee} deg");
        assert!(force < 0.02 * peak + 1.0, "{force} N");
        assert!(shank < 20.0, "{shank} rad/s");
    }
    // The paper's parameters and Table 1's corners keep the default substep.
    for damper in [
        Damper::Mr(MrDamper::TABLE_2),
        Damper::Mr(MrDamper {
            c_o: 1000.0,
            f_c: 200.0,
            f_o: 250.0,
        }),
    ] {
        let config = SwingConfig {
            damper,
            ..SwingConfig::default()
        };
        assert_eq!(config.effective_substep(), config.max_substep);
    }
}

/// `stable_step` is `2.5 / (lambda + omega)` with the modes written out by
/// hand: lambda = (c r^2 + c_stop r_b^2) / I and omega = sqrt((k r^2 +
/// k_stop r_b^2) / I), r = s b / |b - s| bounding the damper's moment arm
/// (r_b the stop's). Every term is made to matter: a hydraulic damper with
/// both c and K against an acting stop with its own lever arm, an MR damper
/// whose friction slope f_c / v_f dominates c_o, and pins that coincide
/// (s = b), where r is capped at s b / (1e-6 b).
#[test]
fn the_stable_step_is_rk4_s_bound_written_out() {
    let leg = swingknee_model::LegParams::default();
    let inertia = leg.i2 + leg.m2 * leg.a2 * leg.a2;
    let stop = ExtensionStop {
        enabled: true,
        stiffness: 3.0e5,
        damping: 700.0,
        lever_arm: 0.03,
    };
    let hydraulic = SwingConfig {
        damper: Damper::Hydraulic(swingknee_model::HydraulicDamper {
            k: 4.0e4,
            l_o: 0.2,
            c: 900.0,
        }),
        stop,
        ..SwingConfig::default()
    };
    let r = leg.s * leg.b / (leg.b - leg.s);
    let lambda = (900.0 * r * r + 700.0 * 0.03 * 0.03) / inertia;
    let omega = ((4.0e4 * r * r + 3.0e5 * 0.03 * 0.03) / inertia).sqrt();
    let agrees = |config: &SwingConfig, expected: f64| {
        assert!(
            (config.stable_step() - expected).abs() < 1e-12 * expected,
            "{} s against {expected} s",
            config.stable_step()
        );
    };
    agrees(&hydraulic, 2.5 / (lambda + omega));

    let mr = SwingConfig {
        damper: Damper::Mr(MrDamper {
            c_o: 50.0,
            f_c: 300.0,
            f_o: 0.0,
        }),
        friction_velocity: 2e-3,
        stop: ExtensionStop {
            enabled: false,
            ..stop
        },
        ..SwingConfig::default()
    };
    // The friction's rate f_c / friction_velocity adds to c_o.
    let mr_bound = |r: f64| 2.5 * inertia / ((50.0 + 300.0 / 2e-3) * r * r);
    agrees(&mr, mr_bound(r));

    let coincident = SwingConfig {
        leg: swingknee_model::LegParams { b: leg.s, ..leg },
        ..mr
    };
    agrees(&coincident, mr_bound(leg.s * leg.s / (1e-6 * leg.s)));

    let free = SwingConfig {
        damper: Damper::None,
        ..mr
    };
    assert_eq!(free.stable_step(), f64::INFINITY);
    assert_eq!(free.effective_substep(), free.max_substep);
}
