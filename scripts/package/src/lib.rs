//! # swingknee-package: writes `SwingKnee.fmu`, `GaitSource.fmu` and the SSP package
//!
//! An FMU is a zip archive with a fixed layout (FMI 2.0 section 2.3, FMI 3.0 section
//! 2.5); one binary serves both standards, each packaged with its own model
//! description ([`Standard`]). This crate assembles them from things that cannot
//! drift from the binary:
//!
//! | Entry | From |
//! |---|---|
//! | `modelDescription.xml` | FMI 2.0 or 3.0, generated from the model's variable table (`swingknee_fmu::swingknee::variables::MODEL` or `swingknee_fmu::gaitsource::variables::MODEL`) by `fmi-description` |
//! | `binaries/linux64/<modelIdentifier>.so` (FMI 3.0: `binaries/x86_64-linux/`) | the FMU crate's cdylib, copied unchanged |
//! | `resources/winter_swing.csv` | the Winter data the model crate embeds (`model/data/`) |
//! | `resources/PROVENANCE.md` | `model/data/PROVENANCE.md` |
//! | `terminalsAndIcons/terminalsAndIcons.xml` (FMI 3.0) | the model's terminals (`Model::TERMINALS`): the thigh motion, the limb loads |
//! | `documentation/index.html` | the model's template (or `templates/model.html`) with the variables table generated from the same table (FMI 3.0: and a first section on what differs) |
//!
//! Every entry is deflate-compressed, named with forward slashes, and stamped with the
//! zip epoch (1980-01-01), so the same inputs give the same bytes.
//!
//! [`ssp`] packs a system structure (`systems/SystemStructure.ssd`) with the FMUs it
//! names into an SSP 1.0 package. The binaries `package-fmu` and `package-ssp` are the
//! command-line front ends (`scripts/build-fmu` runs both).

#![forbid(unsafe_code)]

pub mod docs;
pub mod ssp;

use std::fs;
use std::io::{Seek, Write};
use std::path::{Path, PathBuf};

use fmi_description::{ModelSpec, SpecError, XmlError};
use thiserror::Error;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// Name of the model description entry.
pub const MODEL_DESCRIPTION_ENTRY: &str = "modelDescription.xml";
/// Name of the Winter data entry.
pub const WINTER_DATA_ENTRY: &str = "resources/winter_swing.csv";
/// Name of the data provenance entry.
pub const PROVENANCE_ENTRY: &str = "resources/PROVENANCE.md";
/// Name of the FMI 3.0 terminals entry.
pub const TERMINALS_ENTRY: &str = "terminalsAndIcons/terminalsAndIcons.xml";
/// Name of the documentation entry (FMI 2.0: `documentation/index.html` is the entry point).
pub const DOCUMENTATION_ENTRY: &str = "documentation/index.html";

/// Winter's swing, as the model crate embeds it (`model/data/winter_swing.csv`): the
/// resource is byte for byte the data the FMU's built-in thigh sources use.
pub const WINTER_SWING_CSV: &str = swingknee_model::gait_data::WINTER_SWING_CSV;
/// `model/data/PROVENANCE.md`: where the Winter data come from and how they were
/// transformed.
pub const PROVENANCE_MD: &str = include_str!("../../../model/data/PROVENANCE.md");

/// The first four bytes of every ELF file.
const ELF_MAGIC: &[u8; 4] = b"\x7fELF";

/// Permissions recorded for the shared library (the others get 0o644).
const LIBRARY_MODE: u32 = 0o755;
/// Permissions recorded for the data and text entries.
const FILE_MODE: u32 = 0o644;

