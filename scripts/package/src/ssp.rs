//! An SSP 1.0 package (System Structure and Parameterization, section 7): a zip with
//! `SystemStructure.ssd` at its root and the FMUs it uses under `resources/`.
//!
//! The system description is committed (`systems/SystemStructure.ssd`) and checked
//! against the SSP schema by the tests; this module only packs it, after checking
//! that every component's `source` is one of the FMUs given, that every FMU given
//! is used, and that each FMU is what its file name says (`X.fmu` holds the
//! modelIdentifier `X`), so a package cannot ship a dangling or swapped reference.

use std::collections::BTreeSet;
use std::fs;
use std::io::{Cursor, Read};
use std::path::{Path, PathBuf};

use quick_xml::events::Event;
use quick_xml::Reader;

use crate::{Entry, PackageError};

/// The system structure's name inside the package.
pub const SSD_ENTRY: &str = "SystemStructure.ssd";

const FILE_MODE: u32 = 0o644;

/// The values of the attribute `attribute` of every element called `element`
/// (local name) in the XML document `text`, named `what` in errors; an element
/// without the attribute is an error.
fn attributes(
    text: &str,
    what: &str,
    element: &str,
    attribute: &str,
) -> Result<Vec<String>, PackageError> {
    let fail = |message: String| PackageError::Ssp(format!("{what}: {message}"));
    let mut reader = Reader::from_str(text);
    let mut values = Vec::new();
    loop {
        match reader.read_event() {
            Ok(Event::Start(e) | Event::Empty(e))
                if e.local_name().as_ref() == element.as_bytes() =>
            {
                let value = e
                    .try_get_attribute(attribute)
                    .map_err(|err| fail(err.to_string()))?
                    .ok_or_else(|| fail(format!("a {element} has no {attribute}")))?
                    .normalized_value(quick_xml::XmlVersion::Explicit1_0)
                    .map_err(|err| fail(err.to_string()))?;
                values.push(value.into_owned());
            }
            Ok(Event::Eof) => break,
            Ok(_) => {}
            Err(err) => return Err(fail(format!("not well-formed XML: {err}"))),
        }
    }
    Ok(values)
}

/// The `source` attributes of the `Component` elements of an SSD.
pub fn component_sources(ssd: &str) -> Result<Vec<String>, PackageError> {
    attributes(ssd, SSD_ENTRY, "Component", "source")
}

/// Checks that the FMU `name` (`X.fmu`) is a zip whose modelDescription.xml
/// declares the Co-Simulation modelIdentifier `X`.
fn check_fmu(name: &str, bytes: &[u8]) -> Result<(), PackageError> {
    let fail = |message: String| PackageError::Ssp(format!("{name}: {message}"));
    let mut zip = zip::ZipArchive::new(Cursor::new(bytes))
        .map_err(|err| fail(format!("not an FMU (zip): {err}")))?;
    let mut text = String::new();
    zip.by_name(crate::MODEL_DESCRIPTION_ENTRY)
        .map_err(|err| fail(format!("no modelDescription.xml: {err}")))?
        .read_to_string(&mut text)
        .map_err(|err| fail(format!("modelDescription.xml: {err}")))?;
    let identifiers = attributes(&text, name, "CoSimulation", "modelIdentifier")?;
    let stem = name.strip_suffix(".fmu").unwrap_or(name);
    if identifiers != [stem] {
        return Err(fail(format!(
            "its modelIdentifier is {identifiers:?}, not {stem:?}: the file name and the FMU disagree"
        )));
    }
    Ok(())
}

/// The package's entries: the SSD, then each FMU as `resources/<file name>`.
pub fn entries(ssd: &str, fmus: &[(String, Vec<u8>)]) -> Result<Vec<Entry>, PackageError> {
    let used: BTreeSet<String> = component_sources(ssd)?.into_iter().collect();
    let given: BTreeSet<String> = fmus
        .iter()
        .map(|(name, _)| format!("resources/{name}"))
        .collect();
    if let Some(missing) = used.difference(&given).next() {
        return Err(PackageError::Ssp(format!(
            "a component's source is {missing}, which is not among the FMUs given ({})",
            given.iter().cloned().collect::<Vec<_>>().join(", ")
        )));
    }
    if let Some(unused) = given.difference(&used).next() {
        return Err(PackageError::Ssp(format!(
            "{unused} is given but no component uses it"
        )));
    }
    for (name, data) in fmus {
        check_fmu(name, data)?;
    }
    let mut entries = vec![Entry {
        name: SSD_ENTRY.to_owned(),
        data: ssd.as_bytes().to_vec(),
        mode: FILE_MODE,
    }];
    entries.extend(fmus.iter().map(|(name, data)| Entry {
        name: format!("resources/{name}"),
        data: data.clone(),
        mode: FILE_MODE,
    }));
    Ok(entries)
}

