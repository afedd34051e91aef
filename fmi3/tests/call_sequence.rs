//! The state machines of FMI 3.0.2, Co-Simulation (sections 2.3 and 4.2.1) and Model Exchange
//! (sections 2.3 and 3.2.1), checked call by call: the standard's two tables written here, the
//! layer's one table compared with their union, and every instance function called in every
//! state the plant, the controller and a toy reach in Co-Simulation, and the plant and the
//! controller in Model Exchange.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::*;
use fmi3::state::{Function as F, Rule, State};
use fmu_core::testing::alloc::{held, quietly, Held};
use fmu_core::Status;

/// The standard's table for a Co-Simulation FMU without event mode: one row per function that
/// takes an instance, one column per state in the order of [`Column::ALL`] (Instantiated,
/// Initialization Mode, Step Mode, Terminated, Terminated after an fmi3Error, after fmi3Fatal);
/// `x`: the call is allowed. Read from "Allowed Function Calls" of each state:
/// - FMU State Settable (2.3.1): fmi3SetDebugLogging, fmi3Reset, fmi3FreeInstance and the six
///   FMU-state functions, in every state; fmi3Error leads to Terminated; after fmi3Fatal "the
///   importer must not call any other function for any instance of the FMU" (2.2.3).
/// - Instantiated (2.3.2): fmi3Set{VariableType}, fmi3EnterInitializationMode,
///   fmi3EnterConfigurationMode; fmi3Get{VariableType} for the start values (its table).
/// - Initialization Mode (2.3.3): get and set, directional and adjoint derivatives, the shift
///   and interval functions of clocks, fmi3ExitInitializationMode.
/// - Initialized (2.3.4): fmi3Terminate; Step Mode (4.2.1): get, set (inputs and tunable
///   parameters), output, directional and adjoint derivatives, fmi3DoStep, fmi3EnterEventMode,
///   fmi3EnterConfigurationMode (tunable structural parameters only).
/// - Terminated (2.3.9): get, directional, adjoint and output derivatives.
/// - Model Exchange, Event Mode, Configuration Mode and Scheduled Execution functions: in no
///   state a Co-Simulation FMU without event mode reaches.
/// - 2.2.11 restricts fmi3GetNumberOfVariableDependencies and fmi3GetVariableDependencies to no
///   state: FMU State Settable.
///
/// The third field: for a function the FMUs refuse by design, the capability its refusal names
/// (fmi3EnterEventMode: allowed by the layer's table in Step Mode, then refused for it). The
/// directional and adjoint derivatives are refused by a model without them (the controller, the
/// toy), with the reason; the Model Exchange functions that the layer's table allows in a state
/// both interfaces share refuse a Co-Simulation instance, with the reason.
#[rustfmt::skip]
const TABLE: [(F, &str, Option<&str>); 71] = [
    (F::SetDebugLogging,                 "x x x x x .", None),
    (F::FreeInstance,                    "x x x x x .", None),
    (F::EnterInitializationMode,         "x . . . . .", None),
    (F::ExitInitializationMode,          ". x . . . .", None),
    (F::EnterEventMode,                  ". . x . . .", Some("hasEventMode = false")),
    (F::Terminate,                       ". . x . . .", None),
    (F::Reset,                           "x x x x x .", None),
    (F::GetFloat32,                      "x x x x x .", None),
    (F::GetFloat64,                      "x x x x x .", None),
    (F::GetInt8,                         "x x x x x .", None),
    (F::GetUInt8,                        "x x x x x .", None),
    (F::GetInt16,                        "x x x x x .", None),
    (F::GetUInt16,                       "x x x x x .", None),
    (F::GetInt32,                        "x x x x x .", None),
    (F::GetUInt32,                       "x x x x x .", None),
    (F::GetInt64,                        "x x x x x .", None),
    (F::GetUInt64,                       "x x x x x .", None),
    (F::GetBoolean,                      "x x x x x .", None),
    (F::GetString,                       "x x x x x .", None),
    (F::GetBinary,                       "x x x x x .", None),
    (F::GetClock,                        ". . . . . .", Some("no clocks")),
    (F::SetFloat32,                      "x x x . . .", None),
    (F::SetFloat64,                      "x x x . . .", None),
    (F::SetInt8,                         "x x x . . .", None),
    (F::SetUInt8,                        "x x x . . .", None),
    (F::SetInt16,                        "x x x . . .", None),
    (F::SetUInt16,                       "x x x . . .", None),
    (F::SetInt32,                        "x x x . . .", None),
    (F::SetUInt32,                       "x x x . . .", None),
    (F::SetInt64,                        "x x x . . .", None),
    (F::SetUInt64,                       "x x x . . .", None),
    (F::SetBoolean,                      "x x x . . .", None),
    (F::SetString,                       "x x x . . .", None),
    (F::SetBinary,                       "x x x . . .", None),
    (F::SetClock,                        ". . . . . .", Some("no clocks")),
    (F::GetNumberOfVariableDependencies, "x x x x x .", Some("providesPerElementDependencies = false")),
    (F::GetVariableDependencies,         "x x x x x .", Some("providesPerElementDependencies = false")),
    (F::GetFmuState,                     "x x x x x .", None),
    (F::SetFmuState,                     "x x x x x .", None),
    (F::FreeFmuState,                    "x x x x x .", None),
    (F::SerializedFmuStateSize,          "x x x x x .", None),
    (F::SerializeFmuState,               "x x x x x .", None),
    (F::DeserializeFmuState,             "x x x x x .", None),
    (F::GetDirectionalDerivative,        ". x x x x .", None),
    (F::GetAdjointDerivative,            ". x x x x .", None),
    (F::EnterConfigurationMode,          "x . x . . .", Some("no structural parameters")),
    (F::ExitConfigurationMode,           ". . . . . .", Some("no structural parameters")),
    (F::GetIntervalDecimal,              ". x . . . .", Some("no clocks")),
    (F::GetIntervalFraction,             ". x . . . .", Some("no clocks")),
    (F::GetShiftDecimal,                 ". x . . . .", Some("no clocks")),
    (F::GetShiftFraction,                ". x . . . .", Some("no clocks")),
    (F::SetIntervalDecimal,              ". x . . . .", Some("no clocks")),
    (F::SetIntervalFraction,             ". x . . . .", Some("no clocks")),
    (F::SetShiftDecimal,                 ". x . . . .", Some("no clocks")),
    (F::SetShiftFraction,                ". x . . . .", Some("no clocks")),
    (F::EvaluateDiscreteStates,          ". . . . . .", Some("no clocks")),
    (F::UpdateDiscreteStates,            ". . . . . .", None),
    (F::EnterContinuousTimeMode,         ". . . . . .", None),
    (F::CompletedIntegratorStep,         ". . . . . .", None),
    (F::SetTime,                         ". . . . . .", None),
    (F::SetContinuousStates,             ". . . . . .", None),
    (F::GetContinuousStateDerivatives,   ". . . . . .", None),
    (F::GetEventIndicators,              ". . . . . .", None),
    (F::GetContinuousStates,             ". . . . . .", None),
    (F::GetNominalsOfContinuousStates,   ". . . . . .", None),
    (F::GetNumberOfEventIndicators,      ". . . . . .", None),
    (F::GetNumberOfContinuousStates,     ". . . . . .", None),
    (F::EnterStepMode,                   ". . . . . .", Some("hasEventMode = false")),
    (F::GetOutputDerivatives,            ". . x x x .", Some("maxOutputDerivativeOrder = 0")),
    (F::DoStep,                          ". . x . . .", None),
    (F::ActivateModelPartition,          ". . . . . .", Some("not Scheduled Execution")),
];

