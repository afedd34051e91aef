//! The plant and the controller as FMI 3.0 Model Exchange through the layer's functions: the
//! event loop of a master (an explicit Euler of its own over fmi3GetContinuousStateDerivatives),
//! the numbers of states and event indicators, every bad argument refused with its reason logged
//! and the instance unchanged (those FMI 2.0 refuses alike from the cases of
//! `fmu_core::testing::me_refusals`), the directional derivatives against central differences of the
//! derivatives, the adjoint against the transpose product, and the two interfaces refusing each
//! other's calls and FMU states.

// Test code: a failed unwrap or expect is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::ffi::c_void;
use std::ptr::null_mut;

use common::*;
use fmi3::api;
use fmi3::dialect::of_index;
use fmi3::ffi::{Boolean, TRUE};
use fmi3::state::State;
use fmu_controller::Controller;
use fmu_core::testing::me_refusals::{self, MeFunctions};
use fmu_core::{Model, Status};
use fmu_plant::Plant;

const NX: usize = 10;

/// An instance of `M` made for Model Exchange and initialized at t = 0, in Event Mode.
fn model_exchange<M: Model>() -> Inst<M> {
    let inst = Inst::<M>::model_exchange();
    assert_eq!(inst.state(), State::Instantiated);
    inst.init(0.0, None);
    assert_eq!(inst.state(), State::EventMode);
    inst
}

fn ok(s: Status, inst: &Inst<impl Model>) {
    assert_eq!(s, Status::Ok, "{:?}", inst.records());
}

fn enter_continuous_time_mode<M: Model>(inst: &Inst<M>) {
    // SAFETY: a live instance.
    ok(unsafe { api::enter_continuous_time_mode::<M>(inst.c()) }, inst);
}

fn states(inst: &Inst<Plant>) -> [f64; NX] {
    let mut x = [f64::NAN; NX];
    // SAFETY: an array of NX.
    ok(
        unsafe { api::get_continuous_states::<Plant>(inst.c(), x.as_mut_ptr(), NX) },
        inst,
    );
    x
}

fn set_states(inst: &Inst<Plant>, x: &[f64; NX]) {
    // SAFETY: an array of NX.
    ok(
        unsafe { api::set_continuous_states::<Plant>(inst.c(), x.as_ptr(), NX) },
        inst,
    );
}

fn derivatives(inst: &Inst<Plant>) -> [f64; NX] {
    let mut dx = [f64::NAN; NX];
    // SAFETY: an array of NX.
    ok(
        unsafe { api::get_continuous_state_derivatives::<Plant>(inst.c(), dx.as_mut_ptr(), NX) },
        inst,
    );
    dx
}

#[test]
fn an_event_loop_integrates_the_plant_between_its_time_events() {
    let inst = model_exchange::<Plant>();
    let (s, (need, terminate, _, _, next)) = update_discrete_states(&inst);
    ok(s, &inst);
    assert!(!need && !terminate);
    // The first disturbance boundary (noise.period = 1 ms) is the next time event.
    assert_eq!(next, Some(1e-3));
    enter_continuous_time_mode(&inst);
    assert_eq!(inst.state(), State::ContinuousTimeMode);
    let h = 1e-5;
    let mut t = 0.0;
    let mut x = states(&inst);
    for _ in 0..50 {
        let dx = derivatives(&inst);
        // der(theta) is omega: the derivative function is that of the state it reads.
        assert_eq!(&dx[..4], &x[4..8]);
        x = std::array::from_fn(|i| x[i] + h * dx[i]);
        t += h;
        // SAFETY (here and below): a live instance, valid out-pointers.
        ok(unsafe { api::set_time::<Plant>(inst.c(), t) }, &inst);
        set_states(&inst, &x);
        let (mut enter, mut terminate) = (7, 7);
        let s =
            unsafe { api::completed_integrator_step::<Plant>(inst.c(), TRUE, &mut enter, &mut terminate) };
        assert_eq!((s, enter, terminate), (Status::Ok, 0, 0));
    }
    assert_eq!(states(&inst), x);
    assert_eq!(inst.time(), t);
    // The outputs follow the states set.
    let (s, theta1) = inst.get_f64(&[vr::<Plant>("theta[1]")]);
    assert_eq!((s, theta1[0]), (Status::Ok, x[0]));
    ok(unsafe { api::enter_event_mode::<Plant>(inst.c()) }, &inst);
    assert_eq!(inst.state(), State::EventMode);
    ok(update_discrete_states(&inst).0, &inst);
    ok(inst.terminate(), &inst);
    assert_eq!(inst.state(), State::Terminated);
    // Terminated: the states and derivatives can still be read (3.0.2, 2.3.9).
    assert_eq!(states(&inst), x);
}

