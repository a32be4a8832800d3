//! The serialized FMU state: a versioned little-endian byte format.
//!
//! Written by hand, not with serde + bincode, so that the bytes depend on this
//! file alone (a dependency update cannot change them) and so that every field
//! is checked on the way in. Layout: magic `SKNEE\0FS`, format version (u32),
//! the GUID (u32 length + bytes), the payload, and a CRC-32 of all that
//! precedes it. A truncated, corrupted, foreign or future blob is refused.

use swingknee_model::{AngleHistory, FullExtension, ShankState, SwingEvents, ThighInputs};

use crate::instance::Data;
use crate::settings::Values;
use crate::state::State;
use crate::variables::{N_BOOLEAN, N_INTEGER, N_REAL};

const MAGIC: &[u8; 8] = b"SKNEE\0FS";
/// The current format version.
pub const VERSION: u32 = 1;

/// Serializes `data` for the FMU whose GUID is `guid`.
pub fn serialize(data: &Data, guid: &str) -> Vec<u8> {
    let mut w = Writer(Vec::with_capacity(512));
    w.0.extend_from_slice(MAGIC);
    w.u32(VERSION);
    w.u32(guid.len() as u32);
    w.0.extend_from_slice(guid.as_bytes());
    w.u8(data.state as u8);
    for v in [data.start_time, data.time] {
        w.f64(v);
    }
    w.option(data.stop_time);
    w.u32(N_REAL as u32);
    data.values.reals.iter().for_each(|&v| w.f64(v));
    w.u32(N_INTEGER as u32);
    data.values.integers.iter().for_each(|&v| w.u32(v as u32));
    w.u32(N_BOOLEAN as u32);
    data.values.booleans.iter().for_each(|&v| w.u8(v as u8));
    data.input_derivatives
        .iter()
        .flatten()
        .for_each(|&v| w.f64(v));
    w.u8(data.angle_derivatives_given as u8);
    let samples = data.history.samples();
    w.u8(samples.len() as u8);
    for &(t, a) in samples {
        w.f64(t);
        w.f64(a);
    }
    match &data.swing {
        None => w.u8(0),
        Some(swing) => {
            w.u8(1);
            let (s, e) = (swing.state(), swing.events());
            for v in [s.t, s.shank_angle, s.shank_angular_velocity] {
                w.f64(v);
            }
            w.f64(e.max_flexion.0);
            w.f64(e.max_flexion.1);
            w.f64(e.peak_stop_force);
            match e.full_extension {
                None => w.u8(0),
                Some(f) => {
                    w.u8(1);
                    for v in [f.t, f.shank_angular_velocity, f.knee_rate] {
                        w.f64(v);
                    }
                }
            }
        }
    }
    match data.held {
        None => w.u8(0),
        Some(u) => {
            w.u8(1);
            for v in [
                u.angle,
                u.angular_velocity,
                u.angular_acceleration,
                u.hip_acceleration_x,
                u.hip_acceleration_y,
            ] {
                w.f64(v);
            }
        }
    }
    let crc = crc32fast::hash(&w.0);
    w.u32(crc);
    w.0
}