/// The standard's table for Model Exchange, one column per state in the order of
/// [`MeColumn::ALL`] (Instantiated, Initialization Mode, Event Mode, Continuous-Time Mode,
/// Terminated, after fmi3Fatal). Read from "Allowed Function Calls" of each state:
/// - FMU State Settable (2.3.1) as for Co-Simulation, now with Event Mode and Continuous-Time
///   Mode.
/// - Instantiated (2.3.2): set, get (start values), fmi3EnterInitializationMode,
///   fmi3EnterConfigurationMode, fmi3GetNumberOfContinuousStates, fmi3GetNumberOfEventIndicators.
/// - Initialization Mode (2.3.3): get, set, fmi3GetContinuousStateDerivatives,
///   fmi3GetContinuousStates, fmi3GetNominalsOfContinuousStates, fmi3GetEventIndicators,
///   directional and adjoint derivatives, the shift and interval functions of clocks,
///   fmi3ExitInitializationMode (which leads to Event Mode, 3.2.1).
/// - Initialized (2.3.4): fmi3GetNominalsOfContinuousStates, fmi3Terminate.
/// - Event Mode (2.3.5): get, set, fmi3GetClock, fmi3SetClock, fmi3GetInterval*, directional and
///   adjoint derivatives, fmi3GetContinuousStates, fmi3GetContinuousStateDerivatives,
///   fmi3GetEventIndicators, the two fmi3GetNumberOf* functions, fmi3EvaluateDiscreteStates,
///   fmi3UpdateDiscreteStates, fmi3EnterConfigurationMode, fmi3EnterContinuousTimeMode.
/// - Continuous-Time Mode (3.2.1): fmi3SetTime, set (continuous inputs and states), get,
///   fmi3SetContinuousStates, fmi3GetContinuousStates, fmi3GetContinuousStateDerivatives,
///   fmi3GetEventIndicators, fmi3CompletedIntegratorStep, fmi3EnterEventMode, directional and
///   adjoint derivatives.
/// - Terminated (2.3.9): get, fmi3GetContinuousStateDerivatives, fmi3GetContinuousStates,
///   fmi3GetNominalsOfContinuousStates, fmi3GetEventIndicators, directional, adjoint and output
///   derivatives (the last a Co-Simulation function).
/// - Co-Simulation's and Scheduled Execution's own functions: in no state.
///
/// Which functions the FMUs refuse by design is [`TABLE`]'s third field.
#[rustfmt::skip]
const ME_TABLE: [(F, &str); 71] = [
    (F::SetDebugLogging,                 "x x x x x ."),
    (F::FreeInstance,                    "x x x x x ."),
    (F::EnterInitializationMode,         "x . . . . ."),
    (F::ExitInitializationMode,          ". x . . . ."),
    (F::EnterEventMode,                  ". . . x . ."),
    (F::Terminate,                       ". . x x . ."),
    (F::Reset,                           "x x x x x ."),
    (F::GetFloat32,                      "x x x x x ."),
    (F::GetFloat64,                      "x x x x x ."),
    (F::GetInt8,                         "x x x x x ."),
    (F::GetUInt8,                        "x x x x x ."),
    (F::GetInt16,                        "x x x x x ."),
    (F::GetUInt16,                       "x x x x x ."),
    (F::GetInt32,                        "x x x x x ."),
    (F::GetUInt32,                       "x x x x x ."),
    (F::GetInt64,                        "x x x x x ."),
    (F::GetUInt64,                       "x x x x x ."),
    (F::GetBoolean,                      "x x x x x ."),
    (F::GetString,                       "x x x x x ."),
    (F::GetBinary,                       "x x x x x ."),
    (F::GetClock,                        ". . x . . ."),
    (F::SetFloat32,                      "x x x x . ."),
    (F::SetFloat64,                      "x x x x . ."),
    (F::SetInt8,                         "x x x x . ."),
    (F::SetUInt8,                        "x x x x . ."),
    (F::SetInt16,                        "x x x x . ."),
    (F::SetUInt16,                       "x x x x . ."),
    (F::SetInt32,                        "x x x x . ."),
    (F::SetUInt32,                       "x x x x . ."),
    (F::SetInt64,                        "x x x x . ."),
    (F::SetUInt64,                       "x x x x . ."),
    (F::SetBoolean,                      "x x x x . ."),
    (F::SetString,                       "x x x x . ."),
    (F::SetBinary,                       "x x x x . ."),
    (F::SetClock,                        ". . x . . ."),
    (F::GetNumberOfVariableDependencies, "x x x x x ."),
    (F::GetVariableDependencies,         "x x x x x ."),
    (F::GetFmuState,                     "x x x x x ."),
    (F::SetFmuState,                     "x x x x x ."),
    (F::FreeFmuState,                    "x x x x x ."),
    (F::SerializedFmuStateSize,          "x x x x x ."),
    (F::SerializeFmuState,               "x x x x x ."),
    (F::DeserializeFmuState,             "x x x x x ."),
    (F::GetDirectionalDerivative,        ". x x x x ."),
    (F::GetAdjointDerivative,            ". x x x x ."),
    (F::EnterConfigurationMode,          "x . x . . ."),
    (F::ExitConfigurationMode,           ". . . . . ."),
    (F::GetIntervalDecimal,              ". x x . . ."),
    (F::GetIntervalFraction,             ". x x . . ."),
    (F::GetShiftDecimal,                 ". x . . . ."),
    (F::GetShiftFraction,                ". x . . . ."),
    (F::SetIntervalDecimal,              ". x . . . ."),
    (F::SetIntervalFraction,             ". x . . . ."),
    (F::SetShiftDecimal,                 ". x . . . ."),
    (F::SetShiftFraction,                ". x . . . ."),
    (F::EvaluateDiscreteStates,          ". . x . . ."),
    (F::UpdateDiscreteStates,            ". . x . . ."),
    (F::EnterContinuousTimeMode,         ". . x . . ."),
    (F::CompletedIntegratorStep,         ". . . x . ."),
    (F::SetTime,                         ". . . x . ."),
    (F::SetContinuousStates,             ". . . x . ."),
    (F::GetContinuousStateDerivatives,   ". x x x x ."),
    (F::GetEventIndicators,              ". x x x x ."),
    (F::GetContinuousStates,             ". x x x x ."),
    (F::GetNominalsOfContinuousStates,   ". x x x x ."),
    (F::GetNumberOfEventIndicators,      "x . x . . ."),
    (F::GetNumberOfContinuousStates,     "x . x . . ."),
    (F::EnterStepMode,                   ". . . . . ."),
    (F::GetOutputDerivatives,            ". . . . . ."),
    (F::DoStep,                          ". . . . . ."),
    (F::ActivateModelPartition,          ". . . . . ."),
];

