//! Prints a reference trajectory of [`swingknee_model::simulate`] as CSV on
//! stdout: the numbers the FMU's tests (tests/, Python) compare against.
//!
//! ```text
//! cargo run --release -p swingknee-model --example trajectory -- \
//!     <mr|hydraulic> <physical|literal> <winter|harmonic> <t_end> <output_step> [--with-inputs] [--rk4]
//!     [--controlled=C_O,F_C,F_O,FIELD_C_O,BASE,ONSET,GAIN,EXT_ONSET,EXT_GAIN]
//! ```
//!
//! The damper has its Table 2 parameters, everything else the defaults of
//! [`SwingConfig`], the initial state is Winter's toe-off frame and time starts
//! at toe-off (0 s). Columns: `time,knee_angle,shank_angle,
//! shank_angular_velocity,damper_length,damper_velocity,damper_force,
//! knee_torque,stop_force` (SI units, the model's sign conventions), and with
//! `--with-inputs` also the thigh motion the model used at each output time:
//! `thigh_angle,thigh_angular_velocity,thigh_angular_acceleration,
//! hip_acceleration_x,hip_acceleration_y` (named as the FMU's inputs). With
//! `--rk4` the integrator is the fixed-step RK4 instead of the default
//! adaptive one (what a fixed-step reimplementation compares with). With
//! `--controlled=...` the MR damper (c_o, f_c, f_o: its field-off
//! parameters; field_c_o: the field's c_o gain, no yield-force gain) is
//! commanded by the phase law (base command, flexion onset rad, flexion gain
//! 1/rad, extension onset rad, extension gain 1/rad) sampling every
//! output_step ([`closed_loop`]): what SwingKnee and SwingController coupled
//! by a Jacobi master give. Floats are printed with `{:?}`, which parses back
//! to the same bits.

use std::fmt::Write as _;
use std::process::ExitCode;

use swingknee_model::{
    closed_loop, simulate, winter_harmonic, Controller, Damper, ForceConvention, GaitTable,
    HydraulicDamper, Integrator, MrDamper, MrField, PhaseGains, SwingConfig, ThighMotion,
    Trajectory,
};

/// The command line, for the usage message.
const USAGE: &str = "usage: trajectory <mr|hydraulic> <physical|literal> <winter|harmonic> <t_end> <output_step> [--with-inputs] [--rk4]
  damper      mr = MR damper (Table 2), hydraulic = hydraulic damper (Table 2)
  convention  physical = damping dissipates, literal = the paper's Eq. (3)-(5) as printed
  source      winter = Winter's thigh splines, harmonic = the Eq. (7) fit
  t_end       end time, s from toe-off (> 0)
  output_step output interval, s (> 0)
  --with-inputs  also print the thigh inputs at each output time
  --rk4          integrate with fixed-step RK4 (0.5 ms) instead of the adaptive default
  --controlled=C_O,F_C,F_O,FIELD_C_O,BASE,ONSET,GAIN,EXT_ONSET,EXT_GAIN
                 the MR damper (field off) commanded by the phase law";

/// The trajectory's columns.
const HEADER: &str = "time,knee_angle,shank_angle,shank_angular_velocity,damper_length,damper_velocity,damper_force,knee_torque,stop_force";

/// The extra columns of `--with-inputs`.
const INPUT_HEADER: &str = "thigh_angle,thigh_angular_velocity,thigh_angular_acceleration,hip_acceleration_x,hip_acceleration_y";

/// Where the thigh motion comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    /// Winter's samples, not-a-knot splines.
    Winter,
    /// Eq. (7) fitted to Winter's thigh angle.
    Harmonic,
}

