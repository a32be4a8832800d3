//! FMU state compatibility: a serialized SwingKnee state committed in
//! `tests/data/` (Winter's thigh, 1 ms steps, the first communication point
//! with the extension stop in contact) must still read back and continue bit
//! for bit like the live instance it was taken from, and serializing that
//! instance now must give the same bytes. A silent change of the format (a
//! field added, dropped or reordered) fails here; a deliberate one bumps
//! `snapshot::VERSION` and regenerates the file with
//! `SWINGKNEE_BLESS=1 cargo test -p swingknee-fmu --test api golden_state`
//! (so does a change of the interface, which changes the GUID in the frame).

use crate::common;

use std::ffi::c_char;
use std::path::Path;

use common::*;
use swingknee_fmu::exports::*;
use swingknee_fmu::ffi::*;

const H: f64 = 1e-3;

fn golden_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/state_full_extension.bin")
}

/// An instance run on Winter's thigh to the first point where the stop
/// pushes; returns it and its time.
fn at_full_extension() -> (Fmu, f64) {
    let fmu = Fmu::new(true);
    assert_eq!(fmu.set_int("thigh_source", 2), OK);
    fmu.init(None);
    for k in 0..400 {
        assert_eq!(fmu.step(k as f64 * H, H), OK);
        if fmu.get_real("stop_force").1 > 0.0 {
            return (fmu, (k + 1) as f64 * H);
        }
    }
    panic!("no full extension in 0.4 s");
}

fn serialize(fmu: &Fmu) -> Vec<u8> {
    fmu.serialize_state().iter().map(|&b| b as u8).collect()
}

/// The outputs after each of `n` more steps from `t`.
fn continue_run(fmu: &Fmu, t: f64, n: usize) -> Vec<[f64; 12]> {
    (0..n)
        .map(|k| {
            assert_eq!(fmu.step(t + k as f64 * H, H), OK);
            let (s, v) = fmu.outputs();
            assert_eq!(s, OK);
            v
        })
        .collect()
}

#[test]
fn the_committed_state_reads_back_and_continues_bit_for_bit() {
    let (live, t) = at_full_extension();
    let now = serialize(&live);
    if std::env::var_os("SWINGKNEE_BLESS").is_some() {
        std::fs::create_dir_all(golden_path().parent().unwrap()).unwrap();
        std::fs::write(golden_path(), &now).unwrap();
    }
    let golden = std::fs::read(golden_path()).expect("the committed FMU state");
    assert!(
        golden == now,
        "serializing the same instance gives other bytes ({} vs {} committed): the FMU state format changed; bump snapshot::VERSION if deliberate and regenerate (SWINGKNEE_BLESS=1)",
        now.len(),
        golden.len()
    );
    // Read back into a fresh instance that never ran...
    let fresh = Fmu::new(true);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: live instance, `golden` holds golden.len() bytes.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(
                fresh.0,
                golden.as_ptr() as *const c_char,
                golden.len(),
                &mut state
            ),
            OK
        );
        assert_eq!(fmi2SetFMUstate(fresh.0, state), OK);
        assert_eq!(fmi2FreeFMUstate(fresh.0, &mut state), OK);
    }
    let mut time = f64::NAN;
    // SAFETY: live instance, valid out-pointer.
    unsafe {
        assert_eq!(
            fmi2GetRealStatus(fresh.0, LAST_SUCCESSFUL_TIME, &mut time),
            OK
        )
    };
    assert_eq!(time, t);
    assert_eq!(fresh.outputs(), live.outputs());
    // ... which continues exactly as the live one.
    assert_eq!(continue_run(&fresh, t, 40), continue_run(&live, t, 40));
}