/// The layer's departures toward leniency from [`ME_TABLE`]: the two fmi3GetNumberOf* queries,
/// which change nothing, are also answered in Initialization Mode, Continuous-Time Mode and
/// Terminated (the standard's text lists Instantiated and Event Mode; the Reference FMUs answer
/// them in any state), so that an importer sizing its arrays there gets the count, not an error.
const LENIENT: [(F, MeColumn); 6] = [
    (F::GetNumberOfEventIndicators, MeColumn::InitializationMode),
    (F::GetNumberOfEventIndicators, MeColumn::ContinuousTimeMode),
    (F::GetNumberOfEventIndicators, MeColumn::Terminated),
    (F::GetNumberOfContinuousStates, MeColumn::InitializationMode),
    (F::GetNumberOfContinuousStates, MeColumn::ContinuousTimeMode),
    (F::GetNumberOfContinuousStates, MeColumn::Terminated),
];

/// Whether the layer allows `f` in `column` of Model Exchange: the standard's table and the
/// [`LENIENT`] cells.
fn me_allowed(f: F, column: MeColumn) -> bool {
    standard_me_allowed(f, column) || LENIENT.contains(&(f, column))
}

/// Whether Model Exchange's table allows `f` in `column`.
fn standard_me_allowed(f: F, column: MeColumn) -> bool {
    let (_, marks) = ME_TABLE
        .iter()
        .find(|(g, _)| *g == f)
        .expect("function in the ME table");
    let marks: Vec<char> = marks.chars().filter(|c| !c.is_whitespace()).collect();
    assert_eq!(marks.len(), MeColumn::ALL.len(), "ME row of {}", f.name());
    let i = MeColumn::ALL.iter().position(|&c| c == column).unwrap();
    marks[i] == 'x'
}

