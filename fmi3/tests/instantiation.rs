//! fmi3InstantiateCoSimulation's bad arguments, refused with NULL and the reason logged, and
//! the instantiate functions of the interface types the FMUs do not have.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::ffi::CString;
use std::ptr::null;

use common::*;
use fmi3::api;
use fmu_core::Status;

for_each_subject!(instantiation_arguments);

/// fmi3InstantiateCoSimulation with valid arguments changed by `edit`: NULL with one error logged that
/// contains `fragment`.
fn instantiation_refused<S: Subject>(edit: impl FnOnce(&mut Instantiation), fragment: &str) {
    let host = HostLog::new(INSTANCE_NAME);
    let name = CString::new(INSTANCE_NAME).unwrap();
    let token = token::<S>();
    let mut a = Instantiation::valid(&name, &token, host.env(), logger());
    edit(&mut a);
    let c = unsafe { instantiate_raw::<S>(&a) };
    assert!(c.is_null(), "{}: {fragment}: instantiated", S::LABEL);
    let records = host.take();
    assert_eq!(records.len(), 1, "{records:?}");
    assert_eq!(records[0].status, Status::Error);
    assert!(
        records[0].message.starts_with("fmi3InstantiateCoSimulation: ")
            && records[0].message.contains(fragment),
        "{}: expected \"{fragment}\", got {:?}",
        S::LABEL,
        records[0].message
    );
}

fn instantiation_arguments<S: Subject>() {
    let foreign = token::<S::Foreign>();
    let garbage = CString::new("{not-a-token}").unwrap();
    // Another FMU's token, garbage (this model's FMI 2.0 GUID: tests/versions).
    for t in [&foreign, &garbage] {
        instantiation_refused::<S>(|a| a.token = t.as_ptr(), "wrong instantiationToken");
    }
    instantiation_refused::<S>(|a| a.token = null(), "wrong instantiationToken: NULL");
    let empty = CString::new("").unwrap();
    let blank = CString::new(" \t").unwrap();
    instantiation_refused::<S>(|a| a.name = empty.as_ptr(), "instanceName");
    instantiation_refused::<S>(|a| a.name = blank.as_ptr(), "instanceName");
    instantiation_refused::<S>(|a| a.name = null(), "instanceName");
    instantiation_refused::<S>(|a| a.event_mode_used = true, "eventModeUsed = true");
    let out = [vr::<S>(S::real_output())];
    instantiation_refused::<S>(
        |a| {
            a.intermediate = out.as_ptr();
            a.n_intermediate = 1;
        },
        "requiredIntermediateVariables",
    );
    instantiation_refused::<S>(|a| a.n_intermediate = 2, "requiredIntermediateVariables");
    // Model Exchange and Scheduled Execution: NULL, the reason logged.
    let host = HostLog::new(INSTANCE_NAME);
    let name = CString::new(INSTANCE_NAME).unwrap();
    for function in [
        "fmi3InstantiateModelExchange",
        "fmi3InstantiateScheduledExecution",
    ] {
        let c = unsafe { api::instantiate_other::<S>(function, name.as_ptr(), host.env(), logger(), 1) };
        assert!(c.is_null());
        let records = host.take();
        assert_eq!(records.len(), 1, "{records:?}");
        assert!(
            records[0].message.starts_with(&format!("{function}: "))
                && records[0].message.contains("Co-Simulation")
        );
    }
    // With logging off, a refusal is still reported (errors are always logged).
    instantiation_refused::<S>(
        |a| {
            a.logging_on = false;
            a.token = garbage.as_ptr();
        },
        "wrong instantiationToken",
    );
}
