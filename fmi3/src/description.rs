//! The FMI 3.0 modelDescription.xml and documentation of a model, from its variable table.
//!
//! The twin of the FMI 2.0 layer's description, built from the same table with the same shared
//! pieces (`fmu_core::description::{unit_definitions, enum_types, initial, initial_knowns, ...}`), so the
//! two FMUs of a model declare the same variables with the same names, descriptions, units,
//! causality, variability, `initial`, start values and `min`. Written from FMI 3.0.2; where
//! FMI 3.0 asks for what FMI 2.0 did not have, this follows the standard:
//!
//! - `time` is declared as the one `independent` variable (2.4.7.4, `causality`): a `Float64`
//!   with value reference 0 ([`crate::dialect::TIME`]), `variability="continuous"`, no `start` and
//!   no `initial` (2.4.7.5, `initial` and `start`), and no `unit`, which then is implicitly `s`.
//! - Value references are unique across all variables whatever their type (2.4.7.4,
//!   `valueReference`): the table's variable at position `i` has `i + 1` ([`crate::dialect`]).
//! - The root carries `instantiationToken` in place of `guid` (2.4.1), a name-based UUID of the
//!   XML written with an empty token, as the FMI 2.0 GUID is, and no `numberOfEventIndicators`.
//! - `variableNamingConvention="flat"` (2.4.7.5.1): the names keep their FMI 2.0 spelling
//!   (`theta[1]`), which in FMI 3.0's structured convention would denote array elements.
//! - `<ModelStructure>` names unknowns and knowns by value reference (2.4.8), with an `<Output>`
//!   for every output and an `<InitialUnknown>` for every output with `initial="calculated"`.
//!   The dependencies are FMI 2.0's, renumbered: none for outputs (they change only in
//!   fmi3DoStep), the parameters and the inputs the table names for initial unknowns. `time`,
//!   which 2.4.8 counts among the knowns, is in neither list: the table does not say which
//!   outputs depend on the start time, and FMI 2.0 had no variable to name it by.
//! - The log categories are FMI 2.0's; their descriptions name the statuses `fmi3*`.
//! - The law is an `<Enumeration>` of an `<EnumerationType>` (2.4.4), read and written with
//!   fmi3GetInt64 / fmi3SetInt64.
//! - The capability flags are those of `fmi3InterfaceType.xsd`: state get/set and
//!   serialization, variable steps, the directional and adjoint derivatives of a model that
//!   computes them; no intermediate update, Co-Simulation event mode or early return. A model
//!   with Model Exchange has `<ModelExchange>` (before `<CoSimulation>`, as the XSD orders them)
//!   and an `<EventIndicator>` per event indicator; no `<ScheduledExecution>` element.

use model_description::fmi3 as v3;
use model_description::Causality;

use fmu_core::description::{
    default_experiment, display_unit, doc_rows, documentation_page, enum_types, enumeration_items, header,
    initial, initial_knowns, log_categories, real_min, unit_definitions, DocRow, Page,
};
use fmu_core::{Kind, Model, Variable};

use crate::dialect as vr;

/// The tool named in `generationTool`.
pub const GENERATION_TOOL: &str = concat!("dual-arm-fmu fmi3 layer ", env!("CARGO_PKG_VERSION"));

