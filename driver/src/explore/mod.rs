//! `swingknee explore`: a local web page (served by the binary itself, on
//! 127.0.0.1) to move a damper's parameters, the force convention and the
//! thigh motion, and see the swing the FMU gives, its Table 3 metrics, the
//! objective of Eq. (6) and the acceptability verdict.
//!
//! The server is synchronous (`tiny_http`) and answers one request at a
//! time: a swing costs well under a millisecond, so there is nothing to gain
//! from concurrency, and every simulation goes through the driver's own
//! [`Evaluator`](crate::evaluator::Evaluator) (`Study::score`), never a copy
//! of the physics. The page (HTML, CSS, JavaScript; hand-drawn canvas plots)
//! is compiled into the binary, so the explorer works offline.
//!
//! Endpoints (all `GET`):
//! - `/`, `/explore.js`, `/explore.css`: the page;
//! - `/api/config`: dampers (names, units, Table 1 bounds, Table 2 values,
//!   the limits the server accepts), the normal metrics, the acceptance rule;
//! - `/api/fits`: the driver's last fit (`--out`/fit.json), re-read each time;
//! - `/api/simulate?damper=mr&c_o=..&f_c=..&f_o=..&convention=physical&source=winter&amplitude=1&frequency=1`:
//!   the swing's samples, metrics (`report::metrics_json`) and verdict;
//!   4xx with `{"error": "..."}` for a bad request.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde_json::{json, Value};
use swingknee_model::ForceConvention;

use crate::case::{DamperKind, DamperParams, SwingCase, ThighChoice};
use crate::context::{previous_fits, Context};
use crate::report;
use crate::robustness::Acceptance;
use crate::study::STEP;
use crate::DriverError;

const PAGE: &str = include_str!("page.html");
const SCRIPT: &str = include_str!("page.js");
const STYLE: &str = include_str!("page.css");

/// How far the server lets a parameter go: Table 1's range widened this many
/// times about its centre (lower bounds of non-negative parameters stay 0).
pub const WIDEN_LIMIT: f64 = 64.0;

/// The range accepted for the amplitude and frequency scale factors.
pub const SCALE_LIMITS: (f64, f64) = (0.1, 3.0);

/// Options of explore.
#[derive(Debug, Clone, clap::Args)]
pub struct ExploreArgs {
    /// TCP port on 127.0.0.1 (0: any free port; the URL is printed).
    #[arg(long, default_value_t = 0)]
    pub port: u16,
}

/// Whether each parameter of `kind` is physically non-negative (then its
/// lower bound never widens below 0).
pub fn non_negative(kind: DamperKind) -> [bool; 3] {
    match kind {
        DamperKind::Mr => [true, true, false],
        DamperKind::Hydraulic => [true, true, true],
    }
}

/// `range` widened `factor` times about its centre, floored at 0 when
/// `floor` (the page's "widen" button does the same).
pub fn widen((lo, hi): (f64, f64), factor: f64, floor: bool) -> (f64, f64) {
    let centre = 0.5 * (lo + hi);
    let half = 0.5 * (hi - lo) * factor;
    let lo = centre - half;
    (if floor { lo.max(0.0) } else { lo }, centre + half)
}

/// The values the server accepts for each parameter of `kind`.
pub fn limits(kind: DamperKind) -> [(f64, f64); 3] {
    let bounds = kind.table_1_bounds();
    let floor = non_negative(kind);
    [0, 1, 2].map(|i| widen(bounds[i], WIDEN_LIMIT, floor[i]))
}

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

/// A request that cannot be answered, with its status and message.
#[derive(Debug, Clone, PartialEq)]
pub struct ApiError {
    /// 400 (bad request) or 422 (the simulation failed).
    pub status: u16,
    /// One line for the page.
    pub message: String,
}

fn bad(message: impl Into<String>) -> ApiError {
    ApiError {
        status: 400,
        message: message.into(),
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
                        "non_negative": non_negative(k),
                        "fmu_value": k.fmu_value(),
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
        })
    }

    /// The last fit of each damper, if `fit.json` has one.
    pub fn fits(&self) -> Value {
        let found = previous_fits(&self.fit_json);
        let of = |kind: DamperKind| {
            found
                .iter()
                .find(|(k, _)| *k == kind)
                .map(|(_, p)| report::parameters_json(&DamperParams::new(kind, *p)))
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
        let case = if matches!(request.source, Source::Winter) && a == 1.0 && f == 1.0 {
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
            }
        };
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
            "parameters": report::parameters_json(&request.damper),
            "convention": convention_name(request.convention),
            "source": request.source.name(),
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
            "metrics": report::metrics_json(&scored.metrics),
            "acceptable": verdict.is_ok(),
            "reason": verdict.err(),
            "simulation_ms": seconds * 1e3,
        }))
    }
}

