//! The state machine of FMI 2.0.4 section 4.2.4 (Co-Simulation), checked call by call: every
//! instance function in every state an instance can reach, for the toy, the plant and the
//! controller; the layer's table against the standard's Model Exchange table of section
//! 3.2.3, and that table call by call on Model Exchange instances of the plant and the
//! controller. The real FMUs reach neither Error nor Fatal (see `REAL_REACHABLE`): the toy
//! covers those states.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::*;
use fmi2::state::{Function, State};
use fmi2::Status;
use fmu_core::testing::alloc::{held, quietly, Held};

/// The standard's table, one row per function, one column per state in the order
/// Instantiated, InitializationMode, StepComplete, StepInProgress, StepFailed, StepCanceled,
/// Terminated, Error, Fatal. `x`: the call is allowed.
const TABLE: [(Function, &str); 30] = [
    (Function::SetDebugLogging, "x x x x x x x x ."),
    (Function::SetupExperiment, "x . . . . . . . ."),
    (Function::EnterInitializationMode, "x . . . . . . . ."),
    (Function::ExitInitializationMode, ". x . . . . . . ."),
    (Function::Terminate, ". . x . x . . . ."),
    (Function::Reset, "x x x . x x x x ."),
    (Function::GetReal, ". x x . x x x x ."),
    (Function::GetInteger, ". x x . x x x x ."),
    (Function::GetBoolean, ". x x . x x x x ."),
    (Function::GetString, ". x x . x x x x ."),
    (Function::SetReal, "x x x . . . . . ."),
    (Function::SetInteger, "x x x . . . . . ."),
    (Function::SetBoolean, "x x x . . . . . ."),
    (Function::SetString, "x x x . . . . . ."),
    (Function::GetFmuState, "x x x . x x x x ."),
    (Function::SetFmuState, "x x x . x x x x ."),
    (Function::FreeFmuState, "x x x . x x x x ."),
    (Function::SerializedFmuStateSize, "x x x . x x x x ."),
    (Function::SerializeFmuState, "x x x . x x x x ."),
    (Function::DeSerializeFmuState, "x x x . x x x x ."),
    (Function::GetDirectionalDerivative, ". x x . x x x x ."),
    (Function::SetRealInputDerivatives, "x x x . . . . . ."),
    (Function::GetRealOutputDerivatives, ". . x . x x x x ."),
    (Function::DoStep, ". . x . . . . . ."),
    (Function::CancelStep, ". . . x . . . . ."),
    (Function::GetStatus, ". . x x x . x . ."),
    (Function::GetRealStatus, ". . x x x . x . ."),
    (Function::GetIntegerStatus, ". . x x x . x . ."),
    (Function::GetBooleanStatus, ". . x x x . x . ."),
    (Function::GetStringStatus, ". . x x x . x . ."),
];

const COLUMNS: [State; 9] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepInProgress,
    State::StepFailed,
    State::StepCanceled,
    State::Terminated,
    State::Error,
    State::Fatal,
];

fn allowed(f: Function, s: State) -> bool {
    let (_, row) = TABLE.iter().find(|(g, _)| *g == f).expect("function in table");
    let marks: Vec<char> = row.chars().filter(|c| !c.is_whitespace()).collect();
    assert_eq!(marks.len(), COLUMNS.len(), "row of {}", f.name());
    let i = COLUMNS.iter().position(|&c| c == s).expect("state in table");
    marks[i] == 'x'
}

#[test]
fn the_table_has_every_instance_function_once() {
    for f in INSTANCE_FUNCTIONS {
        assert_eq!(TABLE.iter().filter(|(g, _)| *g == f).count(), 1, "{}", f.name());
    }
}

/// The layer's table agrees with the standard's, also for the two states that no instance of
/// the layer can reach (no asynchronous steps).
#[test]
fn layer_table_matches_the_standard() {
    for f in INSTANCE_FUNCTIONS {
        for s in COLUMNS {
            assert_eq!(
                f.allowed_in(s),
                allowed(f, s),
                "{} in state {}",
                f.name(),
                s.name()
            );
        }
    }
    // fmi2FreeInstance must always work, or a fatally failed instance could not be released.
    for s in COLUMNS {
        assert!(
            Function::FreeInstance.allowed_in(s),
            "fmi2FreeInstance in {}",
            s.name()
        );
    }
}