/// The grasp applied in Event Mode resets the filtered load acceleration (the model notes), and
/// the update says the continuous states changed.
#[test]
fn a_grasp_in_event_mode_changes_the_continuous_states() {
    let inst = model_exchange::<Plant>();
    ok(update_discrete_states(&inst).0, &inst);
    ok(inst.set_bool(&[vr::<Plant>("grasp")], &[true]), &inst);
    let (s, (_, _, _, values_changed, _)) = update_discrete_states(&inst);
    ok(s, &inst);
    assert!(values_changed);
    let mut z = [f64::NAN];
    // SAFETY: an array of 1.
    ok(
        unsafe { api::get_event_indicators::<Plant>(inst.c(), z.as_mut_ptr(), 1) },
        &inst,
    );
    // Grasped, the indicator is load.ax, which the grasp set to 0.
    assert_eq!(z[0], states(&inst)[8]);
    // The variable its <EventIndicator> references reads the same.
    assert_eq!(indicator_variable(&inst), z[0]);
}

/// The local variable the description's `<EventIndicator>` references.
fn indicator_variable(inst: &Inst<Plant>) -> f64 {
    let (s, z) = inst.get_f64(&[vr::<Plant>("contact.indicator")]);
    ok(s, inst);
    z[0]
}

/// Free, the indicator is the constant 1 (no branch to switch), whatever the filtered
/// acceleration; grasped it follows load.ax between events.
#[test]
fn the_event_indicator_is_1_while_free_and_load_ax_while_grasped() {
    for grasped in [false, true] {
        let inst = model_exchange::<Plant>();
        ok(inst.set_bool(&[vr::<Plant>("grasp")], &[grasped]), &inst);
        ok(update_discrete_states(&inst).0, &inst);
        enter_continuous_time_mode(&inst);
        let mut x = states(&inst);
        x[8] = -0.25;
        set_states(&inst, &x);
        let mut z = [f64::NAN];
        // SAFETY: an array of 1.
        ok(
            unsafe { api::get_event_indicators::<Plant>(inst.c(), z.as_mut_ptr(), 1) },
            &inst,
        );
        assert_eq!(z[0], if grasped { -0.25 } else { 1.0 });
        assert_eq!(indicator_variable(&inst), z[0]);
    }
}

/// The number of states and event indicators in Instantiated and Event Mode (3.0.2, 2.3.2 and
/// 2.3.5): the plant's ten states and one indicator, the controller's none.
#[test]
fn the_numbers_of_states_and_event_indicators() {
    fn numbers<M: Model>(inst: &Inst<M>) -> (usize, usize) {
        let (mut nx, mut nz) = (usize::MAX, usize::MAX);
        // SAFETY: a live instance, valid out-pointers.
        ok(
            unsafe { api::get_number_of_continuous_states::<M>(inst.c(), &mut nx) },
            inst,
        );
        ok(
            unsafe { api::get_number_of_event_indicators::<M>(inst.c(), &mut nz) },
            inst,
        );
        (nx, nz)
    }
    let plant = Inst::<Plant>::model_exchange();
    assert_eq!(numbers(&plant), (NX, 1));
    plant.init(0.0, None);
    assert_eq!(numbers(&plant), (NX, 1));
    let controller = Inst::<Controller>::model_exchange();
    assert_eq!(numbers(&controller), (0, 0));
    controller.init(0.0, None);
    assert_eq!(numbers(&controller), (0, 0));
    // The controller's first sample is a time event at its sample period.
    let (s, (_, _, _, _, next)) = update_discrete_states(&controller);
    ok(s, &controller);
    assert_eq!(next, Some(1e-4));
}

/// `call` is refused with a logged message containing every word of `words`, and the instance
/// is what it was.
fn refused<M: Model>(inst: &Inst<M>, call: impl FnOnce() -> Status, words: &[&str]) {
    let before = inst.fingerprint();
    inst.take();
    assert_eq!(call(), Status::Error);
    assert!(
        inst.fingerprint() == before,
        "a refused call changed the instance"
    );
    let messages = inst.take();
    assert!(
        messages
            .iter()
            .any(|r| r.status == Status::Error && words.iter().all(|w| r.message.contains(w))),
        "expected {words:?} in {messages:?}"
    );
}

