//! The parts of a modelDescription that FMI 2.0 and FMI 3.0 write alike, from the variable table.
//!
//! Units, enumeration items, log categories and the default experiment have the same XML in
//! both versions; which variables get which `initial`, `min` and display unit, and which knowns
//! an output depends on in initialization mode, is the same decision in both.

use model_description::fmi2 as md;
use model_description::{Causality, Initial};

use crate::logging::CATEGORIES;
use crate::units::Unit;
use crate::{EnumType, InitialDependencies, Kind, ModelInfo, Rule, Variable};

/// `UnitDefinitions`: every unit a Real variable uses, once, sorted by name; `None` if none.
pub fn unit_definitions<M>(vars: &[Variable<M>]) -> Option<md::UnitDefinitions> {
    let mut units: Vec<&'static Unit> = Vec::new();
    for v in vars {
        if let Kind::Real { unit: Some(u), .. } = v.kind {
            if !units.iter().any(|known| known.name == u.name) {
                units.push(u);
            }
        }
    }
    units.sort_by_key(|u| u.name);
    (!units.is_empty()).then(|| md::UnitDefinitions {
        units: units.iter().map(|u| unit_definition(u)).collect(),
    })
}

fn unit_definition(u: &Unit) -> md::Unit {
    let exp = |e: i32| (e != 0).then_some(e);
    md::Unit {
        name: u.name.into(),
        base_unit: Some(md::BaseUnit {
            kg: exp(u.kg),
            m: exp(u.m),
            s: exp(u.s),
            a: None,
            k: None,
            mol: None,
            cd: None,
            rad: exp(u.rad),
            factor: None,
            offset: None,
        }),
        display_units: u
            .display
            .iter()
            .map(|&(name, factor)| md::DisplayUnit {
                name: name.into(),
                factor: Some(factor),
                offset: None,
            })
            .collect(),
    }
}

/// The enumeration types the variables declare, once each, in order of first use.
pub fn enum_types<M>(vars: &[Variable<M>]) -> Vec<&'static EnumType> {
    let mut enums: Vec<&'static EnumType> = Vec::new();
    for v in vars {
        if let Kind::Enumeration { declared, .. } = v.kind {
            if !enums.iter().any(|e| e.name == declared.name) {
                enums.push(declared);
            }
        }
    }
    enums
}

/// The `<Item>`s of an enumeration type.
pub fn enumeration_items(e: &EnumType) -> Vec<md::Item> {
    e.items
        .iter()
        .map(|&(name, value, description)| md::Item {
            name: name.into(),
            value,
            description: Some(description.into()),
        })
        .collect()
}

/// `LogCategories`: the layer's categories.
pub fn log_categories() -> md::LogCategories {
    md::LogCategories {
        categories: CATEGORIES
            .iter()
            .map(|&(name, description)| md::Category {
                name: name.into(),
                description: Some(description.into()),
            })
            .collect(),
    }
}

/// `DefaultExperiment` from the model's info.
pub fn default_experiment(info: &ModelInfo) -> md::DefaultExperiment {
    md::DefaultExperiment {
        start_time: Some(info.start_time),
        stop_time: Some(info.stop_time),
        tolerance: None,
        step_size: Some(info.step_size),
    }
}

/// `initial` of a variable with this causality: parameters are exact, outputs calculated (no
/// start value), inputs have none.
pub fn initial(causality: Causality) -> Option<Initial> {
    match causality {
        Causality::Parameter => Some(Initial::Exact),
        Causality::Output => Some(Initial::Calculated),
        _ => None,
    }
}

/// `min` of a Real variable with this range rule.
pub fn real_min(rule: Option<Rule>) -> Option<f64> {
    // The XML can only say "min, inclusive"; a Positive rule is checked strictly at
    // initialization.
    rule.map(|_| 0.0)
}

/// `displayUnit` of a Real variable with this unit: the unit's first display unit.
pub fn display_unit(unit: Option<&Unit>) -> Option<String> {
    unit.and_then(|u| u.display.first()).map(|d| d.0.to_string())
}

/// The table positions of the knowns an output with these dependencies depends on in
/// initialization mode, in table order: every parameter, and the inputs the dependencies name.
pub fn initial_knowns<M>(vars: &[Variable<M>], deps: &InitialDependencies) -> Vec<usize> {
    // The variant is resolved into plain values before the loop. Matching on it inside the
    // loop let the optimizer (fat LTO) test the slice of `ParametersAnd` ahead of the tag,
    // whatever the variant: harmless, as the result is the same either way, but a branch
    // on an undefined value to valgrind's memcheck.
    let (every_input, named): (bool, &[String]) = match deps {
        InitialDependencies::Parameters => (false, &[]),
        InitialDependencies::ParametersAndInputs => (true, &[]),
        InitialDependencies::ParametersAnd(names) => (false, names),
    };
    (0..vars.len())
        .filter(|&i| match vars[i].causality {
            Causality::Parameter => true,
            Causality::Input => every_input || named.contains(&vars[i].name),
            _ => false,
        })
        .collect()
}
