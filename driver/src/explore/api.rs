//! The explorer's answers: the page's assets, `/api/config`, `/api/fits` and
//! `/api/simulate`, each a [`Reply`] (status, content type, body). Every
//! simulation goes through the driver's own
//! [`Evaluator`](crate::simulation::evaluator::Evaluator) (`Study::score`), never a copy
//! of the physics; nothing here knows about sockets (see `server`).

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde_json::{json, Value};

use super::limits::{limits, SCALE_LIMITS, WIDEN_LIMIT};
use super::request::{
    bad, convention_name, parse_query, ApiError, SimulateRequest, Source, GAIN_KEYS,
    PAGE_FIELD_C_O, PAGE_GAINS,
};
use crate::context::Context;
use crate::evidence::robustness::Acceptance;
use crate::fitting::record::previous_fits;
use crate::report::tables;
use crate::simulation::case::{Control, DamperKind, DamperParams, SwingCase, ThighChoice};
use crate::simulation::selectors;
use crate::simulation::study::STEP;
use crate::DriverError;
use swingknee_model::{Controller, MrField};

const PAGE: &str = include_str!("page.html");
const SCRIPT: &str = include_str!("page.js");
const PLOT_SCRIPT: &str = include_str!("plot.js");
const STYLE: &str = include_str!("page.css");

/// An answer: status, content type, body.
#[derive(Debug, Clone, PartialEq)]
pub struct Reply {
    /// HTTP status.
    pub status: u16,
    /// Content-Type header.
    pub content_type: &'static str,
    /// The body.
    pub body: Vec<u8>,
}

impl Reply {
    fn text(content_type: &'static str, body: &str) -> Self {
        Self {
            status: 200,
            content_type,
            body: body.as_bytes().to_vec(),
        }
    }

    fn json(status: u16, value: &Value) -> Self {
        Self {
            status,
            content_type: "application/json; charset=utf-8",
            body: value.to_string().into_bytes(),
        }
    }

    fn error(status: u16, message: impl Into<String>) -> Self {
        Self::json(status, &json!({ "error": message.into() }))
    }
}

/// The explorer: the shared context and where the last fit lives.
pub struct Explorer<'a> {
    context: &'a Context<'a>,
    fit_json: PathBuf,
    acceptance: Acceptance,
}

impl<'a> Explorer<'a> {
    /// The explorer over `context`, with the last fit read from `out`/fit.json.
    pub fn new(context: &'a Context<'a>, out: &Path) -> Self {
        Self {
            context,
            fit_json: out.join("fit.json"),
            acceptance: Acceptance::default(),
        }
    }

