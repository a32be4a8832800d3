//! The limb loads against independent mechanics: the shank's moment balance
//! about its centre of mass (with the joint force from Newton's second law),
//! and the two-link chain's Euler-Lagrange equations evaluated by finite
//! differences of its Lagrangian along a simulated swing.

use swingknee_model::geometry::moment_arm;
use swingknee_model::loads::{limb_loads, ThighParams};
use swingknee_model::{
    knee_loads, simulate, Damper, HydraulicDamper, Integrator, MrDamper, ShankState, SwingConfig,
    ThighInputs, ThighMotion,
};

/// An analytic thigh and hip motion (angle, velocity, acceleration exact).
struct Analytic;

impl Analytic {
    fn hip(t: f64) -> [f64; 2] {
        [0.05 * (6.0 * t).sin() + 1.4 * t, 0.02 * (7.0 * t).cos()]
    }
}

impl ThighMotion for Analytic {
    fn at(&self, t: f64) -> ThighInputs {
        ThighInputs {
            angle: 0.1 + 0.3 * (5.0 * t).sin(),
            angular_velocity: 1.5 * (5.0 * t).cos(),
            angular_acceleration: -7.5 * (5.0 * t).sin(),
            hip_acceleration_x: -1.8 * (6.0 * t).sin(),
            hip_acceleration_y: -0.98 * (7.0 * t).cos(),
        }
    }
}

fn configs() -> Vec<SwingConfig> {
    vec![
        SwingConfig {
            damper: Damper::Mr(MrDamper::TABLE_2),
            ..SwingConfig::default()
        },
        SwingConfig {
            damper: Damper::Hydraulic(HydraulicDamper {
                k: 900.0,
                l_o: 0.2,
                c: 30.0,
            }),
            ..SwingConfig::default()
        },
    ]
}

#[test]
fn joint_force_and_shank_moment_balance_agree() {
    let thigh_params = ThighParams::PAPER;
    for config in configs() {
        let leg = config.leg;
        for (k, t) in [0.0, 0.07, 0.21].iter().enumerate() {
            let u = Analytic.at(*t);
            let (theta_s, omega_s) = (-0.6 + 0.2 * k as f64, -1.0 + 1.5 * k as f64);
            let l = limb_loads(
                &config,
                &thigh_params,
                &u,
                theta_s,
                omega_s,
                swingknee_model::DamperState::RELAXED,
            );
            // Moments about the shank's centre of mass G: the joint force on
            // the shank (-knee_force) at K, the damper tension at P2 along
            // P2 -> P1, and the stop couple.
            let (st, ct) = u.angle.sin_cos();
            let (ss, cs) = theta_s.sin_cos();
            let g_from_k = (leg.a2 * ss, -leg.a2 * cs);
            let p1 = (-leg.s * ct, -leg.s * st);
            let p2 = (leg.b * ss, -leg.b * cs);
            let n = ((p1.0 - p2.0).powi(2) + (p1.1 - p2.1).powi(2)).sqrt();
            let f = (
                l.knee.damper_force * (p1.0 - p2.0) / n,
                l.knee.damper_force * (p1.1 - p2.1) / n,
            );
            let cross = |a: (f64, f64), b: (f64, f64)| a.0 * b.1 - a.1 * b.0;
            let k_from_g = (-g_from_k.0, -g_from_k.1);
            let p2_from_g = (p2.0 - g_from_k.0, p2.1 - g_from_k.1);
            let moment = cross(k_from_g, (-l.knee_force_x, -l.knee_force_y)) + cross(p2_from_g, f)
                - l.knee.stop_force * config.stop.lever_arm;
            let expected = leg.i2 * l.knee.shank_angular_acceleration;
            assert!(
                (moment - expected).abs() < 1e-9 * (1.0 + expected.abs()),
                "{moment} vs {expected}"
            );
            // The damper's moment about the knee is minus its flexion torque
            // on the shank, T r(theta_k).
            let arm = moment_arm(&leg, l.knee.knee_angle);
            assert!((cross(p2, f) + l.knee.damper_force * arm).abs() < 1e-9);
        }
    }
}

/// Lagrangian of the two-link chain with the hip moving as in [`Analytic`].
fn lagrangian(config: &SwingConfig, p: &ThighParams, t: f64, q: [f64; 2], qd: [f64; 2]) -> f64 {
    let leg = config.leg;
    let h = Analytic::hip(t);
    let hd = [0.3 * (6.0 * t).cos() + 1.4, -0.14 * (7.0 * t).sin()];
    let (st, ct) = q[0].sin_cos();
    let (ss, cs) = q[1].sin_cos();
    // Centre-of-mass velocities: d/dt of H + a (sin, -cos).
    let v1 = [hd[0] + p.a1 * qd[0] * ct, hd[1] + p.a1 * qd[0] * st];
    let v2 = [
        hd[0] + leg.l1 * qd[0] * ct + leg.a2 * qd[1] * cs,
        hd[1] + leg.l1 * qd[0] * st + leg.a2 * qd[1] * ss,
    ];
    let kinetic = 0.5 * p.m1 * (v1[0] * v1[0] + v1[1] * v1[1])
        + 0.5 * p.i1 * qd[0] * qd[0]
        + 0.5 * leg.m2 * (v2[0] * v2[0] + v2[1] * v2[1])
        + 0.5 * leg.i2 * qd[1] * qd[1];
    let y1 = h[1] - p.a1 * ct;
    let y2 = h[1] - leg.l1 * ct - leg.a2 * cs;
    kinetic - leg.g * (p.m1 * y1 + leg.m2 * y2)
}

