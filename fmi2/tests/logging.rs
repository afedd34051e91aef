//! The logger's categories: fmi2SetDebugLogging's category names checked and refused with the
//! problem named, every message under its category, and debug messages filtered by loggingOn
//! and the categories enabled. The category suite runs against the toy, the plant and the
//! controller; the message tests against the toy.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::ptr::null;

use common::*;
use fmi2::api;
use fmi2::ffi::{FmiString, TRUE};
use fmi2::Status;

for_each_subject!(debug_logging_categories);

fn debug_logging_categories<S: Subject>() {
    let k = Cases::default();
    let inst = running::<S>();
    let c = inst.c();
    k.refused(
        &inst,
        "fmi2SetDebugLogging",
        "unknown log category \"logFoo\"",
        || inst.set_debug_logging(true, &["logEvents", "logFoo"]),
    );
    k.refused(&inst, "fmi2SetDebugLogging", "unknown log category \"\"", || {
        inst.set_debug_logging(false, &[""])
    });
    unsafe {
        k.refused(&inst, "fmi2SetDebugLogging", "NULL", || {
            api::set_debug_logging::<S>(fmi2::state::Function::SetDebugLogging, c, TRUE, 2, null())
        });
        k.refused(&inst, "fmi2SetDebugLogging", "NULL", || {
            let cats: [FmiString; 2] = [c"logEvents".as_ptr(), null()];
            api::set_debug_logging::<S>(fmi2::state::Function::SetDebugLogging, c, TRUE, 2, cats.as_ptr())
        });
        k.refused(&inst, "fmi2SetDebugLogging", "UTF-8", || {
            let bad = [0xFFu8, 0];
            let cats: [FmiString; 1] = [bad.as_ptr().cast()];
            api::set_debug_logging::<S>(fmi2::state::Function::SetDebugLogging, c, TRUE, 1, cats.as_ptr())
        });
    }
    // A '%' in a message is text, never a conversion (the logger asserts the format is "%s"),
    // and over-long messages are cut.
    k.refused(&inst, "fmi2SetDebugLogging", "\"%s%n%d\"", || {
        inst.set_debug_logging(true, &["%s%n%d"])
    });
    let long = "y".repeat(5000);
    inst.take();
    assert_eq!(inst.set_debug_logging(true, &[&long]), Status::Error);
    let e = inst.errors();
    assert!(
        e.len() == 1 && e[0].len() < 2000 && e[0].ends_with(" [...]"),
        "{} chars",
        e[0].len()
    );
    // Every category of the modelDescription is known.
    let md = fmi2::description::model_description::<S>();
    let names: Vec<String> = md
        .log_categories
        .expect("LogCategories")
        .categories
        .into_iter()
        .map(|c| c.name)
        .collect();
    for name in &names {
        k.accepted(&inst, name, || inst.set_debug_logging(true, &[name]));
        k.accepted(&inst, name, || inst.set_debug_logging(false, &[name]));
    }
    let all: Vec<&str> = names.iter().map(String::as_str).collect();
    k.accepted(&inst, "all", || inst.set_debug_logging(true, &all));
    k.accepted(&inst, "none", || inst.set_debug_logging(false, &[]));
    k.report::<S>("debug logging");
}

