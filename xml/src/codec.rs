//! Text ↔ [`FmiModelDescription`]: serialisation with an XML declaration and
//! indentation, and parsing that tolerates what this crate does not model.

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;
use thiserror::Error;

use crate::generate::FMI_VERSION;
use crate::schema::FmiModelDescription;

/// Failure to write or read `modelDescription.xml`.
#[derive(Debug, Error)]
pub enum XmlError {
    /// quick-xml could not serialise the description.
    #[error("cannot serialise the model description: {0}")]
    Serialize(#[from] quick_xml::SeError),
    /// The text is not well-formed XML, or does not have the shape of an FMI 2.0 model
    /// description (a required attribute or element is missing or has the wrong type).
    #[error("cannot parse the model description: {0}")]
    Deserialize(#[from] quick_xml::DeError),
    /// The XML declaration could not be written.
    #[error("cannot write the XML declaration: {0}")]
    Declaration(#[from] std::io::Error),
    /// The writer produced bytes that are not UTF-8 (it should not; reported rather than
    /// hidden).
    #[error("serialised XML is not UTF-8: {0}")]
    Utf8(#[from] std::string::FromUtf8Error),
    /// A terminal breaks the rules of [`crate::fmi3::terminals_and_icons`].
    #[error(transparent)]
    Spec(#[from] crate::SpecError),
    /// The file is a model description of another FMI version.
    #[error("fmiVersion is {0:?}, not \"2.0\"")]
    UnsupportedFmiVersion(String),
}

/// `desc` as the text of a `modelDescription.xml`: an `<?xml version="1.0"
/// encoding="UTF-8"?>` declaration, then the document indented by two spaces.
pub fn to_xml(desc: &FmiModelDescription) -> Result<String, XmlError> {
    document(desc)
}

/// `root` as an `<fmiModelDescription>` document (either FMI version): the XML
/// declaration, then the element indented by two spaces, then a newline.
pub(crate) fn document(root: &impl serde::Serialize) -> Result<String, XmlError> {
    document_named("fmiModelDescription", root)
}

/// `root` as a document whose root element is called `name`.
pub(crate) fn document_named(name: &str, root: &impl serde::Serialize) -> Result<String, XmlError> {
    let mut writer = Writer::new_with_indent(Vec::new(), b' ', 2);
    writer.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    writer.write_serializable(name, root)?;
    let mut text = String::from_utf8(writer.into_inner())?;
    text.push('\n');
    Ok(text)
}

/// Parses the text of an FMI 2.0 `modelDescription.xml`.
///
/// Elements and attributes that [`crate::schema`] does not model are skipped, so files
/// written by other tools parse. Files of another FMI version are refused.
pub fn from_xml(text: &str) -> Result<FmiModelDescription, XmlError> {
    let desc: FmiModelDescription = quick_xml::de::from_str(text)?;
    if desc.fmi_version != FMI_VERSION {
        return Err(XmlError::UnsupportedFmiVersion(desc.fmi_version));
    }
    Ok(desc)
}
