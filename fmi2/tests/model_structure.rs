//! The plant's FMI 2.0 `ModelStructure`, read from the modelDescription.xml the layer writes,
//! against the dependencies of its equations (`fmu_plant::sensitivity::depends_structurally`,
//! itself checked against the sparsity the exact Jacobian measures): `Derivatives` and
//! `Outputs` on the continuous states and Real inputs, `InitialUnknowns` on the Real inputs (and
//! at least on the start parameters of the states the equations read).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::BTreeSet;

use fmu_plant::sensitivity::{depends_structurally, Known, Unknown};
use fmu_plant::Plant;
use model_description::fmi2::ModelDescription;
use model_description::Causality;

/// The description as the FMU carries it: the layer's XML, parsed back.
fn description() -> ModelDescription {
    let xml = fmi2::description::model_description_xml::<Plant>().expect("the plant's XML");
    ModelDescription::from_xml(&xml).expect("the plant's XML parses")
}

/// The name of the variable at 1-based `index`.
fn name(md: &ModelDescription, index: u32) -> String {
    md.model_variables.variables[index as usize - 1].name.clone()
}

/// Each unknown of a list by name, with the names of its declared dependencies.
fn declared(
    md: &ModelDescription,
    list: &model_description::fmi2::Unknowns,
) -> Vec<(String, BTreeSet<String>)> {
    list.unknowns
        .iter()
        .map(|u| {
            let deps = u
                .dependencies
                .as_ref()
                .unwrap_or_else(|| panic!("{}: no dependencies attribute", name(md, u.index)));
            (name(md, u.index), deps.iter().map(|&d| name(md, d)).collect())
        })
        .collect()
}

/// The Jacobian's knowns `unknown` depends on, by name (`load.m`, an output of time alone, is
/// no row of the Jacobian and depends on none).
fn structural(unknown: &str) -> BTreeSet<String> {
    match Unknown::from_name(unknown) {
        Some(u) => Known::all()
            .filter(|&k| depends_structurally(u, k))
            .map(Known::name)
            .collect(),
        None => {
            assert_eq!(unknown, "load.m", "an unknown the Jacobian does not have");
            BTreeSet::new()
        }
    }
}

/// The Real inputs of the description.
fn real_inputs(md: &ModelDescription) -> BTreeSet<String> {
    md.model_variables
        .variables
        .iter()
        .filter(|v| v.causality == Some(Causality::Input) && Known::from_name(&v.name).is_some())
        .map(|v| v.name.clone())
        .collect()
}

/// Between events: the declared dependencies on states and Real inputs are the structural
/// ones, and any other is a discrete input (`grasp`, no known of a Jacobian).
fn check_continuous(md: &ModelDescription, list: &model_description::fmi2::Unknowns, what: &str) {
    let knowns: BTreeSet<String> = Known::all().map(Known::name).collect();
    assert!(!list.unknowns.is_empty(), "{what}: empty");
    for (unknown, deps) in declared(md, list) {
        let on_knowns: BTreeSet<String> = deps.intersection(&knowns).cloned().collect();
        assert_eq!(on_knowns, structural(&unknown), "{what}: {unknown}");
        for other in deps.difference(&knowns) {
            let v = md
                .model_variables
                .variables
                .iter()
                .find(|v| &v.name == other)
                .unwrap();
            assert_eq!(
                v.causality,
                Some(Causality::Input),
                "{what}: {unknown} on {other}"
            );
        }
    }
}

#[test]
fn derivatives_depend_on_what_the_equations_say() {
    let md = description();
    let list = md.model_structure.derivatives.as_ref().expect("<Derivatives>");
    let names: Vec<String> = declared(&md, list).into_iter().map(|(n, _)| n).collect();
    let expected: Vec<String> = Unknown::all()
        .filter(|u| matches!(u, Unknown::Derivative(_)))
        .map(Unknown::name)
        .collect();
    assert_eq!(
        names, expected,
        "one <Unknown> per state derivative, in state order"
    );
    check_continuous(&md, list, "Derivatives");
}

#[test]
fn outputs_depend_on_what_the_equations_say() {
    let md = description();
    let list = md.model_structure.outputs.as_ref().expect("<Outputs>");
    let names: BTreeSet<String> = declared(&md, list).into_iter().map(|(n, _)| n).collect();
    let outputs: BTreeSet<String> = md
        .model_variables
        .variables
        .iter()
        .filter(|v| v.causality == Some(Causality::Output))
        .map(|v| v.name.clone())
        .collect();
    assert_eq!(names, outputs, "one <Unknown> per output");
    check_continuous(&md, list, "Outputs");
}

/// The parameter a state starts from: `theta0[j]`, `omega0[j]`; the filtered accelerations
/// start at 0.
fn start_parameter(state: &str) -> Option<String> {
    let (base, rest) = state.split_once('[')?;
    matches!(base, "theta" | "omega").then(|| format!("{base}0[{rest}"))
}

/// At initialization the states are no knowns: they are computed from their start parameters.
/// An initial unknown depends on a Real input exactly where its equation does, and is declared
/// to depend on a state's start parameter wherever its equation depends on the state. (The
/// variable table declares every initial unknown dependent on every parameter, so the start
/// parameters too: coarser than the equations, which FMI 2.0 allows, but it means this half is
/// an inclusion, not an equality.)
#[test]
fn initial_unknowns_depend_on_the_inputs_and_start_values_the_equations_say() {
    let md = description();
    let list = md
        .model_structure
        .initial_unknowns
        .as_ref()
        .expect("<InitialUnknowns>");
    let inputs = real_inputs(&md);
    let starts: BTreeSet<String> = Known::all().filter_map(|k| start_parameter(&k.name())).collect();
    assert_eq!(starts.len(), 8);
    let mut checked = 0;
    let mut wrong = Vec::new();
    for (unknown, deps) in declared(&md, list) {
        let on_inputs: BTreeSet<String> = deps.intersection(&inputs).cloned().collect();
        let on_starts: BTreeSet<String> = deps.intersection(&starts).cloned().collect();
        let equation = structural(&unknown);
        let want_inputs: BTreeSet<String> = equation.intersection(&inputs).cloned().collect();
        let want_starts: BTreeSet<String> = equation.iter().filter_map(|k| start_parameter(k)).collect();
        if on_inputs != want_inputs {
            wrong.push(format!(
                "{unknown} on the inputs: declared {on_inputs:?}, equations {want_inputs:?}"
            ));
        }
        if !on_starts.is_superset(&want_starts) {
            wrong.push(format!(
                "{unknown} on the start values: declared {on_starts:?}, equations {want_starts:?}"
            ));
        }
        checked += 1;
    }
    assert!(wrong.is_empty(), "InitialUnknowns: {wrong:#?}");
    // Every output and every derivative.
    let outputs = md
        .model_variables
        .variables
        .iter()
        .filter(|v| v.causality == Some(Causality::Output) || v.name.starts_with("der("))
        .count();
    assert_eq!(checked, outputs);
}