/// The FMI 3.0 functions under the table of bad arguments both versions refuse alike.
const FUNCTIONS: MeFunctions = MeFunctions {
    set_continuous_states: api::set_continuous_states::<Plant>,
    get_continuous_states: api::get_continuous_states::<Plant>,
    get_derivatives: api::get_continuous_state_derivatives::<Plant>,
    get_event_indicators: api::get_event_indicators::<Plant>,
    get_nominals_of_continuous_states: api::get_nominals_of_continuous_states::<Plant>,
    set_time: api::set_time::<Plant>,
    directional_derivative: directional_at,
};

/// fmi3GetDirectionalDerivative of one unknown with respect to one known, by table positions,
/// seed 1.
unsafe fn directional_at(c: *mut c_void, unknown: usize, known: usize) -> Status {
    let (u, k, seed, mut out) = ([of_index(unknown)], [of_index(known)], [1.0], [0.0]);
    let j = api::Jacobian {
        unknowns: (u.as_ptr(), 1),
        knowns: (k.as_ptr(), 1),
        seed: (seed.as_ptr(), 1),
        sensitivity: (out.as_mut_ptr(), 1),
    };
    // SAFETY: the caller's instance; arrays of 1.
    unsafe { api::get_directional_derivative::<Plant>(c, j) }
}

#[test]
fn bad_states_and_counts_are_refused_and_change_nothing() {
    let inst = model_exchange::<Plant>();
    let c = inst.c();
    // SAFETY (all calls): a live instance; arrays at least as long as the counts given.
    let mut flags: [Boolean; 5] = [0; 5];
    let [need, terminate, nominals, values, defined] = &mut flags;
    let without_next = api::DiscreteStatesOut {
        need_update: need,
        terminate,
        nominals_changed: nominals,
        values_changed: values,
        next_defined: defined,
        next_time: null_mut(),
    };
    refused(
        &inst,
        || unsafe { api::update_discrete_states::<Plant>(c, without_next) },
        &["nextEventTime", "NULL"],
    );
    refused(
        &inst,
        || unsafe { api::get_number_of_continuous_states::<Plant>(c, null_mut()) },
        &["nContinuousStates", "NULL"],
    );
    // FMI 3.0 sets the time in Continuous-Time Mode only (FMI 2.0 also in Event Mode).
    refused(
        &inst,
        || unsafe { api::set_time::<Plant>(c, 0.5) },
        &["illegal call sequence", "Event Mode"],
    );
    ok(update_discrete_states(&inst).0, &inst);
    enter_continuous_time_mode(&inst);
    // The counts are answered in Continuous-Time Mode too (fmi3/src/state.rs: COUNTS).
    let mut m = usize::MAX;
    // SAFETY: a live instance, a valid out-pointer.
    ok(
        unsafe { api::get_number_of_event_indicators::<Plant>(c, &mut m) },
        &inst,
    );
    assert_eq!(m, 1);
    // fmi3SetContinuousStates names its array `continuousStates`.
    for case in me_refusals::cases::<Plant>("continuousStates") {
        let words: Vec<&str> = case.words.iter().map(String::as_str).collect();
        // SAFETY: a live instance of the plant, the plant's functions.
        refused(
            &inst,
            || unsafe { case.bad.call::<Plant>(&FUNCTIONS, inst.c()) },
            &words,
        );
    }
    let mut out = [0.0; 2];
    let (mut enter, mut terminate) = (0, 0);
    refused(
        &inst,
        || unsafe { api::completed_integrator_step::<Plant>(c, TRUE, null_mut(), &mut terminate) },
        &["enterEventMode", "NULL"],
    );
    let _ = &mut enter;
    // Discrete inputs change in Event Mode only.
    refused(
        &inst,
        || inst.set_bool(&[vr::<Plant>("grasp")], &[true]),
        &["grasp", "Event Mode"],
    );
    // Co-Simulation's step in Model Exchange.
    refused(
        &inst,
        || inst.do_step(0.0, 1e-3).0,
        &["fmi3DoStep", "illegal call sequence"],
    );
    let (u, seed) = ([vr::<Plant>("der(omega[1])")], [1.0]);
    // nSeed is one per known, nSensitivity one per unknown.
    let k = [vr::<Plant>("theta[1]")];
    refused(
        &inst,
        || jacobian_call(&inst, Side::Directional, &u, &k, &[1.0, 2.0], &mut out[..1]),
        &["seed", "2", "1"],
    );
    refused(
        &inst,
        || jacobian_call(&inst, Side::Adjoint, &u, &k, &seed, &mut out[..2]),
        &["sensitivity", "2", "1"],
    );
    refused(
        &inst,
        || jacobian_call(&inst, Side::Adjoint, &u, &k, &[f64::NAN], &mut out[..1]),
        &["seed", "NaN"],
    );
}

