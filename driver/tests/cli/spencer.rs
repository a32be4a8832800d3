//! The Spencer damper through the driver: a case with `spencer` set runs
//! SwingKnee with `damper = 3` and its ten parameters through the `fmi`
//! crate, and gives the model's in-process swing (FMI 2.0 and 3.0, two
//! thighs), also when the instances alternate with Bingham cases (a reused
//! instance must not keep the other damper).

use crate::common;

use std::sync::Arc;

use swingknee_driver::evidence::spencer::matched;
use swingknee_driver::simulation::case::{DamperParams, ThighChoice};
use swingknee_driver::simulation::evaluator::Evaluator;
use swingknee_driver::simulation::fmu::FmuFile;
use swingknee_driver::simulation::runner::{ModelRunner, Runner};
use swingknee_driver::simulation::study::Study;
use swingknee_model::DEFAULT_WINDOW;

#[test]
fn spencer_cases_through_the_fmus_are_the_model_s_swings() {
    let study = Study::new(None, DEFAULT_WINDOW).unwrap();
    let bingham = DamperParams::Mr {
        c_o: 900.0,
        f_c: 40.0,
        f_o: -97.0,
    };
    let spencer = matched(bingham, 0.2081);
    let mut cases = Vec::new();
    for thigh in [
        study.measured_thigh(),
        ThighChoice::Harmonic {
            amplitude: 1.1,
            frequency: 0.9,
        },
    ] {
        for with in [Some(spencer), None, Some(spencer)] {
            let mut case = study.case(bingham, swingknee_model::ForceConvention::Physical);
            case.thigh = thigh.clone();
            case.spencer = with;
            cases.push(case);
        }
    }
    let model = ModelRunner {
        gait: Arc::clone(&study.gait),
    };
    let expected = model.run_all(&cases);
    // The two models differ (so the equality below is not vacuous).
    let knee = |i: usize| expected[i].as_ref().unwrap().samples[200].knee_angle;
    assert!((knee(0) - knee(1)).abs() > 1e-3, "{} {}", knee(0), knee(1));
    for fmi3 in [false, true] {
        let fmu = FmuFile::open(&if fmi3 { common::fmu3() } else { common::fmu() }).unwrap();
        let evaluator = Evaluator::new(&fmu, 1).unwrap();
        let got = evaluator.run_all(&cases);
        for ((case, g), e) in cases.iter().zip(&got).zip(&expected) {
            let (g, e) = (g.as_ref().unwrap(), e.as_ref().unwrap());
            assert_eq!(g.samples.len(), e.samples.len());
            for (a, b) in g.samples.iter().zip(&e.samples) {
                assert_eq!(
                    (a.knee_angle, a.damper_force),
                    (b.knee_angle, b.damper_force),
                    "FMI 3.0 {fmi3}, Spencer {}, {:?}, t = {}",
                    case.spencer.is_some(),
                    case.thigh,
                    a.t
                );
            }
        }
    }
}
