//! What the host reads from an FMI 2.0 modelDescription.xml (FMI 2.0.4, 2.2): the model's
//! names, the GUID, every variable with its value reference, type, causality, variability and
//! start value, and the items of the enumeration types. It is the host's own reader, not the
//! exporters' schema types, so that a mistake there is not read back as right here.
//!
//! A `<ScalarVariable>` holds its attributes, its one type element (`<Real>`, `<Integer>`,
//! `<Boolean>`, `<String>`, `<Enumeration>`) the type, the start value and the `declaredType`.
//! Defaults the attributes leave out follow 2.2.7: causality `local`, variability `continuous`.

use std::collections::HashMap;

use crate::{xml, Type, Variability, Variable};

/// One item of an enumeration type.
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    /// The item's name.
    pub name: String,
    /// Its value.
    pub value: i32,
}

/// An enumeration type of TypeDefinitions (`<SimpleType>` with `<Enumeration>`): its items in
/// their order.
#[derive(Debug, Clone, PartialEq)]
pub struct EnumerationType {
    /// The type's name.
    pub name: String,
    /// Its items.
    pub items: Vec<Item>,
}

/// The parts of an FMI 2.0 modelDescription.xml the host uses.
#[derive(Debug, Clone, PartialEq)]
pub struct Description {
    /// `fmiVersion`.
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `guid`.
    pub guid: String,
    /// `CoSimulation` `modelIdentifier`, if there is a CoSimulation element.
    pub co_simulation: Option<String>,
    /// `ModelExchange` `modelIdentifier`, if there is a ModelExchange element.
    pub model_exchange: Option<String>,
    /// `numberOfEventIndicators` (0 when absent).
    pub number_of_event_indicators: usize,
    /// The number of continuous states: the `<Unknown>`s of ModelStructure's `<Derivatives>`
    /// (2.2.8).
    pub number_of_continuous_states: usize,
    /// Every variable, in the order of ModelVariables.
    pub variables: Vec<Variable>,
    /// The `declaredType` of each variable that has one, by the variable's name.
    pub declared_types: HashMap<String, String>,
    /// The enumeration types of TypeDefinitions.
    pub enumeration_types: Vec<EnumerationType>,
}

const ROOT: &str = "fmiModelDescription";
const VARIABLES: &str = "ModelVariables";

/// A `<ScalarVariable>` read up to its type element.
struct Pending {
    name: String,
    vr: u32,
    causality: crate::Causality,
    variability: Variability,
}