fn row(f: F) -> (&'static str, Option<&'static str>) {
    let (_, marks, refused) = TABLE.iter().find(|(g, _, _)| *g == f).expect("function in table");
    (marks, *refused)
}

fn allowed(f: F, column: Column) -> bool {
    let marks: Vec<char> = row(f).0.chars().filter(|c| !c.is_whitespace()).collect();
    assert_eq!(marks.len(), Column::ALL.len(), "row of {}", f.name());
    let i = Column::ALL.iter().position(|&c| c == column).unwrap();
    marks[i] == 'x'
}

/// One row per function of the layer, in the order of fmi3Functions.h: the 75 functions but
/// fmi3GetVersion and the three instantiate functions, which take no instance.
#[test]
fn the_table_has_every_instance_function_once_in_the_headers_order() {
    let functions: Vec<F> = TABLE.iter().map(|(f, _, _)| *f).collect();
    assert_eq!(functions, F::ALL);
    let functions: Vec<F> = ME_TABLE.iter().map(|(f, _)| *f).collect();
    assert_eq!(functions, F::ALL);
    assert_eq!(F::ALL.len(), 75 - 4);
}

/// The layer's one table equals the union of the standard's two: a function is allowed in a
/// state if either interface's table allows it there (the instance's interface is checked by the
/// function), and a function refused by design names its capability. Departures: the [`LENIENT`]
/// cells, and
/// fmi3FreeInstance after fmi3Fatal, which the standard forbids the importer, is accepted, so
/// that an importer that frees anyway releases the memory.
#[test]
fn layer_table_matches_the_standard() {
    let mut cells = 0;
    for (f, _, refused) in TABLE {
        match (f.rule(), refused) {
            (Rule::In(_), _) => {
                for state in State::ALL {
                    cells += 1;
                    let cs = Column::ALL.iter().any(|&c| c.state() == state && allowed(f, c));
                    let me = MeColumn::ALL
                        .iter()
                        .any(|&c| c.state() == state && me_allowed(f, c));
                    let standard = cs || me || (f == F::FreeInstance && state == State::Fatal);
                    assert_eq!(f.allowed_in(state), standard, "{} in {state:?}", f.name());
                }
            }
            (Rule::Refused(why), Some(capability)) => {
                cells += State::ALL.len();
                assert!(
                    why.contains(capability),
                    "{}: {why:?} does not name {capability:?}",
                    f.name()
                );
                // Refused in every state with its reason, but after fmi3Fatal like every call.
                for state in State::ALL {
                    assert_eq!(f.allowed_in(state), state != State::Fatal, "{}", f.name());
                }
            }
            (rule, refused) => panic!(
                "{}: the layer has {rule:?}, the standard's table {refused:?}",
                f.name()
            ),
        }
    }
    assert_eq!(cells, 71 * State::ALL.len());
    println!(
        "call-sequence table: {} functions x {} states = {cells} cells",
        TABLE.len(),
        State::ALL.len()
    );
}