/// The thigh source of a request.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// Winter's data (thigh_source = 2).
    Winter,
    /// Eq. (7) (thigh_source = 3).
    Harmonic,
}

impl Source {
    fn name(self) -> &'static str {
        match self {
            Source::Winter => "winter",
            Source::Harmonic => "harmonic",
        }
    }
}

fn convention_name(c: ForceConvention) -> &'static str {
    match c {
        ForceConvention::Physical => "physical",
        ForceConvention::PaperLiteral => "literal",
    }
}

/// A checked `/api/simulate` query.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulateRequest {
    /// The damper and its parameters.
    pub damper: DamperParams,
    /// The force convention.
    pub convention: ForceConvention,
    /// The thigh source.
    pub source: Source,
    /// A_s.
    pub amplitude: f64,
    /// F_s.
    pub frequency: f64,
}

fn number(name: &str, text: &str) -> Result<f64, ApiError> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| bad(format!("{name} = {text:?} is not a number")))?;
    if !value.is_finite() {
        return Err(bad(format!("{name} = {text:?} is not a finite number")));
    }
    Ok(value)
}

impl SimulateRequest {
    /// Checks a decoded query; missing damper parameters take Table 2's
    /// values, a missing convention `default_convention`.
    pub fn parse(
        query: &[(String, String)],
        default_convention: ForceConvention,
    ) -> Result<Self, ApiError> {
        let get = |key: &str| {
            query
                .iter()
                .rev()
                .find(|(k, _)| k == key)
                .map(|(_, v)| v.as_str())
        };
        let kind = match get("damper").map(str::trim) {
            Some("mr") | Some("MR") => DamperKind::Mr,
            Some("hydraulic") => DamperKind::Hydraulic,
            None => return Err(bad("missing damper: use damper=mr or damper=hydraulic")),
            Some(other) => {
                return Err(bad(format!(
                    "unknown damper {other:?}: use mr or hydraulic"
                )))
            }
        };
        let names = kind.parameter_names();
        for (key, _) in query {
            let known = ["damper", "convention", "source", "amplitude", "frequency"];
            if !known.contains(&key.as_str()) && !names.contains(&key.as_str()) {
                return Err(bad(format!(
                    "unknown parameter {key:?} for the {} damper (its parameters: {})",
                    kind.label(),
                    names.join(", ")
                )));
            }
        }
        let limits = limits(kind);
        let units = kind.parameter_units();
        let mut values = kind.table_2();
        for i in 0..3 {
            if let Some(text) = get(names[i]) {
                values[i] = number(names[i], text)?;
            }
            let (lo, hi) = limits[i];
            if !(lo..=hi).contains(&values[i]) {
                return Err(bad(format!(
                    "{} = {} {} is out of range: the explorer accepts {lo} to {hi} {} \
                     (Table 1 widened {WIDEN_LIMIT} times)",
                    names[i], values[i], units[i], units[i]
                )));
            }
        }
        let convention = match get("convention").map(str::trim) {
            None => default_convention,
            Some("physical") => ForceConvention::Physical,
            Some("literal") => ForceConvention::PaperLiteral,
            Some(other) => {
                return Err(bad(format!(
                    "unknown convention {other:?}: use physical or literal"
                )))
            }
        };
        let source = match get("source").map(str::trim) {
            None | Some("winter") => Source::Winter,
            Some("harmonic") | Some("eq7") => Source::Harmonic,
            Some(other) => {
                return Err(bad(format!(
                    "unknown thigh source {other:?}: use winter or harmonic (Eq. (7))"
                )))
            }
        };
        let scale = |name: &str| -> Result<f64, ApiError> {
            let value = get(name).map_or(Ok(1.0), |t| number(name, t))?;
            let (lo, hi) = SCALE_LIMITS;
            if !(lo..=hi).contains(&value) {
                return Err(bad(format!(
                    "{name} scale {value} is out of range: use {lo} to {hi}"
                )));
            }
            Ok(value)
        };
        Ok(Self {
            damper: DamperParams::new(kind, values),
            convention,
            source,
            amplitude: scale("amplitude")?,
            frequency: scale("frequency")?,
        })
    }
}

/// `a=1&b=%20x` decoded into pairs (`+` is a space).
pub fn parse_query(query: &str) -> Result<Vec<(String, String)>, ApiError> {
    query
        .split('&')
        .filter(|s| !s.is_empty())
        .map(|item| {
            let (k, v) = item.split_once('=').unwrap_or((item, ""));
            Ok((percent_decode(k)?, percent_decode(v)?))
        })
        .collect()
}

