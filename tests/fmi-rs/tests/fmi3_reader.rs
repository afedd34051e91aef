//! The two gaps of the `fmi` crate's FMI 3.0 reader that the FMI 3.0 import works around
//! (src/fmi3/import.rs), on a small modelDescription of the shape the FMUs write: each test
//! fails once the crate closes its gap, so that the workaround is then removed.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmi::fmi3::schema::{Fmi3ModelDescription, Variable};
use fmi::schema::traits::FmiModelDescription;
use fmi_rs_master::fmi3::{enumeration_variables, without_unread_attributes, UNREAD_FLOAT64_ATTRIBUTES};

const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{x}">
  <CoSimulation modelIdentifier="M"/>
  <UnitDefinitions><Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit></UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="ControlLaw"><Item name="PID" value="0"/><Item name="SMC" value="1"/></EnumerationType>
  </TypeDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="theta[1]" valueReference="1" description="a &amp; b" causality="output" unit="rad" displayUnit="deg" quantity="Angle" nominal="1"/>
    <Enumeration name="law" valueReference="2" declaredType="ControlLaw" causality="parameter" variability="tunable" start="1"/>
    <Boolean name="grasp" valueReference="3" causality="input" start="false"/>
  </ModelVariables>
  <ModelStructure><Output valueReference="1"/></ModelStructure>
</fmiModelDescription>"#;

#[test]
fn the_crate_refuses_units_on_float64_variables() {
    let err = Fmi3ModelDescription::deserialize(XML)
        .err()
        .map(|e| e.to_string());
    // Refused for the attribute the workaround removes, not for anything else in the XML.
    assert_eq!(
        err.as_deref(),
        Some(r#"unknown field "unit" in element "FmiFloat64""#),
        "the crate now reads unit on <Float64>: drop the workaround"
    );
    // Each of the attributes removed is one the crate refuses, on its own.
    let readable = without_unread_attributes(XML).unwrap();
    for attribute in UNREAD_FLOAT64_ATTRIBUTES {
        let time = r#"<Float64 name="time""#;
        assert!(readable.contains(time), "{readable}");
        let one = readable.replace(time, &format!(r#"<Float64 {attribute}="1" name="time""#));
        let err = Fmi3ModelDescription::deserialize(&one)
            .err()
            .map(|e| e.to_string());
        assert_eq!(
            err,
            Some(format!(r#"unknown field "{attribute}" in element "FmiFloat64""#)),
            "the crate now reads {attribute} on <Float64>: drop it from the workaround"
        );
    }
}

#[test]
fn without_the_unread_attributes_the_crate_reads_the_rest() {
    let readable = without_unread_attributes(XML).unwrap();
    for attribute in UNREAD_FLOAT64_ATTRIBUTES {
        assert!(
            !readable.contains(&format!(" {attribute}=\"")),
            "{attribute} left in:\n{readable}"
        );
    }
    // Only those attributes went; the escaped description and everything else stayed.
    assert!(readable.contains(r#"description="a &amp; b""#), "{readable}");
    assert!(
        readable.contains(r#"<DisplayUnit name="deg" factor="57.29577951308232"/>"#),
        "{readable}"
    );
    let md = Fmi3ModelDescription::deserialize(&readable).unwrap_or_else(|e| panic!("{e}\n{readable}"));
    let names: Vec<(&str, u32)> = md
        .model_variables
        .variables
        .iter()
        .map(|v| match v {
            Variable::Float64(v) => (v.name.as_str(), v.value_reference),
            Variable::Boolean(v) => (v.name.as_str(), v.value_reference),
            other => panic!("{other:?}"),
        })
        .collect();
    // The crate skips the Enumeration variable without a word: it must be read elsewhere.
    assert_eq!(names, [("time", 0), ("theta[1]", 1), ("grasp", 3)]);
}

#[test]
fn the_enumeration_variables_are_read_beside_the_crate() {
    let vars = enumeration_variables(XML).unwrap();
    assert_eq!(vars.len(), 1);
    assert_eq!(
        (
            vars[0].name.as_str(),
            vars[0].value_reference,
            vars[0].declared_type.as_str()
        ),
        ("law", 2, "ControlLaw")
    );
}
