//! A swing with a commanded MR damper: each step takes the coil command
//! held over it, and the damper acts with the field level's mean over the
//! step ([`crate::field`]). The one implementation for every caller that
//! commands the damper step by step (a controller, an FMU).

use crate::field::{validate_command, MrField};
use crate::{
    Damper, ModelError, MrDamper, ShankState, StepReport, Swing, SwingConfig, ThighMotion,
};

/// A [`Swing`] whose MR damper follows a command through its field.
#[derive(Debug, Clone, PartialEq)]
pub struct CommandedSwing {
    swing: Swing,
    /// The damper with the field off.
    base: MrDamper,
    field: MrField,
    /// The field level now, in [0, 1].
    level: f64,
}

impl CommandedSwing {
    /// Starts a swing at `initial` whose damper is `config`'s MR damper (its
    /// field-off parameters) under `field`, the field at `level` (in [0, 1];
    /// the level a command held before the start would have settled to).
    pub fn new(
        config: SwingConfig,
        initial: ShankState,
        field: MrField,
        level: f64,
    ) -> Result<Self, ModelError> {
        let Damper::Mr(base) = config.damper else {
            return Err(ModelError::Unsupported(
                "a commanded damper is an MR damper: set the MR damper (damper = 1)",
            ));
        };
        field.validate()?;
        validate_command("field level", level)?;
        Ok(Self {
            swing: Swing::new(field.config_at(&config, level), initial)?,
            base,
            field,
            level,
        })
    }

    /// The swing (its state, events, configuration: the damper as in the
    /// last step).
    pub fn swing(&self) -> &Swing {
        &self.swing
    }

    /// The field level now, in [0, 1].
    pub fn level(&self) -> f64 {
        self.level
    }

    /// The damper at the field level now (what acts at this instant).
    pub fn damper_now(&self) -> MrDamper {
        self.field.damper(self.base, self.level)
    }

    /// The configuration with the damper at the field level now: the loads
    /// at this instant are this configuration's (the swing's own holds the
    /// last step's mean level).
    pub fn config_now(&self) -> SwingConfig {
        SwingConfig {
            damper: Damper::Mr(self.damper_now()),
            ..*self.swing.config()
        }
    }

    /// Advances by `dt` s with the command `command` (in [0, 1]) held: the
    /// damper at the field's mean level over the step, then the level at the
    /// step's end. On error nothing changes.
    pub fn step(
        &mut self,
        dt: f64,
        thigh: &impl ThighMotion,
        command: f64,
    ) -> Result<StepReport, ModelError> {
        self.step_from(self.swing.state().t, dt, thigh, command)
    }

    /// [`CommandedSwing::step`] from the caller's clock `t`, s
    /// ([`Swing::step_from`]).
    pub fn step_from(
        &mut self,
        t: f64,
        dt: f64,
        thigh: &impl ThighMotion,
        command: f64,
    ) -> Result<StepReport, ModelError> {
        validate_command("damper_command", command)?;
        let mean = self.field.mean_level(self.level, command, dt);
        let off = SwingConfig {
            damper: Damper::Mr(self.base),
            ..*self.swing.config()
        };
        let mut swing = self.swing.clone();
        swing.reconfigure(self.field.config_at(&off, mean))?;
        let report = swing.step_from(t, dt, thigh)?;
        self.swing = swing;
        self.level = self.field.level_after(self.level, command, dt);
        Ok(report)
    }
}