fn percent_decode(text: &str) -> Result<String, ApiError> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'+' => out.push(b' '),
            b'%' => {
                let hex = text
                    .get(i + 1..i + 3)
                    .and_then(|h| u8::from_str_radix(h, 16).ok())
                    .ok_or_else(|| bad(format!("bad percent-encoding in {text:?}")))?;
                out.push(hex);
                i += 2;
            }
            b => out.push(b),
        }
        i += 1;
    }
    String::from_utf8(out).map_err(|_| bad(format!("{text:?} is not UTF-8")))
}

/// Serves the explorer on 127.0.0.1:`port` until the process is stopped;
/// `ready` gets the page's URL once the socket listens.
pub fn serve(explorer: &Explorer, port: u16, ready: impl FnOnce(&str)) -> Result<(), DriverError> {
    let cannot = |e: &dyn std::fmt::Display| {
        DriverError::Usage(format!(
            "cannot listen on 127.0.0.1:{port}: {e} (pass another --port, or 0 for any free one)"
        ))
    };
    let listener = std::net::TcpListener::bind(("127.0.0.1", port)).map_err(|e| cannot(&e))?;
    let addr = listener.local_addr().map_err(|e| cannot(&e))?;
    no_delay(&listener);
    let server = tiny_http::Server::from_listener(listener, None).map_err(|e| cannot(&e))?;
    ready(&format!("http://{addr}/"));
    for request in server.incoming_requests() {
        let reply = explorer.handle(request.method().as_str(), request.url());
        let mut response =
            tiny_http::Response::from_data(reply.body).with_status_code(reply.status);
        for (name, value) in [
            ("Content-Type", reply.content_type),
            ("Cache-Control", "no-store"),
        ] {
            if let Ok(h) = tiny_http::Header::from_bytes(name.as_bytes(), value.as_bytes()) {
                response.add_header(h);
            }
        }
        if let Err(e) = request.respond(response) {
            log::warn!("explore: could not answer a request: {e}");
        }
    }
    Ok(())
}

/// TCP_NODELAY on the listening socket, which Linux passes on to the
/// accepted ones. Without it, tiny_http's two writes per response (headers,
/// then body) meet Nagle's algorithm and the browser's delayed ACK, and every
/// answer waits about 40 ms.
#[cfg(target_os = "linux")]
fn no_delay(listener: &std::net::TcpListener) {
    use std::os::fd::AsRawFd;
    let one: libc::c_int = 1;
    // SAFETY: a valid socket descriptor owned by `listener`, which outlives
    // the call; the option value is a c_int of the size passed.
    let status = unsafe {
        libc::setsockopt(
            listener.as_raw_fd(),
            libc::IPPROTO_TCP,
            libc::TCP_NODELAY,
            std::ptr::from_ref(&one).cast(),
            std::mem::size_of::<libc::c_int>() as libc::socklen_t,
        )
    };
    if status != 0 {
        log::warn!("explore: cannot set TCP_NODELAY; answers may be delayed by ~40 ms");
    }
}

#[cfg(not(target_os = "linux"))]
fn no_delay(_: &std::net::TcpListener) {}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(s: &str) -> Vec<(String, String)> {
        parse_query(s).unwrap()
    }

    #[test]
    fn parses_and_refuses_queries() {
        let r = SimulateRequest::parse(
            &q("damper=mr&c_o=100&f_c=2&f_o=-50&convention=literal&source=harmonic&amplitude=0.8&frequency=1.1"),
            ForceConvention::Physical,
        )
        .unwrap();
        assert_eq!(
            r.damper,
            DamperParams::new(DamperKind::Mr, [100.0, 2.0, -50.0])
        );
        assert_eq!(r.convention, ForceConvention::PaperLiteral);
        assert_eq!(r.source, Source::Harmonic);
        assert_eq!((r.amplitude, r.frequency), (0.8, 1.1));
        let err = |s: &str| SimulateRequest::parse(&q(s), ForceConvention::Physical).unwrap_err();
        assert!(err("damper=x").message.contains("unknown damper"));
        assert!(err("damper=mr&c_o=NaN").message.contains("not a finite"));
        assert!(err("damper=mr&c_o=").message.contains("not a number"));
        assert!(err("damper=mr&c_o=-1").message.contains("out of range"));
        assert!(err("damper=mr&K=1").message.contains("unknown parameter"));
        assert!(err("damper=hydraulic&amplitude=9")
            .message
            .contains("out of range"));
        assert_eq!(q("a=%20b+c")[0].1, " b c");
        assert!(parse_query("a=%zz").is_err());
    }

    #[test]
    fn limits_widen_table_1() {
        assert_eq!(widen((0.0, 1000.0), 2.0, true), (0.0, 1500.0));
        assert_eq!(widen((-300.0, 250.0), 2.0, false), (-575.0, 525.0));
        let l = limits(DamperKind::Hydraulic);
        assert_eq!(l[0].0, 0.0);
        assert!(l[0].1 > 1500.0);
    }
}
