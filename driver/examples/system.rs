//! Runs `systems/control/`'s controlled knee as the driver couples its three
//! FMUs (GaitSource, SwingKnee, SwingController through the `fmi` crate, a
//! fixed-step Jacobi master: `FmuInstance::run_system`) and prints, as CSV on
//! stdout, the knee's `knee_angle` and `shank_angle` at t_1..t_n: what
//! `tests/test_control_coupling.py` compares with libcosim's run of the same
//! system. The parameters are the system files': Winter's data, the MR
//! damper with the field off (c_o = 0, f_c = 0, f_o = -97.04 N), the field's
//! c_o gain 1000 N s/m, the phase law (base 0.05, flexion onset 0.7 rad at 5
//! per rad, extension onset 0.5 rad at 2 per rad), 1 ms steps.
//!
//! ```text
//! cargo run --release -p swingknee-driver --example system -- FMU_DIR T_END
//! ```
//!
//! FMU_DIR holds GaitSource.fmu, SwingKnee.fmu and SwingController.fmu
//! (`bash scripts/build-fmu` packs them into target/fmu/).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use swingknee_driver::simulation::case::{Control, DamperParams, SwingCase, ThighChoice};
use swingknee_driver::simulation::fmu::controller::ControllerFile;
use swingknee_driver::simulation::fmu::gait_source::GaitSourceFile;
use swingknee_driver::simulation::fmu::FmuFile;
use swingknee_driver::DriverError;
use swingknee_model::{Controller, ForceConvention, GaitTable, MrField, PhaseGains};

fn run(dir: PathBuf, t_end: f64) -> Result<String, DriverError> {
    let knee = FmuFile::open(&dir.join("SwingKnee.fmu"))?;
    let controller = ControllerFile::open(&dir.join("SwingController.fmu"))?;
    let gait = GaitSourceFile::open(&dir.join("GaitSource.fmu"))?;
    let case = SwingCase {
        damper: DamperParams::Mr {
            c_o: 0.0,
            f_c: 0.0,
            f_o: -97.04,
        },
        convention: ForceConvention::Physical,
        thigh: ThighChoice::Winter {
            amplitude: 1.0,
            frequency: 1.0,
        },
        initial: GaitTable::winter().toe_off_state(),
        t_end,
        step: 1e-3,
        control: Some(Control {
            field: MrField {
                c_o_gain: 1000.0,
                ..MrField::OFF
            },
            law: Controller::Phase(PhaseGains {
                base: 0.05,
                flexion_onset: 0.7,
                flexion_gain: 5.0,
                extension_onset: 0.5,
                extension_gain: 2.0,
            }),
        }),
        spencer: None,
    };
    let trajectory =
        knee.instance()?
            .run_system(&case, &mut controller.instance()?, &mut gait.instance()?)?;
    let mut csv = String::from("time,knee_angle,shank_angle\n");
    for s in trajectory.samples.iter().skip(1) {
        let _ = writeln!(csv, "{:?},{:?},{:?}", s.t, s.knee_angle, s.shank_angle);
    }
    Ok(csv)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(dir), Some(Ok(t_end))) = (args.first(), args.get(1).map(|s| s.parse::<f64>())) else {
        eprintln!("system: give FMU_DIR T_END (s), e.g. target/fmu 0.344");
        return ExitCode::FAILURE;
    };
    match run(PathBuf::from(dir), t_end) {
        Ok(csv) => {
            print!("{csv}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("system: {e}");
            ExitCode::FAILURE
        }
    }
}
