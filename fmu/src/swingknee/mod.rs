//! The SwingKnee model: the knee's swing under a thigh motion (the inputs
//! or a built-in source), its outputs and their loads. What every model
//! shares (lifecycle, value store, checks, FMU state) is the FMI layer's
//! ([`crate::instance`]); no FFI and no C function names here.

mod exchange;
mod jacobian;
mod motion;
mod outputs;
pub mod settings;
mod snapshot;
pub mod variables;

use fmi_description::{ModelSpec, VariableSpec};
use std::cell::OnceCell;
use std::sync::OnceLock;
use swingknee_model::{AngleHistory, GaitTable, ShankState, Swing, ThighInputs, ThighMotion};

use crate::lifecycle::{Experiment, Interface};
use crate::model::{Direction, EventUpdate, Model, StepEnd, StepNote};
use crate::slot;
use crate::snapshot::{Reader, Writer};
use crate::sources::Sources;
use crate::user_gait::{self, UserGait};
use crate::values::Values;
use exchange::Exchange;
use outputs::load_output;
pub use outputs::LoadsCache;
use settings::{Settings, ThighSource};
use variables::MODEL;

/// The GUID of SwingKnee's interface (a hash of its variable table).
pub fn guid() -> &'static str {
    static GUID: OnceLock<String> = OnceLock::new();
    GUID.get_or_init(|| fmi_description::guid(&MODEL))
}

pub(super) const KNEE_ANGLE: usize = slot!("knee_angle");
pub(super) const SHANK_ANGLE: usize = slot!("shank_angle");
pub(super) const SHANK_ANGULAR_VELOCITY: usize = slot!("shank_angular_velocity");
pub(super) const DAMPER_LENGTH: usize = slot!("damper_length");
pub(super) const DAMPER_VELOCITY: usize = slot!("damper_velocity");
pub(super) const DAMPER_FORCE: usize = slot!("damper_force");
pub(super) const KNEE_TORQUE: usize = slot!("knee_torque");
pub(super) const STOP_FORCE: usize = slot!("stop_force");
pub(super) const KNEE_FORCE_X: usize = slot!("knee_force_x");
pub(super) const KNEE_FORCE_Y: usize = slot!("knee_force_y");
pub(super) const KNEE_MOMENT_ON_THIGH: usize = slot!("knee_moment_on_thigh");
pub(super) const HIP_TORQUE: usize = slot!("hip_torque");
const DAMPER_COMMAND: usize = slot!("damper_command");
const FIELD_LEVEL: usize = slot!("field_level");
pub(super) const DER_SHANK_ANGLE: usize = slot!("der(shank_angle)");
pub(super) const DER_SHANK_ANGULAR_VELOCITY: usize = slot!("der(shank_angular_velocity)");
pub(super) const DAMPER_DEFLECTION: usize = slot!("damper_deflection");
pub(super) const DAMPER_HYSTERESIS: usize = slot!("damper_hysteresis");
pub(super) const DER_DAMPER_DEFLECTION: usize = slot!("der(damper_deflection)");
pub(super) const DER_DAMPER_HYSTERESIS: usize = slot!("der(damper_hysteresis)");
pub(crate) const GAIT_FILE: usize = slot!("gait_file");

/// The five thigh inputs in value-reference order.
const INPUTS: [usize; 5] = [
    slot!("thigh_angle"),
    slot!("thigh_angular_velocity"),
    slot!("thigh_angular_acceleration"),
    slot!("hip_acceleration_x"),
    slot!("hip_acceleration_y"),
];

