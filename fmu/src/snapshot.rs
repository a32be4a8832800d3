//! The frame of a serialized FMU state, shared by all models: a versioned
//! little-endian byte format, with each model writing its own payload.
//!
//! Written by hand, not with serde + bincode, so that the bytes depend on this
//! crate alone (a dependency update cannot change them) and so that every field
//! is checked on the way in. Layout: magic `SKNEE\0FS`, format version (u32),
//! the GUID (u32 length + bytes), the payload, and a CRC-32 of all that
//! precedes it. A truncated, corrupted, foreign or future blob is refused.

const MAGIC: &[u8; 8] = b"SKNEE\0FS";
/// The current format version. 2: SwingKnee no longer saves held inputs
/// (after a step its inputs hold the extrapolated motion themselves).
/// 3: the interface (Model Exchange or Co-Simulation) before the state
/// code, and SwingKnee's Model Exchange record after the swing.
/// 6: the Spencer damper's two states after each shank state, and four
/// states (not two) in the integrator's step.
pub const VERSION: u32 = 6;

/// A blob for the FMU whose GUID is `guid`, with the payload `write` adds.
pub fn frame(guid: &str, write: impl FnOnce(&mut Writer)) -> Vec<u8> {
    let mut w = Writer(Vec::with_capacity(512));
    w.0.extend_from_slice(MAGIC);
    w.u32(VERSION);
    w.u32(guid.len() as u32);
    w.0.extend_from_slice(guid.as_bytes());
    write(&mut w);
    let crc = crc32fast::hash(&w.0);
    w.u32(crc);
    w.0
}

/// The payload of a blob written by [`frame`] for the same GUID, read by
/// `read`, which must consume all of it.
pub fn unframe<T>(
    bytes: &[u8],
    guid: &str,
    read: impl FnOnce(&mut Reader) -> Result<T, String>,
) -> Result<T, String> {
    if bytes.len() < MAGIC.len() + 8 || &bytes[..MAGIC.len()] != MAGIC {
        return Err("not an FMU state of this library (bad magic bytes)".into());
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
    let value = read(&mut r)?;
    if r.at != body.len() {
        return Err(format!("{} unexpected trailing bytes", body.len() - r.at));
    }
    Ok(value)
}

/// Appends little-endian fields.
pub struct Writer(Vec<u8>);

impl Writer {
    /// A byte.
    pub fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    /// A u32.
    pub fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    /// A u64.
    pub fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    /// An f64.
    pub fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    /// A flag and a value (0 when absent).
    pub fn option(&mut self, v: Option<f64>) {
        self.u8(v.is_some() as u8);
        self.f64(v.unwrap_or(0.0));
    }
    /// A count and the values.
    pub fn f64s(&mut self, values: &[f64]) {
        self.u32(values.len() as u32);
        values.iter().for_each(|&v| self.f64(v));
    }
    /// A count and the values.
    pub fn i32s(&mut self, values: &[i32]) {
        self.u32(values.len() as u32);
        values.iter().for_each(|&v| self.u32(v as u32));
    }
    /// A text: its UTF-8 length and bytes.
    pub fn text(&mut self, s: &str) {
        self.u32(s.len() as u32);
        self.0.extend_from_slice(s.as_bytes());
    }
}

/// Reads what [`Writer`] wrote, checking lengths.
pub struct Reader<'a> {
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
    /// A byte.
    pub fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    /// A u32.
    pub fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().map_err(|_| "truncated")?,
        ))
    }
    /// A u64.
    pub fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().map_err(|_| "truncated")?,
        ))
    }
    /// An f64.
    pub fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().map_err(|_| "truncated")?,
        ))
    }
    /// What [`Writer::option`] wrote.
    pub fn option(&mut self) -> Result<Option<f64>, String> {
        let some = self.u8()? != 0;
        let v = self.f64()?;
        Ok(some.then_some(v))
    }
    /// A count that must be `expected` (written before an array).
    pub fn expect_count(&mut self, expected: usize) -> Result<(), String> {
        let n = self.u32()? as usize;
        if n == expected {
            Ok(())
        } else {
            Err(format!("{n} values where this FMU has {expected}"))
        }
    }
    /// What [`Writer::f64s`] wrote, into `out` (whose length must match).
    pub fn f64s(&mut self, out: &mut [f64]) -> Result<(), String> {
        self.expect_count(out.len())?;
        for v in out.iter_mut() {
            *v = self.f64()?;
        }
        Ok(())
    }
    /// What [`Writer::text`] wrote, refusing bytes that are not UTF-8.
    pub fn text(&mut self) -> Result<String, String> {
        let n = self.u32()? as usize;
        let bytes = self.take(n)?;
        String::from_utf8(bytes.to_vec()).map_err(|_| "a text in the FMU state is not UTF-8".into())
    }
    /// What [`Writer::i32s`] wrote, into `out` (whose length must match).
    pub fn i32s(&mut self, out: &mut [i32]) -> Result<(), String> {
        self.expect_count(out.len())?;
        for v in out.iter_mut() {
            *v = self.u32()? as i32;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn blob() -> Vec<u8> {
        frame("{guid}", |w| {
            w.u8(3);
            w.f64s(&[1.5, -2.0]);
            w.option(Some(0.25));
        })
    }

    fn read(r: &mut Reader) -> Result<(u8, [f64; 2], Option<f64>), String> {
        let code = r.u8()?;
        let mut values = [0.0; 2];
        r.f64s(&mut values)?;
        Ok((code, values, r.option()?))
    }

    #[test]
    fn round_trips() {
        assert_eq!(
            unframe(&blob(), "{guid}", read).unwrap(),
            (3, [1.5, -2.0], Some(0.25))
        );
    }

    #[test]
    fn refuses_damaged_foreign_future_or_padded_blobs() {
        let bytes = blob();
        assert!(unframe(&bytes, "{other}", read)
            .unwrap_err()
            .contains("another FMU"));
        for cut in [0, 5, 20, bytes.len() - 1] {
            assert!(
                unframe(&bytes[..cut], "{guid}", read).is_err(),
                "cut at {cut}"
            );
        }
        for i in 0..bytes.len() {
            let mut b = bytes.clone();
            b[i] ^= 0x40;
            assert!(unframe(&b, "{guid}", read).is_err(), "flipped byte {i}");
        }
        let mut future = bytes.clone();
        future[8] = VERSION as u8 + 1;
        assert!(unframe(&future, "{guid}", read)
            .unwrap_err()
            .contains(&format!("version {}", VERSION + 1)));
        let padded = frame("{guid}", |w| {
            w.u8(3);
            w.f64s(&[1.5, -2.0]);
            w.option(Some(0.25));
            w.u8(0);
        });
        assert!(unframe(&padded, "{guid}", read)
            .unwrap_err()
            .contains("trailing"));
    }
}