/// The categories and statuses of every message during a run with everything logged.
#[test]
fn messages_carry_their_category() {
    let inst = Inst::<PointMass>::new();
    assert_eq!(inst.set_debug_logging(true, &[]), Status::Ok);
    inst.init(0.0, None);
    assert_eq!(inst.set_real(&[vr::F], &[1.0]), Status::Ok);
    assert_eq!(inst.step(0.0, 0.1), Status::Ok);
    assert_eq!(inst.step(0.5, 0.1), Status::Error);
    assert_eq!(inst.set_real(&[vr::F], &[HUGE_FORCE]), Status::Ok);
    assert_eq!(inst.step(0.1, 0.1), Status::Discard);
    let records = inst.records();
    let by = |cat: &str| records.iter().filter(|r| r.category == cat).count();
    assert!(by("logEvents") >= 2, "initialized, moving: {records:?}");
    assert!(by("logCalls") == 3, "{records:?}");
    assert_eq!(by("logStatusError"), 1);
    assert_eq!(by("logStatusDiscard"), 1);
    for r in &records {
        let expected = match r.category.as_str() {
            "logStatusError" => Status::Error,
            "logStatusDiscard" => Status::Discard,
            "logStatusWarning" => Status::Warning,
            "logStatusFatal" => Status::Fatal,
            "logEvents" | "logCalls" => Status::Ok,
            other => panic!("undeclared category {other}"),
        };
        assert_eq!(r.status, expected, "{r:?}");
        assert_eq!(r.instance, INSTANCE_NAME);
    }
}

/// With logging off, debug messages (events, calls) are not sent, errors are; fmi2SetDebugLogging
/// with categories enables exactly those (FMI 2.0.4, 2.1.5: "only debug messages according to
/// the categories argument shall be output").
#[test]
fn category_filtering() {
    let quiet = Inst::<PointMass>::with_logging(false);
    quiet.init(0.0, None);
    assert_eq!(quiet.set_real(&[vr::F], &[1.0]), Status::Ok);
    assert_eq!(quiet.step(0.0, 0.1), Status::Ok);
    assert_eq!(
        quiet.records(),
        vec![],
        "logging off, nothing failed: nothing sent"
    );
    assert_eq!(quiet.step(0.0, 0.1), Status::Error);
    let r = quiet.take();
    assert_eq!(r.len(), 1, "{r:?}");
    assert_eq!(r[0].category, "logStatusError");

    // Logging on for events only: no logCalls messages.
    let events = Inst::<PointMass>::with_logging(false);
    assert_eq!(events.set_debug_logging(true, &["logEvents"]), Status::Ok);
    events.init(0.0, None);
    assert_eq!(events.set_real(&[vr::F], &[1.0]), Status::Ok);
    assert_eq!(events.step(0.0, 0.1), Status::Ok);
    let r = events.take();
    assert!(
        !r.is_empty() && r.iter().all(|r| r.category == "logEvents"),
        "{r:?}"
    );

    // Calls only: no events.
    let calls = Inst::<PointMass>::new();
    assert_eq!(calls.set_debug_logging(true, &["logCalls"]), Status::Ok);
    calls.init(0.0, None);
    assert_eq!(calls.set_real(&[vr::F], &[1.0]), Status::Ok);
    assert_eq!(calls.step(0.0, 0.1), Status::Ok);
    let r = calls.take();
    assert!(
        !r.is_empty() && r.iter().all(|r| r.category == "logCalls"),
        "{r:?}"
    );

    // Switched off again: only errors.
    assert_eq!(calls.set_debug_logging(false, &[]), Status::Ok);
    assert_eq!(calls.step(0.1, 0.1), Status::Ok);
    assert_eq!(calls.records(), vec![]);
    assert_eq!(calls.step(7.0, 0.1), Status::Error);
    assert_eq!(calls.take().len(), 1);

    // loggingOn = false "switches debug logging off", whatever categories are named.
    let off = Inst::<PointMass>::new();
    assert_eq!(off.set_debug_logging(false, &["logCalls"]), Status::Ok);
    off.init(0.0, None);
    assert_eq!(off.set_real(&[vr::F], &[1.0]), Status::Ok);
    assert_eq!(off.step(0.0, 0.1), Status::Ok);
    assert_eq!(off.records(), vec![]);
    // ... and loggingOn = true without categories outputs everything again.
    assert_eq!(off.set_debug_logging(true, &[]), Status::Ok);
    assert_eq!(off.step(0.1, 0.1), Status::Ok);
    assert!(off.take().iter().any(|r| r.category == "logCalls"));
}
