//! The initial dependencies each model declares (`ModelStructure/InitialUnknowns`), against the
//! ones observed: an input changed before initialization may move only the outputs that say
//! they depend on it, and every output that names a particular input does move with it.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmu_controller::Controller;
use fmu_core::{InitialDependencies, Kind, Log, Model, Variable};
use fmu_plant::Plant;
use model_description::Causality;

/// A model at its start values (each Real parameter moved off it by about 1 % when `moved`, so
/// that no output agrees with another value by the coincidence of round start values), with
/// `change` applied to it, initialized at t = 0; its outputs.
fn initial_outputs<M: Model>(moved: bool, change: impl FnOnce(&mut M)) -> Vec<(String, String)> {
    let mut m = M::with_start_values();
    for v in M::variables() {
        if let (
            true,
            Causality::Parameter,
            Kind::Real {
                get, set: Some(set), ..
            },
        ) = (moved, v.causality, &v.kind)
        {
            let x = get(&m, v.index);
            set(&mut m, v.index, x * 1.01 + 0.001);
        }
    }
    change(&mut m);
    m.initialize(0.0, &Log::silent()).expect("initializes");
    M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| (v.name.clone(), value(&m, v)))
        .collect()
}

/// The value as text (bit-exact for Reals), so that any change shows.
fn value<M>(m: &M, v: &Variable<M>) -> String {
    match &v.kind {
        Kind::Real { get, .. } => format!("{:x}", get(m, v.index).to_bits()),
        Kind::Integer { get, .. } | Kind::Enumeration { get, .. } => get(m, v.index).to_string(),
        Kind::Boolean { get, .. } => get(m, v.index).to_string(),
    }
}

/// Each input changed on its own, at the start values and off them: the outputs that moved
/// must declare a dependency on it, and off the start values the outputs that name it must
/// have moved.
fn check<M: Model>() {
    check_at::<M>(false);
    check_at::<M>(true);
}

fn check_at<M: Model>(moved: bool) {
    let base = initial_outputs::<M>(moved, |_| {});
    for input in M::variables().iter().filter(|v| v.causality == Causality::Input) {
        let changed = initial_outputs::<M>(moved, |m| match &input.kind {
            Kind::Real {
                get, set: Some(set), ..
            } => {
                let x = get(m, input.index);
                set(m, input.index, x + 0.01 * x.abs().max(1.0));
            }
            Kind::Boolean {
                get, set: Some(set), ..
            } => set(m, input.index, !get(m, input.index)),
            _ => panic!("{}: an input of an unexpected kind", input.name),
        });
        for (out, (b, c)) in M::variables()
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .zip(base.iter().zip(&changed))
        {
            let declared = match &out.initial_dependencies {
                InitialDependencies::Parameters => false,
                InitialDependencies::ParametersAndInputs => true,
                InitialDependencies::ParametersAnd(names) => names.contains(&input.name),
            };
            assert!(
                b.1 == c.1 || declared,
                "{}: {} moves with {} but declares no dependency on it",
                M::INFO.model_name,
                out.name,
                input.name
            );
            if let (true, InitialDependencies::ParametersAnd(names)) = (moved, &out.initial_dependencies) {
                assert!(
                    b.1 != c.1 || !names.contains(&input.name),
                    "{}: {} declares a dependency on {} but does not move with it",
                    M::INFO.model_name,
                    out.name,
                    input.name
                );
            }
        }
    }
}

#[test]
fn plant_declares_the_initial_dependencies_it_has() {
    check::<Plant>();
}

#[test]
fn controller_declares_the_initial_dependencies_it_has() {
    check::<Controller>();
}
