//! Writing a model description as `modelDescription.xml` and reading it back (both versions).

use serde::de::DeserializeOwned;
use serde::Serialize;

/// Failure to write or read a model description.
///
/// The underlying quick-xml error is kept as text so that this crate's public
/// API does not depend on quick-xml's error types.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Error {
    /// The data could not be written as XML.
    Serialize(String),
    /// The text is not a model description this crate understands.
    Deserialize(String),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Serialize(msg) => write!(f, "cannot write modelDescription.xml: {msg}"),
            Error::Deserialize(msg) => write!(f, "cannot read modelDescription.xml: {msg}"),
        }
    }
}

impl std::error::Error for Error {}

/// Writes `value` as a complete XML document: an XML declaration, then the root element
/// indented by two spaces, ending with a newline. The output depends only on `value`. Both
/// versions of the schema are written through it, so they share one layout.
pub(crate) fn write<T: Serialize>(value: &T) -> Result<String, Error> {
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let mut ser = quick_xml::se::Serializer::new(&mut xml);
    ser.indent(' ', 2);
    value
        .serialize(ser)
        .map_err(|e| Error::Serialize(e.to_string()))?;
    xml.push('\n');
    Ok(xml)
}

/// Reads an XML document into `T`, ignoring the elements and attributes `T` does not model.
pub(crate) fn read<T: DeserializeOwned>(xml: &str) -> Result<T, Error> {
    quick_xml::de::from_str(xml).map_err(|e| Error::Deserialize(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_display_names_direction() {
        let e = Error::Deserialize("bad".to_owned());
        assert_eq!(e.to_string(), "cannot read modelDescription.xml: bad");
    }
}