/// What can go wrong while packaging.
#[derive(Debug, Error)]
pub enum PackageError {
    /// The variable table breaks an FMI 2.0 rule (then the FMU must not be shipped).
    #[error("the variable table is not a valid FMI 2.0 interface: {0}")]
    Spec(#[from] SpecError),
    /// The model description could not be written.
    #[error(transparent)]
    Xml(#[from] XmlError),
    /// The shared library could not be read.
    #[error("cannot read the shared library {path}: {source} (build it with `cargo build --release -p swingknee-fmu`)")]
    ReadLibrary {
        /// The path given.
        path: PathBuf,
        /// Why it could not be read.
        source: std::io::Error,
    },
    /// The file given as the shared library is not an ELF file (e.g. the rlib).
    #[error("{0} is not an ELF shared library (expected the cdylib, target/release/libswingknee_fmu.so)")]
    NotElf(PathBuf),
    /// The output file or its folder could not be written.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The zip writer failed.
    #[error("cannot write the zip archive: {0}")]
    Zip(#[from] zip::result::ZipError),
    /// The documentation template is malformed (an unknown or unclosed placeholder).
    #[error("documentation template: {0}")]
    Template(String),
    /// An SSP input file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The system structure does not fit the FMUs given for it.
    #[error("SSP package: {0}")]
    Ssp(String),
}

/// One file of the archive.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    /// Path inside the archive, forward slashes.
    pub name: String,
    /// Contents.
    pub data: Vec<u8>,
    /// Unix permission bits recorded in the archive.
    pub mode: u32,
}

/// Which standard a package is for: one binary serves both, with its own
/// model description and binaries folder for each.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standard {
    /// FMI 2.0: `binaries/linux64/`, a GUID.
    Fmi2,
    /// FMI 3.0: `binaries/x86_64-linux/` (the platform tuple), an instantiation token.
    Fmi3,
}

/// The archive path of the shared library for `spec`, named after the
/// `modelIdentifier`: `binaries/linux64/<modelIdentifier>.so` in FMI 2.0,
/// `binaries/x86_64-linux/<modelIdentifier>.so` in FMI 3.0.
pub fn library_entry(spec: &ModelSpec, standard: Standard) -> String {
    let platform = match standard {
        Standard::Fmi2 => "linux64",
        Standard::Fmi3 => "x86_64-linux",
    };
    format!("binaries/{platform}/{}.so", spec.model_identifier)
}

/// The text of `modelDescription.xml` for `spec` (validated first).
pub fn model_description_xml(spec: &ModelSpec, standard: Standard) -> Result<String, PackageError> {
    Ok(match standard {
        Standard::Fmi2 => fmi_description::to_xml(&fmi_description::model_description(spec)?)?,
        Standard::Fmi3 => {
            fmi_description::fmi3::to_xml(&fmi_description::fmi3::model_description(spec)?)?
        }
    })
}

/// All entries of the FMU, in archive order, with `library` as the shared library's
/// bytes (checked to be an ELF file).
pub fn entries(
    spec: &ModelSpec,
    standard: Standard,
    library: Vec<u8>,
    library_path: &Path,
) -> Result<Vec<Entry>, PackageError> {
    if !library.starts_with(ELF_MAGIC) {
        return Err(PackageError::NotElf(library_path.to_owned()));
    }
    let text = |name: &str, data: &str| Entry {
        name: name.to_owned(),
        data: data.as_bytes().to_vec(),
        mode: FILE_MODE,
    };
    let mut entries = vec![
        text(
            MODEL_DESCRIPTION_ENTRY,
            &model_description_xml(spec, standard)?,
        ),
        Entry {
            name: library_entry(spec, standard),
            data: library,
            mode: LIBRARY_MODE,
        },
        text(WINTER_DATA_ENTRY, WINTER_SWING_CSV),
        text(PROVENANCE_ENTRY, PROVENANCE_MD),
        text(
            DOCUMENTATION_ENTRY,
            &match standard {
                Standard::Fmi2 => docs::index_html(spec)?,
                Standard::Fmi3 => docs::index_html_fmi3(spec)?,
            },
        ),
    ];
    let terminals = swingknee_fmu::registry::by_identifier(spec.model_identifier)
        .map_or(&[][..], |m| m.terminals);
    if standard == Standard::Fmi3 && !terminals.is_empty() {
        entries.push(text(
            TERMINALS_ENTRY,
            &fmi_description::fmi3::terminals_and_icons(spec, terminals)?,
        ));
    }
    Ok(entries)
}

/// Writes `entries` as a zip archive to `writer`, every entry deflate-compressed and
/// dated at the zip epoch; returns the writer.
pub fn write_archive<W: Write + Seek>(entries: &[Entry], writer: W) -> Result<W, PackageError> {
    let mut zip = ZipWriter::new(writer);
    for entry in entries {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(entry.mode);
        zip.start_file(entry.name.as_str(), options)?;
        zip.write_all(&entry.data)
            .map_err(zip::result::ZipError::Io)?;
    }
    Ok(zip.finish()?)
}

/// Packages the FMU of `spec` with the shared library at `library` into `out`
/// (folders created as needed; written to a temporary file beside `out` and renamed,
/// so a failed run leaves no half-written FMU).
pub fn write_fmu(
    spec: &ModelSpec,
    standard: Standard,
    library: &Path,
    out: &Path,
) -> Result<(), PackageError> {
    let bytes = fs::read(library).map_err(|source| PackageError::ReadLibrary {
        path: library.to_owned(),
        source,
    })?;
    write_zip(&entries(spec, standard, bytes, library)?, out)
}

/// Writes `entries` as a zip archive to `out`: folders created as needed, written to
/// a temporary file beside `out` and renamed, so a failed run leaves no half-written
/// archive.
pub fn write_zip(entries: &[Entry], out: &Path) -> Result<(), PackageError> {
    let write_error = |path: &Path| {
        let path = path.to_owned();
        move |source| PackageError::Write { path, source }
    };
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir).map_err(write_error(dir))?;
    }
    let mut partial = out.as_os_str().to_owned();
    partial.push(".partial");
    let partial = PathBuf::from(partial);
    let file = fs::File::create(&partial).map_err(write_error(&partial))?;
    let result = write_archive(entries, file)
        .and_then(|file| file.sync_all().map_err(write_error(&partial)))
        .and_then(|()| fs::rename(&partial, out).map_err(write_error(out)));
    if result.is_err() {
        // Best effort: the error being reported is the interesting one.
        let _ = fs::remove_file(&partial);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::{Cursor, Read};
    use swingknee_fmu::swingknee::variables::MODEL;
    use zip::ZipArchive;

    /// A stand-in for the cdylib: ELF magic and some bytes.
    fn fake_library() -> Vec<u8> {
        let mut bytes = ELF_MAGIC.to_vec();
        bytes.extend((0..4096u32).map(|i| (i % 251) as u8));
        bytes
    }

    fn archive() -> ZipArchive<Cursor<Vec<u8>>> {
        let entries = entries(&MODEL, Standard::Fmi2, fake_library(), Path::new("lib.so")).unwrap();
        let bytes = write_archive(&entries, Cursor::new(Vec::new()))
            .unwrap()
            .into_inner();
        ZipArchive::new(Cursor::new(bytes)).unwrap()
    }

    fn read(zip: &mut ZipArchive<Cursor<Vec<u8>>>, name: &str) -> Vec<u8> {
        let mut data = Vec::new();
        zip.by_name(name).unwrap().read_to_end(&mut data).unwrap();
        data
    }

    #[test]
    fn the_archive_has_the_fmi_layout_all_deflated() {
        let mut zip = archive();
        let names: Vec<String> = zip.file_names().map(str::to_owned).collect();
        let mut sorted = names.clone();
        sorted.sort();
        assert_eq!(
            sorted,
            [
                "binaries/linux64/SwingKnee.so",
                "documentation/index.html",
                "modelDescription.xml",
                "resources/PROVENANCE.md",
                "resources/winter_swing.csv",
            ]
        );
        for i in 0..zip.len() {
            let file = zip.by_index(i).unwrap();
            assert_eq!(
                file.compression(),
                CompressionMethod::Deflated,
                "{}",
                file.name()
            );
            assert!(!file.name().contains('\\'), "{}", file.name());
        }
        assert_eq!(
            read(&mut zip, "binaries/linux64/SwingKnee.so"),
            fake_library()
        );
        assert_eq!(
            read(&mut zip, WINTER_DATA_ENTRY),
            include_bytes!("../../../model/data/winter_swing.csv")
        );
        assert_eq!(read(&mut zip, PROVENANCE_ENTRY), PROVENANCE_MD.as_bytes());
    }

    #[test]
    fn the_model_description_parses_back_with_the_tables_guid() {
        let mut zip = archive();
        let text = String::from_utf8(read(&mut zip, MODEL_DESCRIPTION_ENTRY)).unwrap();
        let desc = fmi_description::from_xml(&text).unwrap();
        assert_eq!(desc.guid, fmi_description::guid(&MODEL));
        assert_eq!(desc.model_name, MODEL.model_name);
        let cs = desc.co_simulation.expect("a Co-Simulation FMU");
        assert_eq!(cs.model_identifier, "SwingKnee");
        assert_eq!(desc.model_variables.variables.len(), MODEL.variables.len());
    }

    #[test]
    fn the_documentation_lists_every_variable() {
        let mut zip = archive();
        let html = String::from_utf8(read(&mut zip, DOCUMENTATION_ENTRY)).unwrap();
        for v in MODEL.variables {
            assert!(
                html.contains(&format!("<code>{}</code>", v.name)),
                "{} missing",
                v.name
            );
        }
        assert!(html.contains(&fmi_description::guid(&MODEL)));
        assert!(!html.contains("{{"), "an unfilled placeholder");
    }

    #[test]
    fn the_fmi3_package_has_the_terminals_and_its_own_binaries_folder() {
        let entries = entries(&MODEL, Standard::Fmi3, fake_library(), Path::new("lib.so")).unwrap();
        let names: Vec<&str> = entries.iter().map(|e| e.name.as_str()).collect();
        assert!(
            names.contains(&"binaries/x86_64-linux/SwingKnee.so"),
            "{names:?}"
        );
        assert!(names.contains(&TERMINALS_ENTRY), "{names:?}");
        let terminals = &entries
            .iter()
            .find(|e| e.name == TERMINALS_ENTRY)
            .unwrap()
            .data;
        let text = String::from_utf8(terminals.clone()).unwrap();
        assert!(text.contains("name=\"thighMotion\"") && text.contains("name=\"limbLoads\""));
        let md = &entries
            .iter()
            .find(|e| e.name == MODEL_DESCRIPTION_ENTRY)
            .unwrap()
            .data;
        assert!(String::from_utf8_lossy(md).contains("fmiVersion=\"3.0\""));
        // FMI 2.0 has no terminals file.
        let fmi2 = entries_of(Standard::Fmi2);
        assert!(!fmi2.iter().any(|e| e.name == TERMINALS_ENTRY));
    }

    fn entries_of(standard: Standard) -> Vec<Entry> {
        entries(&MODEL, standard, fake_library(), Path::new("lib.so")).unwrap()
    }

    #[test]
    fn packaging_is_reproducible() {
        let entries = entries(&MODEL, Standard::Fmi2, fake_library(), Path::new("lib.so")).unwrap();
        let a = write_archive(&entries, Cursor::new(Vec::new()))
            .unwrap()
            .into_inner();
        let b = write_archive(&entries, Cursor::new(Vec::new()))
            .unwrap()
            .into_inner();
        assert_eq!(a, b);
    }

    #[test]
    fn a_file_that_is_not_a_shared_library_is_refused() {
        let err = entries(
            &MODEL,
            Standard::Fmi2,
            b"!<arch>\n".to_vec(),
            Path::new("libswingknee_fmu.rlib"),
        )
        .unwrap_err();
        assert!(
            err.to_string()
                .contains("libswingknee_fmu.rlib is not an ELF"),
            "{err}"
        );
    }

    #[test]
    fn write_fmu_writes_the_file_and_leaves_no_partial() {
        let dir = std::env::temp_dir().join(format!("swingknee-package-{}", std::process::id()));
        let library = dir.join("libfake.so");
        fs::create_dir_all(&dir).unwrap();
        fs::write(&library, fake_library()).unwrap();
        let out = dir.join("sub").join("SwingKnee.fmu");
        write_fmu(&MODEL, Standard::Fmi2, &library, &out).unwrap();
        let zip = ZipArchive::new(fs::File::open(&out).unwrap()).unwrap();
        assert_eq!(zip.len(), 5);
        assert!(!dir.join("sub").join("SwingKnee.fmu.partial").exists());
        let missing = write_fmu(&MODEL, Standard::Fmi2, &dir.join("nope.so"), &out).unwrap_err();
        assert!(missing.to_string().contains("nope.so"), "{missing}");
        fs::remove_dir_all(&dir).unwrap();
    }
}
