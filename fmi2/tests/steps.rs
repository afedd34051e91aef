//! Variable communication steps: the FMU's time is exactly where the host says.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::*;
use fmi2::ffi::LAST_SUCCESSFUL_TIME;
use fmi2::Status;

fn time<M: Toy>(inst: &Inst<M>) -> f64 {
    let (s, t) = inst.real_status(LAST_SUCCESSFUL_TIME);
    assert_eq!(s, Status::Ok);
    t
}

#[test]
fn variable_steps_land_where_the_host_says() {
    let stop = 0.5;
    let inst = Inst::<PointMass>::new();
    inst.init(0.0, Some(stop));
    assert_eq!(inst.set_real(&[vr::F], &[1.0]), Status::Ok);
    let mut t = 0.0;
    for h in [0.1, 0.25] {
        assert_eq!(inst.step(t, h), Status::Ok);
        t += h;
        assert_eq!(time(&inst).to_bits(), t.to_bits(), "after h = {h}");
    }
    // The short last step that a master takes to reach the stop time.
    let h = stop - t;
    assert!(h < 0.25);
    assert_eq!(inst.step(t, h), Status::Ok, "{:?}", inst.records());
    t += h;
    assert_eq!(time(&inst).to_bits(), t.to_bits());
    assert!((t - stop).abs() <= f64::EPSILON);
    // Nothing goes beyond the stop time.
    assert_eq!(inst.step(t, 0.1), Status::Error);
}

#[test]
fn communication_points_may_differ_by_rounding_only() {
    let inst = Inst::<PointMass>::new();
    inst.init(0.0, None);
    assert_eq!(inst.step(0.0, 0.1), Status::Ok);
    assert_eq!(inst.step(0.1, 0.25), Status::Ok);
    let t: f64 = 0.1 + 0.25;
    assert_eq!(inst.time().to_bits(), t.to_bits());

    // One ulp above: accepted, and the FMU moves to the host's t + h.
    let up = t.next_up();
    assert_eq!(inst.step(up, 0.1), Status::Ok, "{:?}", inst.records());
    assert_eq!(time(&inst).to_bits(), (up + 0.1).to_bits());
    // One ulp below.
    let t = up + 0.1;
    let down = t.next_down();
    assert_eq!(inst.step(down, 0.1), Status::Ok, "{:?}", inst.records());
    let t = down + 0.1;
    assert_eq!(time(&inst).to_bits(), t.to_bits());
    // The sum of ten 0.1 steps is not 1.0 exactly; a master counting k * h is accepted too.
    let inst = Inst::<PointMass>::new();
    inst.init(0.0, None);
    for k in 0..10 {
        assert_eq!(inst.step(k as f64 * 0.1, 0.1), Status::Ok, "{k}");
    }

    // Off by 1e-6: a different communication point, refused.
    let inst = Inst::<PointMass>::new();
    inst.init(0.0, None);
    assert_eq!(inst.step(0.0, 0.1), Status::Ok);
    for bad in [0.1 + 1e-6, 0.1 - 1e-6] {
        inst.take();
        assert_eq!(inst.step(bad, 0.1), Status::Error);
        let e = inst.errors();
        assert!(e.len() == 1 && e[0].contains("does not match"), "{e:?}");
        assert_eq!(time(&inst), 0.1);
    }
}

/// Results do not depend on how the host splits the time when the model's own substeps are
/// the same: two steps of h / 2 with 2 substeps each equal one step of h with 4.
#[test]
fn results_follow_the_substeps() {
    let a = Inst::<PointMass>::new();
    let b = Inst::<PointMass>::new();
    for (inst, n) in [(&a, 4), (&b, 2)] {
        assert_eq!(inst.setup(0.0, None), Status::Ok);
        assert_eq!(inst.enter(), Status::Ok);
        assert_eq!(inst.set_integer(&[vr::SUBSTEPS], &[n]), Status::Ok);
        assert_eq!(inst.exit(), Status::Ok);
        assert_eq!(inst.set_real(&[vr::F], &[1.0]), Status::Ok);
    }
    assert_eq!(a.step(0.0, 0.5), Status::Ok);
    assert_eq!(b.step(0.0, 0.25), Status::Ok);
    assert_eq!(b.step(0.25, 0.25), Status::Ok);
    assert_eq!(outputs(&a), outputs(&b));
}

/// After fmi2DoStep(t, h) the outputs are the model's values at t + h (not one step behind),
/// computed from the start values of the table.
#[test]
fn outputs_after_a_step_are_those_at_t_plus_h() {
    // The toy integrated directly, with the start values of its table.
    let mut toy = ToyState {
        f: 2.0,
        m: 1.0,
        c: 0.5,
        gain: 1.0,
        substeps: 4,
        method: 2,
        x0: 0.1,
        ..ToyState::zero()
    };
    toy.initialize().unwrap();
    let log = fmu_core::Log::silent();

    let inst = Inst::<PointMass>::new();
    inst.init(0.0, None);
    let (s, at0) = inst.get_real(&vr::REAL_OUTPUTS);
    assert_eq!(s, Status::Ok);
    assert_eq!(at0, vec![0.1, 0.0, 0.0, 0.0], "initial outputs with F = 0");
    assert_eq!(inst.set_real(&[vr::F], &[2.0]), Status::Ok);
    for k in 0..5 {
        let t = k as f64 * 0.1;
        toy.do_step(t, 0.1, &log).unwrap();
        assert_eq!(inst.step(t, 0.1), Status::Ok);
        let (s, got) = inst.get_real(&vr::REAL_OUTPUTS);
        assert_eq!(s, Status::Ok);
        let want = [toy.x, toy.v, toy.a, toy.energy];
        assert_eq!(
            got.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            want.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            "after step {k}"
        );
        // fmi2True is 1.
        assert_eq!(inst.get_boolean(&[vr::MOVING]), (Status::Ok, vec![1]));
    }
}

/// In initialization mode the outputs (initial unknowns) follow the parameters and inputs set
/// there.
#[test]
fn initialization_mode_outputs_follow_what_was_set() {
    let inst = Inst::<PointMass>::new();
    assert_eq!(inst.setup(0.0, None), Status::Ok);
    assert_eq!(inst.enter(), Status::Ok);
    assert_eq!(inst.real(vr::X), 0.1);
    assert_eq!(
        inst.set_real(&[vr::X0, vr::F, vr::M], &[0.7, 3.0, 2.0]),
        Status::Ok
    );
    assert_eq!(inst.get_real(&[vr::X, vr::A]), (Status::Ok, vec![0.7, 1.5]));
    assert_eq!(inst.set_real(&[vr::GAIN], &[2.0]), Status::Ok);
    assert_eq!(inst.real(vr::A), 3.0);
    assert_eq!(inst.exit(), Status::Ok);
    assert_eq!(inst.get_real(&[vr::X, vr::A]), (Status::Ok, vec![0.7, 3.0]));
}
