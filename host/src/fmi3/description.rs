//! What the host reads from an FMI 3.0 modelDescription.xml (FMI 3.0.2, 2.4): the model's
//! names, the instantiationToken, every variable with its value reference, type, causality,
//! variability and start value, and the items of the enumeration types.
//!
//! The base types map onto the host's [`Type`]: `Float64` is [`Type::Real`], `Int32`
//! [`Type::Integer`], `Boolean`, `String` and `Enumeration` are themselves; any other FMI 3.0 type
//! is [`Type::Other`]. Defaults the attributes leave out follow 2.4.7.4: causality `local`;
//! variability `fixed` for parameters, `continuous` for Float64 and `discrete` for the rest.

use std::collections::HashMap;

use crate::{xml, Causality, Type, Variability, Variable};

/// The enumeration type of TypeDefinitions: its items' names and values, in their order.
#[derive(Debug, Clone, PartialEq)]
pub struct EnumerationType {
    /// The type's name.
    pub name: String,
    /// Its items, `(name, value)`.
    pub items: Vec<(String, i64)>,
}

/// The parts of an FMI 3.0 modelDescription.xml the host uses.
#[derive(Debug, Clone, PartialEq)]
pub struct Description {
    /// `fmiVersion`.
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `instantiationToken`.
    pub instantiation_token: String,
    /// `CoSimulation` `modelIdentifier`, if there is a CoSimulation element.
    pub co_simulation: Option<String>,
    /// `ModelExchange` `modelIdentifier`, if there is a ModelExchange element.
    pub model_exchange: Option<String>,
    /// The number of event indicators: ModelStructure's `<EventIndicator>`s (2.4.8).
    pub number_of_event_indicators: usize,
    /// The number of continuous states: ModelStructure's `<ContinuousStateDerivative>`s.
    pub number_of_continuous_states: usize,
    /// Every variable, in the order of ModelVariables.
    pub variables: Vec<Variable>,
    /// The `declaredType` of each variable that has one, by the variable's name.
    pub declared_types: HashMap<String, String>,
    /// The enumeration types of TypeDefinitions.
    pub enumeration_types: Vec<EnumerationType>,
}

const ROOT: &str = "fmiModelDescription";

impl Description {
    /// Reads `xml`.
    pub fn from_xml(xml: &str) -> Result<Description, String> {
        let mut d = Description {
            fmi_version: String::new(),
            model_name: String::new(),
            instantiation_token: String::new(),
            co_simulation: None,
            model_exchange: None,
            number_of_event_indicators: 0,
            number_of_continuous_states: 0,
            variables: Vec::new(),
            declared_types: HashMap::new(),
            enumeration_types: Vec::new(),
        };
        xml::walk(xml, |up, e| {
            let up: Vec<&str> = up.iter().map(String::as_str).collect();
            match (up.as_slice(), e.name.as_str()) {
                ([], ROOT) => {
                    d.fmi_version = e.required("fmiVersion")?.into();
                    d.model_name = e.required("modelName")?.into();
                    d.instantiation_token = e.required("instantiationToken")?.into();
                }
                ([], other) => return Err(format!("the root element is <{other}>, not <{ROOT}>")),
                ([ROOT], "CoSimulation") => {
                    d.co_simulation = Some(e.required("modelIdentifier")?.into());
                }
                ([ROOT], "ModelExchange") => {
                    d.model_exchange = Some(e.required("modelIdentifier")?.into());
                }
                ([ROOT, "ModelStructure"], "ContinuousStateDerivative") => {
                    d.number_of_continuous_states += 1;
                }
                ([ROOT, "ModelStructure"], "EventIndicator") => {
                    d.number_of_event_indicators += 1;
                }
                ([ROOT, "TypeDefinitions"], "EnumerationType") => {
                    d.enumeration_types.push(EnumerationType {
                        name: e.required("name")?.into(),
                        items: Vec::new(),
                    });
                }
                ([ROOT, "TypeDefinitions", "EnumerationType"], "Item") => {
                    let item = (e.required("name")?.to_string(), xml::number(e, "value")?);
                    if let Some(t) = d.enumeration_types.last_mut() {
                        t.items.push(item);
                    }
                }
                ([ROOT, "ModelVariables"], _) => {
                    let v = variable(e)?;
                    if let Some(t) = e.get("declaredType") {
                        d.declared_types.insert(v.name.clone(), t.into());
                    }
                    d.variables.push(v);
                }
                _ => {}
            }
            Ok(())
        })?;
        Ok(d)
    }
}

