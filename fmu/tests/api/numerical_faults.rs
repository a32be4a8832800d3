//! Numerical faults: extreme but legal parameters, huge and tiny steps,
//! jumping and absurd inputs. The contract (docs/reliability.md, section 4):
//!
//! - Any legal parameter value is integrated to finite outputs with fmi2OK:
//!   the RK4 substep is bounded by the stiffness and damping it sees
//!   (`SwingConfig::effective_substep`), so stiff settings are accurate, not
//!   only stable, and nothing is discarded.
//! - A step is integrated whatever its size if it takes at most
//!   `MAX_SUBSTEPS_PER_STEP` substeps; a larger one is refused up front with
//!   fmi2Discard and a message, the instance unchanged, so that the master
//!   can restore a state (or the same one) and go on with smaller steps.
//! - Finite inputs are taken as given, however absurd (the FMU does not judge
//!   their plausibility): finite outputs with fmi2OK, or, when the loads
//!   overflow, fmi2Error from fmi2GetReal naming the output and fmi2Discard
//!   from fmi2DoStep, never inf or NaN with fmi2OK.
//!
//! `cargo test -p swingknee-fmu --test api numerical_faults -- --nocapture`
//! prints the figures of docs/reliability.md.

use crate::common;

use common::*;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;
use swingknee_model::{GaitTable, ThighMotion};

/// Outcome of a run: steps done with OK, the first non-OK status, the largest
/// |output| seen, the largest |shank angular velocity|.
#[derive(Debug)]
struct Run {
    ok_steps: usize,
    stopped: Option<(fmi2Status, String)>,
    max_abs_output: f64,
    max_abs_shank_velocity: f64,
}

impl Run {
    /// Asserts that all `n` steps returned fmi2OK.
    fn all_ok(&self, n: usize, label: &str) {
        assert!(
            self.ok_steps == n && self.stopped.is_none(),
            "{label}: {self:?}"
        );
    }
}

/// Steps `n` times by `h` with `inputs(k)` setting thigh inputs before step k;
/// checks after every step that OK means finite outputs and that a non-OK
/// status has a message.
fn run(fmu: &Fmu, h: f64, n: usize, mut inputs: impl FnMut(usize, &Fmu)) -> Run {
    let mut r = Run {
        ok_steps: 0,
        stopped: None,
        max_abs_output: 0.0,
        max_abs_shank_velocity: 0.0,
    };
    for k in 0..n {
        inputs(k, fmu);
        let from = log_len();
        let st = fmu.step(k as f64 * h, h);
        if st != OK {
            let said = log_since(from);
            assert!(
                said.iter().any(|(s, m)| *s == st && !m.is_empty()),
                "status {st} without a message"
            );
            r.stopped = Some((st, said.last().unwrap().1.clone()));
            break;
        }
        let (s, v) = fmu.outputs();
        assert_eq!(s, OK);
        assert!(
            v.iter().all(|x| x.is_finite()),
            "fmi2OK with non-finite outputs {v:?} at step {k}"
        );
        r.ok_steps += 1;
        r.max_abs_output = v.iter().fold(r.max_abs_output, |m, x| m.max(x.abs()));
        r.max_abs_shank_velocity = r.max_abs_shank_velocity.max(v[2].abs());
    }
    r
}

fn winter(params: &[(&str, f64)], damper: i32) -> Fmu {
    winter_with(params, damper, 1)
}

/// The reference of the stiff cases: fixed RK4 (integrator = 2) at a 10 us
/// substep, a scheme with no stepping code in common with the default.
fn winter_fine_rk4(params: &[(&str, f64)], damper: i32) -> Fmu {
    let mut params = params.to_vec();
    params.push(("max_substep", 1e-5));
    winter_with(&params, damper, 2)
}

fn winter_with(params: &[(&str, f64)], damper: i32, integrator: i32) -> Fmu {
    let fmu = Fmu::new(true);
    assert_eq!(fmu.set_int("thigh_source", 2), OK);
    assert_eq!(fmu.set_int("damper", damper), OK);
    assert_eq!(fmu.set_int("integrator", integrator), OK);
    for &(name, v) in params {
        assert_eq!(fmu.set_real(name, v), OK, "{name} = {v}");
    }
    fmu.init(None);
    fmu
}

/// The largest |thigh angular velocity| of Winter's splined thigh at the
/// communication points 1 ms .. 344 ms: a locked knee makes the shank turn
/// with the thigh.
fn max_thigh_velocity() -> f64 {
    let thigh = GaitTable::winter().thigh().unwrap();
    (1..=344)
        .map(|k| thigh.at(k as f64 * 1e-3).angular_velocity.abs())
        .fold(0.0, f64::max)
}