/// What a call the standard does not allow logs: the interface's refusal where the layer's
/// table allows the call (the state is one of the other interface's too), the illegal call
/// sequence otherwise.
fn refusal(f: F, state: State, interface: &str) -> String {
    if f.allowed_in(state) {
        format!("the instance was made for {interface}")
    } else {
        format!("illegal call sequence in state {}", state.name())
    }
}

/// What an allowed call of a partial derivative gives on a model without them.
const NO_DERIVATIVES: &str = "provides no directional derivatives";

fn is_derivative(f: F) -> bool {
    matches!(f, F::GetDirectionalDerivative | F::GetAdjointDerivative)
}

for_each_subject!(
    every_function_in_every_reachable_state,
    free_instance_works_in_every_reachable_state
);

/// Every function but fmi3FreeInstance, with valid arguments, on a fresh instance driven into
/// each reachable state: allowed calls are not refused for their state (and succeed, where the
/// FMU implements them); the others return fmi3Error with the reason logged and change nothing.
fn every_function_in_every_reachable_state<S: Subject>() {
    let (mut cases, mut refused) = (0, 0);
    for &column in S::reachable() {
        for &f in F::ALL.iter().filter(|&&f| f != F::FreeInstance) {
            cases += 1;
            let inst = Inst::<S>::new();
            let mut ctx = context(&inst);
            ctx.time = drive(&inst, column);
            let before = inst.fingerprint();
            inst.take();

            let result = call_valid(&inst, f, &mut ctx);
            let records = inst.take();
            let what = format!("{}: {} in {column:?}", S::LABEL, f.name());
            let allowed = allowed(f, column);
            let capability = row(f).1;
            let lacking = is_derivative(f) && !S::DIRECTIONAL_DERIVATIVES;
            match capability {
                None if allowed && lacking => {
                    refused += 1;
                    assert_eq!(result.status, Status::Error, "{what}");
                    assert!(
                        records.len() == 1 && records[0].message.contains(NO_DERIVATIVES),
                        "{what}: {records:?}"
                    );
                    assert!(inst.fingerprint() == before, "{what}: the instance changed");
                }
                None if allowed => {
                    assert_eq!(result.status, Status::Ok, "{what}: {records:?}");
                    assert_ne!(result.wrote, Some(false), "{what}: output not written");
                    assert!(
                        records.iter().all(|r| r.status == Status::Ok),
                        "{what}: {records:?}"
                    );
                }
                _ => {
                    refused += 1;
                    let state = column.state();
                    let reason = match (capability, f.rule()) {
                        _ if column == Column::Fatal => {
                            format!("illegal call sequence in state {}", state.name())
                        }
                        (Some(capability), Rule::Refused(why)) => {
                            assert!(why.contains(capability));
                            format!("not supported: {why}")
                        }
                        // fmi3EnterEventMode in Step Mode: the standard's cell, refused for the
                        // capability.
                        (Some(capability), Rule::In(_)) if f.allowed_in(state) => {
                            format!(
                                "not supported: the FMU has no Event Mode in Co-Simulation ({capability})"
                            )
                        }
                        _ => refusal(f, state, "Co-Simulation, not for Model Exchange"),
                    };
                    let expected = Record {
                        instance: INSTANCE_NAME.into(),
                        status: Status::Error,
                        category: "logStatusError".into(),
                        message: format!("{}: {reason}", f.name()),
                    };
                    assert_eq!(result.status, Status::Error, "{what}");
                    assert_eq!(records, vec![expected], "{what}");
                    assert_ne!(result.wrote, Some(true), "{what}: wrote its output");
                    assert_eq!(inst.state(), column.state(), "{what}");
                    assert!(inst.fingerprint() == before, "{what}: the instance changed");
                }
            }
            release(&inst, &mut ctx);
        }
    }
    println!(
        "call sequence, {}: {cases} (function, state) cases, {refused} refused, {} allowed",
        S::LABEL,
        cases - refused
    );
    assert_eq!(cases, (F::ALL.len() - 1) * S::reachable().len());
}