fn variable(e: &xml::Element) -> Result<Variable, String> {
    let name = e.required("name")?.to_string();
    let ty = match e.name.as_str() {
        "Float64" => Type::Real,
        "Int32" => Type::Integer,
        "Boolean" => Type::Boolean,
        "String" => Type::String,
        "Enumeration" => Type::Enumeration,
        _ => Type::Other,
    };
    let causality = xml::causality(e, &name)?;
    let absent = if matches!(causality, Causality::Parameter | Causality::CalculatedParameter) {
        Variability::Fixed
    } else if ty == Type::Real {
        Variability::Continuous
    } else {
        Variability::Discrete
    };
    let variability = xml::variability(e, &name, absent)?;
    let start = xml::start(e, &name, ty)?;
    Ok(Variable {
        name,
        vr: xml::number(e, "valueReference")?,
        ty,
        causality,
        variability,
        start,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Value;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{abc}">
  <CoSimulation modelIdentifier="M_id" canGetAndSetFMUState="true"/>
  <TypeDefinitions>
    <Float64Type name="Angle" unit="rad"/>
    <EnumerationType name="Law"><Item name="A" value="1"/><Item name="B" value="7"/></EnumerationType>
  </TypeDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="x" valueReference="1" causality="output"><Dimension start="2"/></Float64>
    <Enumeration name="law" valueReference="2" causality="parameter" variability="tunable" declaredType="Law" start="7"/>
    <Boolean name="b" valueReference="3" causality="input" start="true"/>
    <Int8 name="small" valueReference="4" start="3"/>
  </ModelVariables>
  <ModelStructure><Output valueReference="1"/></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn model_exchange_and_its_counts_are_read() {
        let me = xml::with_model_exchange(
            XML,
            concat!(
                r#"<ContinuousStateDerivative valueReference="1"/><ContinuousStateDerivative valueReference="1"/>"#,
                r#"<InitialUnknown valueReference="1"/><EventIndicator valueReference="1"/>"#,
            ),
        );
        let count = |d: &Description| (d.number_of_event_indicators, d.number_of_continuous_states);
        xml::check_model_exchange::<crate::fmi3::library::Fmi3>(XML, &me, count, (1, 2));
    }

    #[test]
    fn names_variables_and_items_are_read() {
        let d = Description::from_xml(XML).unwrap();
        assert_eq!(
            (
                d.fmi_version.as_str(),
                d.model_name.as_str(),
                d.instantiation_token.as_str()
            ),
            ("3.0", "M", "{abc}")
        );
        assert_eq!(d.co_simulation.as_deref(), Some("M_id"));
        let names: Vec<&str> = d.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["time", "x", "law", "b", "small"]);
        let x = &d.variables[1];
        assert_eq!((x.vr, x.ty, x.causality), (1, Type::Real, Causality::Output));
        assert_eq!(x.variability, Variability::Continuous);
        let law = &d.variables[2];
        assert_eq!(
            (law.ty, law.start.clone()),
            (Type::Enumeration, Some(Value::Integer(7)))
        );
        assert_eq!(d.declared_types["law"], "Law");
        assert_eq!(d.variables[3].start, Some(Value::Boolean(true)));
        assert_eq!(d.variables[3].variability, Variability::Discrete);
        assert_eq!(
            (d.variables[4].ty, d.variables[4].start.clone()),
            (Type::Other, None)
        );
        assert_eq!(
            d.enumeration_types,
            [EnumerationType {
                name: "Law".into(),
                items: vec![("A".into(), 1), ("B".into(), 7)]
            }]
        );
    }

    #[test]
    fn a_bad_description_says_what_is_wrong() {
        let e = Description::from_xml(&XML.replace(r#" instantiationToken="{abc}""#, "")).unwrap_err();
        assert!(e.contains("instantiationToken"), "{e}");
        let e = Description::from_xml(&XML.replace(r#"valueReference="3""#, r#"valueReference="x""#))
            .unwrap_err();
        assert!(e.contains("valueReference") && e.contains("\"x\""), "{e}");
        let e = Description::from_xml("<fmiModelDescription fmiVersion=\"3.0\"").unwrap_err();
        assert!(!e.is_empty());
    }
}