/// The typed FMI 3.0 modelDescription of `M`, with its instantiation token computed from it.
pub fn model_description<M: Model>() -> v3::ModelDescription {
    let info = M::INFO;
    let vars = M::variables();
    let mut variables = vec![time()];
    variables.extend(vars.iter().enumerate().map(|(i, v)| variable(i, v)));

    let outputs: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].causality == Causality::Output)
        .collect();
    let by_name = |name: &String| vars.iter().position(|v| &v.name == name).map(vr::of_index);
    let derivatives: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].derivative_of.is_some())
        .collect();
    // Between events (Model Exchange) an output or a derivative depends on the states and inputs
    // its row names, as in FMI 2.0; a Co-Simulation output changes in fmi3DoStep only.
    let continuous = |i: usize| {
        let mut dependencies: Vec<u32> = vars[i].dependencies.iter().filter_map(by_name).collect();
        dependencies.sort_unstable();
        v3::Unknown {
            value_reference: vr::of_index(i),
            dependencies: Some(dependencies),
        }
    };
    let initial_unknowns: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].causality == Causality::Output || vars[i].derivative_of.is_some())
        .collect();
    let model_structure = v3::ModelStructure {
        outputs: outputs.iter().map(|&i| continuous(i)).collect(),
        continuous_state_derivatives: derivatives.iter().map(|&i| continuous(i)).collect(),
        // FMI 3.0.2, 2.4.8: every event indicator, by the variable whose sign it follows, with
        // that variable's dependencies between events.
        event_indicators: M::EVENT_INDICATOR_VARIABLES
            .iter()
            .filter_map(|name| vars.iter().position(|v| v.name == *name))
            .map(continuous)
            .collect(),
        // Every output and every derivative is calculated (no start value), so each is an
        // initial unknown.
        initial_unknowns: initial_unknowns
            .iter()
            .map(|&i| v3::Unknown {
                value_reference: vr::of_index(i),
                dependencies: Some(
                    initial_knowns(vars, &vars[i].initial_dependencies)
                        .into_iter()
                        .map(vr::of_index)
                        .collect(),
                ),
            })
            .collect(),
    };

    let enums = enum_types(vars);
    let mut categories = log_categories();
    // The same categories as FMI 2.0; their descriptions name the statuses of FMI 3.0.
    for c in &mut categories.categories {
        c.description = c.description.take().map(|d| d.replace("fmi2", "fmi3"));
    }

    v3::ModelDescription {
        // needsCompletedIntegratorStep = false: the models have no step events (3.2.1).
        model_exchange: M::MODEL_EXCHANGE.then(|| v3::ModelExchange {
            model_identifier: info.model_identifier.into(),
            needs_execution_tool: Some(false),
            can_be_instantiated_only_once_per_process: Some(false),
            can_get_and_set_fmu_state: Some(true),
            can_serialize_fmu_state: Some(true),
            provides_directional_derivatives: Some(M::DIRECTIONAL_DERIVATIVES),
            provides_adjoint_derivatives: Some(M::DIRECTIONAL_DERIVATIVES),
            provides_per_element_dependencies: Some(false),
            needs_completed_integrator_step: Some(false),
            provides_evaluate_discrete_states: Some(false),
        }),
        co_simulation: Some(v3::CoSimulation {
            model_identifier: info.model_identifier.into(),
            needs_execution_tool: Some(false),
            can_be_instantiated_only_once_per_process: Some(false),
            can_get_and_set_fmu_state: Some(true),
            can_serialize_fmu_state: Some(true),
            // The adjoint is the transpose product of the same exact Jacobian.
            provides_directional_derivatives: Some(M::DIRECTIONAL_DERIVATIVES),
            provides_adjoint_derivatives: Some(M::DIRECTIONAL_DERIVATIVES),
            provides_per_element_dependencies: Some(false),
            can_handle_variable_communication_step_size: Some(true),
            fixed_internal_step_size: None,
            max_output_derivative_order: Some(0),
            recommended_intermediate_input_smoothness: None,
            provides_intermediate_update: Some(false),
            might_return_early_from_do_step: Some(false),
            can_return_early_after_intermediate_update: Some(false),
            has_event_mode: Some(false),
            provides_evaluate_discrete_states: Some(false),
        }),
        unit_definitions: unit_definitions(vars),
        type_definitions: (!enums.is_empty()).then(|| v3::TypeDefinitions {
            types: enums
                .into_iter()
                .map(|e| {
                    v3::TypeDefinition::EnumerationType(v3::EnumerationType {
                        name: e.name.into(),
                        description: Some(e.description.into()),
                        quantity: None,
                        items: enumeration_items(e),
                    })
                })
                .collect(),
        }),
        log_categories: Some(categories),
        default_experiment: Some(default_experiment(&info)),
        model_variables: v3::ModelVariables { variables },
        model_structure,
        ..v3::ModelDescription::from(header(&info, GENERATION_TOOL, "flat"))
    }
    .with_computed_instantiation_token()
}

