//! The SwingKnee model as a [`Slave`]: an instance's values, its swing and
//! what a step needs. No FFI here; `exports` turns these results into
//! statuses and log messages.

pub mod settings;
mod snapshot;
pub mod variables;

use std::sync::OnceLock;
use swingknee_model::loads::{limb_loads, LimbLoads};
use swingknee_model::{
    AngleHistory, ExtrapolatedInputs, GaitTable, KneeLoads, ShankState, Swing, ThighInputs,
    ThighMotion,
};

use swingknee_xml::{BaseType, Causality};

use crate::slave::{apply_changes, error, Experiment, Failure, Outcome, Slave, StepNote};
use crate::slot;
use crate::sources::{BuiltinMotion, Sources};
use settings::{DerivativeMode, Settings, ThighSource, Values};
use variables::MODEL;

/// The GUID of SwingKnee's interface (a hash of its variable table).
pub fn guid() -> &'static str {
    static GUID: OnceLock<String> = OnceLock::new();
    GUID.get_or_init(|| swingknee_xml::guid(&MODEL))
}

/// The most RK4 substeps one fmi2DoStep may take (about a second of work; a
/// 1 s step at the default 0.5 ms substep takes 2000).
pub const MAX_SUBSTEPS_PER_STEP: u64 = 10_000_000;

const KNEE_ANGLE: usize = slot!("knee_angle");
const SHANK_ANGLE: usize = slot!("shank_angle");
const SHANK_ANGULAR_VELOCITY: usize = slot!("shank_angular_velocity");
const DAMPER_LENGTH: usize = slot!("damper_length");
const DAMPER_VELOCITY: usize = slot!("damper_velocity");
const DAMPER_FORCE: usize = slot!("damper_force");
const KNEE_TORQUE: usize = slot!("knee_torque");
const STOP_FORCE: usize = slot!("stop_force");
const KNEE_FORCE_X: usize = slot!("knee_force_x");
const KNEE_FORCE_Y: usize = slot!("knee_force_y");
const KNEE_MOMENT_ON_THIGH: usize = slot!("knee_moment_on_thigh");
const HIP_TORQUE: usize = slot!("hip_torque");

/// What one fmi2GetReal call has computed so far of the outputs.
#[derive(Debug, Default)]
struct OutputCache {
    knee: Option<KneeLoads>,
    limb: Option<LimbLoads>,
}

/// The five thigh inputs in value-reference order.
const INPUTS: [usize; 5] = [
    slot!("thigh_angle"),
    slot!("thigh_angular_velocity"),
    slot!("thigh_angular_acceleration"),
    slot!("hip_acceleration_x"),
    slot!("hip_acceleration_y"),
];

/// Everything that fmi2GetFMUstate saves and fmi2Reset restores.
#[derive(Debug, Clone, PartialEq)]
pub struct Data {
    /// The state machine and the experiment's times.
    pub experiment: Experiment,
    /// Variable values.
    pub values: Values,
    /// Their checked meaning, kept in step with `values`.
    pub settings: Settings,
    /// Input derivatives of order 1 and 2 (fmi2SetRealInputDerivatives), per input.
    pub input_derivatives: [[f64; 2]; 5],
    /// Whether the master gave derivatives of thigh_angle for the next step.
    pub angle_derivatives_given: bool,
    /// Communication-point thigh angles, for the estimator.
    pub history: AngleHistory,
    /// The swing, from fmi2ExitInitializationMode on.
    pub swing: Option<Swing>,
    /// The knee-level loads at the current communication point, computed by
    /// fmi2DoStep (which checks them) and kept for fmi2GetReal until any value
    /// or input derivative changes. Always equal to what [`SwingKnee::loads`]
    /// computes from the values (a cache, not a second truth). (The limb
    /// loads are computed when asked for.)
    pub outputs: Option<KneeLoads>,
}

impl Data {
    /// The state right after fmi2Instantiate.
    pub fn initial() -> Self {
        let values = Values::start();
        Self {
            experiment: Experiment::INITIAL,
            settings: values
                .settings(0.0)
                .expect("the table's start values are valid (tested)"),
            values,
            input_derivatives: [[0.0; 2]; 5],
            angle_derivatives_given: false,
            history: AngleHistory::default(),
            swing: None,
            outputs: None,
        }
    }
}

/// The five fields of a thigh motion, in input order.
fn end_fields(u: &ThighInputs) -> [f64; 5] {
    [
        u.angle,
        u.angular_velocity,
        u.angular_acceleration,
        u.hip_acceleration_x,
        u.hip_acceleration_y,
    ]
}

