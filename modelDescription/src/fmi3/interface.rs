//! `<ModelExchange>` and `<CoSimulation>` of FMI 3.0: the interface types and their capability
//! flags, the attributes of every interface type (`fmi3InterfaceType.xsd`) declared once.

use serde::{Deserialize, Serialize};

use crate::values;

interface_types! {
    shared {
        #[serde(
            rename = "@canBeInstantiatedOnlyOncePerProcess",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub can_be_instantiated_only_once_per_process: Option<bool>,
        /// `canGetAndSetFMUState`.
        #[serde(
            rename = "@canGetAndSetFMUState",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub can_get_and_set_fmu_state: Option<bool>,
        #[serde(
            rename = "@canSerializeFMUState",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub can_serialize_fmu_state: Option<bool>,
        #[serde(
            rename = "@providesDirectionalDerivatives",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub provides_directional_derivatives: Option<bool>,
        #[serde(
            rename = "@providesAdjointDerivatives",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub provides_adjoint_derivatives: Option<bool>,
        #[serde(
            rename = "@providesPerElementDependencies",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub provides_per_element_dependencies: Option<bool>,
    }
    shared after own {}
    /// `<ModelExchange>` (`fmi3ModelExchange` in `fmi3InterfaceType.xsd`): the attributes of every
    /// interface type, then those of Model Exchange. Absent flags mean the XSD default (`false`).
    ModelExchange {
        #[serde(
            rename = "@needsCompletedIntegratorStep",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub needs_completed_integrator_step: Option<bool>,
        #[serde(
            rename = "@providesEvaluateDiscreteStates",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub provides_evaluate_discrete_states: Option<bool>,
    }
    /// `<CoSimulation>` (`fmi3CoSimulation` in `fmi3InterfaceType.xsd`): the attributes of every
    /// interface type, then those of Co-Simulation. Absent flags mean the XSD default (`false`,
    /// `0`). `modelIdentifier` prefixes nothing in FMI 3.0 (the functions keep their names), but
    /// still names the shared library in `binaries/<platform>/`.
    CoSimulation {
        #[serde(
            rename = "@canHandleVariableCommunicationStepSize",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub can_handle_variable_communication_step_size: Option<bool>,
        #[serde(
            rename = "@fixedInternalStepSize",
            default,
            skip_serializing_if = "Option::is_none",
            with = "values::opt_f64"
        )]
        pub fixed_internal_step_size: Option<f64>,
        #[serde(
            rename = "@maxOutputDerivativeOrder",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub max_output_derivative_order: Option<u32>,
        #[serde(
            rename = "@recommendedIntermediateInputSmoothness",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub recommended_intermediate_input_smoothness: Option<i32>,
        #[serde(
            rename = "@providesIntermediateUpdate",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub provides_intermediate_update: Option<bool>,
        #[serde(
            rename = "@mightReturnEarlyFromDoStep",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub might_return_early_from_do_step: Option<bool>,
        #[serde(
            rename = "@canReturnEarlyAfterIntermediateUpdate",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub can_return_early_after_intermediate_update: Option<bool>,
        #[serde(rename = "@hasEventMode", default, skip_serializing_if = "Option::is_none")]
        pub has_event_mode: Option<bool>,
        #[serde(
            rename = "@providesEvaluateDiscreteStates",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub provides_evaluate_discrete_states: Option<bool>,
    }
}