/// SwingKnee's state besides its values: what the values mean, the input
/// derivatives, the estimator's history and the swing.
#[derive(Debug, Clone, PartialEq)]
pub struct SwingKnee {
    /// The values' checked meaning, kept in step with them.
    pub settings: Settings,
    /// The commanded MR damper's field level now, in [0, 1]
    /// ([`swingknee_model::field`]).
    pub field_level: f64,
    /// Input derivatives of order 1 and 2 (fmi2SetRealInputDerivatives), per input.
    pub input_derivatives: [[f64; 2]; 5],
    /// Whether the master gave derivatives of thigh_angle for the next step.
    pub angle_derivatives_given: bool,
    /// Communication-point thigh angles, for the estimator.
    pub history: AngleHistory,
    /// The swing, from fmi2ExitInitializationMode on.
    pub swing: Option<Swing>,
    /// Model Exchange's record (the stop's held phase, the last accepted
    /// point), from fmi2ExitInitializationMode on; None in Co-Simulation.
    pub exchange: Option<Exchange>,
    /// The user's gait file, if `gait_file` names one: its motions replace
    /// the resources' for the built-in thigh sources.
    pub gait: Option<UserGait>,
    /// The outputs' loads.
    pub loads: LoadsCache,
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

/// The event to log when `swing` has just reached full extension (it had
/// not before, `was_extended` false).
pub fn extension_note(was_extended: bool, swing: &Swing) -> Option<StepNote> {
    let f = swing.events().full_extension.filter(|_| !was_extended)?;
    Some(StepNote::Event(format!(
        "full extension at t = {:.6} s, shank angular velocity {:.4} rad/s",
        f.t, f.shank_angular_velocity
    )))
}

/// The five thigh inputs' values.
fn inputs(values: &Values) -> [f64; 5] {
    INPUTS.map(|i| values.reals[i])
}

impl SwingKnee {
    /// The shank's state: the swing's, or the initial one before it starts.
    fn shank(&self) -> ShankState {
        self.swing
            .as_ref()
            .map_or(self.settings.initial, |s| s.state())
    }

    /// Gives `swing` the configuration a step by `h` integrates with: the MR
    /// damper at the field's mean level over the step, the command held
    /// ([`swingknee_model::MrField::mean_level`]). Nothing to do (and no
    /// cost on every step) while the field does not act.
    fn configure_step(&self, swing: &mut Swing, values: &Values, h: f64) -> Result<(), String> {
        let field = &self.settings.field;
        if !field.acts() {
            return Ok(());
        }
        let mean = field.mean_level(self.field_level, values.reals[DAMPER_COMMAND], h);
        swing
            .reconfigure(self.settings.config_at(mean))
            .map_err(|e| e.to_string())
    }

    /// Marks the loads as out of date.
    fn changed(&mut self) {
        self.loads = LoadsCache::default();
    }
}

impl Model for SwingKnee {
    type Fixed = Sources;