/// A SwingKnee instance.
pub struct SwingKnee {
    /// Built-in thigh motions.
    sources: Sources,
    /// The saved-and-restored part.
    data: Data,
}

/// The thigh motion for one step or one instant.
enum Motion<'a> {
    Inputs(ExtrapolatedInputs),
    Builtin(BuiltinMotion<'a>),
}

impl ThighMotion for Motion<'_> {
    fn at(&self, t: f64) -> ThighInputs {
        match self {
            Motion::Inputs(m) => m.at(t),
            Motion::Builtin(m) => m.at(t),
        }
    }
}

/// The motion implied by the settings, the inputs and their derivatives at
/// the current communication point (`history` includes its angle); borrows
/// only `sources`, so that the caller may change `data` meanwhile.
fn motion<'a>(sources: &'a Sources, data: &Data, history: &AngleHistory) -> Motion<'a> {
    let d = data;
    let s = &d.settings;

    match s.source {
        ThighSource::Builtin(which) => {
            Motion::Builtin(sources.motion(which, s.amplitude, s.frequency))
        }
        ThighSource::Inputs => {
            let v = |i: usize| d.values.reals[INPUTS[i]];
            let der = &d.input_derivatives;
            let (angle, velocity, acceleration, jerk) = match s.derivatives {
                DerivativeMode::Inputs => (v(0), v(1), v(2), der[2][0]),
                DerivativeMode::Estimated if d.angle_derivatives_given => {
                    (v(0), der[0][0], der[0][1], 0.0)
                }
                DerivativeMode::Estimated => {
                    let (_, w, a) = history.estimate().unwrap_or((v(0), 0.0, 0.0));
                    (v(0), w, a, 0.0)
                }
            };
            // A Taylor expansion about the communication point: the angle
            // moves with its velocity and acceleration, so that the inputs
            // stay consistent within the step.
            Motion::Inputs(ExtrapolatedInputs {
                at_t0: ThighInputs {
                    angle,
                    angular_velocity: velocity,
                    angular_acceleration: acceleration,
                    hip_acceleration_x: v(3),
                    hip_acceleration_y: v(4),
                },
                rate: ThighInputs {
                    angle: velocity,
                    angular_velocity: acceleration,
                    angular_acceleration: jerk,
                    hip_acceleration_x: der[3][0],
                    hip_acceleration_y: der[4][0],
                },
                rate2: ThighInputs {
                    angle: acceleration,
                    angular_velocity: jerk,
                    angular_acceleration: der[2][1],
                    hip_acceleration_x: der[3][1],
                    hip_acceleration_y: der[4][1],
                },
                t0: d.experiment.time,
            })
        }
    }
}

impl SwingKnee {
    /// A new instance with the built-in sources from `gait`.
    pub fn new(gait: &GaitTable) -> Result<Self, String> {
        Ok(Self {
            sources: Sources::new(gait)?,
            data: Data::initial(),
        })
    }

