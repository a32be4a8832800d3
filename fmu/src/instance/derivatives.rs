//! fmi2GetDirectionalDerivative's checks, once for every model: the
//! unknowns are Real outputs or state derivatives, the knowns Real inputs or
//! continuous states (FMI 2.0 section 2.1.9: "the unknowns and knowns ...
//! of the ModelStructure"), the seed is finite, and so is the answer. The
//! model computes `J seed`.

use fmi_description::{Causality, VariableSpec};

use crate::model::{Direction, Model};
use crate::slave::{error, Failure, Outcome};

use super::Instance;

impl<M: Model> Instance<M> {
    /// The Real variable `vr`, if `role` allows it; else the reason.
    fn role(vr: u32, unknown: bool) -> Outcome<&'static VariableSpec> {
        let Some(v) = M::real_variable(vr) else {
            return error(format!("unknown Real value reference {vr}"));
        };
        let spec = M::SPEC;
        let ok = if unknown {
            v.causality == Causality::Output || spec.state_of_derivative(v.name).is_some()
        } else {
            v.causality == Causality::Input || spec.state(v.name).is_some()
        };
        if ok {
            Ok(v)
        } else if unknown {
            error(format!(
                "{} is not an unknown (an output or a state derivative)",
                v.name
            ))
        } else {
            error(format!(
                "{} is not a known (an input or a continuous state)",
                v.name
            ))
        }
    }

    pub(super) fn directional_derivative_of(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Outcome {
        let unknown_specs = unknowns
            .iter()
            .map(|&vr| Self::role(vr, true))
            .collect::<Outcome<Vec<_>>>()?;
        let known_specs = knowns
            .iter()
            .map(|&vr| Self::role(vr, false))
            .collect::<Outcome<Vec<_>>>()?;
        if let Some((k, v)) = seed.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return error(format!("dvKnown[{k}] = {v} is not finite"));
        }
        let d = &self.data;
        let mut buffer = vec![0.0; out.len()];
        d.model
            .directional_derivative(
                &self.fixed,
                &d.values,
                &d.experiment,
                &Direction {
                    unknowns: &unknown_specs,
                    knowns: &known_specs,
                    seed,
                },
                &mut buffer,
            )
            .map_err(Failure::Error)?;
        if let Some((k, v)) = buffer.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return error(format!(
                "the derivative of {} = {v} is not finite at t = {}",
                unknown_specs[k].name, d.experiment.time
            ));
        }
        out.copy_from_slice(&buffer);
        Ok(())
    }
}
