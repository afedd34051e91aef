//! A step the model cannot complete (fmi2Discard), a step that fails (fmi2Error), and a panic
//! inside the model (fmi2Fatal).

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::ptr::null_mut;

use common::*;
use fmi2::ffi::{LAST_SUCCESSFUL_TIME, TERMINATED};
use fmi2::state::State;
use fmi2::Status;

#[test]
fn discard_stops_at_the_reached_time() {
    let inst = Inst::<PointMass>::new();
    inst.init(0.0, None);
    assert_eq!(inst.set_real(&[vr::F], &[1.0]), Status::Ok);
    assert_eq!(inst.step(0.0, 0.1), Status::Ok);
    let mut before = null_mut();
    assert_eq!(inst.get_state(&mut before), Status::Ok);
    let at_01 = inst.snapshot();
    inst.take();

    assert_eq!(inst.set_real(&[vr::F], &[HUGE_FORCE]), Status::Ok);
    assert_eq!(inst.step(0.1, 0.1), Status::Discard);
    assert_eq!(inst.state(), State::StepFailed);
    let r = inst.take();
    assert!(
        r.iter().any(|r| r.status == Status::Discard
            && r.category == "logStatusDiscard"
            && r.message.starts_with("fmi2DoStep: ")
            && r.message.contains("not finite")),
        "{r:?}"
    );

    // The toy's energy overflows in its third of four substeps: it reached t + 2 h / 4.
    let reached: f64 = 0.1 + 2.0 * (0.1 / 4.0);
    let (s, t) = inst.real_status(LAST_SUCCESSFUL_TIME);
    assert_eq!(s, Status::Ok);
    assert_eq!(t.to_bits(), reached.to_bits(), "fmi2LastSuccessfulTime = {t}");
    assert!(t > 0.1 && t < 0.2);
    assert_eq!(
        inst.boolean_status(TERMINATED),
        (Status::Ok, 0),
        "the FMU does not ask to stop"
    );

    // The outputs are those at the reached time: finite, and moved on from t = 0.1.
    let (s, out) = inst.get_real(&vr::REAL_OUTPUTS);
    assert_eq!(s, Status::Ok);
    assert!(out.iter().all(|v| v.is_finite()), "{out:?}");
    assert!(out[1] > 1e150, "v = {}", out[1]);

    // No further step, no new inputs; terminating is allowed.
    assert_eq!(inst.step(reached, 0.1), Status::Error);
    assert_eq!(inst.set_real(&[vr::F], &[0.0]), Status::Error);
    let snapshot_failed = inst.snapshot();
    assert_eq!(inst.terminate(), Status::Ok);
    assert_eq!(inst.state(), State::Terminated);
    assert_eq!(inst.get_real(&[vr::X]).0, Status::Ok);

    // Or the host goes back to the state before the step and retries with another input.
    assert_eq!(inst.set_state(before), Status::Ok);
    assert_eq!(inst.snapshot(), at_01);
    assert_eq!(inst.set_real(&[vr::F], &[1.0]), Status::Ok);
    assert_eq!(inst.step(0.1, 0.1), Status::Ok);
    assert_eq!(inst.real_status(LAST_SUCCESSFUL_TIME), (Status::Ok, 0.1 + 0.1));
    assert_ne!(inst.snapshot(), snapshot_failed);
    assert_eq!(inst.free_state(&mut before), Status::Ok);
}

#[test]
fn error_step_leaves_the_instance_in_error() {
    let inst = Inst::<PointMass>::new();
    drive(&inst, State::StepComplete);
    let mut before = null_mut();
    assert_eq!(inst.get_state(&mut before), Status::Ok);
    assert_eq!(inst.set_boolean(&[vr::FAIL], &[true]), Status::Ok);
    inst.take();
    assert_eq!(inst.step(inst.time(), 0.1), Status::Error);
    let e = inst.errors();
    assert!(
        e.len() == 1 && e[0].starts_with("fmi2DoStep: ") && e[0].contains("failure requested"),
        "{e:?}"
    );
    assert_eq!(inst.state(), State::Error);
    // Reading for debugging, and going back to an earlier state, are still possible.
    assert_eq!(inst.get_real(&[vr::X]).0, Status::Ok);
    assert_eq!(inst.terminate(), Status::Error);
    assert_eq!(inst.set_state(before), Status::Ok);
    assert_eq!(inst.state(), State::StepComplete);
    assert_eq!(inst.set_boolean(&[vr::FAIL], &[false]), Status::Ok);
    assert_eq!(inst.step(inst.time(), 0.1), Status::Ok);
    assert_eq!(inst.free_state(&mut before), Status::Ok);
}

#[test]
fn panic_is_fatal_for_its_instance_only() {
    let bystander = scenario_instance::<PointMass>();
    let reference = run(&scenario_instance::<PointMass>(), 0..40);
    let mut got = run(&bystander, 0..20);

    let inst = Inst::<PointMass>::new();
    drive(&inst, State::StepComplete);
    let t = inst.time();
    let mut saved = null_mut();
    assert_eq!(inst.get_state(&mut saved), Status::Ok);
    assert_eq!(inst.set_real(&[vr::F], &[PANIC_FORCE]), Status::Ok);
    inst.take();
    assert_eq!(inst.step(t, 0.1), Status::Fatal);
    assert_eq!(inst.state(), State::Fatal);
    let r = inst.take();
    let fatal: Vec<_> = r.iter().filter(|r| r.status == Status::Fatal).collect();
    assert_eq!(fatal.len(), 1, "{r:?}");
    assert_eq!(fatal[0].category, "logStatusFatal");
    assert!(
        fatal[0].message.starts_with("fmi2DoStep: "),
        "{}",
        fatal[0].message
    );
    assert!(
        fatal[0]
            .message
            .contains("toy model: deliberate panic at F = 13013"),
        "the panic text is reported: {}",
        fatal[0].message
    );

    // Every later call but fmi2FreeInstance is refused, and the instance does not change.
    let mut ctx = CallContext {
        saved,
        bytes: Vec::new(),
        time: t,
    };
    let before = inst.peek();
    for f in INSTANCE_FUNCTIONS {
        let result = call_valid(&inst, f, &mut ctx);
        assert_eq!(result.status, Status::Error, "{} after fmi2Fatal", f.name());
        let r = inst.take();
        assert_eq!(r.len(), 1, "{r:?}");
        assert_eq!(
            r[0].message,
            format!("{}: illegal call sequence in state Fatal", f.name())
        );
    }
    assert!(inst.peek() == before);

    // The other instance runs on as if nothing happened.
    got.extend(run(&bystander, 20..40));
    assert_eq!(got, reference);
    assert!(bystander.records().is_empty(), "{:?}", bystander.records());
    // The state saved before the panic is still good in another instance.
    let other = Inst::<PointMass>::new();
    assert_eq!(other.set_state(ctx.saved), Status::Ok);
    assert_eq!(other.step(t, 0.1), Status::Ok);
    assert_eq!(other.free_state(&mut ctx.saved), Status::Ok);

    // fmi2FreeInstance works.
    drop(inst);
    let fresh = Inst::<PointMass>::new();
    drive(&fresh, State::StepComplete);
}