#[derive(Clone, Copy)]
enum Side {
    Directional,
    Adjoint,
}

/// fmi3GetDirectionalDerivative or fmi3GetAdjointDerivative with the arrays' own sizes.
fn jacobian_call<M: Model>(
    inst: &Inst<M>,
    side: Side,
    u: &[u32],
    k: &[u32],
    seed: &[f64],
    out: &mut [f64],
) -> Status {
    let j = api::Jacobian {
        unknowns: (u.as_ptr(), u.len()),
        knowns: (k.as_ptr(), k.len()),
        seed: (seed.as_ptr(), seed.len()),
        sensitivity: (out.as_mut_ptr(), out.len()),
    };
    // SAFETY: arrays of the lengths passed.
    unsafe {
        match side {
            Side::Directional => api::get_directional_derivative::<M>(inst.c(), j),
            Side::Adjoint => api::get_adjoint_derivative::<M>(inst.c(), j),
        }
    }
}

/// `J seed` (directional: a seed per known) or `J' seed` (adjoint: a seed per unknown).
fn product(inst: &Inst<Plant>, side: Side, u: &[u32], k: &[u32], seed: &[f64]) -> Vec<f64> {
    let n = match side {
        Side::Directional => u.len(),
        Side::Adjoint => k.len(),
    };
    let mut out = vec![f64::NAN; n];
    let s = jacobian_call(inst, side, u, k, seed, &mut out);
    assert_eq!(s, Status::Ok, "{:?}", inst.take());
    out
}

fn names(patterns: &[&str]) -> Vec<u32> {
    patterns
        .iter()
        .flat_map(|n| (1..=4).map(move |j| vr::<Plant>(&n.replace('#', &j.to_string()))))
        .chain(
            patterns
                .iter()
                .any(|n| n.starts_with("der("))
                .then(|| ["der(load.ax)", "der(load.ay)"].map(vr::<Plant>))
                .into_iter()
                .flatten(),
        )
        .collect()
}

/// The state derivatives with respect to the ten states and the four torques, at a state away
/// from rest (every coupling term at work), free and grasped.
fn at_a_state_away_from_rest(grasped: bool) -> (Inst<Plant>, Vec<u32>, Vec<u32>, [f64; NX]) {
    let inst = model_exchange::<Plant>();
    ok(inst.set_bool(&[vr::<Plant>("grasp")], &[grasped]), &inst);
    ok(update_discrete_states(&inst).0, &inst);
    enter_continuous_time_mode(&inst);
    let x: [f64; NX] = std::array::from_fn(|i| states(&inst)[i] + 0.1 * (i as f64 + 1.0).sin());
    set_states(&inst, &x);
    let ders = names(&["der(theta[#])", "der(omega[#])"]);
    let mut knowns: Vec<u32> = names(&["theta[#]", "omega[#]"]);
    knowns.extend(["load.ax", "load.ay"].map(vr::<Plant>));
    knowns.extend(names(&["u[#]"]));
    (inst, ders, knowns, x)
}

#[test]
fn directional_derivatives_equal_central_differences_of_the_derivatives() {
    for grasped in [false, true] {
        let (inst, ders, knowns, x) = at_a_state_away_from_rest(grasped);
        let h = 1e-6;
        for (col, &k) in knowns.iter().enumerate() {
            let exact = product(&inst, Side::Directional, &ders, &[k], &[1.0]);
            let shifted = |d: f64| {
                if col < NX {
                    let mut xs = x;
                    xs[col] += d;
                    set_states(&inst, &xs);
                } else {
                    ok(inst.set_f64(&[k], &[d]), &inst);
                }
                let dx = derivatives(&inst);
                set_states(&inst, &x);
                ok(inst.set_f64(&names(&["u[#]"]), &[0.0; 4]), &inst);
                dx
            };
            let (up, down) = (shifted(h), shifted(-h));
            for (row, e) in exact.iter().enumerate() {
                let fd = (up[row] - down[row]) / (2.0 * h);
                assert!(
                    (e - fd).abs() <= 1e-5 * (1.0 + fd.abs()),
                    "grasped {grasped}: d der[{row}] / d known[{col}]: directional {e}, central difference {fd}"
                );
            }
        }
    }
}