impl Description {
    /// Reads `xml`.
    pub fn from_xml(xml: &str) -> Result<Description, String> {
        let mut d = Description {
            fmi_version: String::new(),
            model_name: String::new(),
            guid: String::new(),
            co_simulation: None,
            model_exchange: None,
            number_of_event_indicators: 0,
            number_of_continuous_states: 0,
            variables: Vec::new(),
            declared_types: HashMap::new(),
            enumeration_types: Vec::new(),
        };
        let mut simple_type: Option<String> = None;
        let mut pending: Option<Pending> = None;
        xml::walk(xml, |up, e| {
            let up: Vec<&str> = up.iter().map(String::as_str).collect();
            match (up.as_slice(), e.name.as_str()) {
                ([], ROOT) => {
                    d.fmi_version = e.required("fmiVersion")?.into();
                    d.model_name = e.required("modelName")?.into();
                    d.guid = e.required("guid")?.into();
                    if e.get("numberOfEventIndicators").is_some() {
                        d.number_of_event_indicators = xml::number(e, "numberOfEventIndicators")?;
                    }
                }
                ([], other) => return Err(format!("the root element is <{other}>, not <{ROOT}>")),
                ([ROOT], "CoSimulation") => {
                    d.co_simulation = Some(e.required("modelIdentifier")?.into());
                }
                ([ROOT], "ModelExchange") => {
                    d.model_exchange = Some(e.required("modelIdentifier")?.into());
                }
                ([ROOT, "ModelStructure", "Derivatives"], "Unknown") => {
                    d.number_of_continuous_states += 1;
                }
                ([ROOT, "TypeDefinitions"], "SimpleType") => {
                    simple_type = Some(e.required("name")?.into());
                }
                ([ROOT, "TypeDefinitions", "SimpleType"], "Enumeration") => {
                    let name = simple_type.clone().unwrap_or_default();
                    d.enumeration_types.push(EnumerationType {
                        name,
                        items: Vec::new(),
                    });
                }
                ([ROOT, "TypeDefinitions", "SimpleType", "Enumeration"], "Item") => {
                    let item = Item {
                        name: e.required("name")?.into(),
                        value: xml::number(e, "value")?,
                    };
                    if let Some(t) = d.enumeration_types.last_mut() {
                        t.items.push(item);
                    }
                }
                ([ROOT, VARIABLES], "ScalarVariable") => {
                    if let Some(p) = pending.take() {
                        return Err(format!("{}: <ScalarVariable> without a type element", p.name));
                    }
                    let name = e.required("name")?.to_string();
                    pending = Some(Pending {
                        vr: xml::number(e, "valueReference")?,
                        causality: xml::causality(e, &name)?,
                        variability: xml::variability(e, &name, Variability::Continuous)?,
                        name,
                    });
                }
                ([ROOT, VARIABLES, "ScalarVariable"], kind) => {
                    let ty = match kind {
                        "Real" => Type::Real,
                        "Integer" => Type::Integer,
                        "Boolean" => Type::Boolean,
                        "String" => Type::String,
                        "Enumeration" => Type::Enumeration,
                        // Annotations and the like.
                        _ => return Ok(()),
                    };
                    let p = pending
                        .take()
                        .ok_or_else(|| format!("a second type element <{kind}> in one <ScalarVariable>"))?;
                    if let Some(t) = e.get("declaredType") {
                        d.declared_types.insert(p.name.clone(), t.into());
                    }
                    let start = xml::start(e, &p.name, ty)?;
                    d.variables.push(Variable {
                        name: p.name,
                        vr: p.vr,
                        ty,
                        causality: p.causality,
                        variability: p.variability,
                        start,
                    });
                }
                _ => {}
            }
            Ok(())
        })?;
        match pending {
            Some(p) => Err(format!("{}: <ScalarVariable> without a type element", p.name)),
            None => Ok(d),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Causality, Value};

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{abc}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="M_id" canGetAndSetFMUstate="true"/>
  <TypeDefinitions>
    <SimpleType name="Angle"><Real unit="rad"/></SimpleType>
    <SimpleType name="Law"><Enumeration><Item name="A" value="1"/><Item name="B" value="7"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="x" valueReference="1" causality="output"><Real start="0.5"/></ScalarVariable>
    <ScalarVariable name="law" valueReference="2" causality="parameter" variability="tunable"><Enumeration declaredType="Law" start="7"/></ScalarVariable>
    <ScalarVariable name="b" valueReference="3" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="s" valueReference="4" variability="fixed" causality="parameter"><String start="a &lt; b"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2"/></Outputs></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn names_variables_and_items_are_read() {
        let d = Description::from_xml(XML).unwrap();
        assert_eq!(
            (d.fmi_version.as_str(), d.model_name.as_str(), d.guid.as_str()),
            ("2.0", "M", "{abc}")
        );
        assert_eq!(d.co_simulation.as_deref(), Some("M_id"));
        let names: Vec<&str> = d.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["time", "x", "law", "b", "s"]);
        let x = &d.variables[1];
        assert_eq!((x.vr, x.ty, x.causality), (1, Type::Real, Causality::Output));
        assert_eq!(
            (x.variability, x.start.clone()),
            (Variability::Continuous, Some(Value::Real(0.5)))
        );
        let law = &d.variables[2];
        assert_eq!(
            (law.ty, law.variability, law.start.clone()),
            (Type::Enumeration, Variability::Tunable, Some(Value::Integer(7)))
        );
        assert_eq!(d.declared_types["law"], "Law");
        assert_eq!(d.variables[3].start, Some(Value::Boolean(true)));
        assert_eq!(d.variables[4].start, Some(Value::String("a < b".into())));
        let item = |name: &str, value| Item {
            name: name.into(),
            value,
        };
        assert_eq!(
            d.enumeration_types,
            [EnumerationType {
                name: "Law".into(),
                items: vec![item("A", 1), item("B", 7)]
            }]
        );
    }

    #[test]
    fn model_exchange_and_its_counts_are_read() {
        let me = xml::with_model_exchange(
            &XML.replace(r#"numberOfEventIndicators="0""#, r#"numberOfEventIndicators="3""#),
            r#"<Derivatives><Unknown index="2"/><Unknown index="2" dependencies=""/></Derivatives>"#,
        );
        let count = |d: &Description| (d.number_of_event_indicators, d.number_of_continuous_states);
        xml::check_model_exchange::<crate::fmi2::library::Fmi2>(XML, &me, count, (3, 2));
        let e = Description::from_xml(&me.replace(
            r#"numberOfEventIndicators="3""#,
            r#"numberOfEventIndicators="-1""#,
        ))
        .unwrap_err();
        assert!(e.contains("numberOfEventIndicators"), "{e}");
    }

    #[test]
    fn a_bad_description_says_what_is_wrong() {
        let e = Description::from_xml(&XML.replace(r#" guid="{abc}""#, "")).unwrap_err();
        assert!(e.contains("guid"), "{e}");
        let e = Description::from_xml(&XML.replace(r#"valueReference="3""#, r#"valueReference="x""#))
            .unwrap_err();
        assert!(e.contains("valueReference") && e.contains("\"x\""), "{e}");
        let e = Description::from_xml(&XML.replace("<Real start=\"0.5\"/>", "")).unwrap_err();
        assert!(e.contains("x: <ScalarVariable> without a type element"), "{e}");
        let e = Description::from_xml("<fmiModelDescription fmiVersion=\"2.0\"").unwrap_err();
        assert!(!e.is_empty());
    }
}
