//! Reading an FMU's modelDescription.xml element by element, whatever its FMI version: each
//! element's name, attributes and ancestors, so that a reader picks out what it needs by position;
//! and the attributes both versions spell alike (numbers, causality, variability, start values).

use std::collections::HashMap;

use quick_xml::events::{BytesStart, Event};

use crate::{Causality, Type, Value, Variability};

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

/// The attribute `name` of `e` as a number of type `T`.
pub(crate) fn number<T: std::str::FromStr>(e: &Element, name: &str) -> Result<T, String>
where
    T::Err: std::fmt::Display,
{
    let text = e.required(name)?;
    text.trim()
        .parse()
        .map_err(|err| format!("<{} {name}={text:?}>: {err}", e.name))
}

/// The `causality` of the variable `variable` (`local` when absent; FMI 3.0's
/// `structuralParameter` is a parameter).
pub(crate) fn causality(e: &Element, variable: &str) -> Result<Causality, String> {
    Ok(match e.get("causality").unwrap_or("local") {
        "parameter" | "structuralParameter" => Causality::Parameter,
        "calculatedParameter" => Causality::CalculatedParameter,
        "input" => Causality::Input,
        "output" => Causality::Output,
        "local" => Causality::Local,
        "independent" => Causality::Independent,
        other => return Err(format!("{variable}: unknown causality {other:?}")),
    })
}

/// The `variability` of the variable `variable`, `absent` when the attribute is.
pub(crate) fn variability(e: &Element, variable: &str, absent: Variability) -> Result<Variability, String> {
    Ok(match e.get("variability") {
        None => absent,
        Some("constant") => Variability::Constant,
        Some("fixed") => Variability::Fixed,
        Some("tunable") => Variability::Tunable,
        Some("discrete") => Variability::Discrete,
        Some("continuous") => Variability::Continuous,
        Some(other) => return Err(format!("{variable}: unknown variability {other:?}")),
    })
}

/// The `start` of `e`, the element of the variable `variable` of base type `ty`, if it has one
/// (none for [`Type::Other`]).
pub(crate) fn start(e: &Element, variable: &str, ty: Type) -> Result<Option<Value>, String> {
    Ok(match (e.get("start"), ty) {
        (None, _) | (Some(_), Type::Other) => None,
        (Some(_), Type::Real) => Some(Value::Real(number(e, "start")?)),
        (Some(_), Type::Integer | Type::Enumeration) => Some(Value::Integer(number(e, "start")?)),
        (Some(text), Type::Boolean) => Some(Value::Boolean(match text.trim() {
            "true" | "1" => true,
            "false" | "0" => false,
            other => return Err(format!("{variable}: start {other:?} is not a Boolean")),
        })),
        (Some(text), Type::String) => Some(Value::String(text.into())),
    })
}

/// Checks a version's reader (its [`crate::library::Import`]) on the ModelExchange element:
/// `plain`, a description of the Co-Simulation `M_id` alone, has no ME, no state and no
/// indicator; `me` has the ME `M_me` too and `counts` (indicators, states, as `count` reads them).
#[cfg(test)]
pub(crate) fn check_model_exchange<I: crate::library::Import>(
    plain: &str,
    me: &str,
    count: fn(&I::Description) -> (usize, usize),
    counts: (usize, usize),
) {
    let interfaces = |xml| {
        let d = I::read(xml).unwrap();
        let ids = (
            I::me_identifier(&d).map(str::to_string),
            I::identifier(&d).map(str::to_string),
        );
        (ids, count(&d))
    };
    let id = |s: &str| Some(s.to_string());
    assert_eq!(interfaces(plain), ((None, id("M_id")), (0, 0)));
    assert_eq!(interfaces(me), ((id("M_me"), id("M_id")), counts));
}

/// `xml` with `<ModelExchange modelIdentifier="M_me"/>` before its `<CoSimulation` and
/// `structure` at the start of its `<ModelStructure>`.
#[cfg(test)]
pub(crate) fn with_model_exchange(xml: &str, structure: &str) -> String {
    xml.replace(
        "<CoSimulation ",
        r#"<ModelExchange modelIdentifier="M_me"/><CoSimulation "#,
    )
    .replace("<ModelStructure>", &format!("<ModelStructure>{structure}"))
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