    /// The motion implied by the settings, the inputs and their derivatives
    /// at the current communication point (`history` includes its angle).
    fn motion(&self, history: &AngleHistory) -> Motion<'_> {
        motion(&self.sources, &self.data, history)
    }
    /// The history with the current thigh_angle as its newest sample.
    fn history_now(&self) -> AngleHistory {
        let mut h = self.data.history;
        h.push(self.data.experiment.time, self.data.values.reals[INPUTS[0]]);
        h
    }

    /// The loads at the current communication point: a function of the
    /// shank's state, the values (inputs included), the input derivatives and
    /// the estimator's history only, so that every output is consistent with
    /// the inputs read back (knee_angle = thigh_angle - shank_angle) and
    /// depends on no input that ModelStructure does not declare.
    fn loads(&self) -> LimbLoads {
        let d = &self.data;
        // (Only the angle and velocity matter: the loads do not depend on t.)
        let state = d.swing.as_ref().map_or(d.settings.initial, |s| s.state());
        let thigh = self.motion(&self.history_now()).at(d.experiment.time);
        limb_loads(
            &d.settings.config,
            &d.settings.thigh,
            &thigh,
            state.shank_angle,
            state.shank_angular_velocity,
        )
    }

    /// The value of a Real variable; `cache` holds what one fmi2GetReal call
    /// has computed so far.
    fn get_real(&self, value_reference: u32, cache: &mut OutputCache) -> Outcome<f64> {
        let Some(spec) = variables::real_variable(value_reference) else {
            return error(format!(
                "fmi2GetReal: unknown value reference {value_reference}"
            ));
        };
        if spec.causality != Causality::Output {
            return Ok(self.data.values.reals[value_reference as usize]);
        }
        let shank = self
            .data
            .swing
            .as_ref()
            .map_or(self.data.settings.initial, |s| s.state());
        let knee = |cache: &mut OutputCache| {
            *cache.knee.get_or_insert_with(|| {
                self.data
                    .outputs
                    .unwrap_or_else(|| cache.limb.get_or_insert_with(|| self.loads()).knee)
            })
        };
        let limb = |cache: &mut OutputCache| *cache.limb.get_or_insert_with(|| self.loads());
        let value = match value_reference as usize {
            KNEE_ANGLE => knee(cache).knee_angle,
            SHANK_ANGLE => shank.shank_angle,
            SHANK_ANGULAR_VELOCITY => shank.shank_angular_velocity,
            DAMPER_LENGTH => knee(cache).damper_length,
            DAMPER_VELOCITY => knee(cache).damper_velocity,
            DAMPER_FORCE => knee(cache).damper_force,
            KNEE_TORQUE => knee(cache).knee_torque,
            STOP_FORCE => knee(cache).stop_force,
            KNEE_FORCE_X => limb(cache).knee_force_x,
            KNEE_FORCE_Y => limb(cache).knee_force_y,
            KNEE_MOMENT_ON_THIGH => limb(cache).knee_moment_on_thigh,
            HIP_TORQUE => limb(cache).hip_torque,
            _ => return error(format!("fmi2GetReal: output {} is not computed", spec.name)),
        };
        // Finite inputs far out of range (say thigh_angular_velocity = 1e308)
        // can overflow the loads: refuse rather than return inf or NaN.
        if !value.is_finite() {
            return error(format!(
                "fmi2GetReal: output {} = {value} is not finite at t = {} (inputs out of range?)",
                spec.name, self.data.experiment.time
            ));
        }
        Ok(value)
    }

    /// fmi2ExitInitializationMode: the swing starts.
    fn start_swing(&mut self) -> Outcome {
        let d = &mut self.data;
        let settings = d
            .values
            .settings(d.experiment.start_time)
            .map_err(Failure::Error)?;
        let swing = Swing::new(settings.config, settings.initial)
            .map_err(|e| Failure::Error(e.to_string()))?;
        d.settings = settings;
        d.swing = Some(swing);
        d.experiment.time = d.experiment.start_time;
        Ok(())
    }
}

