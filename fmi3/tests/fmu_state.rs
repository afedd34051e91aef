//! FMU state, reset, communication steps and tunable parameters of the FMI 3.0 layer: a
//! restored state continues bit for bit, a state of the FMI 2.0 FMU is refused, reset is a
//! fresh instance, variable steps and a gain set in Step Mode give what the FMI 2.0 FMU gives,
//! and fmi3DoStep's Discard leaves the instance as it was.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::ptr::null_mut;

use common::*;
use fmi3::state::State;
use fmu_controller::Controller;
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

/// Every Real value of an FMI 2.0 instance, as bits.
fn values2<M: Model>(inst: &fmi2::testing::Inst<M>) -> Vec<u64> {
    let vrs: Vec<u32> = reals::<M>().into_iter().map(|i| i as u32).collect();
    let (s, v) = inst.get_real(&vrs);
    assert_eq!(s, Status::Ok);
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

for_each_subject!(
    restored_state_continues_bit_for_bit,
    reset_is_a_fresh_instance,
    state_of_the_fmi2_fmu_is_refused
);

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

/// A state of the FMI 2.0 FMU of the same model, serialized: its GUID is not this FMU's
/// instantiationToken, so fmi3DeserializeFMUState refuses it and changes nothing.
fn state_of_the_fmi2_fmu_is_refused<S: Subject>() {
    let fmi2 = fmi2::testing::Inst::<S>::new();
    let bytes2 = fmi2.snapshot();
    let inst = running::<S>();
    let before = inst.fingerprint();
    inst.take();
    let mut s = null_mut();
    assert_eq!(inst.deserialize(&bytes2, &mut s), Status::Error);
    assert!(s.is_null());
    let errors = inst.errors();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].starts_with("fmi3DeserializeFMUState: "), "{errors:?}");
    assert!(inst.fingerprint() == before);
    // And the other way round.
    let bytes3 = inst.snapshot();
    let mut s2 = null_mut();
    assert_eq!(fmi2.deserialize(&bytes3, &mut s2), Status::Error);
    assert!(s2.is_null());
    // A live state handle of the FMI 2.0 FMU (both libraries loaded in one process) is refused
    // as well, by fmi3SetFMUState and fmi3FreeFMUState, and stays the FMI 2.0 FMU's.
    let mut live2 = null_mut();
    assert_eq!(fmi2.get_state(&mut live2), Status::Ok);
    inst.take();
    assert_eq!(inst.set_state(live2), Status::Error);
    assert_eq!(inst.free_state(&mut live2), Status::Error);
    let errors = inst.errors();
    assert_eq!(errors.len(), 2, "{errors:?}");
    assert!(errors[0].contains("another FMU of this model"), "{errors:?}");
    assert!(inst.fingerprint() == before);
    assert_eq!(fmi2.set_state(live2), Status::Ok);
    assert_eq!(fmi2.free_state(&mut live2), Status::Ok);
}

/// Steps of varying size (canHandleVariableCommunicationStepSize) and a tunable gain (SMC's
/// Gamma[1], SMC being the default law) set in Step Mode: the FMI 3.0 controller and plant give
/// the FMI 2.0 ones' values bit for bit, and the gain changes the controller's output from the
/// step after it was set.
#[test]
fn variable_steps_and_a_tunable_gain_as_in_fmi2() {
    let steps = [1e-3, 5e-4, 2.5e-3, 1e-4, 1e-3, 3e-3];
    let gamma = fmu_core::testing::vr::<Controller>("Gamma[1]");
    let theta = fmu_core::testing::vr::<Controller>("theta[1]");
    let u = fmu_core::testing::vr::<Controller>("u[1]");
    let go = |gain: Option<f64>| {
        let c3 = Inst::<Controller>::new();
        let c2 = fmi2::testing::Inst::<Controller>::new();
        c3.init(0.0, None);
        c2.init(0.0, None);
        let mut t = 0.0;
        let mut outputs = Vec::new();
        for (k, &h) in steps.iter().enumerate() {
            // A tracking error, so that the gain matters.
            assert_eq!(
                c3.set_f64(&[fmi3::dialect::of_index(theta as usize)], &[0.01]),
                Status::Ok
            );
            assert_eq!(c2.set_real(&[theta], &[0.01]), Status::Ok);
            if let (Some(g), 3) = (gain, k) {
                assert_eq!(
                    c3.set_f64(&[fmi3::dialect::of_index(gamma as usize)], &[g]),
                    Status::Ok
                );
                assert_eq!(c2.set_real(&[gamma], &[g]), Status::Ok);
            }
            assert_eq!(c3.step(t, h), Status::Ok, "{:?}", c3.records());
            assert_eq!(c2.step(t, h), Status::Ok);
            t += h;
            assert_eq!(c3.time().to_bits(), t.to_bits());
            assert!(
                values3(&c3) == values2(&c2),
                "FMI 3.0 and 2.0 differ after step {k}"
            );
            outputs.push(c3.get_f64(&[fmi3::dialect::of_index(u as usize)]).1[0].to_bits());
        }
        outputs
    };
    let plain = go(None);
    let tuned = go(Some(1500.0));
    assert_eq!(plain[..3], tuned[..3], "the gain acted before it was set");
    assert!(
        plain[3..].iter().zip(&tuned[3..]).all(|(a, b)| a != b),
        "the gain had no effect"
    );

    let p3 = Inst::<Plant>::new();
    let p2 = fmi2::testing::Inst::<Plant>::new();
    p3.init(0.0, None);
    p2.init(0.0, None);
    let mut t = 0.0;
    for h in steps {
        assert_eq!((p3.step(t, h), p2.step(t, h)), (Status::Ok, Status::Ok));
        t += h;
        assert!(values3(&p3) == values2(&p2));
    }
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
