//! fmi2Instantiate's arguments, each bad one refused with NULL and the reason logged;
//! instanceName copied; fmi2GetTypesPlatform and fmi2GetVersion. The suite runs against the
//! toy, the plant and the controller.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::ffi::CString;
use std::ptr::{null, null_mut};

use common::*;
use fmi2::api;
use fmi2::ffi::{CallbackFunctions, FmiString, CO_SIMULATION, MODEL_EXCHANGE};
use fmi2::Status;

for_each_subject!(instantiate_arguments);

#[test]
fn types_platform_and_version() {
    let platform = unsafe { std::ffi::CStr::from_ptr(api::get_types_platform()) };
    let version = unsafe { std::ffi::CStr::from_ptr(api::get_version()) };
    assert_eq!(platform.to_str(), Ok("default"));
    assert_eq!(version.to_str(), Ok("2.0"));
}

// ---------------------------------------------------------------------------------------------
// fmi2Instantiate.

struct Attempt {
    c: fmi2::ffi::Component,
    host: Box<HostLog>,
}

fn attempt<S: Subject>(name: FmiString, fmu_type: i32, guid: FmiString, resources: FmiString) -> Attempt {
    let host = HostLog::new();
    let cb = host.callbacks();
    // SAFETY: the strings are NULL or NUL-terminated; the host log outlives the instance.
    let c = unsafe { instantiate_raw::<S>(name, fmu_type, guid, resources, &cb, true) };
    Attempt { c, host }
}

/// Instantiation failed, and the logger heard why first.
fn failed(a: Attempt, fragment: &str) {
    assert!(a.c.is_null(), "instantiated despite {fragment}");
    let r = a.host.records();
    assert!(
        r.iter().any(|r| r.status == Status::Error
            && r.category == "logStatusError"
            && r.message.starts_with("fmi2Instantiate: ")
            && r.message.contains(fragment)),
        "expected a message about {fragment}: {r:?}"
    );
}

/// Instantiation worked and the instance runs.
fn works<S: Subject>(a: Attempt) -> Inst<S> {
    assert!(!a.c.is_null(), "{:?}", a.host.records());
    // SAFETY: instantiated with callbacks into `a.host`, and owned by nothing else.
    let inst = unsafe { Inst::adopt(a.c, a.host) };
    inst.init(0.0, None);
    assert_eq!(inst.step(0.0, S::H), Status::Ok);
    inst
}

fn instantiate_arguments<S: Subject>() {
    let mut cases = 0;
    let mut case = || cases += 1;
    let name = CString::new(INSTANCE_NAME).unwrap();
    let g = guid::<S>();
    let n = name.as_ptr();

    case();
    failed(
        attempt::<S>(
            n,
            CO_SIMULATION,
            c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
            null(),
        ),
        "wrong GUID",
    );
    // The GUIDs of other interfaces (for the toy: also the same interface with another start
    // value).
    let others = S::other_guids();
    assert!(!others.is_empty());
    for other in &others {
        assert_ne!(*other, g);
        case();
        failed(
            attempt::<S>(n, CO_SIMULATION, other.as_ptr(), null()),
            "wrong GUID",
        );
    }
    case();
    failed(attempt::<S>(n, CO_SIMULATION, null(), null()), "GUID");
    case();
    failed(attempt::<S>(n, CO_SIMULATION, c"".as_ptr(), null()), "wrong GUID");
    case();
    let me = attempt::<S>(n, MODEL_EXCHANGE, g.as_ptr(), null());
    if <S as fmu_core::ModelExchange>::MODEL_EXCHANGE {
        // The same GUID serves both interfaces; a Model Exchange instance does not step.
        assert!(!me.c.is_null(), "{:?}", me.host.records());
        // SAFETY: instantiated with callbacks into `me.host`, and owned by nothing else.
        let inst = unsafe { Inst::<S>::adopt(me.c, me.host) };
        inst.init(0.0, None);
        assert_eq!(inst.step(0.0, S::H), Status::Error);
        assert!(inst
            .records()
            .iter()
            .any(|r| r.message.contains("illegal call sequence")));
    } else {
        failed(me, "fmi2ModelExchange");
    }
    case();
    failed(attempt::<S>(n, 7, g.as_ptr(), null()), "(7)");
    case();
    failed(attempt::<S>(n, -1, g.as_ptr(), null()), "(-1)");
    case();
    failed(
        attempt::<S>(null(), CO_SIMULATION, g.as_ptr(), null()),
        "instanceName",
    );
    case();
    failed(
        attempt::<S>(c"".as_ptr(), CO_SIMULATION, g.as_ptr(), null()),
        "instanceName",
    );

    // No callbacks at all: nothing to report through, NULL.
    case();
    // SAFETY (here and below): valid strings; callbacks NULL or without a logger.
    let c = unsafe { instantiate_raw::<S>(n, CO_SIMULATION, g.as_ptr(), null(), null(), true) };
    assert!(c.is_null());

    // A NULL logger: works, silently, also when refusing calls.
    case();
    let silent = CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    };
    let c = unsafe { instantiate_raw::<S>(n, CO_SIMULATION, g.as_ptr(), null(), &silent, true) };
    assert!(!c.is_null());
    // SAFETY: just instantiated, logging nowhere.
    let inst = unsafe { Inst::<S>::adopt(c, HostLog::new()) };
    inst.init(0.0, None);
    assert_eq!(inst.step(3.0, S::H), Status::Error);
    assert_eq!(inst.step(0.0, S::H), Status::Ok);
    drop(inst);
    case();
    let c = unsafe { instantiate_raw::<S>(n, CO_SIMULATION, c"{bad}".as_ptr(), null(), &silent, true) };
    assert!(c.is_null());

    // resourceLocation: no model needs resources, so any value is accepted.
    let garbage: [u8; 6] = [0xFF, 0xFE, b'%', b'z', 0x01, 0];
    for res in [
        null(),
        c"file:///tmp/x%20y".as_ptr(),
        c"file:/tmp/x".as_ptr(),
        c"http://x".as_ptr(),
        c"file:///bad%zz".as_ptr(),
        c"".as_ptr(),
        garbage.as_ptr().cast(),
    ] {
        case();
        works::<S>(attempt::<S>(n, CO_SIMULATION, g.as_ptr(), res));
    }
    let inst = works::<S>(attempt::<S>(
        n,
        CO_SIMULATION,
        g.as_ptr(),
        c"file:///tmp/x%20y".as_ptr(),
    ));
    assert!(
        inst.records().iter().any(|r| r.message.contains("/tmp/x y")),
        "the decoded resource path is reported: {:?}",
        inst.records()
    );
    println!("instantiate, {}: {cases} cases", S::LABEL);
}

/// The layer keeps its own copy of instanceName: hosts may free theirs right away.
#[test]
fn instance_name_is_copied() {
    let host = HostLog::new();
    let cb = host.callbacks();
    let mut name = CString::new("first-name").unwrap().into_bytes_with_nul();
    let g = guid::<PointMass>();
    // SAFETY: valid strings; the host log outlives the instance.
    let c = unsafe {
        instantiate_raw::<PointMass>(name.as_ptr().cast(), CO_SIMULATION, g.as_ptr(), null(), &cb, true)
    };
    name.fill(b'X');
    drop(name);
    // SAFETY: instantiated with callbacks into `host`.
    let inst = unsafe { Inst::<PointMass>::adopt(c, host) };
    assert_eq!(inst.step(0.0, 0.1), Status::Error);
    let r = inst.records();
    assert!(r.iter().all(|r| r.instance == "first-name"), "{r:?}");
}