/// The standard's table for Model Exchange (FMI 2.0.4 section 3.2.3, "The allowed function
/// calls in the respective states"), one row per function it lists that takes an instance, one
/// column per state in the order of [`ME_COLUMNS`] (instantiated, Initialization Mode, Event
/// Mode, Continuous-Time Mode, terminated, error, fatal). `x`: allowed. The table's conditions
/// count as allowed in the state (they restrict the variables, which the core checks): 1 to 5
/// for get and set, 7 ("always, but retrieved values are usable for debugging only") in error,
/// and 8, fmi2SetTime in Event Mode "only for a Pure Discrete-Time FMU" (the sampled-data
/// controller is one; the plant refuses it for its continuous states).
const ME_TABLE: [(Function, &str); 40] = [
    (Function::SetDebugLogging, "x x x x x x ."),
    (Function::SetupExperiment, "x . . . . . ."),
    (Function::EnterInitializationMode, "x . . . . . ."),
    (Function::ExitInitializationMode, ". x . . . . ."),
    (Function::Terminate, ". . x x . . ."),
    (Function::Reset, "x x x x x x ."),
    (Function::GetReal, ". x x x x x ."),
    (Function::GetInteger, ". x x x x x ."),
    (Function::GetBoolean, ". x x x x x ."),
    (Function::GetString, ". x x x x x ."),
    (Function::SetReal, "x x x x . . ."),
    (Function::SetInteger, "x x x . . . ."),
    (Function::SetBoolean, "x x x . . . ."),
    (Function::SetString, "x x x . . . ."),
    (Function::GetFmuState, "x x x x x x ."),
    (Function::SetFmuState, "x x x x x x ."),
    (Function::FreeFmuState, "x x x x x x ."),
    (Function::SerializedFmuStateSize, "x x x x x x ."),
    (Function::SerializeFmuState, "x x x x x x ."),
    (Function::DeSerializeFmuState, "x x x x x x ."),
    (Function::GetDirectionalDerivative, ". x x x x x ."),
    (Function::EnterEventMode, ". . x x . . ."),
    (Function::NewDiscreteStates, ". . x . . . ."),
    (Function::EnterContinuousTimeMode, ". . x . . . ."),
    (Function::CompletedIntegratorStep, ". . . x . . ."),
    (Function::SetTime, ". . x x . . ."),
    (Function::SetContinuousStates, ". . . x . . ."),
    (Function::GetEventIndicators, ". x x x x x ."),
    (Function::GetContinuousStates, ". x x x x x ."),
    (Function::GetDerivatives, ". x x x x x ."),
    (Function::GetNominalsOfContinuousStates, "x x x x x x ."),
    // Not in the table: functions of Co-Simulation only, which an ME instance reaches in none
    // of its states (the layer refuses them for the interface).
    (Function::DoStep, ". . . . . . ."),
    (Function::CancelStep, ". . . . . . ."),
    (Function::SetRealInputDerivatives, ". . . . . . ."),
    (Function::GetRealOutputDerivatives, ". . . . . . ."),
    (Function::GetStatus, ". . . . . . ."),
    (Function::GetRealStatus, ". . . . . . ."),
    (Function::GetIntegerStatus, ". . . . . . ."),
    (Function::GetBooleanStatus, ". . . . . . ."),
    (Function::GetStringStatus, ". . . . . . ."),
];

const ME_COLUMNS: [State; 7] = [
    State::Instantiated,
    State::InitializationMode,
    State::EventMode,
    State::ContinuousTimeMode,
    State::Terminated,
    State::Error,
    State::Fatal,
];

/// The Co-Simulation functions: in no state of an ME instance (the layer refuses them for the
/// interface in the shared states; the table must refuse them in the two ME modes).
const CS_ONLY: [Function; 9] = [
    Function::DoStep,
    Function::CancelStep,
    Function::SetRealInputDerivatives,
    Function::GetRealOutputDerivatives,
    Function::GetStatus,
    Function::GetRealStatus,
    Function::GetIntegerStatus,
    Function::GetBooleanStatus,
    Function::GetStringStatus,
];

fn me_allowed(f: Function, s: State) -> bool {
    let (_, row) = ME_TABLE
        .iter()
        .find(|(g, _)| *g == f)
        .expect("function in the ME table");
    let marks: Vec<char> = row.chars().filter(|c| !c.is_whitespace()).collect();
    assert_eq!(marks.len(), ME_COLUMNS.len(), "ME row of {}", f.name());
    let i = ME_COLUMNS
        .iter()
        .position(|&c| c == s)
        .expect("state in the ME table");
    marks[i] == 'x'
}

/// Every instance function has one row in the ME table (the Co-Simulation ones among them).
#[test]
fn the_me_table_has_every_instance_function_once() {
    for f in INSTANCE_FUNCTIONS.iter().chain(&ME_FUNCTIONS) {
        assert_eq!(ME_TABLE.iter().filter(|(g, _)| g == f).count(), 1, "{}", f.name());
    }
    assert_eq!(ME_TABLE.len(), INSTANCE_FUNCTIONS.len() + ME_FUNCTIONS.len());
}