/// Reads a blob written by [`serialize`] for the same GUID.
pub fn deserialize(bytes: &[u8], guid: &str) -> Result<Data, String> {
    if bytes.len() < MAGIC.len() + 8 || &bytes[..MAGIC.len()] != MAGIC {
        return Err("not a SwingKnee FMU state (bad magic bytes)".into());
    }
    let (body, tail) = bytes.split_at(bytes.len() - 4);
    let stored = u32::from_le_bytes(tail.try_into().map_err(|_| "truncated")?);
    let mut r = Reader {
        bytes: body,
        at: MAGIC.len(),
    };
    let version = r.u32()?;
    if version != VERSION {
        return Err(format!(
            "FMU state format version {version} is not supported (this FMU reads version {VERSION})"
        ));
    }
    if crc32fast::hash(body) != stored {
        return Err("the FMU state is corrupted (CRC-32 mismatch)".into());
    }
    let guid_len = r.u32()? as usize;
    let theirs = r.take(guid_len)?;
    if theirs != guid.as_bytes() {
        return Err(format!(
            "the FMU state belongs to another FMU (GUID {})",
            String::from_utf8_lossy(theirs)
        ));
    }
    let state = State::from_code(r.u8()?).ok_or("unknown state code")?;
    let (start_time, time) = (r.f64()?, r.f64()?);
    let stop_time = r.option()?;
    let mut values = Values::start();
    r.count(N_REAL)?;
    for v in values.reals.iter_mut() {
        *v = r.f64()?;
    }
    r.count(N_INTEGER)?;
    for v in values.integers.iter_mut() {
        *v = r.u32()? as i32;
    }
    r.count(N_BOOLEAN)?;
    for v in values.booleans.iter_mut() {
        *v = r.u8()? != 0;
    }
    let mut input_derivatives = [[0.0; 2]; 5];
    for v in input_derivatives.iter_mut().flatten() {
        *v = r.f64()?;
    }
    let angle_derivatives_given = r.u8()? != 0;
    let n = r.u8()? as usize;
    if n > 3 {
        return Err(format!("{n} history samples (at most 3)"));
    }
    let mut samples = Vec::with_capacity(n);
    for _ in 0..n {
        samples.push((r.f64()?, r.f64()?));
    }
    let settings = values.settings(start_time)?;
    let swing = match r.u8()? {
        0 => None,
        1 => {
            let state = ShankState {
                t: r.f64()?,
                shank_angle: r.f64()?,
                shank_angular_velocity: r.f64()?,
            };
            let max_flexion = (r.f64()?, r.f64()?);
            let peak_stop_force = r.f64()?;
            let full_extension = match r.u8()? {
                0 => None,
                1 => Some(FullExtension {
                    t: r.f64()?,
                    shank_angular_velocity: r.f64()?,
                    knee_rate: r.f64()?,
                }),
                other => return Err(format!("bad full-extension flag {other}")),
            };
            let mut swing =
                swingknee_model::Swing::new(settings.config, state).map_err(|e| e.to_string())?;
            swing.restore(
                state,
                SwingEvents {
                    max_flexion,
                    full_extension,
                    peak_stop_force,
                },
            );
            Some(swing)
        }
        other => return Err(format!("bad swing flag {other}")),
    };
    let held = match r.u8()? {
        0 => None,
        1 => Some(ThighInputs {
            angle: r.f64()?,
            angular_velocity: r.f64()?,
            angular_acceleration: r.f64()?,
            hip_acceleration_x: r.f64()?,
            hip_acceleration_y: r.f64()?,
        }),
        other => return Err(format!("bad held-inputs flag {other}")),
    };
    if r.at != body.len() {
        return Err(format!("{} unexpected trailing bytes", body.len() - r.at));
    }
    Ok(Data {
        state,
        values,
        settings,
        input_derivatives,
        angle_derivatives_given,
        history: AngleHistory::from_samples(&samples),
        start_time,
        stop_time,
        time,
        swing,
        held,
        outputs: None,
    })
}

struct Writer(Vec<u8>);

impl Writer {
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn option(&mut self, v: Option<f64>) {
        self.u8(v.is_some() as u8);
        self.f64(v.unwrap_or(0.0));
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or("the FMU state is truncated")?;
        let out = &self.bytes[self.at..end];
        self.at = end;
        Ok(out)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().map_err(|_| "truncated")?,
        ))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().map_err(|_| "truncated")?,
        ))
    }
    fn option(&mut self) -> Result<Option<f64>, String> {
        let some = self.u8()? != 0;
        let v = self.f64()?;
        Ok(some.then_some(v))
    }
    fn count(&mut self, expected: usize) -> Result<(), String> {
        let n = self.u32()? as usize;
        if n == expected {
            Ok(())
        } else {
            Err(format!("{n} values where this FMU has {expected}"))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Data {
        let mut d = Data::initial();
        d.state = State::StepComplete;
        d.time = 0.1;
        d.stop_time = Some(0.344);
        d.history.push(0.099, 0.2);
        d.history.push(0.1, 0.21);
        d.swing = Some(swingknee_model::Swing::new(d.settings.config, d.settings.initial).unwrap());
        d
    }

    #[test]
    fn round_trips() {
        let d = sample();
        let bytes = serialize(&d, "{guid}");
        assert_eq!(deserialize(&bytes, "{guid}").unwrap(), d);
    }

    #[test]
    fn refuses_damaged_or_foreign_blobs() {
        let bytes = serialize(&sample(), "{guid}");
        assert!(deserialize(&bytes, "{other}")
            .unwrap_err()
            .contains("another FMU"));
        for cut in [0, 5, 20, bytes.len() - 1] {
            assert!(
                deserialize(&bytes[..cut], "{guid}").is_err(),
                "cut at {cut}"
            );
        }
        for i in (0..bytes.len()).step_by(7) {
            let mut b = bytes.clone();
            b[i] ^= 0x40;
            assert!(deserialize(&b, "{guid}").is_err(), "flipped byte {i}");
        }
        let mut future = bytes.clone();
        future[8] = 2;
        assert!(deserialize(&future, "{guid}")
            .unwrap_err()
            .contains("version 2"));
    }
}
