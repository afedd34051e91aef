//! The Co-Simulation state machine of FMI 3.0.2 (sections 2.3 and 4.2.1), checked call by
//! call: the standard's table written here, the layer's table compared with it, and every
//! instance function called in every state the plant, the controller and a toy reach.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::*;
use fmi3::state::{Function as F, Rule};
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
/// The third field: for a function the FMUs refuse by design, the capability its refusal names.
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
    (F::GetDirectionalDerivative,        ". x x x x .", Some("providesDirectionalDerivatives = false")),
    (F::GetAdjointDerivative,            ". x x x x .", Some("providesAdjointDerivatives = false")),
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
    (F::EvaluateDiscreteStates,          ". . . . . .", Some("no Event Mode")),
    (F::UpdateDiscreteStates,            ". . . . . .", Some("no Event Mode")),
    (F::EnterContinuousTimeMode,         ". . . . . .", Some("not Model Exchange")),
    (F::CompletedIntegratorStep,         ". . . . . .", Some("not Model Exchange")),
    (F::SetTime,                         ". . . . . .", Some("not Model Exchange")),
    (F::SetContinuousStates,             ". . . . . .", Some("not Model Exchange")),
    (F::GetContinuousStateDerivatives,   ". . . . . .", Some("not Model Exchange")),
    (F::GetEventIndicators,              ". . . . . .", Some("not Model Exchange")),
    (F::GetContinuousStates,             ". . . . . .", Some("not Model Exchange")),
    (F::GetNominalsOfContinuousStates,   ". . . . . .", Some("not Model Exchange")),
    (F::GetNumberOfEventIndicators,      ". . . . . .", Some("not Model Exchange")),
    (F::GetNumberOfContinuousStates,     ". . . . . .", Some("not Model Exchange")),
    (F::EnterStepMode,                   ". . . . . .", Some("no Event Mode")),
    (F::GetOutputDerivatives,            ". . x x x .", Some("maxOutputDerivativeOrder = 0")),
    (F::DoStep,                          ". . x . . .", None),
    (F::ActivateModelPartition,          ". . . . . .", Some("not Scheduled Execution")),
];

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
    assert_eq!(F::ALL.len(), 75 - 4);
}

/// The layer's table equals the standard's: the same states for every function it implements,
/// and a refusal naming the capability for every function it refuses by design. One departure:
/// fmi3FreeInstance after fmi3Fatal, which the standard forbids the importer, is accepted, so
/// that an importer that frees anyway releases the memory.
#[test]
fn layer_table_matches_the_standard() {
    let mut cells = 0;
    for (f, _, refused) in TABLE {
        match (f.rule(), refused) {
            (Rule::In(_), None) => {
                for column in Column::ALL {
                    cells += 1;
                    let standard = allowed(f, column) || (f == F::FreeInstance && column == Column::Fatal);
                    assert_eq!(
                        f.allowed_in(column.state()),
                        standard,
                        "{} in {column:?}",
                        f.name()
                    );
                }
            }
            (Rule::Refused(why), Some(capability)) => {
                cells += Column::ALL.len();
                assert!(
                    why.contains(capability),
                    "{}: {why:?} does not name {capability:?}",
                    f.name()
                );
                // Refused in every state with its reason, but after fmi3Fatal like every call.
                for column in Column::ALL {
                    assert_eq!(
                        f.allowed_in(column.state()),
                        column != Column::Fatal,
                        "{}",
                        f.name()
                    );
                }
            }
            (rule, refused) => panic!(
                "{}: the layer has {rule:?}, the standard's table {refused:?}",
                f.name()
            ),
        }
    }
    assert_eq!(cells, 71 * 6);
    println!(
        "call-sequence table: {} functions x {} states = {cells} cells",
        TABLE.len(),
        Column::ALL.len()
    );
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
            match capability {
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
                    let reason = match capability {
                        Some(capability) if column != Column::Fatal => {
                            let Rule::Refused(why) = f.rule() else {
                                unreachable!()
                            };
                            assert!(why.contains(capability));
                            format!("not supported: {why}")
                        }
                        _ => format!("illegal call sequence in state {}", column.state().name()),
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

#[global_allocator]
static GLOBAL: Held = Held;
