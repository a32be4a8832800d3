//! Eight threads, each stepping many instances at once (interleaved), give
//! bitwise the same outputs as one thread running them one after another.
//! fmu/src has no global mutable state (the GUID is a OnceLock, initialised
//! race-free; everything else lives in the instance), which this checks from
//! the outside; `scripts/valgrind helgrind` runs it under helgrind.

use crate::common;

use common::*;
use swingknee_fmu::ffi::*;

const THREADS: usize = 8;

fn per_thread() -> usize {
    std::env::var("SK_INSTANCES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(6)
}

/// Instance `k`'s settings: both dampers, all three thigh sources.
fn make(k: usize) -> Fmu {
    let fmu = Fmu::new(true);
    assert_eq!(fmu.set_int("thigh_source", 1 + (k % 3) as i32), OK);
    assert_eq!(fmu.set_int("damper", 1 + (k / 3 % 2) as i32), OK);
    assert_eq!(fmu.set_real("c_o", 100.0 + 7.0 * k as f64), OK);
    assert_eq!(fmu.set_real("K", 500.0 + 11.0 * k as f64), OK);
    fmu.init(Some(0.344));
    fmu
}

/// Steps all `fmus` together, 1 ms at a time, round robin; every 50 steps
/// instance 0 saves, serializes and restores its state (the FMU-state paths).
fn run_together(ks: &[usize]) -> Vec<Vec<u64>> {
    let fmus: Vec<Fmu> = ks.iter().map(|&k| make(k)).collect();
    let mut out = vec![Vec::new(); fmus.len()];
    for step in 0..344 {
        let t = step as f64 * 1e-3;
        for (j, f) in fmus.iter().enumerate() {
            if ks[j] % 3 == 0 {
                assert_eq!(f.set_real("thigh_angle", 0.3 * (10.0 * t).sin()), OK);
            }
            assert_eq!(f.step(t, 1e-3), OK);
            let (s, v) = f.outputs();
            assert_eq!(s, OK);
            out[j].extend(v.iter().map(|x| x.to_bits()));
            if j == 0 && step % 50 == 0 {
                round_trip(f);
            }
        }
    }
    out
}

fn round_trip(f: &Fmu) {
    use swingknee_fmu::exports::*;
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: live instance, valid pointers.
    unsafe {
        assert_eq!(fmi2GetFMUstate(f.0, &mut s), OK);
        assert_eq!(fmi2SerializedFMUstateSize(f.0, s, &mut size), OK);
        let mut bytes = vec![0 as std::ffi::c_char; size];
        assert_eq!(fmi2SerializeFMUstate(f.0, s, bytes.as_mut_ptr(), size), OK);
        let mut back: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(f.0, bytes.as_ptr(), size, &mut back),
            OK
        );
        assert_eq!(fmi2SetFMUstate(f.0, back), OK);
        assert_eq!(fmi2FreeFMUstate(f.0, &mut back), OK);
        assert_eq!(fmi2FreeFMUstate(f.0, &mut s), OK);
    }
}

#[test]
fn eight_threads_of_interleaved_instances_match_a_sequential_run() {
    let n = per_thread();
    let groups: Vec<Vec<usize>> = (0..THREADS)
        .map(|t| (0..n).map(|j| t * n + j).collect())
        .collect();
    let sequential: Vec<Vec<Vec<u64>>> = groups.iter().map(|g| run_together(g)).collect();
    let parallel: Vec<Vec<Vec<u64>>> = std::thread::scope(|s| {
        let handles: Vec<_> = groups
            .iter()
            .map(|g| s.spawn(move || run_together(g)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(
        sequential == parallel,
        "a parallel run differs from the sequential one"
    );
    // The settings differ, so the runs do too (the comparison is not vacuous).
    assert_ne!(sequential[0][0], sequential[0][1]);
    println!(
        "{} instances x 344 steps x 8 outputs, bitwise equal",
        THREADS * n
    );
}
