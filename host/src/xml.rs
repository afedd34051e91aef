//! Reading an FMU's modelDescription.xml element by element, whatever its FMI version: each
//! element's name, attributes and ancestors, so that a reader picks out what it needs by position.

use std::collections::HashMap;

use quick_xml::events::{BytesStart, Event};

/// One element: its name and its attributes, unescaped.
pub(crate) struct Element {
    pub(crate) name: String,
    pub(crate) attributes: HashMap<String, String>,
}

impl Element {
    /// The attribute `name`, if present.
    pub(crate) fn get(&self, name: &str) -> Option<&str> {
        self.attributes.get(name).map(String::as_str)
    }

    /// The attribute `name`, which the element must have.
    pub(crate) fn required(&self, name: &str) -> Result<&str, String> {
        self.get(name)
            .ok_or_else(|| format!("<{}> has no attribute {name}", self.name))
    }
}

fn element(start: &BytesStart<'_>) -> Result<Element, String> {
    let name = start.name().as_ref().to_string();
    let mut attributes = HashMap::new();
    for a in start.attributes() {
        let a = a.map_err(|e| format!("<{name}>: {e}"))?;
        let value = a
            .normalized_value(quick_xml::XmlVersion::Implicit1_0)
            .map_err(|e| format!("<{name}>: {e}"))?;
        attributes.insert(a.key.as_ref().to_string(), value.into_owned());
    }
    Ok(Element { name, attributes })
}

/// Calls `visit` with every element of `xml`, in document order, with the names of the
/// elements it is in (its ancestors, the root first).
pub(crate) fn walk(
    xml: &str,
    mut visit: impl FnMut(&[String], &Element) -> Result<(), String>,
) -> Result<(), String> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut ancestors: Vec<String> = Vec::new();
    loop {
        let event = reader
            .read_event()
            .map_err(|e| format!("modelDescription.xml at byte {}: {e}", reader.error_position()))?;
        match event {
            Event::Start(start) => {
                let e = element(&start)?;
                visit(&ancestors, &e)?;
                ancestors.push(e.name);
            }
            Event::Empty(start) => visit(&ancestors, &element(&start)?)?,
            Event::End(_) => {
                ancestors.pop();
            }
            Event::Eof => return Ok(()),
            _ => {}
        }
    }
}

/// The `fmiVersion` of the root element of `xml`.
pub(crate) fn fmi_version(xml: &str) -> Result<String, String> {
    let mut version = None;
    walk(xml, |ancestors, e| {
        if ancestors.is_empty() {
            version = Some(e.required("fmiVersion")?.to_string());
        }
        Ok(())
    })?;
    version.ok_or_else(|| "modelDescription.xml has no root element".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elements_come_with_their_ancestors_and_unescaped_attributes() {
        let xml = r#"<?xml version="1.0"?><a fmiVersion="3.0"><b x="1 &lt; 2"/><c><d/></c></a>"#;
        let mut seen = Vec::new();
        walk(xml, |up, e| {
            seen.push((up.join("/"), e.name.clone(), e.get("x").map(str::to_string)));
            Ok(())
        })
        .unwrap();
        assert_eq!(
            seen,
            [
                ("".into(), "a".into(), None),
                ("a".into(), "b".into(), Some("1 < 2".into())),
                ("a".into(), "c".into(), None),
                ("a/c".into(), "d".into(), None),
            ]
        );
        assert_eq!(fmi_version(xml).unwrap(), "3.0");
        assert!(fmi_version("<a/>").unwrap_err().contains("fmiVersion"));
    }
}
