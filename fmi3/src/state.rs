//! The state machines of FMI 3.0.2, Co-Simulation (sections 2.3 and 4.2.1) and Model Exchange
//! (sections 2.3 and 3.2.1), as one table: each function has the set of states in which it may
//! be called, checked in one place before it does anything.
//!
//! An instance's core keeps its life-cycle stage as the core's [`fmu_core::call::State`],
//! which both layers share (an FMU state saved by one is that of the same model); this module
//! reads it as FMI 3.0's states:
//!
//! | core stage | FMI 3.0 state |
//! | --- | --- |
//! | Instantiated | Instantiated |
//! | InitializationMode | Initialization Mode |
//! | StepComplete | Step Mode |
//! | EventMode | Event Mode (Model Exchange) |
//! | ContinuousTimeMode | Continuous-Time Mode (Model Exchange) |
//! | Terminated, Error | Terminated (2.3.1: after fmi3Error the FMU is in Terminated) |
//! | Fatal | none: after fmi3Fatal only fmi3FreeInstance (2.3.1, left FMU State Settable) |
//!
//! The two machines share Instantiated, Initialization Mode and Terminated; a Co-Simulation
//! instance never reaches Event Mode or Continuous-Time Mode, a Model Exchange one never Step
//! Mode, and each interface's own functions also refuse an instance of the other
//! (`api/model_exchange.rs`, `api/co_simulation.rs`). The other states are never entered by
//! these FMUs: Configuration and Reconfiguration Mode (no structural parameters), Co-Simulation's
//! Event Mode (`hasEventMode = false`) and Intermediate Update Mode (`providesIntermediateUpdate
//! = false`). Their functions are refused in every state with the capability they need.

use fmu_core::call::{Call, State as Core};

/// The FMI 3.0 states an instance of this layer can be in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// After fmi3InstantiateCoSimulation or fmi3Reset.
    Instantiated,
    /// Between fmi3EnterInitializationMode and fmi3ExitInitializationMode.
    InitializationMode,
    /// After initialization, between steps.
    StepMode,
    /// After fmi3Terminate, or after a call returned fmi3Error.
    Terminated,
    /// After a call returned fmi3Fatal.
    Fatal,
    /// Model Exchange: Event Mode.
    EventMode,
    /// Model Exchange: Continuous-Time Mode.
    ContinuousTimeMode,
}

impl State {
    /// Every state, in the order of the standard's chapters.
    pub const ALL: [State; 7] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepMode,
        State::EventMode,
        State::ContinuousTimeMode,
        State::Terminated,
        State::Fatal,
    ];

    /// The FMI 3.0 state of a core in `stage`.
    pub fn of(stage: Core) -> State {
        match stage {
            Core::Instantiated => State::Instantiated,
            Core::InitializationMode => State::InitializationMode,
            Core::StepComplete | Core::StepInProgress => State::StepMode,
            Core::StepFailed | Core::StepCanceled | Core::Terminated | Core::Error => State::Terminated,
            Core::Fatal => State::Fatal,
            Core::EventMode => State::EventMode,
            Core::ContinuousTimeMode => State::ContinuousTimeMode,
        }
    }

    /// The state's name as the standard writes it.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "Initialization Mode",
            State::StepMode => "Step Mode",
            State::Terminated => "Terminated",
            State::Fatal => "Fatal (after fmi3Fatal)",
            State::EventMode => "Event Mode",
            State::ContinuousTimeMode => "Continuous-Time Mode",
        }
    }

    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

const fn mask(states: &[State]) -> u8 {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i].bit();
        i += 1;
    }
    m
}

use State::*;

/// FMU State Settable (2.3.1): every state from instantiation on, until a fatal error.
const SETTABLE: u8 = mask(&[
    Instantiated,
    InitializationMode,
    StepMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
]);
/// fmi3Get{VariableType}: the start values in Instantiated (2.3.2's table), the values in
/// Initialization Mode, Step Mode (4.2.1), Event Mode (2.3.5), Continuous-Time Mode (3.2.1) and
/// Terminated (2.3.9).
const READABLE: u8 = SETTABLE;
/// fmi3Set{VariableType}: Instantiated and Initialization Mode (2.3.2, 2.3.3), inputs and tunable
/// parameters in Step Mode (4.2.1) and Event Mode (2.3.5), continuous inputs and states in
/// Continuous-Time Mode (3.2.1); which variable may be set when is checked per variable.
const WRITABLE: u8 = mask(&[
    Instantiated,
    InitializationMode,
    StepMode,
    EventMode,
    ContinuousTimeMode,
]);
/// Initialized (2.3.4): fmi3Terminate, in Step Mode, Event Mode and Continuous-Time Mode.
const INITIALIZED: u8 = mask(&[StepMode, EventMode, ContinuousTimeMode]);
/// The directional and adjoint derivatives: Initialization Mode (2.3.3), Step Mode (4.2.1),
/// Event Mode (2.3.5), Continuous-Time Mode (3.2.1), Terminated (2.3.9).
const DERIVATIVES: u8 = mask(&[
    InitializationMode,
    StepMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
]);
/// Model Exchange's reads of states, derivatives and event indicators: Initialization Mode
/// (2.3.3), Event Mode (2.3.5), Continuous-Time Mode (3.2.1), Terminated (2.3.9).
const ME_READABLE: u8 = mask(&[InitializationMode, EventMode, ContinuousTimeMode, Terminated]);
/// The two fmi3GetNumberOf* queries: every state of a live Model Exchange instance.
const COUNTS: u8 = mask(&[
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
]);