/// fmi3FreeInstance releases an instance in every state, after fmi3Fatal too: every byte it
/// and its model held is given back (counted on this thread by [`Held`]).
fn free_instance_works_in_every_reachable_state<S: Subject>() {
    for &column in S::reachable() {
        // The first round builds what the layer builds once per process; the second is counted.
        for counted in [false, true] {
            let before = held();
            let inst = Inst::<S>::new();
            quietly(|| drive(&inst, column));
            let live = held() - before;
            drop(inst);
            if counted {
                assert!(live > 0, "{column:?}: the instance holds no memory");
                assert_eq!(
                    held() - before,
                    0,
                    "{column:?}: fmi3FreeInstance kept bytes of the {live} the instance held"
                );
            }
        }
    }
}

/// The toy reaches every column, so every cell of the table is tried on some instance.
#[test]
fn the_toy_reaches_every_column() {
    assert_eq!(Toy3::reachable(), &Column::ALL);
}

mod model_exchange {
    #[test]
    fn plant() {
        super::every_function_in_every_model_exchange_state::<::fmu_plant::Plant>()
    }
    #[test]
    fn controller() {
        super::every_function_in_every_model_exchange_state::<::fmu_controller::Controller>()
    }
}

/// As [`every_function_in_every_reachable_state`], on instances made by
/// fmi3InstantiateModelExchange and driven into each state of Model Exchange, against
/// [`ME_TABLE`].
fn every_function_in_every_model_exchange_state<S: Subject>() {
    let (mut cases, mut refused) = (0, 0);
    for column in MeColumn::REACHABLE {
        for &f in F::ALL.iter().filter(|&&f| f != F::FreeInstance) {
            cases += 1;
            let inst = Inst::<S>::model_exchange();
            let mut ctx = context(&inst);
            drive_me(&inst, column);
            let before = inst.fingerprint();
            inst.take();

            let result = call_valid(&inst, f, &mut ctx);
            let records = inst.take();
            let what = format!("{} (ME): {} in {column:?}", S::LABEL, f.name());
            let allowed = me_allowed(f, column);
            let lacking = is_derivative(f) && !S::DIRECTIONAL_DERIVATIVES;
            match f.rule() {
                Rule::In(_) if allowed && !lacking => {
                    assert_eq!(result.status, Status::Ok, "{what}: {records:?}");
                    assert_ne!(result.wrote, Some(false), "{what}: output not written");
                    assert!(
                        records.iter().all(|r| r.status == Status::Ok),
                        "{what}: {records:?}"
                    );
                }
                rule => {
                    refused += 1;
                    let reason = match rule {
                        Rule::In(_) if allowed => NO_DERIVATIVES.to_string(),
                        Rule::In(_) => format!(
                            "{}: illegal call sequence in state {}",
                            f.name(),
                            column.state().name()
                        ),
                        Rule::Refused(why) => format!("{}: not supported: {why}", f.name()),
                    };
                    assert_eq!(result.status, Status::Error, "{what}");
                    assert!(
                        records.len() == 1
                            && records[0].status == Status::Error
                            && records[0].message.contains(&reason),
                        "{what}: expected {reason:?}, got {records:?}"
                    );
                    assert_ne!(result.wrote, Some(true), "{what}: wrote its output");
                    assert_eq!(inst.state(), column.state(), "{what}");
                    assert!(inst.fingerprint() == before, "{what}: the instance changed");
                }
            }
            release(&inst, &mut ctx);
        }
    }
    println!(
        "call sequence, {} (Model Exchange): {cases} (function, state) cases, {refused} refused, {} allowed",
        S::LABEL,
        cases - refused
    );
    assert_eq!(cases, (F::ALL.len() - 1) * MeColumn::REACHABLE.len());
}

#[global_allocator]
static GLOBAL: Held = Held;
