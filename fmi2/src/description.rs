//! The modelDescription.xml of a model, generated from its variable table.

use model_description as md;
use model_description::{Causality, Initial, Variability};

use crate::logging::CATEGORIES;
use crate::units::Unit;
use crate::{EnumType, InitialDependencies, Kind, Model, Variable};

/// The tool named in `generationTool`.
pub const GENERATION_TOOL: &str = concat!("dual-arm-fmu fmi2 layer ", env!("CARGO_PKG_VERSION"));

/// The typed modelDescription of `M`, with its GUID computed from its content.
pub fn model_description<M: Model>() -> md::ModelDescription {
    let info = M::INFO;
    let vars = M::variables();
    let model_variables = md::ModelVariables {
        variables: vars
            .iter()
            .enumerate()
            .map(|(i, v)| scalar_variable(i, v))
            .collect(),
    };

    // 1-based positions in ModelVariables.
    let index = |i: usize| i as u32 + 1;
    let outputs: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].causality == Causality::Output)
        .collect();
    // The knowns an output depends on in initialization mode, in index order.
    let knowns = |deps: &InitialDependencies| -> Vec<u32> {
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
            .map(index)
            .collect()
    };
    let model_structure = md::ModelStructure {
        // A co-simulation output of this layer only changes in fmi2DoStep: no direct feedthrough.
        outputs: (!outputs.is_empty()).then(|| md::Unknowns {
            unknowns: outputs
                .iter()
                .map(|&i| md::Unknown {
                    index: index(i),
                    dependencies: Some(vec![]),
                })
                .collect(),
        }),
        derivatives: None,
        // Every output is calculated (no start value), so every output is an initial unknown.
        initial_unknowns: (!outputs.is_empty()).then(|| md::Unknowns {
            unknowns: outputs
                .iter()
                .map(|&i| md::Unknown {
                    index: index(i),
                    dependencies: Some(knowns(&vars[i].initial_dependencies)),
                })
                .collect(),
        }),
    };

    let mut units: Vec<&'static Unit> = Vec::new();
    for v in vars {
        if let Kind::Real { unit: Some(u), .. } = v.kind {
            if !units.iter().any(|known| known.name == u.name) {
                units.push(u);
            }
        }
    }
    units.sort_by_key(|u| u.name);

    let mut enums = Vec::new();
    for v in vars {
        if let Kind::Enumeration { declared, .. } = v.kind {
            if !enums.iter().any(|e: &&EnumType| e.name == declared.name) {
                enums.push(declared);
            }
        }
    }

    md::ModelDescription {
        fmi_version: "2.0".into(),
        model_name: info.model_name.into(),
        guid: String::new(),
        description: Some(info.description.into()),
        author: Some(info.author.into()),
        version: Some(info.version.into()),
        copyright: Some(info.copyright.into()),
        license: Some(info.license.into()),
        generation_tool: Some(GENERATION_TOOL.into()),
        variable_naming_convention: Some("structured".into()),
        number_of_event_indicators: Some(0),
        co_simulation: Some(md::CoSimulation {
            model_identifier: info.model_identifier.into(),
            needs_execution_tool: Some(false),
            can_handle_variable_communication_step_size: Some(true),
            can_interpolate_inputs: Some(false),
            max_output_derivative_order: Some(0),
            can_run_asynchronuously: Some(false),
            can_be_instantiated_only_once_per_process: Some(false),
            can_not_use_memory_management_functions: Some(true),
            can_get_and_set_fmu_state: Some(true),
            can_serialize_fmu_state: Some(true),
            provides_directional_derivative: Some(false),
        }),
        unit_definitions: (!units.is_empty()).then(|| md::UnitDefinitions {
            units: units.iter().map(|u| unit_definition(u)).collect(),
        }),
        type_definitions: (!enums.is_empty()).then(|| md::TypeDefinitions {
            simple_types: enums
                .iter()
                .map(|e| md::SimpleType {
                    name: e.name.into(),
                    description: Some(e.description.into()),
                    enumeration: md::EnumerationType {
                        quantity: None,
                        items: e
                            .items
                            .iter()
                            .map(|&(name, value, description)| md::Item {
                                name: name.into(),
                                value,
                                description: Some(description.into()),
                            })
                            .collect(),
                    },
                })
                .collect(),
        }),
        log_categories: Some(md::LogCategories {
            categories: CATEGORIES
                .iter()
                .map(|&(name, description)| md::Category {
                    name: name.into(),
                    description: Some(description.into()),
                })
                .collect(),
        }),
        default_experiment: Some(md::DefaultExperiment {
            start_time: Some(info.start_time),
            stop_time: Some(info.stop_time),
            tolerance: None,
            step_size: Some(info.step_size),
        }),
        model_variables,
        model_structure,
    }
    .with_computed_guid()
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