macro_rules! functions {
    ($($variant:ident = $name:literal: $rule:expr;)*) => {
        /// The FMI 3.0 functions that take an instance.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        #[allow(missing_docs)]
        pub enum Function {
            $($variant,)*
        }

        impl Function {
            /// Every function, in the order of `fmi3Functions.h`.
            pub const ALL: &'static [Function] = &[$(Function::$variant,)*];

            /// The name of the C function.
            pub fn name(self) -> &'static str {
                match self {
                    $(Function::$variant => $name,)*
                }
            }

            /// Whether the layer implements the function, or in which states it may be called.
            pub fn rule(self) -> Rule {
                match self {
                    $(Function::$variant => $rule,)*
                }
            }
        }
    };
}

/// What a function's row of the table says.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// Implemented; allowed in the states of the mask.
    In(u8),
    /// Refused in every state, for the reason given (a capability these FMUs do not have).
    Refused(&'static str),
}

const NO_EVENTS: Rule = Rule::Refused("the FMU has no Event Mode in Co-Simulation (hasEventMode = false)");
const NO_CLOCKS: Rule = Rule::Refused("the FMU has no clocks");

functions! {
    SetDebugLogging = "fmi3SetDebugLogging": Rule::In(SETTABLE);
    FreeInstance = "fmi3FreeInstance": Rule::In(u8::MAX);
    EnterInitializationMode = "fmi3EnterInitializationMode": Rule::In(mask(&[Instantiated]));
    ExitInitializationMode = "fmi3ExitInitializationMode": Rule::In(mask(&[InitializationMode]));
    // Model Exchange: from Continuous-Time Mode (3.2.1); Co-Simulation: from Step Mode with
    // eventModeUsed (4.2.1), which these FMUs refuse at instantiation, so the function refuses
    // a Co-Simulation instance with the capability named.
    EnterEventMode = "fmi3EnterEventMode": Rule::In(mask(&[StepMode, ContinuousTimeMode]));
    Terminate = "fmi3Terminate": Rule::In(INITIALIZED);
    Reset = "fmi3Reset": Rule::In(SETTABLE);
    GetFloat32 = "fmi3GetFloat32": Rule::In(READABLE);
    GetFloat64 = "fmi3GetFloat64": Rule::In(READABLE);
    GetInt8 = "fmi3GetInt8": Rule::In(READABLE);
    GetUInt8 = "fmi3GetUInt8": Rule::In(READABLE);
    GetInt16 = "fmi3GetInt16": Rule::In(READABLE);
    GetUInt16 = "fmi3GetUInt16": Rule::In(READABLE);
    GetInt32 = "fmi3GetInt32": Rule::In(READABLE);
    GetUInt32 = "fmi3GetUInt32": Rule::In(READABLE);
    GetInt64 = "fmi3GetInt64": Rule::In(READABLE);
    GetUInt64 = "fmi3GetUInt64": Rule::In(READABLE);
    GetBoolean = "fmi3GetBoolean": Rule::In(READABLE);
    GetString = "fmi3GetString": Rule::In(READABLE);
    GetBinary = "fmi3GetBinary": Rule::In(READABLE);
    GetClock = "fmi3GetClock": NO_CLOCKS;
    SetFloat32 = "fmi3SetFloat32": Rule::In(WRITABLE);
    SetFloat64 = "fmi3SetFloat64": Rule::In(WRITABLE);
    SetInt8 = "fmi3SetInt8": Rule::In(WRITABLE);
    SetUInt8 = "fmi3SetUInt8": Rule::In(WRITABLE);
    SetInt16 = "fmi3SetInt16": Rule::In(WRITABLE);
    SetUInt16 = "fmi3SetUInt16": Rule::In(WRITABLE);
    SetInt32 = "fmi3SetInt32": Rule::In(WRITABLE);
    SetUInt32 = "fmi3SetUInt32": Rule::In(WRITABLE);
    SetInt64 = "fmi3SetInt64": Rule::In(WRITABLE);
    SetUInt64 = "fmi3SetUInt64": Rule::In(WRITABLE);
    SetBoolean = "fmi3SetBoolean": Rule::In(WRITABLE);
    SetString = "fmi3SetString": Rule::In(WRITABLE);
    SetBinary = "fmi3SetBinary": Rule::In(WRITABLE);
    SetClock = "fmi3SetClock": NO_CLOCKS;
    GetNumberOfVariableDependencies = "fmi3GetNumberOfVariableDependencies":
        Rule::Refused("the FMU gives its dependencies in modelDescription.xml only (providesPerElementDependencies = false)");
    GetVariableDependencies = "fmi3GetVariableDependencies":
        Rule::Refused("the FMU gives its dependencies in modelDescription.xml only (providesPerElementDependencies = false)");
    GetFmuState = "fmi3GetFMUState": Rule::In(SETTABLE);
    SetFmuState = "fmi3SetFMUState": Rule::In(SETTABLE);
    FreeFmuState = "fmi3FreeFMUState": Rule::In(SETTABLE);
    SerializedFmuStateSize = "fmi3SerializedFMUStateSize": Rule::In(SETTABLE);
    SerializeFmuState = "fmi3SerializeFMUState": Rule::In(SETTABLE);
    DeserializeFmuState = "fmi3DeserializeFMUState": Rule::In(SETTABLE);
    // Refused by a model without them (providesDirectionalDerivatives = false), with its reason.
    GetDirectionalDerivative = "fmi3GetDirectionalDerivative": Rule::In(DERIVATIVES);
    GetAdjointDerivative = "fmi3GetAdjointDerivative": Rule::In(DERIVATIVES);
    EnterConfigurationMode = "fmi3EnterConfigurationMode":
        Rule::Refused("the FMU has no structural parameters, so no Configuration Mode");
    ExitConfigurationMode = "fmi3ExitConfigurationMode":
        Rule::Refused("the FMU has no structural parameters, so no Configuration Mode");
    GetIntervalDecimal = "fmi3GetIntervalDecimal": NO_CLOCKS;
    GetIntervalFraction = "fmi3GetIntervalFraction": NO_CLOCKS;
    GetShiftDecimal = "fmi3GetShiftDecimal": NO_CLOCKS;
    GetShiftFraction = "fmi3GetShiftFraction": NO_CLOCKS;
    SetIntervalDecimal = "fmi3SetIntervalDecimal": NO_CLOCKS;
    SetIntervalFraction = "fmi3SetIntervalFraction": NO_CLOCKS;
    SetShiftDecimal = "fmi3SetShiftDecimal": NO_CLOCKS;
    SetShiftFraction = "fmi3SetShiftFraction": NO_CLOCKS;
    EvaluateDiscreteStates = "fmi3EvaluateDiscreteStates":
        Rule::Refused("the FMU has no clocks (providesEvaluateDiscreteStates = false)");
    UpdateDiscreteStates = "fmi3UpdateDiscreteStates": Rule::In(mask(&[EventMode]));
    EnterContinuousTimeMode = "fmi3EnterContinuousTimeMode": Rule::In(mask(&[EventMode]));
    CompletedIntegratorStep = "fmi3CompletedIntegratorStep": Rule::In(mask(&[ContinuousTimeMode]));
    SetTime = "fmi3SetTime": Rule::In(mask(&[ContinuousTimeMode]));
    SetContinuousStates = "fmi3SetContinuousStates": Rule::In(mask(&[ContinuousTimeMode]));
    GetContinuousStateDerivatives = "fmi3GetContinuousStateDerivatives": Rule::In(ME_READABLE);
    GetEventIndicators = "fmi3GetEventIndicators": Rule::In(ME_READABLE);
    GetContinuousStates = "fmi3GetContinuousStates": Rule::In(ME_READABLE);
    // Initialization Mode (2.3.3), Initialized (2.3.4), Terminated (2.3.9).
    GetNominalsOfContinuousStates = "fmi3GetNominalsOfContinuousStates": Rule::In(ME_READABLE);
    // Instantiated (2.3.2) and Event Mode (2.3.5) in the standard's text; answered in every
    // state of a live instance, as the Reference FMUs do: a query that changes nothing, which an
    // importer may make to size its arrays wherever it is.
    GetNumberOfEventIndicators = "fmi3GetNumberOfEventIndicators": Rule::In(COUNTS);
    GetNumberOfContinuousStates = "fmi3GetNumberOfContinuousStates": Rule::In(COUNTS);
    EnterStepMode = "fmi3EnterStepMode": NO_EVENTS;
    GetOutputDerivatives = "fmi3GetOutputDerivatives":
        Rule::Refused("the FMU provides no output derivatives (maxOutputDerivativeOrder = 0)");
    DoStep = "fmi3DoStep": Rule::In(mask(&[StepMode]));
    ActivateModelPartition = "fmi3ActivateModelPartition":
        Rule::Refused("the FMU offers Model Exchange and Co-Simulation, not Scheduled Execution");
}

impl Function {
    /// Whether the function may be called in `state`: a refused-by-design function may be
    /// called in every state but Fatal, and then says why it is refused.
    pub fn allowed_in(self, state: State) -> bool {
        match self.rule() {
            Rule::In(states) => states & state.bit() != 0,
            Rule::Refused(_) => state != State::Fatal,
        }
    }
}

impl Call for Function {
    fn name(self) -> &'static str {
        Function::name(self)
    }

    fn allowed_in(self, stage: Core) -> bool {
        Function::allowed_in(self, State::of(stage))
    }

    const FREE_INSTANCE: &'static str = "fmi3FreeInstance";

    fn state_name(self, stage: Core) -> &'static str {
        State::of(stage).name()
    }
}