/// The layer's table agrees with the standard's Model Exchange table in every state an ME
/// instance has (for the Co-Simulation functions, in Event and Continuous-Time Mode, the two
/// states only ME reaches), and refuses the ME functions in the states only Co-Simulation
/// reaches.
#[test]
fn layer_table_matches_the_standard_for_model_exchange() {
    let mut mismatches = Vec::new();
    for (f, _) in ME_TABLE {
        for s in ME_COLUMNS {
            let me_only = matches!(s, State::EventMode | State::ContinuousTimeMode);
            if CS_ONLY.contains(&f) && !me_only {
                continue;
            }
            if f.allowed_in(s) != me_allowed(f, s) {
                mismatches.push(format!(
                    "{} in {}: layer {}, standard {}",
                    f.name(),
                    s.name(),
                    f.allowed_in(s),
                    me_allowed(f, s)
                ));
            }
        }
    }
    for f in ME_FUNCTIONS {
        for s in COLUMNS {
            if !ME_COLUMNS.contains(&s) && f.allowed_in(s) {
                mismatches.push(format!(
                    "{} allowed in the Co-Simulation state {}",
                    f.name(),
                    s.name()
                ));
            }
        }
    }
    assert!(
        mismatches.is_empty(),
        "the layer's ME table against the standard's: {mismatches:#?}"
    );
}

/// Every function (the common ones, Co-Simulation's and the ten of Model Exchange) in every
/// state a Model Exchange instance reaches (see `ME_REACHABLE`), with valid arguments, against
/// the standard's ME table: where it allows the call, the call is not refused for its sequence
/// (and succeeds unless the FMU declares the feature absent); elsewhere it is refused, with the
/// reason logged, and the instance is unchanged: state, snapshot bytes, white-box view.
fn every_function_in_every_model_exchange_state<S: Subject>() {
    let (mut cases, mut refused) = (0, 0);
    for state in ME_REACHABLE {
        for f in INSTANCE_FUNCTIONS.into_iter().chain(ME_FUNCTIONS) {
            cases += 1;
            let inst = Inst::<S>::model_exchange();
            let mut ctx = context(&inst);
            ctx.time = drive_me(&inst, state);
            let before = inst.fingerprint();
            inst.take();

            let result = call_valid(&inst, f, &mut ctx);
            let records = inst.take();
            let what = format!("{} (ME): {} in state {}", S::LABEL, f.name(), state.name());
            let sequence = records
                .iter()
                .any(|r| r.message.contains("illegal call sequence"));
            if me_allowed(f, state) {
                assert!(!sequence, "{what}: refused for its call sequence: {records:?}");
                if succeeds_when_allowed::<S>(f) {
                    assert_eq!(result.status, Status::Ok, "{what}: {records:?}");
                    assert_ne!(result.wrote, Some(false), "{what}: output not written");
                } else {
                    assert_eq!(result.status, Status::Error, "{what}");
                }
            } else {
                refused += 1;
                assert_eq!(result.status, Status::Error, "{what}: {records:?}");
                // The table refuses it, or (a Co-Simulation function in a state both interfaces
                // share) the interface does; the input and output derivatives are offered by
                // neither.
                let expected = if f.allowed_in(state) {
                    assert!(CS_ONLY.contains(&f), "{what}: the layer's table allows it");
                    if matches!(
                        f,
                        Function::SetRealInputDerivatives | Function::GetRealOutputDerivatives
                    ) {
                        "not supported".to_string()
                    } else {
                        "made for Model Exchange, not for Co-Simulation".to_string()
                    }
                } else {
                    format!("illegal call sequence in state {}", state.name())
                };
                let prefix = format!("{}: ", f.name());
                assert!(
                    records.len() == 1
                        && records[0].status == Status::Error
                        && records[0].message.starts_with(&prefix)
                        && records[0].message.contains(&expected),
                    "{what}: {records:?}"
                );
                assert_ne!(result.wrote, Some(true), "{what}: wrote its output");
                assert_eq!(inst.state(), state, "{what}");
                assert!(inst.fingerprint() == before, "{what}: the instance changed");
            }
            release(&inst, &mut ctx);
        }
    }
    println!(
        "call sequence, {} (Model Exchange): {cases} (function, state) cases, {refused} refused",
        S::LABEL
    );
    assert_eq!(
        cases,
        (INSTANCE_FUNCTIONS.len() + ME_FUNCTIONS.len()) * ME_REACHABLE.len()
    );
}