/// The parsed command line.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Args {
    /// The damper and the force convention.
    config: SwingConfig,
    /// The thigh source.
    source: Source,
    /// End time, s.
    t_end: f64,
    /// Output interval, s.
    output_step: f64,
    /// Whether to print the thigh inputs too.
    with_inputs: bool,
    /// The field and the phase law commanding the MR damper, if any.
    control: Option<(MrField, PhaseGains)>,
}

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let args = match parse(&argv) {
        Ok(args) => args,
        Err(message) => {
            eprintln!("trajectory: {message}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(csv) => {
            print!("{csv}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("trajectory: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Parses the positional arguments (without the program name).
fn parse(argv: &[String]) -> Result<Args, String> {
    let (positional, flags): (Vec<&String>, Vec<&String>) =
        argv.iter().partition(|a| !a.starts_with("--"));
    let mut with_inputs = false;
    let mut integrator = Integrator::default();
    let mut controlled = None;
    for flag in flags {
        match flag.as_str() {
            "--with-inputs" => with_inputs = true,
            "--rk4" => integrator = Integrator::FixedRk4,
            other => match other.strip_prefix("--controlled=") {
                Some(list) => controlled = Some(controlled_of(list)?),
                None => return Err(format!("unknown option '{other}'")),
            },
        }
    }
    let [damper, convention, source, t_end, output_step] = positional.as_slice() else {
        return Err(format!("expected 5 arguments, got {}", positional.len()));
    };
    let damper = match damper.as_str() {
        "mr" if controlled.is_some() => Damper::Mr(controlled.expect("checked").0),
        "mr" => Damper::Mr(MrDamper::TABLE_2),
        "hydraulic" => Damper::Hydraulic(HydraulicDamper::TABLE_2),
        other => return Err(format!("damper must be mr or hydraulic, not '{other}'")),
    };
    let convention = match convention.as_str() {
        "physical" => ForceConvention::Physical,
        "literal" => ForceConvention::PaperLiteral,
        other => {
            return Err(format!(
                "convention must be physical or literal, not '{other}'"
            ))
        }
    };
    let source = match source.as_str() {
        "winter" => Source::Winter,
        "harmonic" => Source::Harmonic,
        other => return Err(format!("source must be winter or harmonic, not '{other}'")),
    };
    let number = |name: &str, text: &str| -> Result<f64, String> {
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
            _ => Err(format!("{name} must be a positive number, not '{text}'")),
        }
    };
    Ok(Args {
        config: SwingConfig {
            damper,
            convention,
            integrator,
            ..SwingConfig::default()
        },
        source,
        t_end: number("t_end", t_end)?,
        output_step: number("output_step", output_step)?,
        with_inputs,
        control: controlled.map(|(_, field, gains)| (field, gains)),
    })
}

/// The nine numbers of `--controlled=`: the field-off damper, the field's
/// c_o gain and the phase law.
fn controlled_of(list: &str) -> Result<(MrDamper, MrField, PhaseGains), String> {
    let x: Vec<f64> = list
        .split(',')
        .map(|t| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| format!("--controlled: '{t}' is not a number"))
        })
        .collect::<Result<_, _>>()?;
    let [c_o, f_c, f_o, field_c_o, base, onset, gain, ext_onset, ext_gain] = x.as_slice() else {
        return Err(format!("--controlled takes 9 numbers, not {}", x.len()));
    };
    Ok((
        MrDamper {
            c_o: *c_o,
            f_c: *f_c,
            f_o: *f_o,
        },
        MrField {
            c_o_gain: *field_c_o,
            f_c_gain: 0.0,
            ..MrField::OFF
        },
        PhaseGains {
            base: *base,
            flexion_onset: *onset,
            flexion_gain: *gain,
            extension_onset: *ext_onset,
            extension_gain: *ext_gain,
        },
    ))
}

/// Simulates and formats the CSV.
fn run(args: &Args) -> Result<String, Box<dyn std::error::Error>> {
    let gait = GaitTable::winter();
    match args.source {
        Source::Winter => csv(args, &gait, &gait.thigh()?),
        Source::Harmonic => csv(args, &gait, &winter_harmonic(&gait)?),
    }
}

/// The CSV of one simulation with the thigh motion `thigh`.
fn csv(
    args: &Args,
    gait: &GaitTable,
    thigh: &impl ThighMotion,
) -> Result<String, Box<dyn std::error::Error>> {
    let start = gait.toe_off_state();
    let trajectory: Trajectory = match args.control {
        None => simulate(&args.config, thigh, start, args.t_end, args.output_step)?,
        Some((field, gains)) => {
            let law = Controller::Phase(gains);
            closed_loop(
                &args.config,
                field,
                &law,
                thigh,
                start,
                args.t_end,
                args.output_step,
            )?
            .trajectory
        }
    };
    let mut out = String::from(HEADER);
    if args.with_inputs {
        write!(out, ",{INPUT_HEADER}")?;
    }
    out.push('\n');
    for s in &trajectory.samples {
        write!(
            out,
            "{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
            s.state.t,
            s.loads.knee_angle,
            s.state.shank_angle,
            s.state.shank_angular_velocity,
            s.loads.damper_length,
            s.loads.damper_velocity,
            s.loads.damper_force,
            s.loads.knee_torque,
            s.loads.stop_force
        )?;
        if args.with_inputs {
            let u = thigh.at(s.state.t);
            write!(
                out,
                ",{:?},{:?},{:?},{:?},{:?}",
                u.angle,
                u.angular_velocity,
                u.angular_acceleration,
                u.hip_acceleration_x,
                u.hip_acceleration_y
            )?;
        }
        out.push('\n');
    }
    Ok(out)
}
