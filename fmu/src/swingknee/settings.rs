//! From the variables' values to the model's configuration, with the physical
//! range checks: the one place that knows what each parameter means.

use crate::slot;
use crate::sources::Builtin;
use crate::values::Values;
use swingknee_model::loads::ThighParams;
use swingknee_model::{
    Damper, DamperState, ExtensionStop, ForceConvention, HydraulicDamper, Integrator, LegParams,
    MrDamper, MrField, ShankState, SpencerDamper, SwingConfig,
};

/// Where the thigh motion comes from (`thigh_source`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ThighSource {
    /// The five inputs.
    Inputs,
    /// A built-in motion.
    Builtin(Builtin),
}

/// How the thigh's velocity and acceleration are obtained (`thigh_derivatives`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DerivativeMode {
    /// From the velocity and acceleration inputs.
    Inputs,
    /// Estimated from thigh_angle.
    Estimated,
}

/// Everything the values mean, checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// The model's configuration, the MR damper's field off.
    pub config: SwingConfig,
    /// The commanded MR damper's field (no effect while its gains are 0).
    pub field: MrField,
    /// The thigh's mass properties (for the hip torque).
    pub thigh: ThighParams,
    /// The thigh source.
    pub source: ThighSource,
    /// The derivative mode.
    pub derivatives: DerivativeMode,
    /// A_s.
    pub amplitude: f64,
    /// F_s.
    pub frequency: f64,
    /// The shank's state at the start time.
    pub initial: ShankState,
}

impl Settings {
    /// The checked meaning of `values`, or a message naming the first
    /// variable out of its physical range and its value.
    pub fn from_values(values: &Values, start_time: f64) -> Result<Self, String> {
        macro_rules! r {
            ($name:literal) => {
                values.reals[slot!($name)]
            };
        }
        let mr = MrDamper {
            c_o: r!("c_o"),
            f_c: r!("f_c"),
            f_o: r!("f_o"),
        };
        let hydraulic = HydraulicDamper {
            k: r!("K"),
            l_o: r!("l_o"),
            c: r!("C"),
        };
        let spencer = SpencerDamper {
            c0: r!("spencer_c0"),
            k0: r!("spencer_k0"),
            c1: r!("spencer_c1"),
            k1: r!("spencer_k1"),
            x0: r!("spencer_x0"),
            alpha: r!("spencer_alpha"),
            gamma: r!("spencer_gamma"),
            beta: r!("spencer_beta"),
            a: r!("spencer_A"),
            n: r!("spencer_n"),
        };
        // Every damper's parameters are checked, whichever acts, so that a bad
        // value is reported when it is set rather than when the damper changes.
        for d in [
            Damper::Mr(mr),
            Damper::Hydraulic(hydraulic),
            Damper::Spencer(spencer),
        ] {
            d.validate().map_err(|e| e.to_string())?;
        }
        let damper = match values.integers[DAMPER] {
            1 => Damper::Mr(mr),
            2 => Damper::Hydraulic(hydraulic),
            _ => Damper::Spencer(spencer),
        };
        let convention = match values.integers[CONVENTION] {
            1 => ForceConvention::Physical,
            _ => ForceConvention::PaperLiteral,
        };
        let config = SwingConfig {
            leg: LegParams {
                l1: r!("l1"),
                m2: r!("m2"),
                a2: r!("a2"),
                i2: r!("I2"),
                s: r!("s"),
                b: r!("b"),
                g: r!("g"),
            },
            damper,
            convention,
            stop: ExtensionStop {
                enabled: values.booleans[STOP_ENABLED],
                stiffness: r!("stop_stiffness"),
                damping: r!("stop_damping"),
                lever_arm: r!("stop_lever_arm"),
            },
            friction_velocity: r!("friction_velocity"),
            max_substep: r!("max_substep"),
            integrator: match values.integers[INTEGRATOR] {
                1 => Integrator::Adaptive {
                    tolerance: r!("tolerance"),
                },
                _ => Integrator::FixedRk4,
            },
        };
        config.validate().map_err(|e| e.to_string())?;
        let field = MrField {
            c_o_gain: r!("field_c_o"),
            f_c_gain: r!("field_f_c"),
            saturation: r!("field_saturation"),
            time_constant: r!("field_time_constant"),
        };
        field.validate().map_err(|e| e.to_string())?;
        let thigh = ThighParams {
            m1: r!("m1"),
            a1: r!("a1"),
            i1: r!("I1"),
        };
        for (name, v, positive) in [
            ("m1", thigh.m1, true),
            ("a1", thigh.a1, false),
            ("I1", thigh.i1, true),
        ] {
            let ok = v.is_finite() && if positive { v > 0.0 } else { v >= 0.0 };
            if !ok {
                let rule = if positive { "> 0" } else { ">= 0" };
                return Err(format!(
                    "{name} = {v} is invalid: must be finite and {rule}"
                ));
            }
        }
        for (name, v) in [
            ("amplitude_scale", r!("amplitude_scale")),
            ("frequency_scale", r!("frequency_scale")),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v} is invalid: must be finite and > 0"));
            }
        }
        let source = match values.integers[SOURCE] {
            1 => ThighSource::Inputs,
            2 => ThighSource::Builtin(Builtin::Winter),
            _ => ThighSource::Builtin(Builtin::Harmonic),
        };
        let derivatives = match values.integers[DERIVATIVES] {
            1 => DerivativeMode::Inputs,
            _ => DerivativeMode::Estimated,
        };
        Ok(Settings {
            config,
            field,
            thigh,
            source,
            derivatives,
            amplitude: r!("amplitude_scale"),
            frequency: r!("frequency_scale"),
            initial: ShankState {
                t: start_time,
                shank_angle: r!("shank_angle_start"),
                shank_angular_velocity: r!("shank_angular_velocity_start"),
                damper: DamperState::RELAXED,
            },
        })
    }

    /// The configuration with the MR damper at field level `level` (the
    /// configuration itself for the hydraulic and the Spencer damper, which
    /// the field does not command).
    pub fn config_at(&self, level: f64) -> SwingConfig {
        self.field.config_at(&self.config, level)
    }
}