mod every_function_in_every_model_exchange_state {
    #[test]
    fn plant() {
        super::every_function_in_every_model_exchange_state::<::fmu_plant::Plant>()
    }
    #[test]
    fn controller() {
        super::every_function_in_every_model_exchange_state::<::fmu_controller::Controller>()
    }
}

for_each_subject!(
    every_function_in_every_reachable_state,
    free_instance_works_in_every_reachable_state,
    instantiate_is_independent_of_other_instances_states,
);

fn every_function_in_every_reachable_state<S: Subject>() {
    let mut cases = 0;
    let mut refused = 0;
    for &state in S::reachable() {
        for f in INSTANCE_FUNCTIONS {
            cases += 1;
            let inst = Inst::<S>::new();
            let mut ctx = context(&inst);
            ctx.time = drive(&inst, state);
            let before = inst.fingerprint();
            inst.take();

            let result = call_valid(&inst, f, &mut ctx);
            let records = inst.take();
            let what = format!("{}: {} in state {}", S::LABEL, f.name(), state.name());

            if allowed(f, state) {
                assert!(
                    !records
                        .iter()
                        .any(|r| r.message.contains("illegal call sequence")),
                    "{what}: refused for its call sequence: {records:?}"
                );
                if succeeds_when_allowed::<S>(f) {
                    assert_eq!(result.status, Status::Ok, "{what}: {records:?}");
                    assert_ne!(result.wrote, Some(false), "{what}: output not written");
                } else {
                    assert_eq!(result.status, Status::Error, "{what}");
                    let prefix = format!("{}: ", f.name());
                    assert!(
                        records
                            .iter()
                            .any(|r| r.status == Status::Error && r.message.starts_with(&prefix)),
                        "{what}: no reason logged: {records:?}"
                    );
                }
            } else {
                refused += 1;
                assert_eq!(result.status, Status::Error, "{what}");
                let expected = Record {
                    instance: INSTANCE_NAME.into(),
                    status: Status::Error,
                    category: "logStatusError".into(),
                    message: format!("{}: illegal call sequence in state {}", f.name(), state.name()),
                };
                assert_eq!(records, vec![expected], "{what}");
                assert_ne!(result.wrote, Some(true), "{what}: wrote its output");
                assert_eq!(inst.state(), state, "{what}");
                assert!(inst.fingerprint() == before, "{what}: the instance changed");
            }
            release(&inst, &mut ctx);
        }
    }
    println!(
        "call sequence, {}: {cases} (function, state) cases, {refused} refused, {} allowed",
        S::LABEL,
        cases - refused
    );
    assert_eq!(cases, INSTANCE_FUNCTIONS.len() * S::reachable().len());
}

/// The toy reaches every state but the two of asynchronous steps.
#[test]
fn the_toy_reaches_every_synchronous_state() {
    let expected: Vec<State> = COLUMNS
        .into_iter()
        .filter(|s| !matches!(s, State::StepInProgress | State::StepCanceled))
        .collect();
    assert_eq!(PointMass::reachable(), &expected[..]);
}

/// In every state, after fmi2Fatal too, fmi2FreeInstance releases the instance: every byte it
/// and its model held is given back (counted on this thread by [`Held`]; other instances are
/// untouched: see the panic tests).
fn free_instance_works_in_every_reachable_state<S: Subject>() {
    for &state in S::reachable() {
        // The first round builds what the layer builds once per process; the second is counted.
        for counted in [false, true] {
            let before = held();
            let inst = Inst::<S>::new();
            quietly(|| drive(&inst, state));
            let live = held() - before;
            drop(inst);
            if counted {
                assert!(live > 0, "{}: the instance holds no memory", state.name());
                assert_eq!(
                    held() - before,
                    0,
                    "{}: fmi2FreeInstance kept bytes of the {live} the instance held",
                    state.name()
                );
            }
        }
    }
}

/// fmi2Instantiate needs no instance: it works while other instances are in every state.
fn instantiate_is_independent_of_other_instances_states<S: Subject>() {
    let others: Vec<_> = S::reachable()
        .iter()
        .map(|&s| {
            let inst = Inst::<S>::new();
            drive(&inst, s);
            inst
        })
        .collect();
    let fresh = Inst::<S>::new();
    assert_eq!(fresh.state(), State::Instantiated);
    fresh.init(0.0, None);
    assert_eq!(fresh.step(0.0, S::H), Status::Ok);
    for (inst, &s) in others.iter().zip(S::reachable().iter()) {
        assert_eq!(inst.state(), s);
    }
}

#[global_allocator]
static GLOBAL: Held = Held;