/// What the documentation says of `time`.
const TIME_DESCRIPTION: &str = "Simulation time, the independent variable";

/// `time`, the independent variable.
fn time() -> v3::Variable {
    v3::Variable::Float64(v3::Float64 {
        name: "time".into(),
        value_reference: vr::TIME,
        description: Some(TIME_DESCRIPTION.into()),
        causality: Some(Causality::Independent),
        variability: Some(v3::Variability::Continuous),
        ..Default::default()
    })
}

/// The variable at `position` of the table, with its FMI 3.0 value reference.
fn variable<M>(position: usize, v: &Variable<M>) -> v3::Variable {
    let typed = match &v.kind {
        Kind::Real { unit, start, .. } => v3::Variable::Float64(v3::Float64 {
            unit: unit.map(|u| u.name.to_string()),
            display_unit: display_unit(*unit),
            min: real_min(v.rule),
            start: *start,
            derivative: v.derivative_of.map(vr::of_index),
            ..Default::default()
        }),
        Kind::Integer { start, .. } => v3::Variable::Int32(v3::Int32 {
            start: *start,
            ..Default::default()
        }),
        Kind::Boolean { start, .. } => v3::Variable::Boolean(v3::Boolean {
            start: *start,
            ..Default::default()
        }),
        Kind::Enumeration { declared, start, .. } => v3::Variable::Enumeration(v3::Enumeration {
            declared_type: declared.name.into(),
            start: start.map(i64::from),
            ..Default::default()
        }),
    };
    typed.with_shared(v3::Shared {
        name: v.name.clone(),
        value_reference: vr::of_index(position),
        description: Some(v.description.clone()),
        causality: Some(v.causality),
        variability: Some(v.variability),
        initial: initial(v.causality),
    })
}

/// The modelDescription.xml of `M` as FMI 3.0 (Model Exchange if the model offers it, and
/// Co-Simulation).
pub fn model_description_xml<M: Model>() -> Result<String, String> {
    model_description::<M>().to_xml().map_err(|e| e.to_string())
}

/// The `instantiationToken` of `M`'s FMI 3.0 modelDescription.
pub fn instantiation_token<M: Model>() -> String {
    model_description::<M>().instantiation_token
}

/// `documentation/index.html` of the FMI 3.0 FMU of `M`: as FMI 2.0's, with `time` first, the
/// FMI 3.0 value references and type names, and the fmi3 functions.
pub fn documentation_html<M: Model>() -> String {
    let token = instantiation_token::<M>();
    let page = Page {
        interface: if M::MODEL_EXCHANGE {
            "FMI 3.0 Model Exchange and Co-Simulation"
        } else {
            "FMI 3.0 Co-Simulation"
        },
        token_name: "instantiation token",
        token: &token,
        value_references: "The value reference of <code>time</code> is 0; the other variables \
                           follow in table order from 1, each one more than in the FMI 2.0 FMU \
                           (FMI 3.0 numbers all variables together, whatever their type).",
        exit_initialization: "fmi3ExitInitializationMode",
        note: "<p>The notes below were written for the FMI 2.0 interface of this model and name \
               its functions; the equations and the variables are those of this FMU too.</p>\n",
    };
    let mut rows = vec![DocRow {
        name: "time".into(),
        value_reference: vr::TIME,
        causality: Causality::Independent,
        variability: v3::Variability::Continuous,
        type_name: "Float64",
        unit: "s".into(),
        start: Some("startTime of fmi3EnterInitializationMode".into()),
        range: String::new(),
        description: TIME_DESCRIPTION.into(),
    }];
    rows.extend(doc_rows(M::variables()).into_iter().map(|r| DocRow {
        value_reference: vr::of_index(r.value_reference as usize),
        type_name: match r.type_name {
            "Real" => "Float64",
            "Integer" => "Int32",
            other => other,
        },
        ..r
    }));
    documentation_page(&M::INFO, &page, &rows)
}