    const SPEC: &'static ModelSpec = &MODEL;
    const DOCUMENTATION: Option<&'static str> = Some(include_str!("documentation.html"));
    const TERMINALS: &'static [fmi_description::fmi3::TerminalSpec] =
        &[crate::table::THIGH_MOTION, variables::LIMB_LOADS];
    fn guid() -> &'static str {
        guid()
    }
    fn real_variable(vr: u32) -> Option<&'static VariableSpec> {
        variables::real_variable(vr)
    }
    fn fixed(gait: &GaitTable) -> Result<Sources, String> {
        Sources::new(gait)
    }
    fn new(values: &Values) -> Self {
        Self {
            settings: Settings::from_values(values, 0.0)
                .expect("the table's start values are valid (tested)"),
            field_level: values.reals[DAMPER_COMMAND],
            input_derivatives: [[0.0; 2]; 5],
            angle_derivatives_given: false,
            history: AngleHistory::default(),
            swing: None,
            exchange: None,
            gait: None,
            loads: LoadsCache::default(),
        }
    }
    fn parameters_changed(&mut self, values: &Values, e: &Experiment) -> Result<(), String> {
        let gait = user_gait::for_value(&self.gait, &values.strings[GAIT_FILE])?;
        let settings = Settings::from_values(values, e.start_time)?;
        if self.exchange.is_some() {
            exchange::check_settings(&settings)?;
        }
        if let Some(swing) = self.swing.as_mut() {
            swing
                .reconfigure(settings.config_at(self.field_level))
                .map_err(|e| e.to_string())?;
        }
        self.settings = settings;
        self.gait = gait;
        self.changed();
        Ok(())
    }
    fn invalidate(&mut self) {
        self.changed();
    }
    fn start(&mut self, sources: &Sources, values: &Values, e: &Experiment) -> Result<(), String> {
        let sources = user_gait::sources(&self.gait, sources);
        let settings = Settings::from_values(values, e.start_time)?;
        // The field starts settled at the command of initialization.
        let field_level = values.reals[DAMPER_COMMAND];
        let swing = Swing::new(settings.config_at(field_level), settings.initial)
            .map_err(|e| e.to_string())?;
        let exchange = match e.interface {
            Interface::CoSimulation => None,
            Interface::ModelExchange => {
                exchange::check_settings(&settings)?;
                let thigh = self.thigh_at(sources, &inputs(values), e.time);
                Some(Exchange::start(&settings, &thigh, settings.initial))
            }
        };
        self.settings = settings;
        self.field_level = field_level;
        self.swing = Some(swing);
        self.exchange = exchange;
        self.changed();
        Ok(())
    }
    fn output(
        &self,
        sources: &Sources,
        values: &Values,
        e: &Experiment,
        spec: &VariableSpec,
    ) -> Result<f64, String> {
        let sources = user_gait::sources(&self.gait, sources);
        let shank = self.shank();
        let loads = || self.loads(sources, values, e.time);
        let vr = spec.value_reference as usize;
        Ok(match vr {
            SHANK_ANGLE => shank.shank_angle,
            SHANK_ANGULAR_VELOCITY | DER_SHANK_ANGLE => shank.shank_angular_velocity,
            DAMPER_DEFLECTION => shank.damper.deflection,
            DAMPER_HYSTERESIS => shank.damper.hysteresis,
            FIELD_LEVEL => self.field_level,
            _ => load_output(loads(), vr)
                .ok_or_else(|| format!("output {} is not computed", spec.name))?,
        })
    }
    fn set_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<(), String> {
        let input = INPUTS
            .iter()
            .position(|&i| i as u32 == vr)
            .ok_or_else(|| format!("value reference {vr} is not a Real input"))?;
        if !(1..=2).contains(&order) {
            return Err(format!("order {order} is not supported (1 or 2)"));
        }
        self.input_derivatives[input][order as usize - 1] = value;
        self.angle_derivatives_given |= input == 0;
        self.changed();
        Ok(())
    }
    /// The knee's first full extension, if a step by `h` would reach it: the
    /// step taken on a copy of the swing, with the motion the step would use.
    fn next_event(
        &self,
        sources: &Sources,
        values: &Values,
        e: &Experiment,
        h: f64,
    ) -> Result<Option<f64>, String> {
        let Some(swing) = self.swing.as_ref() else {
            return Ok(None);
        };
        if swing.events().full_extension.is_some() {
            return Ok(None);
        }
        let sources = user_gait::sources(&self.gait, sources);
        let (t, v) = (e.time, inputs(values));
        let history = self.history_at(t, v[0]);
        let motion = self.motion(sources, &v, &history, t);
        let mut ahead = swing.clone();
        self.configure_step(&mut ahead, values, h)?;
        ahead.step_from(t, h, &motion).map_err(|e| e.to_string())?;
        Ok(ahead.events().full_extension.map(|f| f.t))
    }
    fn step(
        &mut self,
        sources: &Sources,
        values: &mut Values,
        e: &Experiment,
        h: f64,
    ) -> Result<Vec<StepNote>, String> {
        let sources = user_gait::sources(&self.gait, sources);
        let (t, v) = (e.time, inputs(values));
        let history = self.history_at(t, v[0]);
        let mut swing = self
            .swing
            .clone()
            .ok_or("the swing has not been initialized")?;
        let was_extended = swing.events().full_extension.is_some();
        self.configure_step(&mut swing, values, h)?;
        // The motion at the end of the step is taken at the master's time
        // t + h (the swing's own clock, t plus the substeps, may differ from
        // it in the last bit); the step's report has it when they agree.
        let end = {
            let motion = self.motion(sources, &v, &history, t);
            let report = swing.step_from(t, h, &motion).map_err(|e| e.to_string())?;
            if report.state.t == t + h {
                report.thigh
            } else {
                motion.at(t + h)
            }
        };
        // The step is made the instance's, the previous swing, history and
        // input derivatives kept to put back should its outputs not be finite.
        let field = &self.settings.field;
        let level = field.level_after(self.field_level, values.reals[DAMPER_COMMAND], h);
        let previous = (
            self.swing.replace(swing),
            std::mem::replace(&mut self.history, history),
            std::mem::take(&mut self.input_derivatives),
            std::mem::replace(&mut self.angle_derivatives_given, false),
            std::mem::replace(&mut self.field_level, level),
        );
        // (The loads' field itself: `sources` borrows the gait.)
        self.loads = LoadsCache::default();
        // With thigh_source = inputs the inputs now hold the motion the step
        // integrated to, extrapolated to its end (canInterpolateInputs), until
        // the master sets them: the outputs read before then are those of
        // that motion, and knee_angle = thigh_angle - shank_angle holds
        // whenever it is read (docs/reliability.md, "Outputs between steps").
        // A built-in motion is the step's own at t + h.
        let (end_inputs, l) = match self.settings.source {
            ThighSource::Inputs => {
                let fields = end_fields(&end);
                (fields, self.loads_at(sources, &fields, t + h))
            }
            ThighSource::Builtin(_) => (v, self.loads_with(&end)),
        };
        let k = l.knee;
        let finite = [k.knee_angle, k.damper_force, k.stop_force, k.knee_torque]
            .iter()
            .chain(&end_fields(&end))
            .all(|v| v.is_finite());
        if !finite {
            (
                self.swing,
                self.history,
                self.input_derivatives,
                self.angle_derivatives_given,
                self.field_level,
            ) = previous;
            return Err("the outputs are no longer finite".into());
        }
        let mut notes: Vec<StepNote> = self
            .swing
            .as_ref()
            .and_then(|s| extension_note(was_extended, s))
            .into_iter()
            .collect();
        if let ThighSource::Builtin(_) = self.settings.source {
            let f = self.settings.frequency;
            notes.extend(sources.leaves_the_data(f, t, t + h).map(StepNote::Warning));
        }
        self.loads = LoadsCache(OnceCell::from(l));
        for (slot, v) in INPUTS.iter().zip(end_inputs) {
            values.reals[*slot] = v;
        }
        Ok(notes)
    }
    fn continuous_states(&self, x: &mut [f64]) {
        let s = self.shank();
        x.copy_from_slice(&[
            s.shank_angle,
            s.shank_angular_velocity,
            s.damper.deflection,
            s.damper.hysteresis,
        ]);
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        self.set_states(x)
    }
    fn nominals(x: &mut [f64]) {
        // The swing's scales: about a radian, several rad/s, and the
        // Spencer damper's millimetres (its hysteretic variable saturates
        // at 6.4 mm with Spencer's shape).
        x.copy_from_slice(&[1.0, 5.0, 1e-2, 1e-2]);
    }
    fn derivatives(
        &self,
        sources: &Sources,
        values: &Values,
        e: &Experiment,
        dx: &mut [f64],
    ) -> Result<(), String> {
        let sources = user_gait::sources(&self.gait, sources);
        let l = self.loads(sources, values, e.time);
        dx.copy_from_slice(&[
            self.shank().shank_angular_velocity,
            l.knee.shank_angular_acceleration,
            l.knee.damper_state_rate.deflection,
            l.knee.damper_state_rate.hysteresis,
        ]);
        Ok(())
    }
    fn event_indicators(
        &self,
        sources: &Sources,
        values: &Values,
        e: &Experiment,
        z: &mut [f64],
    ) -> Result<(), String> {
        let sources = user_gait::sources(&self.gait, sources);
        z[0] = self.loads(sources, values, e.time).knee.knee_angle;
        Ok(())
    }
    fn update_discrete_states(
        &mut self,
        sources: &Sources,
        values: &Values,
        e: &Experiment,
    ) -> Result<EventUpdate, String> {
        // (A handle of its own: `accept` changes `self`.)
        let gait = self.gait.clone();
        let sources = user_gait::sources(&gait, sources);
        let notes = self.accept(sources, values, e, true).notes;
        Ok(EventUpdate {
            notes,
            ..EventUpdate::default()
        })
    }
    fn completed_integrator_step(
        &mut self,
        sources: &Sources,
        values: &Values,
        e: &Experiment,
    ) -> StepEnd {
        // (A handle of its own: `accept` changes `self`.)
        let gait = self.gait.clone();
        let sources = user_gait::sources(&gait, sources);
        self.accept(sources, values, e, false)
    }
    fn directional_derivative(
        &self,
        sources: &Sources,
        values: &Values,
        e: &Experiment,
        direction: &Direction,
        out: &mut [f64],
    ) -> Result<(), String> {
        let sources = user_gait::sources(&self.gait, sources);
        jacobian::directional_derivative(self, sources, values, e.time, direction, out)
    }
    fn write(&self, w: &mut Writer) {
        snapshot::write(w, self);
    }
    fn read(r: &mut Reader, values: &Values, e: &Experiment) -> Result<Self, String> {
        snapshot::read(r, values, e)
    }
}
