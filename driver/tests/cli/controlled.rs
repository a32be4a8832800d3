//! Controlled swings through the FMUs: SwingKnee and SwingController, coupled
//! by the driver through the `fmi` crate, are the model's closed loop
//! (`swingknee_model::closed_loop`) to the last bit, for each law, on
//! Winter's thigh and on a scaled Eq. (7), in FMI 2.0 and in FMI 3.0; and a
//! controlled case without a controller FMU is refused in one line.

use crate::common;

use std::sync::Arc;

use swingknee_driver::simulation::case::{Control, DamperParams, SwingCase, ThighChoice};
use swingknee_driver::simulation::evaluator::Evaluator;
use swingknee_driver::simulation::fmu::controller::ControllerFile;
use swingknee_driver::simulation::fmu::FmuFile;
use swingknee_driver::simulation::runner::{ModelRunner, Runner};
use swingknee_driver::simulation::study::{Study, STEP};
use swingknee_model::{
    CadenceSchedule, Controller, ForceConvention, MrField, PhaseGains, DEFAULT_WINDOW,
};

const FIELD: MrField = MrField {
    c_o_gain: 1000.0,
    f_c_gain: 20.0,
    saturation: 2.0,
    time_constant: 0.01,
};

fn laws() -> [Controller; 3] {
    [
        Controller::Passive(0.3),
        Controller::Scheduled {
            schedule: CadenceSchedule {
                cadences: [0.6, 0.8, 1.0, 1.2],
                commands: [0.1, 0.2, 0.4, 0.7],
            },
            cadence: 0.9,
        },
        Controller::Phase(PhaseGains {
            base: 0.05,
            flexion_onset: 0.7,
            flexion_gain: 5.0,
            extension_onset: 0.5,
            extension_gain: 2.0,
        }),
    ]
}

fn cases(study: &Study) -> Vec<SwingCase> {
    let thighs = [
        ThighChoice::Winter {
            amplitude: 1.0,
            frequency: 1.0,
        },
        ThighChoice::Harmonic {
            amplitude: 0.8,
            frequency: 1.15,
        },
    ];
    let mut cases = Vec::new();
    for thigh in thighs {
        for law in laws() {
            cases.push(SwingCase {
                damper: DamperParams::Mr {
                    c_o: 50.0,
                    f_c: 0.0,
                    f_o: -97.04,
                },
                convention: ForceConvention::Physical,
                thigh: thigh.clone(),
                initial: study.gait.toe_off_state(),
                t_end: 0.36,
                step: STEP,
                control: Some(Control { field: FIELD, law }),
                spencer: None,
            });
        }
    }
    cases
}

#[test]
fn the_driver_couples_the_fmus_as_the_model_closes_the_loop() {
    let study = Study::new(None, DEFAULT_WINDOW).unwrap();
    let model = ModelRunner {
        gait: Arc::clone(&study.gait),
    };
    let cases = cases(&study);
    let expected = model.run_all(&cases);
    for fmi3 in [false, true] {
        let knee = FmuFile::open(&if fmi3 { common::fmu3() } else { common::fmu() }).unwrap();
        let controller = ControllerFile::open(&common::controller(fmi3)).unwrap();
        let evaluator = Evaluator::with_controller(&knee, &controller, 2).unwrap();
        // Twice: instances reused across laws and thighs start afresh.
        for _ in 0..2 {
            let got = evaluator.run_all(&cases);
            for ((case, g), e) in cases.iter().zip(&got).zip(&expected) {
                let (g, e) = (g.as_ref().unwrap(), e.as_ref().unwrap());
                assert_eq!(g.samples.len(), e.samples.len());
                for (a, b) in g.samples.iter().zip(&e.samples) {
                    assert_eq!(
                        (a.knee_angle, a.shank_angular_velocity, a.damper_force),
                        (b.knee_angle, b.shank_angular_velocity, b.damper_force),
                        "FMI 3.0 {fmi3}, {:?}, {:?}, t = {}",
                        case.thigh,
                        case.control.unwrap().law,
                        a.t
                    );
                }
            }
        }
    }
    // The laws differ from each other: the comparison is not of one swing.
    let peak = |r: &Result<_, _>| {
        let t: &swingknee_driver::simulation::sample::SwingTrajectory = r.as_ref().unwrap();
        t.events.max_flexion.0
    };
    assert!((peak(&expected[0]) - peak(&expected[2])).abs() > 0.01);
}

#[test]
fn a_controlled_case_without_a_controller_fmu_is_refused() {
    let study = Study::new(None, DEFAULT_WINDOW).unwrap();
    let knee = FmuFile::open(&common::fmu()).unwrap();
    let evaluator = Evaluator::new(&knee, 1).unwrap();
    let e = evaluator
        .run_all(&cases(&study)[..1])
        .remove(0)
        .unwrap_err();
    assert!(e.to_string().contains("SwingController.fmu"), "{e}");
}

/// `swingknee control` on the whole default grid with a small budget: the
/// passive command is the passive fit (the same verdict on every grid point),
/// and the fitted phase law is acceptable on at least as many points as the
/// passive fit, the best passive damper of the study (docs/study.md,
/// section 8, has the figures of the full budget).
#[test]
fn the_control_command_fits_a_phase_law_at_least_as_robust_as_the_passive_fit() {
    let out = common::scratch("control");
    let run = common::swingknee(
        &out,
        &[
            "--json",
            "control",
            "--control-population",
            "10",
            "--control-generations",
            "3",
            "--control-seeds",
            "1",
        ],
    );
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("control.json")).unwrap()).unwrap();
    assert_eq!(summary, written, "stdout and control.json agree");
    let grids = summary["grids"].as_array().unwrap();
    let count = |i: usize| grids[i]["acceptable"].as_u64().unwrap();
    assert_eq!(grids[0]["cells"].as_u64().unwrap(), 225);
    // The passive fit's own grid: the passive command's verdicts.
    let passive = &summary["passive_fit"];
    assert_eq!(passive["acceptable"], grids[0]["acceptable"]);
    assert_eq!(
        passive["mean_rms_error_deg"],
        grids[0]["mean_rms_error_deg"]
    );
    let fit = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .any(|e| {
            e.file_name()
                .to_string_lossy()
                .starts_with("robustness_control_phase_impact")
        });
    assert!(fit, "the phase law's impact map is written");
    println!(
        "acceptable: passive fit {}, passive command {}, schedule {}, phase law {}",
        passive["acceptable"],
        count(0),
        count(1),
        count(2)
    );
    assert!(count(2) >= count(0), "the phase law is at least as robust");
    let runs = summary["phase_runs"].as_array().unwrap();
    assert_eq!(runs[0]["acceptable_on_grid"].as_u64().unwrap(), count(2));
}
