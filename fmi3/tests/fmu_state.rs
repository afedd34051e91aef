//! FMU state, reset and communication steps of the FMI 3.0 layer: a restored state continues
//! bit for bit, reset is a fresh instance, and fmi3DoStep's Discard leaves the instance as it
//! was. (Against the FMI 2.0 layer, its states refused and its values matched:
//! tests/versions.)

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::ptr::null_mut;

use common::*;
use fmi3::state::State;
use fmu_core::{Kind, Model, Status};
use fmu_plant::Plant;

/// The table positions of every Float64 variable of `M`.
fn reals<M: Model>() -> Vec<usize> {
    M::variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| matches!(v.kind, Kind::Real { .. }))
        .map(|(i, _)| i)
        .collect()
}

/// Every Float64 value of an FMI 3.0 instance, as bits.
fn values3<M: Model>(inst: &Inst<M>) -> Vec<u64> {
    let vrs: Vec<u32> = reals::<M>().into_iter().map(fmi3::dialect::of_index).collect();
    let (s, v) = inst.get_f64(&vrs);
    assert_eq!(s, Status::Ok, "{:?}", inst.records());
    v.into_iter().map(f64::to_bits).collect()
}

/// `n` steps of `h` from the instance's time, with the values after each.
fn run<S: Subject>(inst: &Inst<S>, n: usize, h: f64) -> Vec<Vec<u64>> {
    (0..n)
        .map(|_| {
            let t = inst.time();
            let (s, out) = inst.do_step(t, h);
            assert_eq!(s, Status::Ok, "{:?}", inst.records());
            assert_eq!(out.event_handling_needed, Some(false));
            assert_eq!(out.terminate_simulation, Some(false));
            assert_eq!(out.early_return, Some(false));
            assert_eq!(
                out.last_successful_time.map(f64::to_bits),
                Some((t + h).to_bits())
            );
            values3(inst)
        })
        .collect()
}

fn running<S: Subject>() -> Inst<S> {
    let inst = Inst::<S>::new();
    drive(&inst, Column::StepMode);
    inst
}

for_each_subject!(restored_state_continues_bit_for_bit, reset_is_a_fresh_instance);

/// Saved at step 5 of 20, restored by fmi3SetFMUState into the same instance and by
/// fmi3DeserializeFMUState into a fresh one: steps 6 to 20 again, bit for bit.
fn restored_state_continues_bit_for_bit<S: Subject>() {
    let inst = running::<S>();
    run(&inst, 5, S::H);
    let mut saved = null_mut();
    assert_eq!(inst.get_state(&mut saved), Status::Ok);
    let bytes = inst.serialize(saved);
    let time = inst.time();
    let reference = run(&inst, 15, S::H);

    assert_eq!(inst.set_state(saved), Status::Ok);
    assert_eq!(inst.time().to_bits(), time.to_bits());
    assert!(
        run(&inst, 15, S::H) == reference,
        "{}: after fmi3SetFMUState",
        S::LABEL
    );

    let fresh = Inst::<S>::new();
    let mut copy = null_mut();
    assert_eq!(fresh.deserialize(&bytes, &mut copy), Status::Ok);
    assert_eq!(fresh.set_state(copy), Status::Ok);
    assert_eq!(fresh.state(), State::StepMode);
    assert_eq!(fresh.serialize(copy), bytes, "serialize(deserialize(b)) != b");
    assert!(
        run(&fresh, 15, S::H) == reference,
        "{}: after fmi3DeserializeFMUState",
        S::LABEL
    );
    assert_eq!(fresh.free_state(&mut copy), Status::Ok);
    assert_eq!(inst.free_state(&mut saved), Status::Ok);
}

/// fmi3Reset after steps: the instance is as a fresh one, and runs as one.
fn reset_is_a_fresh_instance<S: Subject>() {
    let inst = running::<S>();
    run(&inst, 3, S::H);
    assert_eq!(inst.reset(), Status::Ok);
    assert_eq!(inst.state(), State::Instantiated);
    let fresh = Inst::<S>::new();
    assert_eq!(inst.snapshot(), fresh.snapshot());
    drive(&inst, Column::StepMode);
    drive(&fresh, Column::StepMode);
    assert!(run(&inst, 5, S::H) == run(&fresh, 5, S::H));
}

/// A step the plant cannot start (a torque whose first stage overflows): fmi3Discard, still in
/// Step Mode, the instance exactly as before the call (3.0.2, 2.2.3), and it steps on once the
/// torque is sane again.
#[test]
fn discard_keeps_step_mode_and_the_state() {
    let inst = running::<Plant>();
    let u = vr::<Plant>("u[1]");
    assert_eq!(inst.set_f64(&[u], &[1e300]), Status::Ok);
    let t = inst.time();
    let before = inst.fingerprint();
    let (s, out) = inst.do_step(t, Plant::H);
    assert_eq!(s, Status::Discard, "{:?}", inst.records());
    assert_eq!(out.last_successful_time.map(f64::to_bits), Some(t.to_bits()));
    assert_eq!(out.early_return, Some(false));
    assert_eq!(inst.state(), State::StepMode);
    assert!(
        inst.fingerprint() == before,
        "a discarded step changed the instance"
    );
    assert_eq!(inst.set_f64(&[u], &[2.0]), Status::Ok);
    assert_eq!(inst.step(t, Plant::H), Status::Ok, "{:?}", inst.records());
}

/// The toy's two ways a step fails: where it started (fmi3Discard, unchanged), and inside the
/// step, the model changed (fmi3Error, Terminated, lastSuccessfulTime where it stopped).
#[test]
fn a_step_that_stops_inside_is_an_error() {
    let inst = running::<Toy3>();
    let f = vr::<Toy3>("F[1]");
    let t = inst.time();
    assert_eq!(inst.set_f64(&[f], &[AT_START_FORCE]), Status::Ok);
    let before = inst.fingerprint();
    assert_eq!(inst.step(t, Toy3::H), Status::Discard);
    assert_eq!(inst.state(), State::StepMode);
    assert!(inst.fingerprint() == before);

    assert_eq!(inst.set_f64(&[f], &[MID_STEP_FORCE]), Status::Ok);
    inst.take();
    let (s, out) = inst.do_step(t, Toy3::H);
    assert_eq!(s, Status::Error);
    assert_eq!(
        out.last_successful_time.map(f64::to_bits),
        Some((t + Toy3::H / 2.0).to_bits())
    );
    assert_eq!(inst.state(), State::Terminated);
    let errors = inst.errors();
    assert!(
        errors.len() == 1 && errors[0].contains("Terminated"),
        "{errors:?}"
    );
    // Terminated after fmi3Error: values readable, fmi3Reset starts anew.
    assert_eq!(inst.get_f64(&[vr::<Toy3>("x")]).0, Status::Ok);
    assert_eq!(inst.reset(), Status::Ok);
    drive(&inst, Column::StepMode);
}