/// Packs the SSD at `ssd` with the FMUs at `fmus` into `out`.
pub fn write_ssp(ssd: &Path, fmus: &[PathBuf], out: &Path) -> Result<(), PackageError> {
    let read = |path: &Path| {
        fs::read(path).map_err(|source| PackageError::Read {
            path: path.to_owned(),
            source,
        })
    };
    let text = String::from_utf8(read(ssd)?)
        .map_err(|_| PackageError::Ssp(format!("{} is not UTF-8", ssd.display())))?;
    let mut files = Vec::with_capacity(fmus.len());
    for path in fmus {
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| PackageError::Ssp(format!("{} has no file name", path.display())))?;
        files.push((name.to_owned(), read(path)?));
    }
    crate::write_zip(&entries(&text, &files)?, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SSD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="s">
  <ssd:System name="s"><ssd:Elements>
    <ssd:Component name="a" type="application/x-fmu-sharedlibrary" source="resources/A.fmu"/>
    <ssd:Component name="b" type="application/x-fmu-sharedlibrary" source="resources/B.fmu"></ssd:Component>
  </ssd:Elements></ssd:System>
</ssd:SystemStructureDescription>"#;

    /// A minimal FMU archive whose modelDescription.xml names `identifier`.
    fn fmu_of(name: &str, identifier: &str) -> (String, Vec<u8>) {
        let xml = format!(
            r#"<fmiModelDescription><CoSimulation modelIdentifier="{identifier}"/></fmiModelDescription>"#
        );
        let entry = Entry {
            name: crate::MODEL_DESCRIPTION_ENTRY.to_owned(),
            data: xml.into_bytes(),
            mode: FILE_MODE,
        };
        let bytes = crate::write_archive(&[entry], Cursor::new(Vec::new()))
            .unwrap()
            .into_inner();
        (name.to_owned(), bytes)
    }

    fn fmu(name: &str) -> (String, Vec<u8>) {
        fmu_of(name, name.strip_suffix(".fmu").unwrap())
    }

    #[test]
    fn finds_every_components_source() {
        assert_eq!(
            component_sources(SSD).unwrap(),
            ["resources/A.fmu", "resources/B.fmu"]
        );
    }

    #[test]
    fn packs_the_ssd_first_and_the_fmus_under_resources() {
        let e = entries(SSD, &[fmu("A.fmu"), fmu("B.fmu")]).unwrap();
        let names: Vec<&str> = e.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(
            names,
            ["SystemStructure.ssd", "resources/A.fmu", "resources/B.fmu"]
        );
        assert_eq!(e[0].data, SSD.as_bytes());
    }

    #[test]
    fn refuses_missing_unused_or_broken_references() {
        let err = entries(SSD, &[fmu("A.fmu")]).unwrap_err().to_string();
        assert!(err.contains("resources/B.fmu, which is not among"), "{err}");
        let err = entries(SSD, &[fmu("A.fmu"), fmu("B.fmu"), fmu("C.fmu")])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("resources/C.fmu is given but no component"),
            "{err}"
        );
        let err = entries("<a><b></a>", &[]).unwrap_err().to_string();
        assert!(err.contains("not well-formed"), "{err}");
        let err = entries(r#"<Component name="x"/>"#, &[])
            .unwrap_err()
            .to_string();
        assert!(err.contains("a Component has no source"), "{err}");
    }

    #[test]
    fn refuses_an_fmu_that_is_not_what_its_name_says() {
        let err = entries(SSD, &[fmu("A.fmu"), fmu_of("B.fmu", "A")])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("B.fmu: its modelIdentifier is [\"A\"], not \"B\""),
            "{err}"
        );
        let err = entries(SSD, &[fmu("A.fmu"), ("B.fmu".into(), b"PK".to_vec())])
            .unwrap_err()
            .to_string();
        assert!(err.contains("B.fmu: not an FMU (zip)"), "{err}");
    }
}