const DAMPER: usize = slot!("damper");
const CONVENTION: usize = slot!("force_convention");
const SOURCE: usize = slot!("thigh_source");
const DERIVATIVES: usize = slot!("thigh_derivatives");
const STOP_ENABLED: usize = slot!("stop_enabled");
const INTEGRATOR: usize = slot!("integrator");

#[cfg(test)]
mod tests {
    use super::*;
    use crate::swingknee::variables::MODEL;

    #[test]
    fn start_values_are_valid_and_mean_the_papers_setup() {
        let s = Settings::from_values(&Values::start(&MODEL), 0.0).unwrap();
        assert_eq!(s.config.damper, Damper::Mr(MrDamper::TABLE_2));
        assert_eq!(s.source, ThighSource::Inputs);
        assert_eq!(s.config, SwingConfig::default());
    }

    #[test]
    fn out_of_range_values_are_named() {
        let mut v = Values::start(&MODEL);
        v.reals[slot!("m2")] = -1.0;
        assert_eq!(
            Settings::from_values(&v, 0.0).unwrap_err(),
            "m2 = -1 is invalid: must be finite and > 0"
        );
        // The bounds themselves: 0 is refused where a value must be > 0,
        // taken where it may be 0 (a1).
        for (name, zero_ok) in [
            ("m1", false),
            ("I1", false),
            ("a1", true),
            ("amplitude_scale", false),
            ("frequency_scale", false),
        ] {
            let mut v = Values::start(&MODEL);
            v.reals[MODEL.by_name(name).unwrap().value_reference as usize] = 0.0;
            let got = Settings::from_values(&v, 0.0);
            assert_eq!(got.is_ok(), zero_ok, "{name} = 0");
            if !zero_ok {
                assert!(got
                    .unwrap_err()
                    .starts_with(&format!("{name} = 0 is invalid")));
            }
        }
        let damper = MODEL.by_name("damper").unwrap();
        assert!(crate::values::check_integer(damper, 3).is_ok());
        assert!(crate::values::check_integer(damper, 4)
            .unwrap_err()
            .contains("damper = 4 is invalid"));
    }
}
