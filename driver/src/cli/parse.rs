//! The value syntaxes of the flags ("A:B", "LOW:HIGH:STEP", "NAME=VALUE,...",
//! "NAME=LOW:HIGH,...", "TO:HC,..."), parsed into typed values with a
//! one-line error that names the flag and an example.

use swingknee_model::Window;

use crate::request::{Bounds, DamperOverrides};
use crate::simulation::case::DamperKind;
use crate::DriverError;

/// "TO:HC,TO:HC" frame pairs.
pub fn parse_events(text: &str) -> Result<Vec<(usize, usize)>, DriverError> {
    text.split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|item| {
            let bad = || {
                DriverError::Usage(format!(
                    "--events item {item:?} must be TOE_OFF:HEEL_CONTACT frame numbers, e.g. 70:97"
                ))
            };
            let (a, b) = item.split_once(':').ok_or_else(bad)?;
            Ok((
                a.trim().parse().map_err(|_| bad())?,
                b.trim().parse().map_err(|_| bad())?,
            ))
        })
        .collect()
}

/// "A:B" as a window.
pub fn parse_window(text: &str) -> Result<Window, DriverError> {
    let bad = || {
        DriverError::Usage(format!(
            "--window {text:?} must be START:END in seconds, e.g. 0:0.344"
        ))
    };
    let (a, b) = text.split_once(':').ok_or_else(bad)?;
    let (start, end): (f64, f64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if !(start.is_finite() && end.is_finite() && start < end) {
        return Err(bad());
    }
    Ok(Window { start, end })
}

/// "LOW:HIGH:STEP".
pub fn parse_range(flag: &str, text: &str) -> Result<(f64, f64, f64), DriverError> {
    let bad = || {
        DriverError::Usage(format!(
            "{flag} {text:?} must be LOW:HIGH:STEP, e.g. 0.5:1.2:0.05"
        ))
    };
    let parts: Vec<f64> = text
        .split(':')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    match parts[..] {
        [lo, hi, step] => Ok((lo, hi, step)),
        _ => Err(bad()),
    }
}

/// "name=value,..." for `kind`: the values given, by parameter.
pub fn parse_overrides(kind: DamperKind, text: &str) -> Result<DamperOverrides, DriverError> {
    let names = kind.parameter_names();
    let mut values = [None; 3];
    for item in text.split(',').filter(|s| !s.trim().is_empty()) {
        let (name, value) = item.split_once('=').ok_or_else(|| {
            DriverError::Usage(format!(
                "{item:?} must be NAME=VALUE with NAME one of {}",
                names.join(", ")
            ))
        })?;
        let i = names
            .iter()
            .position(|n| *n == name.trim())
            .ok_or_else(|| {
                DriverError::Usage(format!(
                    "unknown {} parameter {:?}: use {}",
                    kind.label(),
                    name.trim(),
                    names.join(", ")
                ))
            })?;
        values[i] = Some(
            value
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    DriverError::Usage(format!("{name} = {value:?} is not a finite number"))
                })?,
        );
    }
    Ok(DamperOverrides { kind, values })
}

/// "name=lo:hi,..." over Table 1's bounds.
pub fn parse_bounds(kind: DamperKind, text: Option<&str>) -> Result<Bounds, DriverError> {
    let names = kind.parameter_names();
    let mut bounds = kind.table_1_bounds();
    for item in text
        .unwrap_or("")
        .split(',')
        .filter(|s| !s.trim().is_empty())
    {
        let bad = || {
            DriverError::Usage(format!(
                "--bounds item {item:?} must be NAME=LOW:HIGH, e.g. c_o=0:1000"
            ))
        };
        let (name, range) = item.split_once('=').ok_or_else(bad)?;
        let Some(i) = names.iter().position(|n| *n == name.trim()) else {
            // A name of the other damper: not for this one.
            let other = [DamperKind::Mr, DamperKind::Hydraulic]
                .iter()
                .any(|k| k.parameter_names().contains(&name.trim()));
            if other {
                continue;
            }
            return Err(DriverError::Usage(format!(
                "--bounds: unknown parameter {:?} (MR: c_o, f_c, f_o; hydraulic: K, l_o, C)",
                name.trim()
            )));
        };
        let (lo, hi) = range.split_once(':').ok_or_else(bad)?;
        let (lo, hi): (f64, f64) = (
            lo.trim().parse().map_err(|_| bad())?,
            hi.trim().parse().map_err(|_| bad())?,
        );
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(DriverError::Usage(format!(
                "--bounds {name}={lo}:{hi}: the low bound must be below the high one"
            )));
        }
        bounds[i] = (lo, hi);
    }
    Ok(bounds)
}
