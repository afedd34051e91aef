//! The modelDescription generated from the toy's variable table, checked against the FMI 2.0
//! rules it must follow.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::*;
use model_description::fmi2::{ModelDescription, VariableKind};
use model_description::{Causality, Initial, Variability};

fn md() -> ModelDescription {
    fmi2::description::model_description::<PointMass>()
}

/// The toy's variables in declaration order, which is value-reference order.
const NAMES: [&str; 13] = [
    "F[1]", "fail", "m", "c", "gain", "substeps", "method", "x0", "x", "v", "a", "energy", "moving",
];

#[test]
fn value_references_are_positions() {
    let md = md();
    let vars = &md.model_variables.variables;
    assert_eq!(vars.len(), NAMES.len());
    for (i, (v, name)) in vars.iter().zip(NAMES).enumerate() {
        assert_eq!(v.name, name);
        assert_eq!(v.value_reference, i as u32, "{name}");
    }
    assert_eq!(vars[vr::F as usize].name, "F[1]");
    assert_eq!(vars[vr::MOVING as usize].name, "moving");
    assert_eq!(vr::COUNT as usize, vars.len());
}

/// 1-based indices of the variables with this causality.
fn indices(md: &ModelDescription, causality: Causality) -> Vec<u32> {
    md.model_variables
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Some(causality))
        .map(|(i, _)| i as u32 + 1)
        .collect()
}

#[test]
fn model_structure() {
    let md = md();
    // x, v, a, energy, moving: positions 9..=13.
    let outputs = vec![9, 10, 11, 12, 13];
    assert_eq!(indices(&md, Causality::Output), outputs);
    let listed = md.model_structure.outputs.as_ref().expect("<Outputs>");
    assert_eq!(
        listed.unknowns.iter().map(|u| u.index).collect::<Vec<_>>(),
        outputs
    );
    for u in &listed.unknowns {
        // Outputs only change in fmi2DoStep: no direct feedthrough, and it must be said
        // (a missing attribute means "depends on everything").
        assert_eq!(u.dependencies, Some(vec![]), "output {}", u.index);
    }
    assert!(md.model_structure.derivatives.is_none());

    let initial = md
        .model_structure
        .initial_unknowns
        .as_ref()
        .expect("<InitialUnknowns>");
    let idx: Vec<u32> = initial.unknowns.iter().map(|u| u.index).collect();
    assert_eq!(
        idx, outputs,
        "InitialUnknowns: exactly the (calculated) outputs, by index"
    );
    let parameters = vec![3, 4, 5, 6, 7, 8];
    let inputs = vec![1, 2];
    assert_eq!(indices(&md, Causality::Parameter), parameters);
    assert_eq!(indices(&md, Causality::Input), inputs);
    for u in &initial.unknowns {
        let deps = u.dependencies.clone().expect("dependencies given");
        // a = (gain F - c v) / m depends on the input F during initialization; the others on
        // the parameters only.
        let expected: Vec<u32> = if u.index == 11 {
            vec![1, 2, 3, 4, 5, 6, 7, 8]
        } else {
            parameters.clone()
        };
        assert_eq!(deps, expected, "initial unknown {}", u.index);
    }
}

#[test]
fn units_are_declared() {
    let md = md();
    let defs = md.unit_definitions.as_ref().expect("UnitDefinitions");
    let mut used = 0;
    for v in &md.model_variables.variables {
        if let VariableKind::Real(r) = &v.kind {
            if let Some(unit) = &r.unit {
                used += 1;
                let def = defs
                    .units
                    .iter()
                    .find(|u| &u.name == unit)
                    .unwrap_or_else(|| panic!("unit {unit} of {} not declared", v.name));
                if let Some(d) = &r.display_unit {
                    assert!(
                        def.display_units.iter().any(|du| &du.name == d),
                        "displayUnit {d} of {} not declared under {unit}",
                        v.name
                    );
                }
            } else {
                assert!(r.display_unit.is_none(), "{}", v.name);
            }
        }
    }
    assert_eq!(used, 8, "every Real but gain has a unit");
    let names: Vec<&str> = defs.units.iter().map(|u| u.name.as_str()).collect();
    for n in ["N", "kg", "N.s/m", "m", "m/s", "m/s2", "J"] {
        assert!(names.contains(&n), "{n} in {names:?}");
    }
    // No unit is declared twice.
    let mut sorted = names.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(sorted.len(), names.len());
    let v = &md.model_variables.variables[vr::V as usize];
    let VariableKind::Real(r) = &v.kind else { panic!() };
    assert_eq!(r.display_unit.as_deref(), Some("km/h"));
}