impl Slave for SwingKnee {
    fn experiment(&mut self) -> &mut Experiment {
        &mut self.data.experiment
    }
    fn exit_initialization(&mut self) -> Outcome {
        self.start_swing()
    }
    fn reset(&mut self) {
        self.data = Data::initial();
    }
    fn get_reals(&self, refs: &[u32], out: &mut [f64]) -> Outcome {
        let mut cache = OutputCache::default();
        let mut values = Vec::with_capacity(refs.len());
        for &r in refs {
            values.push(self.get_real(r, &mut cache)?);
        }
        out.copy_from_slice(&values);
        Ok(())
    }
    fn get_integer(&self, value_reference: u32) -> Option<i32> {
        self.data
            .values
            .integers
            .get(value_reference as usize)
            .copied()
    }
    fn get_boolean(&self, value_reference: u32) -> Option<bool> {
        self.data
            .values
            .booleans
            .get(value_reference as usize)
            .copied()
    }
    fn set_values(&mut self, function: &str, base: BaseType, changes: &[(u32, f64)]) -> Outcome {
        let mut values = self.data.values;
        let touched = apply_changes(
            &MODEL,
            variables::real_variable,
            self.data.experiment.state,
            function,
            base,
            changes,
            &mut values.reals,
            &mut values.integers,
            &mut values.booleans,
        )?;
        if touched.parameters {
            let settings = values
                .settings(self.data.experiment.start_time)
                .map_err(|m| Failure::Error(format!("{function}: {m}")))?;
            if let Some(swing) = self.data.swing.as_mut() {
                swing
                    .reconfigure(settings.config)
                    .map_err(|e| Failure::Error(format!("{function}: {e}")))?;
            }
            self.data.settings = settings;
        }
        self.data.values = values;
        self.data.outputs = None;
        Ok(())
    }
    fn get_output_derivatives(&self, _: &[u32], _: &[i32], _: &mut [f64]) -> Outcome {
        error("fmi2GetRealOutputDerivatives is not supported: maxOutputDerivativeOrder is 0")
    }
    fn set_input_derivatives(&mut self, changes: &[(u32, i32, f64)]) -> Outcome {
        let mut derivatives = self.data.input_derivatives;
        let mut angle_given = self.data.angle_derivatives_given;
        for &(vr, order, value) in changes {
            let Some(input) = INPUTS.iter().position(|&i| i as u32 == vr) else {
                return error(format!(
                    "fmi2SetRealInputDerivatives: value reference {vr} is not a Real input"
                ));
            };
            if !(1..=2).contains(&order) {
                return error(format!(
                    "fmi2SetRealInputDerivatives: order {order} is not supported (1 or 2)"
                ));
            }
            if !value.is_finite() {
                return error(format!(
                    "fmi2SetRealInputDerivatives: derivative {order} of value reference {vr} = {value} is not finite"
                ));
            }
            derivatives[input][order as usize - 1] = value;
            angle_given |= input == 0;
        }
        self.data.input_derivatives = derivatives;
        self.data.angle_derivatives_given = angle_given;
        self.data.outputs = None;
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Outcome<Vec<StepNote>> {
        let d = &self.data;
        d.experiment.check_step(t, h)?;
        // A finite but huge step (or a tiny max_substep) would loop for
        // ceil(h / max_substep) substeps, up to u64::MAX: refuse it up front.
        let substep = d.settings.config.effective_substep();
        let substeps = swingknee_model::swing::substep_count(h, substep);
        if substeps > MAX_SUBSTEPS_PER_STEP {
            return Err(Failure::Discard(format!(
                "fmi2DoStep at t = {t}: h = {h} s would take {substeps} RK4 substeps of {substep} s (the limit is {MAX_SUBSTEPS_PER_STEP}): take smaller communication steps"
            )));
        }
        let history = self.history_now();
        let before = self.data.clone();
        let end = {
            let SwingKnee { sources, data } = &mut *self;
            let motion = motion(sources, data, &history);
            let Some(swing) = data.swing.as_mut() else {
                return error("fmi2DoStep: the swing has not been initialized");
            };
            // The time is aligned to the master's communication point (they
            // agree to 1e-9 s). Swing::step changes nothing when it fails.
            let aligned = ShankState { t, ..swing.state() };
            swing.restore(aligned, swing.events());
            if let Err(e) = swing.step(h, &motion) {
                self.data = before;
                return Err(Failure::Discard(format!("fmi2DoStep at t = {t}: {e}")));
            }
            motion.at(t + h)
        };
        let d = &mut self.data;
        // With thigh_source = inputs the inputs now hold the motion the step
        // integrated to, extrapolated to its end (canInterpolateInputs), until
        // the master sets them: the outputs read before then are those of
        // that motion, and knee_angle = thigh_angle - shank_angle holds
        // whenever it is read (docs/reliability.md, "Outputs between steps").
        if d.settings.source == ThighSource::Inputs {
            for (slot, v) in INPUTS.iter().zip(end_fields(&end)) {
                d.values.reals[*slot] = v;
            }
        }
        d.history = history;
        d.experiment.time = t + h;
        d.input_derivatives = [[0.0; 2]; 5];
        d.angle_derivatives_given = false;
        let l = self.loads().knee;
        let finite = [l.knee_angle, l.damper_force, l.stop_force, l.knee_torque]
            .iter()
            .chain(&end_fields(&end))
            .all(|v| v.is_finite());
        if !finite {
            self.data = before;
            return Err(Failure::Discard(format!(
                "fmi2DoStep at t = {t}: the outputs are no longer finite"
            )));
        }
        let mut notes = Vec::new();
        let events = self.data.swing.as_ref().map(|s| s.events());
        let was = before
            .swing
            .as_ref()
            .and_then(|s| s.events().full_extension);
        if let (None, Some(e)) = (was, events.and_then(|e| e.full_extension)) {
            notes.push(StepNote::Event(format!(
                "full extension at t = {:.6} s, shank angular velocity {:.4} rad/s",
                e.t, e.shank_angular_velocity
            )));
        }
        if let ThighSource::Builtin(_) = self.data.settings.source {
            let f = self.data.settings.frequency;
            notes.extend(
                self.sources
                    .leaves_the_data(f, t, t + h)
                    .map(StepNote::Warning),
            );
        }
        self.data.outputs = Some(l);
        Ok(notes)
    }
    crate::slave::saved_state_methods!(Data, guid, snapshot::write, snapshot::read);
}
