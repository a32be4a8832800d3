//! The `/api/simulate` query: decoded (`url::form_urlencoded`) and checked
//! into a [`SimulateRequest`], or refused with a 400 and a message that names
//! the parameter and the values it accepts.

use swingknee_model::{ForceConvention, PhaseGains};

use super::limits::{limits, SCALE_LIMITS, WIDEN_LIMIT};
use crate::simulation::case::{DamperKind, DamperParams};

/// The phase law's query keys, in [`PhaseGains`]' order.
pub const GAIN_KEYS: [&str; 5] = [
    "base_command",
    "flexion_onset",
    "flexion_gain",
    "extension_onset",
    "extension_gain",
];

/// The phase law the page starts from: the illustrative gains of
/// systems/control/ (docs/study.md, section 8, fits its own).
pub const PAGE_GAINS: PhaseGains = PhaseGains {
    base: 0.05,
    flexion_onset: 0.7,
    flexion_gain: 5.0,
    extension_onset: 0.5,
    extension_gain: 2.0,
};

/// The field's default c_o gain on the page, N s/m: Table 1's c_o range.
pub const PAGE_FIELD_C_O: f64 = 1000.0;

/// A request that cannot be answered, with its status and message.
#[derive(Debug, Clone, PartialEq)]
pub struct ApiError {
    /// 400 (bad request) or 422 (the simulation failed).
    pub status: u16,
    /// One line for the page.
    pub message: String,
}

/// A 400 with `message`.
pub fn bad(message: impl Into<String>) -> ApiError {
    ApiError {
        status: 400,
        message: message.into(),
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
    /// The name the page and the query use.
    pub fn name(self) -> &'static str {
        match self {
            Source::Winter => "winter",
            Source::Harmonic => "harmonic",
        }
    }
}

/// The name the page and the query use for a convention.
pub fn convention_name(c: ForceConvention) -> &'static str {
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
    /// The phase law commanding the MR damper, and the field's c_o gain
    /// (N s/m), when `controller=phase`: the damper's parameters are then
    /// its field-off ones.
    pub control: Option<(PhaseGains, f64)>,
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
            let known = [
                "damper",
                "convention",
                "source",
                "amplitude",
                "frequency",
                "controller",
                "field_c_o",
            ];
            let key = key.as_str();
            if !known.contains(&key) && !names.contains(&key) && !GAIN_KEYS.contains(&key) {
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
        let control =
            match get("controller").map(str::trim) {
                None | Some("off") => None,
                Some("phase") if kind == DamperKind::Mr => Some(phase_law(&get)?),
                Some("phase") => return Err(bad(
                    "the controller commands the MR damper: use damper=mr with controller=phase",
                )),
                Some(other) => {
                    return Err(bad(format!(
                        "unknown controller {other:?}: use off or phase"
                    )))
                }
            };
        Ok(Self {
            damper: DamperParams::new(kind, values),
            convention,
            source,
            amplitude: scale("amplitude")?,
            frequency: scale("frequency")?,
            control,
        })
    }
}

/// The phase law's gains and the field's c_o gain of a query (missing ones:
/// the page's defaults), checked as SwingController.fmu checks them.
fn phase_law<'a>(get: &impl Fn(&str) -> Option<&'a str>) -> Result<(PhaseGains, f64), ApiError> {
    let d = PAGE_GAINS;
    let mut x = [
        d.base,
        d.flexion_onset,
        d.flexion_gain,
        d.extension_onset,
        d.extension_gain,
    ];
    for (v, key) in x.iter_mut().zip(GAIN_KEYS) {
        if let Some(text) = get(key) {
            *v = number(key, text)?;
        }
    }
    let gains = PhaseGains {
        base: x[0],
        flexion_onset: x[1],
        flexion_gain: x[2],
        extension_onset: x[3],
        extension_gain: x[4],
    };
    swingknee_model::Controller::Phase(gains)
        .validate()
        .map_err(|e| bad(e.to_string()))?;
    let field = get("field_c_o").map_or(Ok(PAGE_FIELD_C_O), |t| number("field_c_o", t))?;
    let (lo, hi) = limits(DamperKind::Mr)[0];
    if !(lo..=hi).contains(&field) {
        return Err(bad(format!(
            "field_c_o = {field} N s/m is out of range: the explorer accepts {lo} to {hi} N s/m"
        )));
    }
    Ok((gains, field))
}

/// `a=1&b=%20x` decoded into pairs (`+` is a space). A `%` not followed by
/// two hex digits is refused rather than passed through as text, so a
/// mistyped value is reported instead of read as something else.
pub fn parse_query(query: &str) -> Result<Vec<(String, String)>, ApiError> {
    let bytes = query.as_bytes();
    if let Some(i) = (0..bytes.len()).find(|&i| {
        bytes[i] == b'%'
            && !(bytes.get(i + 1).is_some_and(u8::is_ascii_hexdigit)
                && bytes.get(i + 2).is_some_and(u8::is_ascii_hexdigit))
    }) {
        let end = (i + 3).min(query.len());
        return Err(bad(format!(
            "bad percent-encoding {:?} in the query",
            query.get(i..end).unwrap_or("%")
        )));
    }
    Ok(url::form_urlencoded::parse(query.as_bytes())
        .map(|(k, v)| (k.into_owned(), v.into_owned()))
        .collect())
}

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
        let c = SimulateRequest::parse(
            &q("damper=mr&controller=phase&flexion_gain=7&field_c_o=500"),
            ForceConvention::Physical,
        )
        .unwrap();
        let (gains, field) = c.control.unwrap();
        assert_eq!(
            (gains.flexion_gain, gains.base, field),
            (7.0, PAGE_GAINS.base, 500.0)
        );
        assert!(err("damper=hydraulic&controller=phase")
            .message
            .contains("MR damper"));
        assert!(err("damper=mr&controller=pid")
            .message
            .contains("unknown controller"));
        assert!(err("damper=mr&controller=phase&base_command=2")
            .message
            .contains("base_command"));
        assert!(err("damper=mr&controller=phase&field_c_o=-1")
            .message
            .contains("out of range"));
        assert!(
            SimulateRequest::parse(&q("damper=mr&controller=off"), ForceConvention::Physical)
                .unwrap()
                .control
                .is_none()
        );
        assert_eq!(q("a=%20b+c")[0].1, " b c");
        assert!(parse_query("a=%zz").is_err());
        assert!(parse_query("a=%2").is_err());
        assert_eq!(
            q("c_o=1e2&f_o=-5%2E5"),
            [("c_o".into(), "1e2".into()), ("f_o".into(), "-5.5".into())]
        );
    }
}