fn scalar_variable<M>(position: usize, v: &Variable<M>) -> md::ScalarVariable {
    let initial = match v.causality {
        Causality::Parameter => Some(Initial::Exact),
        Causality::Output => Some(Initial::Calculated),
        _ => None,
    };
    let kind = match &v.kind {
        Kind::Real { unit, start, .. } => md::VariableKind::Real(md::RealAttributes {
            declared_type: None,
            quantity: None,
            unit: unit.map(|u| u.name.to_string()),
            display_unit: unit.and_then(|u| u.display.first()).map(|d| d.0.to_string()),
            relative_quantity: None,
            // The XML can only say "min, inclusive"; a Positive rule is checked strictly at
            // initialization.
            min: v.rule.map(|_| 0.0),
            max: None,
            nominal: None,
            unbounded: None,
            start: *start,
            derivative: None,
            reinit: None,
        }),
        Kind::Integer { start, .. } => md::VariableKind::Integer(md::IntegerAttributes {
            declared_type: None,
            quantity: None,
            min: None,
            max: None,
            start: *start,
        }),
        Kind::Boolean { start, .. } => md::VariableKind::Boolean(md::BooleanAttributes {
            declared_type: None,
            start: *start,
        }),
        Kind::Enumeration { declared, start, .. } => {
            md::VariableKind::Enumeration(md::EnumerationAttributes {
                declared_type: declared.name.into(),
                quantity: None,
                min: None,
                max: None,
                start: *start,
            })
        }
    };
    md::ScalarVariable {
        name: v.name.clone(),
        value_reference: position as u32,
        description: Some(v.description.clone()),
        causality: Some(v.causality),
        variability: Some(v.variability),
        initial,
        can_handle_multiple_set_per_time_instant: None,
        kind,
    }
}

/// The modelDescription.xml text of `M`.
pub fn model_description_xml<M: Model>() -> Result<String, String> {
    model_description::<M>().to_xml().map_err(|e| e.to_string())
}

/// `documentation/index.html` of `M`: the model's own page followed by the variable table.
pub fn documentation_html<M: Model>() -> String {
    let info = M::INFO;
    let md = model_description::<M>();
    let mut rows = String::new();
    for (i, v) in M::variables().iter().enumerate() {
        let (unit, start) = match &v.kind {
            Kind::Real { unit, start, .. } => (unit.map_or("", |u| u.name), start.map(|s| s.to_string())),
            Kind::Integer { start, .. } => ("", start.map(|s| s.to_string())),
            Kind::Boolean { start, .. } => ("", start.map(|s| s.to_string())),
            Kind::Enumeration { declared, start, .. } => (
                "",
                start.map(|s| format!("{} ({})", declared.item(s).unwrap_or("?"), s)),
            ),
        };
        let range = match (&v.kind, v.rule) {
            (_, Some(rule)) => rule.range().to_owned(),
            (Kind::Enumeration { declared, .. }, None) => declared
                .items
                .iter()
                .map(|(name, value, _)| format!("{value} = {name}"))
                .collect::<Vec<_>>()
                .join(", "),
            _ => String::new(),
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            i,
            causality_name(v.causality),
            variability_name(v.variability),
            v.type_name(),
            escape(unit),
            escape(start.as_deref().unwrap_or("calculated")),
            escape(&range),
            escape(&v.description)
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{name}</title>\n\
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.45}}\
table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:2px 6px;text-align:left;vertical-align:top}}\
code,pre{{background:#f4f4f4}}</style>\n</head>\n<body>\n<h1>{name}</h1>\n<p>{description}</p>\n\
<p>FMI 2.0 Co-Simulation, model identifier <code>{id}</code>, GUID <code>{guid}</code>, version {version}.</p>\n\
{documentation}\n<h2>Variables</h2>\n<p>The value reference is the variable's position in this table.</p>\n\
<p>Tunable parameters may also be set between steps; every parameter is checked against its range at \
fmi2ExitInitializationMode, and a tunable one again when it is set.</p>\n\
<table>\n<tr><th>Name</th><th>Value reference</th><th>Causality</th><th>Variability</th><th>Type</th><th>Unit</th>\
<th>Start</th><th>Range</th><th>Description</th></tr>\n\
{rows}</table>\n</body>\n</html>\n",
        name = escape(info.model_name),
        description = escape(info.description),
        id = escape(info.model_identifier),
        guid = escape(&md.guid),
        version = escape(info.version),
        documentation = info.documentation,
    )
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
