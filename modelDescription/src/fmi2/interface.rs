//! `<ModelExchange>` and `<CoSimulation>` of FMI 2.0: the interface types and their capability
//! flags, the attributes both share (`fmi2ModelDescription.xsd`) declared once.

use serde::{Deserialize, Serialize};

interface_types! {
    shared {}
    shared after own {
        #[serde(
            rename = "@canBeInstantiatedOnlyOncePerProcess",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub can_be_instantiated_only_once_per_process: Option<bool>,
        #[serde(
            rename = "@canNotUseMemoryManagementFunctions",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub can_not_use_memory_management_functions: Option<bool>,
        /// `canGetAndSetFMUstate`.
        #[serde(
            rename = "@canGetAndSetFMUstate",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub can_get_and_set_fmu_state: Option<bool>,
        /// `canSerializeFMUstate`.
        #[serde(
            rename = "@canSerializeFMUstate",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub can_serialize_fmu_state: Option<bool>,
        #[serde(
            rename = "@providesDirectionalDerivative",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub provides_directional_derivative: Option<bool>,
    }
    /// `<ModelExchange>`: the Model Exchange interface and its capability flags (FMI 2.0.4, 3.3.1).
    /// Absent flags mean the XSD default (`false`). In an FMU that also has `<CoSimulation>` it
    /// comes first, as the XSD orders them.
    ModelExchange {
        #[serde(
            rename = "@completedIntegratorStepNotNeeded",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub completed_integrator_step_not_needed: Option<bool>,
    }
    /// `<CoSimulation>`: the Co-Simulation interface and its capability flags. Absent flags mean
    /// the XSD default (`false`, or `0` for `maxOutputDerivativeOrder`).
    CoSimulation {
        #[serde(
            rename = "@canHandleVariableCommunicationStepSize",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub can_handle_variable_communication_step_size: Option<bool>,
        #[serde(
            rename = "@canInterpolateInputs",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub can_interpolate_inputs: Option<bool>,
        #[serde(
            rename = "@maxOutputDerivativeOrder",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub max_output_derivative_order: Option<u32>,
        /// Spelled `canRunAsynchronuously` in the FMI 2.0 XSD.
        #[serde(
            rename = "@canRunAsynchronuously",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        pub can_run_asynchronuously: Option<bool>,
    }
}
