//! A user's gait file: the swing CSV (the columns of the resources'
//! winter_swing.csv, as `swingknee gait` writes them) that the String
//! parameter `gait_file` names, read when it is set, in place of the
//! resources' Winter data for the built-in thigh sources. The path is a
//! plain path (relative to the importer's working directory when it is
//! read: when set, and again when a serialized FMU state is read back) or a
//! `file:` URI; only a regular file of at most 16 MiB is read. A saved FMU state holds the path and a CRC-32 of the file's bytes,
//! so that a state restored after the file changed is refused rather than
//! continued on other data.

use std::io::Read;
use std::sync::Arc;

use swingknee_model::GaitTable;

use crate::snapshot::{Reader, Writer};
use crate::sources::Sources;

/// The largest gait file read, bytes: a swing of a few hundred samples is a
/// few tens of kB; a bigger file is not a swing, and reading it (or a device
/// such as /dev/zero) could exhaust the importer's memory.
const MAX_BYTES: u64 = 16 << 20;

/// A gait file read and its motions built.
#[derive(Clone)]
pub struct UserGait {
    path: String,
    digest: u32,
    sources: Arc<Sources>,
}

impl std::fmt::Debug for UserGait {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "UserGait({:?}, crc {:08x})", self.path, self.digest)
    }
}

/// Two gaits are the same file with the same bytes.
impl PartialEq for UserGait {
    fn eq(&self, other: &Self) -> bool {
        self.path == other.path && self.digest == other.digest
    }
}

impl UserGait {
    /// Reads `path` and builds its motions, or says in one line what is
    /// wrong with it (naming `gait_file` and the file).
    pub fn load(path: &str) -> Result<Self, String> {
        let bad = |why: String| format!("gait_file = {path:?}: {why}");
        let file = match url::Url::parse(path) {
            Ok(url) if url.scheme() == "file" => url
                .to_file_path()
                .map_err(|_| bad("not a local file: URI".into()))?,
            _ => std::path::PathBuf::from(path),
        };
        let cannot = |e: std::io::Error| bad(format!("cannot read {}: {e}", file.display()));
        // A regular file only: a FIFO would block the importer, a device
        // never end.
        let opened = std::fs::File::open(&file).map_err(cannot)?;
        if !opened.metadata().map_err(cannot)?.is_file() {
            return Err(bad(format!("{} is not a regular file", file.display())));
        }
        let mut bytes = Vec::new();
        opened
            .take(MAX_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(cannot)?;
        if bytes.len() as u64 > MAX_BYTES {
            return Err(bad(format!(
                "{} is larger than {} MiB: not a swing file",
                file.display(),
                MAX_BYTES >> 20
            )));
        }
        let text = std::str::from_utf8(&bytes).map_err(|_| bad("not a UTF-8 text file".into()))?;
        // A byte-order mark (spreadsheets write one) is not part of the header.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let table = GaitTable::from_csv(text).map_err(|e| bad(e.to_string()))?;
        let sources = Sources::new(&table).map_err(bad)?;
        Ok(Self {
            path: path.to_owned(),
            digest: crc32fast::hash(&bytes),
            sources: Arc::new(sources),
        })
    }

    /// The motions of the file.
    pub fn sources(&self) -> &Sources {
        &self.sources
    }
}

/// The gait `value` (the `gait_file` parameter) names: none for "", the
/// `current` one if it is the same path, else the file read now.
pub fn for_value(current: &Option<UserGait>, value: &str) -> Result<Option<UserGait>, String> {
    match current {
        _ if value.is_empty() => Ok(None),
        Some(g) if g.path == value => Ok(current.clone()),
        _ => UserGait::load(value).map(Some),
    }
}

/// Appends a gait's part of an FMU state: whether there is one, and its
/// file's CRC (the path is in the values).
pub fn write(w: &mut Writer, gait: &Option<UserGait>) {
    match gait {
        None => w.u8(0),
        Some(g) => {
            w.u8(1);
            w.u32(g.digest);
        }
    }
}

/// Reads what [`write`] wrote, reading the file `value` names again and
/// refusing it if its bytes changed since the state was saved.
pub fn read(r: &mut Reader, value: &str) -> Result<Option<UserGait>, String> {
    let saved = match r.u8()? {
        0 => None,
        1 => Some(r.u32()?),
        other => return Err(format!("bad gait flag {other}")),
    };
    let gait = for_value(&None, value)?;
    match (&gait, saved) {
        (None, None) => Ok(None),
        (Some(g), Some(digest)) if g.digest == digest => Ok(gait),
        (Some(g), Some(_)) => Err(format!(
            "gait_file {:?} has changed since the FMU state was saved",
            g.path
        )),
        _ => Err("the FMU state's gait does not match its gait_file".into()),
    }
}

/// The motions to use: the user's, else the resources'.
pub fn sources<'a>(gait: &'a Option<UserGait>, fixed: &'a Sources) -> &'a Sources {
    gait.as_ref().map_or(fixed, UserGait::sources)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two reads of one file are the same gait; another file, or the same
    /// path after its bytes changed, is not; the debug form names the file.
    #[test]
    fn a_gait_is_its_path_and_its_bytes() {
        let winter = include_str!("../../model/data/winter_swing.csv");
        let path =
            std::env::temp_dir().join(format!("swingknee-user-gait-{}.csv", std::process::id()));
        let other = path.with_extension("copy.csv");
        std::fs::write(&path, winter).unwrap();
        std::fs::write(&other, winter).unwrap();
        let p = path.to_str().unwrap();
        let first = UserGait::load(p).unwrap();
        assert_eq!(first, UserGait::load(p).unwrap());
        assert_ne!(first, UserGait::load(other.to_str().unwrap()).unwrap());
        std::fs::write(&path, winter.replacen("-0.127409", "-0.127408", 1)).unwrap();
        assert_ne!(first, UserGait::load(p).unwrap());
        assert!(format!("{first:?}").contains(p));
    }
}
