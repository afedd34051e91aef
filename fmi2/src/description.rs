//! The FMI 2.0 modelDescription.xml of a model, generated from its variable table, and its
//! documentation, from the parts both versions share (`fmu_core::description`).

use fmu_core::description::{
    default_experiment, display_unit, doc_rows, documentation_page, enum_types, enumeration_items, header,
    initial, initial_knowns, log_categories, real_min, unit_definitions, Page,
};
use fmu_core::{Kind, Model, Variable};
use model_description::fmi2 as md;
use model_description::Causality;

/// The tool named in `generationTool`.
pub const GENERATION_TOOL: &str = concat!("dual-arm-fmu fmi2 layer ", env!("CARGO_PKG_VERSION"));

/// The typed modelDescription of `M`, with its GUID computed from its content.
pub fn model_description<M: Model>() -> md::ModelDescription {
    let info = M::INFO;
    let vars = M::variables();
    let enums = enum_types(vars);
    let model_variables = md::ModelVariables {
        variables: vars
            .iter()
            .enumerate()
            .map(|(i, v)| scalar_variable(i, v))
            .collect(),
    };

    // 1-based positions in ModelVariables.
    let index = |i: usize| i as u32 + 1;
    let by_name = |name: &String| vars.iter().position(|v| &v.name == name).map(index);
    let outputs: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].causality == Causality::Output)
        .collect();
    let derivatives: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].derivative_of.is_some())
        .collect();
    // Between events an output or a derivative depends on the states and inputs its row names.
    // A Co-Simulation-only model's outputs change only in fmi2DoStep: no direct feedthrough.
    let continuous = |i: usize| {
        let mut dependencies: Vec<u32> = vars[i].dependencies.iter().filter_map(by_name).collect();
        dependencies.sort_unstable();
        md::Unknown {
            index: index(i),
            dependencies: Some(dependencies),
        }
    };
    let initial_unknowns: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].causality == Causality::Output || vars[i].derivative_of.is_some())
        .collect();
    let model_structure = md::ModelStructure {
        outputs: (!outputs.is_empty()).then(|| md::Unknowns {
            unknowns: outputs.iter().map(|&i| continuous(i)).collect(),
        }),
        derivatives: (!derivatives.is_empty()).then(|| md::Unknowns {
            unknowns: derivatives.iter().map(|&i| continuous(i)).collect(),
        }),
        // Every output and every derivative is calculated (no start value), so each is an
        // initial unknown.
        initial_unknowns: (!initial_unknowns.is_empty()).then(|| md::Unknowns {
            unknowns: initial_unknowns
                .iter()
                .map(|&i| md::Unknown {
                    index: index(i),
                    dependencies: Some(
                        initial_knowns(vars, &vars[i].initial_dependencies)
                            .into_iter()
                            .map(index)
                            .collect(),
                    ),
                })
                .collect(),
        }),
    };

    md::ModelDescription {
        number_of_event_indicators: Some(M::EVENT_INDICATORS as u32),
        model_exchange: M::MODEL_EXCHANGE.then(|| md::ModelExchange {
            model_identifier: info.model_identifier.into(),
            needs_execution_tool: Some(false),
            completed_integrator_step_not_needed: Some(true),
            can_be_instantiated_only_once_per_process: Some(false),
            can_not_use_memory_management_functions: Some(true),
            can_get_and_set_fmu_state: Some(true),
            can_serialize_fmu_state: Some(true),
            provides_directional_derivative: Some(M::DIRECTIONAL_DERIVATIVES),
        }),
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
            provides_directional_derivative: Some(M::DIRECTIONAL_DERIVATIVES),
        }),
        unit_definitions: unit_definitions(vars),
        type_definitions: (!enums.is_empty()).then(|| md::TypeDefinitions {
            simple_types: enums
                .into_iter()
                .map(|e| md::SimpleType {
                    name: e.name.into(),
                    description: Some(e.description.into()),
                    enumeration: md::EnumerationType {
                        quantity: None,
                        items: enumeration_items(e),
                    },
                })
                .collect(),
        }),
        log_categories: Some(log_categories()),
        default_experiment: Some(default_experiment(&info)),
        model_variables,
        model_structure,
        ..md::ModelDescription::from(header(&info, GENERATION_TOOL, "structured"))
    }
    .with_computed_guid()
}

fn scalar_variable<M>(position: usize, v: &Variable<M>) -> md::ScalarVariable {
    let kind = match &v.kind {
        Kind::Real { unit, start, .. } => md::VariableKind::Real(md::RealAttributes {
            declared_type: None,
            quantity: None,
            unit: unit.map(|u| u.name.to_string()),
            display_unit: display_unit(*unit),
            relative_quantity: None,
            min: real_min(v.rule),
            max: None,
            nominal: None,
            unbounded: None,
            start: *start,
            derivative: v.derivative_of.map(|i| i as u32 + 1),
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
        initial: initial(v.causality),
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
    let guid = model_description::<M>().guid;
    let page = Page {
        interface: if M::MODEL_EXCHANGE {
            "FMI 2.0 Model Exchange and Co-Simulation"
        } else {
            "FMI 2.0 Co-Simulation"
        },
        token_name: "GUID",
        token: &guid,
        value_references: "The value reference is the variable's position in this table.",
        exit_initialization: "fmi2ExitInitializationMode",
        note: "",
    };
    documentation_page(&M::INFO, &page, &doc_rows(M::variables()))
}

/// The FMI 2.0 GUID of `M`, as the library's per-load identity.
pub fn guid<M: Model>() -> Result<String, String> {
    Ok(model_description::<M>().guid)
}