#[test]
fn extreme_legal_parameters_are_integrated_with_ok() {
    let locked = max_thigh_velocity();
    // (label, parameters, damper, bound on max |shank velocity| in rad/s)
    for (label, params, damper, check) in [
        ("c_o = 1e6 N s/m (MR)", vec![("c_o", 1e6)], 1, Some(0.05)),
        ("f_c = 1e4 N (MR)", vec![("f_c", 1e4)], 1, Some(0.05)),
        (
            "c_o = 1e6, f_c = 1e4 (MR)",
            vec![("c_o", 1e6), ("f_c", 1e4)],
            1,
            Some(0.05),
        ),
        ("C = 1e6 N s/m (hydraulic)", vec![("C", 1e6)], 2, Some(0.05)),
        ("K = 1e6 N/m (hydraulic)", vec![("K", 1e6)], 2, None),
        ("c_o = 1e4 N s/m (MR)", vec![("c_o", 1e4)], 1, None),
        (
            "c_o = 0, f_c = 0 (free shank)",
            vec![("c_o", 0.0), ("f_c", 0.0)],
            1,
            None,
        ),
    ] {
        let fmu = winter(&params, damper);
        let r = run(&fmu, 1e-3, 344, |_, _| {});
        println!("{label}: {r:?} (locked knee: {locked} rad/s)");
        r.all_ok(344, label);
        // A damper this strong locks the knee: the shank turns with the
        // thigh, whose fastest is the locked-knee figure.
        if let Some(tolerance) = check {
            assert!(
                (r.max_abs_shank_velocity - locked).abs() <= tolerance,
                "{label}: max |shank velocity| {} but a locked knee gives {locked}",
                r.max_abs_shank_velocity
            );
        }
    }
}

#[test]
fn stiff_settings_are_accurate_not_only_stable() {
    // The shank's damping time constant I / (c_o lever^2) at c_o = 1e6 N s/m
    // is far below a millisecond: the default adaptive integrator's steps
    // shrink to it and keep the result within 1.5e-7 rad of fixed RK4 at
    // 10 us.
    let fmu = winter(&[("c_o", 1e6)], 1);
    run(&fmu, 1e-3, 344, |_, _| {}).all_ok(344, "c_o = 1e6");
    let fine = winter_fine_rk4(&[("c_o", 1e6)], 1);
    run(&fine, 1e-3, 344, |_, _| {}).all_ok(344, "c_o = 1e6, 10 us");
    let (a, b) = (fmu.get_real("knee_angle").1, fine.get_real("knee_angle").1);
    println!(
        "c_o = 1e6: knee angle at 0.344 s {a} (default) vs {b} (RK4 at 0.01 ms), difference {:e} rad",
        (a - b).abs()
    );
    assert!((a - b).abs() < 1.5e-7, "{a} vs {b}");
    // K = 1e6 N/m: a 142 rad/s shank is the physics (a 2e5 N spring), the
    // same under fixed RK4 at 10 us.
    let stiff = winter(&[("K", 1e6)], 2);
    let coarse = run(&stiff, 1e-3, 344, |_, _| {});
    let fine = winter_fine_rk4(&[("K", 1e6)], 2);
    let fine = run(&fine, 1e-3, 344, |_, _| {});
    println!(
        "K = 1e6: max |shank velocity| {} (default) vs {} (RK4 at 10 us)",
        coarse.max_abs_shank_velocity, fine.max_abs_shank_velocity
    );
    coarse.all_ok(344, "K = 1e6");
    let relative = (coarse.max_abs_shank_velocity / fine.max_abs_shank_velocity - 1.0).abs();
    assert!(relative < 5e-6, "{coarse:?} vs {fine:?}");
}

#[test]
fn steps_of_any_size_within_the_substep_limit_are_integrated() {
    // The thigh held (thigh_source = inputs, constant): a 1 s step on a
    // quiet input settles the shank (the damper brings it to rest).
    let fmu = Fmu::new(true);
    fmu.init(None);
    let r = run(&fmu, 1.0, 3, |_, f| {
        assert_eq!(f.set_real("thigh_angle", 0.3), OK);
    });
    println!("h = 1 s, constant thigh input: {r:?}");
    r.all_ok(3, "h = 1 s, held thigh");
    assert!(fmu.get_real("shank_angular_velocity").1.abs() < 2.5e-7);
    // On the Winter source 1 s steps leave the data (0.386 s): integrated,
    // with the warning, once.
    let fmu = winter(&[], 1);
    let from = log_len();
    let r = run(&fmu, 1.0, 3, |_, _| {});
    println!("h = 1 s, Winter source, 3 steps: {r:?}");
    r.all_ok(3, "h = 1 s, Winter");
    let warnings = log_since(from)
        .iter()
        .filter(|(s, m)| *s == WARNING && m.contains("past the end of the gait data"))
        .count();
    assert_eq!(warnings, 1);
    run(&winter(&[], 1), 0.1, 3, |_, _| {}).all_ok(3, "h = 0.1 s");
}