#[test]
fn variables_follow_the_fmi_rules() {
    let md = md();
    for v in &md.model_variables.variables {
        let causality = v.causality.expect("causality written");
        let variability = v.variability.expect("variability written");
        let start = match &v.kind {
            VariableKind::Real(r) => r.start.is_some(),
            VariableKind::Integer(i) => i.start.is_some(),
            VariableKind::Boolean(b) => b.start.is_some(),
            VariableKind::Enumeration(e) => e.start.is_some(),
            VariableKind::String(s) => s.start.is_some(),
        };
        match causality {
            Causality::Parameter => {
                assert!(
                    matches!(variability, Variability::Fixed | Variability::Tunable),
                    "{}",
                    v.name
                );
                assert_eq!(v.initial, Some(Initial::Exact), "{}", v.name);
                assert!(start, "{}", v.name);
            }
            Causality::Input => {
                assert!(v.initial.is_none(), "{}", v.name);
                assert!(start, "{}", v.name);
            }
            Causality::Output => {
                assert_eq!(v.initial, Some(Initial::Calculated), "{}", v.name);
                assert!(!start, "{}: calculated variables have no start", v.name);
            }
            other => panic!("{}: unexpected causality {other:?}", v.name),
        }
        if !matches!(v.kind, VariableKind::Real(_)) {
            assert_ne!(
                variability,
                Variability::Continuous,
                "{}: only Real may be continuous",
                v.name
            );
        }
    }
    let var = |vr: u32| &md.model_variables.variables[vr as usize];
    assert_eq!(var(vr::GAIN).variability, Some(Variability::Tunable));
    assert_eq!(var(vr::SUBSTEPS).variability, Some(Variability::Tunable));
    assert_eq!(var(vr::M).variability, Some(Variability::Fixed));
    assert_eq!(var(vr::METHOD).variability, Some(Variability::Fixed));
    assert_eq!(var(vr::F).variability, Some(Variability::Continuous));
    assert_eq!(var(vr::FAIL).variability, Some(Variability::Discrete));
    assert_eq!(var(vr::MOVING).variability, Some(Variability::Discrete));

    // The enumeration's declared type exists and lists items 1, 2, 3.
    let VariableKind::Enumeration(e) = &var(vr::METHOD).kind else {
        panic!("method is an Enumeration")
    };
    assert_eq!(e.start, Some(2));
    let types = md.type_definitions.as_ref().expect("TypeDefinitions");
    let t = types
        .simple_types
        .iter()
        .find(|t| t.name == e.declared_type)
        .expect("declared type defined");
    let values: Vec<i32> = t.enumeration.items.iter().map(|i| i.value).collect();
    assert_eq!(values, vec![1, 2, 3]);

    // Start values as declared in the toy's table.
    let VariableKind::Real(m) = &var(vr::M).kind else {
        panic!()
    };
    assert_eq!(m.start, Some(1.0));
    assert_eq!(m.min, Some(0.0), "m > 0 is shown as min = 0");
}

#[test]
fn guid_is_a_fingerprint_of_the_interface() {
    let a = md();
    assert_eq!(a.guid, a.computed_guid());
    assert_eq!(
        fmi2::description::model_description::<PointMass>().guid,
        a.guid,
        "deterministic"
    );
    let heavy = fmi2::description::model_description::<PointMassHeavy>();
    let other = fmi2::description::model_description::<OtherMass>();
    assert_ne!(heavy.guid, a.guid, "one start value differs");
    assert_ne!(other.guid, a.guid);
    assert_eq!(
        fmu::<PointMass>().guid().unwrap(),
        a.guid,
        "the FMU checks the GUID it describes"
    );
    assert_eq!(fmu::<PointMassHeavy>().guid().unwrap(), heavy.guid);
    // The GUID is in the {8-4-4-4-12} form.
    let g = a.guid.trim_start_matches('{').trim_end_matches('}');
    let groups: Vec<usize> = g.split('-').map(str::len).collect();
    assert_eq!(groups, vec![8, 4, 4, 4, 12], "{}", a.guid);
    assert!(a.guid.starts_with('{') && a.guid.ends_with('}'));
}

#[test]
fn xml_reads_back_equal() {
    let md = md();
    let xml = fmi2::description::model_description_xml::<PointMass>().unwrap();
    let back = ModelDescription::from_xml(&xml).unwrap();
    assert_eq!(back, md);
    // What is read back writes the same bytes: nothing written is lost or reordered on reading.
    assert_eq!(back.to_xml().unwrap(), xml);
    assert!(xml.contains("dependencies=\"\""), "no-feedthrough outputs say so");
    assert!(xml.contains("canHandleVariableCommunicationStepSize=\"true\""));
    assert!(xml.contains("canGetAndSetFMUstate=\"true\""));
    assert!(xml.contains("canSerializeFMUstate=\"true\""));
    let co = md.co_simulation.as_ref().unwrap();
    assert_eq!(co.model_identifier, "PointMass");
}

#[test]
fn documentation_lists_every_variable() {
    let html = fmi2::description::documentation_html::<PointMass>();
    for name in NAMES {
        assert!(html.contains(&format!("<code>{name}</code>")), "{name}");
    }
    assert!(html.contains(&md().guid));
}