/// The adjoint is the transpose product of the directional derivatives' Jacobian:
/// `w' (J v) = (J' w)' v` for seeds `v` (per known) and `w` (per unknown), and `J' w` equals the
/// full Jacobian, column by column from fmi3GetDirectionalDerivative, transposed times `w`.
#[test]
fn the_adjoint_is_the_transpose_product() {
    for grasped in [false, true] {
        let (inst, ders, knowns, _) = at_a_state_away_from_rest(grasped);
        let v: Vec<f64> = (0..knowns.len()).map(|i| (i as f64 * 0.7 + 0.3).cos()).collect();
        let w: Vec<f64> = (0..ders.len()).map(|i| (i as f64 * 1.3 + 0.1).sin()).collect();
        let jv = product(&inst, Side::Directional, &ders, &knowns, &v);
        let jtw = product(&inst, Side::Adjoint, &ders, &knowns, &w);
        let left: f64 = w.iter().zip(&jv).map(|(a, b)| a * b).sum();
        let right: f64 = jtw.iter().zip(&v).map(|(a, b)| a * b).sum();
        assert!(
            (left - right).abs() <= 1e-12 * (1.0 + left.abs()),
            "grasped {grasped}: w'(Jv) = {left}, (J'w)'v = {right}"
        );
        let columns: Vec<Vec<f64>> = knowns
            .iter()
            .map(|&k| product(&inst, Side::Directional, &ders, &[k], &[1.0]))
            .collect();
        for (j, column) in columns.iter().enumerate() {
            let expected: f64 = column.iter().zip(&w).map(|(a, b)| a * b).sum();
            assert!(
                (jtw[j] - expected).abs() <= 1e-12 * (1.0 + expected.abs()),
                "grasped {grasped}: (J'w)[{j}] = {}, full Jacobian gives {expected}",
                jtw[j]
            );
        }
    }
}

/// Both Jacobian functions work in Co-Simulation too (3.0.2, 4.2.1), on the outputs; the
/// controller, which provides no derivatives, refuses them with the reason.
#[test]
fn partial_derivatives_in_co_simulation_and_their_refusal() {
    let cs = Inst::<Plant>::new();
    cs.init(0.0, None);
    let (u, k) = ([vr::<Plant>("theta[1]")], [vr::<Plant>("theta[1]")]);
    assert_eq!(product(&cs, Side::Directional, &u, &k, &[2.0]), vec![2.0]);
    assert_eq!(product(&cs, Side::Adjoint, &u, &k, &[3.0]), vec![3.0]);
    let controller = Inst::<Controller>::new();
    controller.init(0.0, None);
    let (u, k) = ([vr::<Controller>("u[1]")], [vr::<Controller>("theta[1]")]);
    let mut out = [0.0];
    for side in [Side::Directional, Side::Adjoint] {
        refused(
            &controller,
            || jacobian_call(&controller, side, &u, &k, &[1.0], &mut out),
            &["provides no directional derivatives"],
        );
    }
}

#[test]
fn each_interface_refuses_the_other_ones_calls_and_states() {
    let cs = Inst::<Plant>::new();
    let mut n = 0usize;
    // SAFETY (all calls): live instances; arrays of NX.
    refused(
        &cs,
        || unsafe { api::get_number_of_continuous_states::<Plant>(cs.c(), &mut n) },
        &["Co-Simulation", "not for Model Exchange"],
    );
    cs.init(0.0, None);
    let me = model_exchange::<Plant>();
    let mut x = [0.0; NX];
    refused(
        &cs,
        || unsafe { api::get_continuous_states::<Plant>(cs.c(), x.as_mut_ptr(), NX) },
        &["illegal call sequence", "Step Mode"],
    );
    refused(
        &cs,
        || unsafe { api::enter_event_mode::<Plant>(cs.c()) },
        &["hasEventMode = false"],
    );
    // A Model Exchange state does not restore into a Co-Simulation instance, nor back.
    let mut s = null_mut();
    assert_eq!(me.get_state(&mut s), Status::Ok);
    refused(&cs, || cs.set_state(s), &["Model Exchange", "Co-Simulation"]);
    let bytes = me.serialize(s);
    let mut t = null_mut();
    refused(
        &cs,
        || cs.deserialize(&bytes, &mut t),
        &["Model Exchange", "Co-Simulation"],
    );
    assert!(t.is_null());
    assert_eq!(me.free_state(&mut s), Status::Ok);
    assert_eq!(cs.get_state(&mut s), Status::Ok);
    refused(&me, || me.set_state(s), &["Co-Simulation", "Model Exchange"]);
    let bytes = cs.serialize(s);
    refused(
        &me,
        || me.deserialize(&bytes, &mut t),
        &["Co-Simulation", "Model Exchange"],
    );
    assert!(t.is_null());
    assert_eq!(cs.free_state(&mut s), Status::Ok);
}