/// The hip torque's and the shank row's residuals of the Euler-Lagrange
/// equations at output point `i` of a run of `config` from `start` (1e-6 s
/// RK4 substeps, points every 0.1 ms), each relative to its size, and the
/// stop's force there.
fn euler_lagrange_residuals(config: &SwingConfig, start: ShankState, i: usize) -> (f64, f64, f64) {
    let p = ThighParams::PAPER;
    let fine = SwingConfig {
        max_substep: 1e-6,
        integrator: Integrator::FixedRk4,
        ..*config
    };
    let dt = 1e-4;
    let traj = simulate(&fine, &Analytic, start, (i + 2) as f64 * dt, dt).unwrap();
    let state = |j: usize| {
        let s = &traj.samples[j];
        let u = Analytic.at(s.state.t);
        (
            [u.angle, s.state.shank_angle],
            [u.angular_velocity, s.state.shank_angular_velocity],
            s.state.t,
        )
    };
    let (q, qd, t) = state(i);
    // d/dt of dL/dqd_k along the trajectory, minus dL/dq_k.
    let eps = 1e-6;
    let dl_dqd = |k: usize, (q, qd, t): ([f64; 2], [f64; 2], f64)| {
        let (mut up, mut down) = (qd, qd);
        up[k] += eps;
        down[k] -= eps;
        (lagrangian(config, &p, t, q, up) - lagrangian(config, &p, t, q, down)) / (2.0 * eps)
    };
    let dl_dq = |k: usize| {
        let (mut up, mut down) = (q, q);
        up[k] += eps;
        down[k] -= eps;
        (lagrangian(config, &p, t, up, qd) - lagrangian(config, &p, t, down, qd)) / (2.0 * eps)
    };
    let euler_lagrange =
        |k: usize| (dl_dqd(k, state(i + 1)) - dl_dqd(k, state(i - 1))) / (2.0 * dt) - dl_dq(k);
    let u = Analytic.at(t);
    let relaxed = swingknee_model::DamperState::RELAXED;
    let knee = knee_loads(config, &u, q[1], qd[1], relaxed);
    let flexion = knee.knee_torque + knee.stop_force * config.stop.lever_arm;
    // Generalised forces: the flexion torque acts +1 on theta_t and -1 on
    // theta_s (theta_k = theta_t - theta_s); the hip torque on theta_t.
    let l = limb_loads(config, &p, &u, q[1], qd[1], relaxed);
    let (thigh, shank) = (euler_lagrange(0), euler_lagrange(1));
    println!(
        "t = {t:.4}: hip torque {:.6} vs Euler-Lagrange {:.6} N m; shank residual {:.2e}; stop {:.1} N",
        l.hip_torque,
        thigh - flexion,
        shank + flexion,
        knee.stop_force
    );
    // The moment of the damper and the stop on the thigh is the flexion
    // torque (the damper's pull on the two pins has no net moment).
    assert!(
        (l.knee_moment_on_thigh - flexion).abs() < 1e-9 * (1.0 + flexion.abs()),
        "{} vs {flexion}",
        l.knee_moment_on_thigh
    );
    (
        (l.hip_torque - (thigh - flexion)).abs() / (1.0 + l.hip_torque.abs()),
        (shank + flexion).abs() / (1.0 + flexion.abs()),
        knee.stop_force,
    )
}

#[test]
fn hip_torque_and_shank_dynamics_satisfy_euler_lagrange() {
    let start = ShankState {
        t: 0.0,
        shank_angle: -0.8,
        shank_angular_velocity: -2.0,
        damper: Default::default(),
    };
    for config in configs() {
        for i in [500usize, 1200, 2000] {
            let (hip, shank, _) = euler_lagrange_residuals(&config, start, i);
            assert!(hip < 1e-4, "hip torque: {hip}");
            assert!(shank < 1e-4, "shank row: {shank}");
        }
    }
}

/// Inside the extension stop (the knee starting 5 mrad hyperextended and
/// extending at 0.5 rad/s), where the pad's couple acts between thigh and
/// shank, the same equations hold.
#[test]
fn inside_the_stop_the_hip_torque_satisfies_euler_lagrange() {
    let thigh = Analytic.at(0.0);
    let start = ShankState {
        t: 0.0,
        shank_angle: thigh.angle + 0.005,
        shank_angular_velocity: thigh.angular_velocity + 0.5,
        damper: Default::default(),
    };
    for config in configs() {
        for i in [5usize, 10, 20] {
            let (hip, shank, stop) = euler_lagrange_residuals(&config, start, i);
            assert!(stop > 50.0, "in contact: {stop} N");
            assert!(hip < 1e-4, "hip torque: {hip}");
            assert!(shank < 1e-4, "shank row: {shank}");
        }
    }
}

/// The limb loads carry the knee loads of the same instant, the extension
/// stop's phase included: inside the stop (the knee 10 mrad hyperextended)
/// the pad pushes, 10 mrad before it nothing does.
#[test]
fn the_limb_loads_carry_the_stop_s_phase() {
    let config = SwingConfig {
        damper: Damper::Mr(MrDamper::TABLE_2),
        ..SwingConfig::default()
    };
    let u = Analytic.at(0.07);
    for (knee, pushes) in [(-0.01, true), (0.01, false)] {
        let theta_s = u.angle - knee;
        let relaxed = swingknee_model::DamperState::RELAXED;
        // The knee extending at 1 rad/s.
        let omega_s = u.angular_velocity + 1.0;
        let l = limb_loads(&config, &ThighParams::PAPER, &u, theta_s, omega_s, relaxed);
        assert_eq!(
            l.knee,
            knee_loads(&config, &u, theta_s, omega_s, relaxed),
            "knee {knee}"
        );
        assert_eq!(
            l.knee.stop_force > 0.0,
            pushes,
            "knee {knee}: {}",
            l.knee.stop_force
        );
    }
}