#[test]
fn tiny_steps_move_the_shank_by_its_velocity() {
    let fmu = winter(&[], 1);
    let (theta0, omega0) = (
        fmu.get_real("shank_angle").1,
        fmu.get_real("shank_angular_velocity").1,
    );
    let r = run(&fmu, 1e-9, 1000, |_, _| {});
    println!("h = 1e-9 s, 1000 steps: {r:?}");
    r.all_ok(1000, "h = 1e-9 s");
    // After 1 us the shank has moved by omega t, up to alpha t^2 / 2 with
    // |alpha| of a few hundred rad/s^2 (below 1e-9 rad).
    let t = 1e-6;
    let moved = fmu.get_real("shank_angle").1 - theta0;
    assert!(
        (moved - omega0 * t).abs() < 1e-9,
        "moved {moved}, omega t = {}",
        omega0 * t
    );
}

#[test]
fn a_step_over_the_substep_limit_is_discarded_and_the_master_can_go_on() {
    let fmu = winter(&[], 1);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: live instance, valid out-pointer.
    unsafe { assert_eq!(fmi2GetFMUstate(fmu.0, &mut state), OK) };
    let from = log_len();
    assert_eq!(fmu.step(0.0, 1e6), DISCARD);
    let said = log_since(from);
    assert!(
        said.iter().any(|(s, m)| *s == DISCARD
            && m.contains("substeps")
            && m.contains("take smaller communication steps")),
        "{said:?}"
    );
    let mut last = f64::NAN;
    // SAFETY: live instance, valid out-pointers; the state is this instance's.
    unsafe {
        assert_eq!(
            fmi2GetRealStatus(fmu.0, LAST_SUCCESSFUL_TIME, &mut last),
            OK
        );
        assert_eq!(last, 0.0);
        // stepFailed: no further step until the master restores a state.
        assert_eq!(fmu.step(0.0, 1e-3), ERROR);
    }
    let fmu = winter(&[], 1);
    // SAFETY: as above.
    unsafe {
        assert_eq!(fmi2GetFMUstate(fmu.0, &mut state), OK);
        assert_eq!(fmu.step(0.0, 1e6), DISCARD);
        assert_eq!(fmi2SetFMUstate(fmu.0, state), OK);
        assert_eq!(fmi2FreeFMUstate(fmu.0, &mut state), OK);
    }
    // ... and continues exactly as an instance that never tried.
    assert_eq!(fmu.step(0.0, 1e-3), OK);
    let fresh = winter(&[], 1);
    assert_eq!(fresh.step(0.0, 1e-3), OK);
    assert_eq!(fmu.outputs(), fresh.outputs());
}

#[test]
fn jumping_and_huge_finite_inputs_are_taken_as_given() {
    // (label, thigh_angle jump in rad, accelerations, bound on |shank velocity|)
    for (label, jump, acc, bound) in [
        ("thigh_angle jumps by 1 rad every step", 1.0, 0.0, 12.0),
        ("accelerations of 1e4", 0.0, 1e4, 100.0),
        ("both", 1.0, 1e4, 200.0),
        ("accelerations of 1e8", 0.0, 1e8, 1e8),
    ] {
        let fmu = Fmu::new(true);
        fmu.init(None);
        let r = run(&fmu, 1e-3, 300, |k, f| {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            assert_eq!(f.set_real("thigh_angle", 0.3 + sign * jump / 2.0), OK);
            assert_eq!(f.set_real("thigh_angular_acceleration", sign * acc), OK);
            assert_eq!(f.set_real("hip_acceleration_x", sign * acc), OK);
            assert_eq!(f.set_real("hip_acceleration_y", -sign * acc), OK);
        });
        println!("{label}: {r:?}");
        r.all_ok(300, label);
        assert!(r.max_abs_shank_velocity < bound, "{label}: {r:?}");
    }
}

#[test]
fn inputs_that_overflow_the_loads_give_an_error_or_a_discard() {
    for (v, output) in [(1e300, "knee_force_x"), (f64::MAX, "damper_force")] {
        // fmi2GetReal: Error naming the first output that overflows (a fresh
        // instance each: an Error ends the instance).
        let fmu = Fmu::new(true);
        fmu.init(None);
        assert_eq!(fmu.set_real("thigh_angular_velocity", v), OK);
        let from = log_len();
        let (s, _) = fmu.outputs();
        let said = log_since(from);
        println!("thigh_angular_velocity = {v:e}: status {s}, log {said:?}");
        assert_eq!(s, ERROR);
        assert!(
            said.iter().any(|(s, m)| *s == ERROR
                && m.contains(&format!("output {output} ="))
                && m.contains("is not finite")
                && m.contains("inputs out of range?")),
            "{said:?}"
        );
        // fmi2DoStep: Discard, the time unchanged.
        let fmu = Fmu::new(true);
        fmu.init(None);
        assert_eq!(fmu.set_real("thigh_angular_velocity", v), OK);
        let from = log_len();
        assert_eq!(fmu.step(0.0, 1e-3), DISCARD);
        assert!(!log_since(from).is_empty());
        let mut last = f64::NAN;
        // SAFETY: live instance, valid out-pointer.
        unsafe {
            assert_eq!(
                fmi2GetRealStatus(fmu.0, LAST_SUCCESSFUL_TIME, &mut last),
                OK
            )
        };
        assert_eq!(last, 0.0);
    }
}
