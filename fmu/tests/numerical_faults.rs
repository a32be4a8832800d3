//! Numerical faults: extreme but legal parameters, huge and tiny steps,
//! jumping inputs. The FMU must either integrate to finite outputs with fmi2OK
//! or say fmi2Discard / fmi2Error with a message; never NaN or inf with fmi2OK.
//! Each case prints what happened (figures for docs/reliability.md):
//! `cargo test -p swingknee-fmu --test numerical_faults -- --nocapture`.

mod common;

use common::*;
use swingknee_fmu::ffi::*;

/// Outcome of a run: steps done with OK, the first non-OK status, the largest
/// |output| seen, the largest |shank angular velocity|.
#[derive(Debug)]
struct Run {
    ok_steps: usize,
    stopped: Option<(fmi2Status, String)>,
    max_abs_output: f64,
    max_abs_shank_velocity: f64,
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
            // The outputs stay finite at the last good point.
            let (s, v) = fmu.outputs();
            assert_eq!(s, OK);
            assert!(v.iter().all(|x| x.is_finite()), "{v:?}");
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
    let fmu = Fmu::new(true);
    assert_eq!(fmu.set_int("thigh_source", 2), OK);
    assert_eq!(fmu.set_int("damper", damper), OK);
    for &(name, v) in params {
        assert_eq!(fmu.set_real(name, v), OK, "{name} = {v}");
    }
    fmu.init(None);
    fmu
}

#[test]
fn extreme_legal_parameters_give_finite_outputs_or_a_discard() {
    for (label, params, damper) in [
        ("c_o = 1e6 N s/m (MR)", vec![("c_o", 1e6)], 1),
        ("f_c = 1e4 N (MR)", vec![("f_c", 1e4)], 1),
        (
            "c_o = 1e6, f_c = 1e4 (MR)",
            vec![("c_o", 1e6), ("f_c", 1e4)],
            1,
        ),
        ("K = 1e6 N/m (hydraulic)", vec![("K", 1e6)], 2),
        ("C = 1e6 N s/m (hydraulic)", vec![("C", 1e6)], 2),
        ("c_o = 1e4 N s/m (MR)", vec![("c_o", 1e4)], 1),
        (
            "c_o = 0, f_c = 0 (free shank)",
            vec![("c_o", 0.0), ("f_c", 0.0)],
            1,
        ),
    ] {
        let fmu = winter(&params, damper);
        let r = run(&fmu, 1e-3, 344, |_, _| {});
        println!("{label}: {r:?}");
    }
}

#[test]
fn stiff_damping_is_unstable_in_fixed_step_rk4_and_is_discarded() {
    // The shank's damping time constant is about I / (c_o * lever^2): at
    // c_o = 1e6 N s/m it is far below the 0.5 ms substep, so RK4 blows up.
    // The FMU must notice (Discard) rather than return inf/NaN with OK.
    let fmu = winter(&[("c_o", 1e6)], 1);
    let r = run(&fmu, 1e-3, 344, |_, _| {});
    println!("c_o = 1e6: {r:?}");
    // Accuracy, not only stability: against a 50x finer substep.
    let fine = winter(&[("c_o", 1e6), ("max_substep", 1e-5)], 1);
    let rf = run(&fine, 1e-3, 344, |_, _| {});
    let (a, b) = (fmu.get_real("knee_angle").1, fine.get_real("knee_angle").1);
    println!("c_o = 1e6, max_substep 1e-5: {rf:?}; knee angle at 0.344 s: {a} (0.5 ms) vs {b} (0.01 ms), difference {:e} rad", (a - b).abs());
    assert!(
        r.stopped.as_ref().is_some_and(|(s, _)| *s == DISCARD) || r.max_abs_shank_velocity < 100.0,
        "neither discarded nor physically bounded: {r:?}"
    );
}

#[test]
fn huge_and_tiny_steps() {
    // The thigh held (thigh_source = inputs, constant): isolates the
    // integrator from the Winter data's extrapolation past its 0.344 s.
    let fmu = Fmu::new(true);
    fmu.init(None);
    let r = run(&fmu, 1.0, 3, |_, f| {
        assert_eq!(f.set_real("thigh_angle", 0.3), OK);
    });
    println!("h = 1 s, constant thigh input: {r:?}");
    for h in [1.0, 0.1, 1e-9] {
        let fmu = winter(&[], 1);
        let n = if h < 1e-6 { 1000 } else { 3 };
        let r = run(&fmu, h, n, |_, _| {});
        println!("h = {h} s, {n} steps: {r:?}");
        if h == 1e-9 {
            assert_eq!(r.ok_steps, n, "{r:?}");
        }
    }
    // A step too large for the substep count is refused, not attempted.
    let fmu = winter(&[], 1);
    let from = log_len();
    assert_eq!(fmu.step(0.0, 1e6), DISCARD);
    assert!(
        log_since(from)
            .iter()
            .any(|(_, m)| m.contains("RK4 substeps")),
        "{:?}",
        log_since(from)
    );
    // ... and the instance can go on with a sane step after fmi2SetFMUstate or
    // is left in StepFailed, where fmi2Terminate and fmi2Reset work.
    // SAFETY: live instance.
    unsafe {
        assert_eq!(swingknee_fmu::exports::fmi2Terminate(fmu.0), OK);
        assert_eq!(swingknee_fmu::exports::fmi2Reset(fmu.0), OK);
    }
}

#[test]
fn jumping_and_huge_inputs() {
    for (label, jump, acc) in [
        ("thigh_angle jumps by 1 rad every step", 1.0, 0.0),
        ("accelerations of 1e4", 0.0, 1e4),
        ("both", 1.0, 1e4),
        ("accelerations of 1e8", 0.0, 1e8),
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
    }
    // Finite inputs of any size are accepted; the outputs are then checked
    // (on a fresh instance each: an fmi2Error ends the previous one).
    for v in [1e300, f64::MAX] {
        let fmu = Fmu::new(true);
        fmu.init(None);
        assert_eq!(fmu.set_real("thigh_angular_velocity", v), OK);
        let from = log_len();
        let (s, out) = fmu.outputs();
        println!(
            "thigh_angular_velocity = {v:e}: status {s}, outputs {out:?}, log {:?}",
            log_since(from)
        );
        assert!(
            s != OK || out.iter().all(|x| x.is_finite()),
            "fmi2OK with {out:?}"
        );
        if s != OK {
            assert_eq!(s, ERROR);
            assert!(log_since(from)
                .iter()
                .any(|(_, m)| m.contains("is not finite")));
        }
    }
}