    /// Answers one request (`url` is the path with its query string). Never
    /// panics: a panic inside becomes a 500 with its message.
    pub fn handle(&self, method: &str, url: &str) -> Reply {
        if method != "GET" && method != "HEAD" {
            return Reply::error(405, format!("{method} is not supported: use GET"));
        }
        let (path, query) = url.split_once('?').unwrap_or((url, ""));
        match catch_unwind(AssertUnwindSafe(|| self.route(path, query))) {
            Ok(reply) => reply,
            Err(panic) => {
                let what = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "unknown panic".into());
                Reply::error(500, format!("internal error: {what}"))
            }
        }
    }

    fn route(&self, path: &str, query: &str) -> Reply {
        match path {
            "/" | "/index.html" => Reply::text("text/html; charset=utf-8", PAGE),
            "/explore.js" => Reply::text("text/javascript; charset=utf-8", SCRIPT),
            "/plot.js" => Reply::text("text/javascript; charset=utf-8", PLOT_SCRIPT),
            "/explore.css" => Reply::text("text/css; charset=utf-8", STYLE),
            "/api/config" => Reply::json(200, &self.config()),
            "/api/fits" => Reply::json(200, &self.fits()),
            "/api/simulate" => match parse_query(query).and_then(|q| self.simulate(&q)) {
                Ok(v) => Reply::json(200, &v),
                Err(e) => Reply::error(e.status, e.message),
            },
            "/favicon.ico" => Reply {
                status: 204,
                content_type: "image/x-icon",
                body: Vec::new(),
            },
            _ => Reply::error(
                404,
                format!("no such page {path:?}: try / or /api/simulate"),
            ),
        }
    }

    /// What the page needs to build its controls.
    pub fn config(&self) -> Value {
        let study = self.context.study;
        let dampers: serde_json::Map<String, Value> = [DamperKind::Mr, DamperKind::Hydraulic]
            .into_iter()
            .map(|k| {
                (
                    k.label().to_lowercase(),
                    json!({
                        "label": k.label(),
                        "names": k.parameter_names(),
                        "units": k.parameter_units(),
                        "table_1_bounds": k.table_1_bounds(),
                        "table_2": k.table_2(),
                        "limits": limits(k),
                        "non_negative": k.non_negative(),
                        "fmu_value": selectors::damper(k),
                    }),
                )
            })
            .collect();
        let n = &study.normal_metrics;
        json!({
            "dampers": dampers,
            "convention": convention_name(self.context.convention),
            "embedded": study.embedded,
            "heel_contact_s": study.heel_contact(),
            "window": [study.window.start, study.window.end],
            "widen_limit": WIDEN_LIMIT,
            "scale_limits": [SCALE_LIMITS.0, SCALE_LIMITS.1],
            "acceptance": self.acceptance,
            "normal_metrics": {
                "max_flexion_deg": n.max_flexion.to_degrees(),
                "swing_duration_s": n.swing_duration,
                "shank_velocity_at_0_3_s_rad_s": n.shank_velocity_at_0_3_s,
            },
            "fit_json": self.fit_json.display().to_string(),
            "controller": {
                "keys": GAIN_KEYS,
                "labels": ["base command", "flexion onset (rad)", "flexion gain (1/rad)", "extension onset (rad)", "extension gain (1/rad)"],
                "defaults": [PAGE_GAINS.base, PAGE_GAINS.flexion_onset, PAGE_GAINS.flexion_gain, PAGE_GAINS.extension_onset, PAGE_GAINS.extension_gain],
                "field_c_o": PAGE_FIELD_C_O,
            },
        })
    }

    /// The last fit of each damper, if `fit.json` has one.
    pub fn fits(&self) -> Value {
        let found = previous_fits(&self.fit_json);
        let of = |kind: DamperKind| {
            found
                .iter()
                .find(|(k, _)| *k == kind)
                .map(|(_, p)| tables::parameters_json(&DamperParams::new(kind, *p)))
        };
        json!({
            "path": self.fit_json.display().to_string(),
            "mr": of(DamperKind::Mr),
            "hydraulic": of(DamperKind::Hydraulic),
        })
    }

    /// The swing for the query's parameters, as the page plots it.
    pub fn simulate(&self, query: &[(String, String)]) -> Result<Value, ApiError> {
        let request = SimulateRequest::parse(query, self.context.convention)?;
        let study = self.context.study;
        let (a, f) = (request.amplitude, request.frequency);
        let thigh = match request.source {
            Source::Winter if study.embedded => ThighChoice::Winter {
                amplitude: a,
                frequency: f,
            },
            Source::Winter if a == 1.0 && f == 1.0 => study.measured_thigh(),
            Source::Winter => {
                return Err(bad(
                    "scaling the thigh motion of a --data gait file is not supported: \
                     use source=harmonic (Eq. (7)) or amplitude=1 and frequency=1",
                ))
            }
            Source::Harmonic => ThighChoice::Harmonic {
                amplitude: a,
                frequency: f,
            },
        };
        let heel_contact = study.heel_contact() / f;
        let mut case = if matches!(request.source, Source::Winter) && a == 1.0 && f == 1.0 {
            // Exactly the swing of `swingknee evaluate`.
            study.case(request.damper, request.convention)
        } else {
            SwingCase {
                damper: request.damper,
                convention: request.convention,
                thigh,
                initial: study.gait.toe_off_state(),
                t_end: heel_contact.max(study.window.end),
                step: STEP,
                control: None,
                spencer: None,
            }
        };
        case.control = request.control.map(|(gains, c_o_gain)| Control {
            field: MrField {
                c_o_gain,
                f_c_gain: 0.0,
                ..MrField::OFF
            },
            law: Controller::Phase(gains),
        });
        let started = Instant::now();
        let scored = study
            .score(self.context.evaluator, vec![case])
            .pop()
            .unwrap_or_else(|| Err(DriverError::Usage("no simulation result".into())))
            .map_err(|e| ApiError {
                status: 422,
                message: e.to_string(),
            })?;
        let seconds = started.elapsed().as_secs_f64();
        let (domain_start, domain_end) = study.normal.domain();
        let samples = &scored.trajectory.samples;
        let verdict = self.acceptance.judge(&scored.metrics, heel_contact);
        Ok(json!({
            "damper": request.damper.kind(),
            "parameters": tables::parameters_json(&request.damper),
            "convention": convention_name(request.convention),
            "source": request.source.name(),
            "controller": if request.control.is_some() { "phase" } else { "off" },
            "amplitude": a,
            "frequency": f,
            "heel_contact_s": heel_contact,
            "window": [study.window.start, study.window.end],
            "time": samples.iter().map(|s| s.t).collect::<Vec<_>>(),
            "knee_deg": samples.iter().map(|s| s.knee_angle.to_degrees()).collect::<Vec<_>>(),
            "normal_deg": samples
                .iter()
                .map(|s| (s.t >= domain_start && s.t <= domain_end)
                    .then(|| study.normal.knee(s.t)[0].to_degrees()))
                .collect::<Vec<_>>(),
            "damper_force": samples.iter().map(|s| s.damper_force).collect::<Vec<_>>(),
            "metrics": tables::metrics_json(&scored.metrics),
            "acceptable": verdict.is_ok(),
            "reason": verdict.err(),
            "simulation_ms": seconds * 1e3,
        }))
    }
}
