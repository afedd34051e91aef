//! The plant as FMI 2.0 Model Exchange through the layer's functions: the event loop of a
//! master (an explicit Euler of its own over fmi2GetDerivatives, checked against the plant's
//! derivative function), and every bad argument refused with its reason logged and the
//! instance unchanged: NaN states, wrong counts, NULL arrays (the cases of
//! `fmu_core::testing::me_refusals`, which FMI 3.0's test runs too), Model Exchange calls on a
//! Co-Simulation instance and the other way round, FMU states across the two interfaces.

// Test code: a failed unwrap or expect is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::ffi::CString;
use std::ptr::{null, null_mut};

use common::*;
use fmi2::api;
use fmi2::ffi::{Component, EventInfo, MODEL_EXCHANGE, TRUE};
use fmi2::state::State;
use fmi2::testing::vr;
use fmi2::Status;
use fmu_core::testing::me_refusals::{self, MeFunctions};
use fmu_core::testing::white_box::encoded;
use fmu_plant::Plant;

const NX: usize = 10;

/// A plant instantiated for Model Exchange and initialized at t = 0, in Event Mode.
fn model_exchange() -> Inst<Plant> {
    let inst = instantiated();
    inst.init(0.0, None);
    assert_eq!(inst.state(), State::EventMode);
    inst
}

/// A plant instantiated for Model Exchange, not yet initialized.
fn instantiated() -> Inst<Plant> {
    let host = HostLog::new();
    let cb = host.callbacks();
    let name = CString::new(INSTANCE_NAME).unwrap();
    let g = guid::<Plant>();
    // SAFETY: valid strings; the host log outlives the instance.
    let c = unsafe { instantiate_raw::<Plant>(name.as_ptr(), MODEL_EXCHANGE, g.as_ptr(), null(), &cb, true) };
    assert!(!c.is_null(), "{:?}", host.records());
    // SAFETY: instantiated with callbacks into `host`, owned by nothing else.
    unsafe { Inst::adopt(c, host) }
}

fn new_discrete_states(inst: &Inst<Plant>) -> (Status, EventInfo) {
    let mut info = EventInfo::default();
    // SAFETY: a live instance and a valid out-pointer.
    (
        unsafe { api::new_discrete_states::<Plant>(inst.c(), &mut info) },
        info,
    )
}

fn states(inst: &Inst<Plant>) -> [f64; NX] {
    let mut x = [f64::NAN; NX];
    // SAFETY: an array of NX.
    assert_eq!(
        unsafe { api::get_continuous_states::<Plant>(inst.c(), x.as_mut_ptr(), NX) },
        Status::Ok
    );
    x
}

fn derivatives(inst: &Inst<Plant>) -> [f64; NX] {
    let mut dx = [f64::NAN; NX];
    // SAFETY: an array of NX.
    assert_eq!(
        unsafe { api::get_derivatives::<Plant>(inst.c(), dx.as_mut_ptr(), NX) },
        Status::Ok
    );
    dx
}

fn nominals(inst: &Inst<Plant>) -> [f64; NX] {
    let mut n = [f64::NAN; NX];
    // SAFETY: an array of NX.
    assert_eq!(
        unsafe { api::get_nominals_of_continuous_states::<Plant>(inst.c(), n.as_mut_ptr(), NX) },
        Status::Ok
    );
    n
}

/// fmi2GetDerivatives and fmi2GetNominalsOfContinuousStates in Initialization Mode (FMI 2.0.4
/// 3.2.3): the derivatives at the start values and inputs set there, the very values read
/// right after in Event Mode and in Continuous-Time Mode at the same state.
#[test]
fn derivatives_read_in_initialization_mode_are_those_after_it() {
    let inst = instantiated();
    assert_eq!(inst.setup(0.0, None), Status::Ok);
    assert_eq!(inst.enter(), Status::Ok);
    // A start away from rest and torques on every joint, so that every term is at work.
    let omega0: Vec<u32> = (1..=4).map(|j| vr::<Plant>(&format!("omega0[{j}]"))).collect();
    let u: Vec<u32> = (1..=4).map(|j| vr::<Plant>(&format!("u[{j}]"))).collect();
    let (w0, u0) = ([0.3, -0.2, 0.1, 0.4], [1.5, -0.5, 0.25, 2.0]);
    assert_eq!(inst.set_real(&omega0, &w0), Status::Ok, "{:?}", inst.take());
    let initial = derivatives(&inst);
    // der(theta) = omega: the start values set are the state the derivatives are taken at.
    assert_eq!(&initial[..4], &w0);
    assert_eq!(&states(&inst)[4..8], &w0);
    // An input set in Initialization Mode moves the accelerations read there.
    assert_eq!(inst.set_real(&u, &u0), Status::Ok, "{:?}", inst.take());
    let initial = derivatives(&inst);
    assert!(initial.iter().all(|v| v.is_finite()), "{initial:?}");
    let nominal = nominals(&inst);
    let x = states(&inst);
    assert_eq!(inst.exit(), Status::Ok, "{:?}", inst.take());
    assert_eq!(inst.state(), State::EventMode);
    assert_eq!(states(&inst), x);
    assert_eq!(derivatives(&inst), initial, "Event Mode");
    assert_eq!(nominals(&inst), nominal);
    // SAFETY: a live instance in Event Mode.
    assert_eq!(
        unsafe { api::enter_continuous_time_mode::<Plant>(inst.c()) },
        Status::Ok
    );
    assert_eq!(derivatives(&inst), initial, "Continuous-Time Mode");
    let (s, back) = inst.get_real(&u);
    assert_eq!((s, back), (Status::Ok, u0.to_vec()));
}

/// In Initialization Mode with an invalid parameter the derivatives are refused with the
/// parameter named, and the instance is unchanged.
#[test]
fn derivatives_in_initialization_mode_refuse_invalid_parameters() {
    let inst = instantiated();
    assert_eq!(inst.setup(0.0, None), Status::Ok);
    assert_eq!(inst.enter(), Status::Ok);
    assert_eq!(inst.set_real(&[vr::<Plant>("load.T_f")], &[-1.0]), Status::Ok);
    let mut dx = [0.0; NX];
    // SAFETY: an array of NX.
    refused(
        &inst,
        || unsafe { api::get_derivatives::<Plant>(inst.c(), dx.as_mut_ptr(), NX) },
        &["fmi2GetDerivatives", "load.T_f"],
    );
}

#[test]
fn an_event_loop_integrates_the_plant_between_its_time_events() {
    let inst = model_exchange();
    let (s, info) = new_discrete_states(&inst);
    assert_eq!(s, Status::Ok);
    // The first disturbance boundary (noise.period = 1 ms) is the next time event.
    assert_eq!(info.next_event_time_defined, TRUE);
    assert_eq!(info.next_event_time, 1e-3);
    // SAFETY (here and below): a live instance, arrays of the sizes given.
    assert_eq!(
        unsafe { api::enter_continuous_time_mode::<Plant>(inst.c()) },
        Status::Ok
    );
    let h = 1e-5;
    let mut t = 0.0;
    let mut x = states(&inst);
    for _ in 0..50 {
        let dx = derivatives(&inst);
        // der(theta) is omega: the derivative function is that of the state it reads.
        assert_eq!(&dx[..4], &x[4..8]);
        x = std::array::from_fn(|i| x[i] + h * dx[i]);
        t += h;
        assert_eq!(unsafe { api::set_time::<Plant>(inst.c(), t) }, Status::Ok);
        assert_eq!(
            unsafe { api::set_continuous_states::<Plant>(inst.c(), x.as_ptr(), NX) },
            Status::Ok
        );
        let (mut enter, mut terminate) = (7, 7);
        let s =
            unsafe { api::completed_integrator_step::<Plant>(inst.c(), TRUE, &mut enter, &mut terminate) };
        assert_eq!((s, enter, terminate), (Status::Ok, 0, 0));
    }
    assert_eq!(states(&inst), x);
    // The outputs follow the states set.
    let (s, theta1) = inst.get_real(&[vr::<Plant>("theta[1]")]);
    assert_eq!((s, theta1[0]), (Status::Ok, x[0]));
    assert_eq!(unsafe { api::enter_event_mode::<Plant>(inst.c()) }, Status::Ok);
    assert_eq!(new_discrete_states(&inst).0, Status::Ok);
}

/// `call` is refused with a logged message containing every word of `words`, and the
/// instance's core is what it was.
fn refused(inst: &Inst<Plant>, call: impl FnOnce() -> Status, words: &[&str]) {
    // SAFETY: a live instance, no call running.
    let before = unsafe { encoded::<Plant>(inst.c()) };
    inst.take();
    assert_eq!(call(), Status::Error);
    let after = unsafe { encoded::<Plant>(inst.c()) };
    assert!(before == after, "a refused call changed the instance");
    let messages = inst.take();
    assert!(
        messages
            .iter()
            .any(|r| words.iter().all(|w| r.message.contains(w))),
        "expected {words:?} in {messages:?}"
    );
}

/// The FMI 2.0 functions under the table of bad arguments both versions refuse alike.
const FUNCTIONS: MeFunctions = MeFunctions {
    set_continuous_states: api::set_continuous_states::<Plant>,
    get_continuous_states: api::get_continuous_states::<Plant>,
    get_derivatives: api::get_derivatives::<Plant>,
    get_event_indicators: api::get_event_indicators::<Plant>,
    get_nominals_of_continuous_states: api::get_nominals_of_continuous_states::<Plant>,
    set_time: api::set_time::<Plant>,
    directional_derivative: directional_at,
};

/// fmi2GetDirectionalDerivative of one unknown with respect to one known, by table positions
/// (FMI 2.0's value references), seed 1.
unsafe fn directional_at(c: Component, unknown: usize, known: usize) -> Status {
    let (u, k, seed, mut out) = ([unknown as u32], [known as u32], [1.0], [0.0]);
    // SAFETY: the caller's instance; arrays of 1.
    unsafe {
        api::get_directional_derivative::<Plant>(
            c,
            u.as_ptr(),
            1,
            k.as_ptr(),
            1,
            seed.as_ptr(),
            out.as_mut_ptr(),
        )
    }
}

#[test]
fn bad_states_and_counts_are_refused_and_change_nothing() {
    let inst = model_exchange();
    assert_eq!(new_discrete_states(&inst).0, Status::Ok);
    // SAFETY: a live instance in Event Mode.
    unsafe { api::enter_continuous_time_mode::<Plant>(inst.c()) };
    // fmi2SetContinuousStates names its array `x`.
    for case in me_refusals::cases::<Plant>("x") {
        let words: Vec<&str> = case.words.iter().map(String::as_str).collect();
        // SAFETY: a live instance of the plant, the plant's functions.
        refused(
            &inst,
            || unsafe { case.bad.call::<Plant>(&FUNCTIONS, inst.c()) },
            &words,
        );
    }
    // Discrete inputs change in Event Mode only.
    refused(
        &inst,
        || inst.set_boolean(&[vr::<Plant>("grasp")], &[true]),
        &["illegal call sequence", "ContinuousTimeMode"],
    );
    // Co-Simulation's step in Model Exchange.
    refused(
        &inst,
        || inst.step(0.0, 1e-3),
        &["fmi2DoStep", "illegal call sequence"],
    );
}

/// `J seed` by fmi2GetDirectionalDerivative for the unknowns `u` and the knowns `k`.
fn directional(inst: &Inst<Plant>, u: &[u32], k: &[u32], seed: &[f64]) -> Vec<f64> {
    let mut out = vec![f64::NAN; u.len()];
    // SAFETY: arrays of the lengths passed.
    let status = unsafe {
        api::get_directional_derivative::<Plant>(
            inst.c(),
            u.as_ptr(),
            u.len(),
            k.as_ptr(),
            k.len(),
            seed.as_ptr(),
            out.as_mut_ptr(),
        )
    };
    assert_eq!(status, Status::Ok, "{:?}", inst.take());
    out
}

#[test]
fn directional_derivatives_equal_central_differences_of_the_derivatives() {
    let inst = model_exchange();
    assert_eq!(new_discrete_states(&inst).0, Status::Ok);
    // SAFETY: a live instance in Event Mode.
    assert_eq!(
        unsafe { api::enter_continuous_time_mode::<Plant>(inst.c()) },
        Status::Ok
    );
    // A state away from rest, so that every coupling term is at work.
    let x: [f64; NX] = std::array::from_fn(|i| states(&inst)[i] + 0.1 * (i as f64 + 1.0).sin());
    // SAFETY: an array of NX.
    assert_eq!(
        unsafe { api::set_continuous_states::<Plant>(inst.c(), x.as_ptr(), NX) },
        Status::Ok
    );
    let ders: Vec<u32> = ["theta", "omega"]
        .iter()
        .flat_map(|n| (1..=4).map(move |j| vr::<Plant>(&format!("der({n}[{j}])"))))
        .collect();
    let knowns: Vec<u32> = ["theta", "omega"]
        .iter()
        .flat_map(|n| (1..=4).map(move |j| vr::<Plant>(&format!("{n}[{j}]"))))
        .collect();
    let h = 1e-6;
    for (col, &k) in knowns.iter().enumerate() {
        let exact = directional(&inst, &ders, &[k], &[1.0]);
        let shifted = |d: f64| {
            let mut xs = x;
            xs[col] += d;
            // SAFETY: an array of NX.
            assert_eq!(
                unsafe { api::set_continuous_states::<Plant>(inst.c(), xs.as_ptr(), NX) },
                Status::Ok
            );
            derivatives(&inst)
        };
        let (up, down) = (shifted(h), shifted(-h));
        // SAFETY: an array of NX.
        assert_eq!(
            unsafe { api::set_continuous_states::<Plant>(inst.c(), x.as_ptr(), NX) },
            Status::Ok
        );
        for (row, e) in exact.iter().enumerate() {
            let fd = (up[row] - down[row]) / (2.0 * h);
            assert!(
                (e - fd).abs() <= 1e-5 * (1.0 + fd.abs()),
                "d der({row}) / d x[{col}]: directional {e}, central difference {fd}"
            );
        }
    }
    // Two knowns with their seeds give the sum of the two columns.
    let both = directional(&inst, &ders, &knowns[..2], &[2.0, -1.0]);
    let (a, b) = (
        directional(&inst, &ders, &knowns[..1], &[1.0]),
        directional(&inst, &ders, &knowns[1..2], &[1.0]),
    );
    for i in 0..ders.len() {
        assert!((both[i] - (2.0 * a[i] - b[i])).abs() <= 1e-12 * (1.0 + both[i].abs()));
    }
}

#[test]
fn each_interface_refuses_the_other_ones_calls_and_states() {
    let cs = Inst::<Plant>::new();
    cs.init(0.0, None);
    let me = model_exchange();
    let mut x = [0.0; NX];
    // SAFETY (all calls): live instances; arrays of NX.
    refused(
        &cs,
        || unsafe { api::get_continuous_states::<Plant>(cs.c(), x.as_mut_ptr(), NX) },
        &["illegal call sequence", "StepComplete"],
    );
    refused(
        &cs,
        || unsafe { api::enter_event_mode::<Plant>(cs.c()) },
        &["illegal call sequence"],
    );
    // A Model Exchange state does not restore into a Co-Simulation instance, nor back.
    let mut s = null_mut();
    assert_eq!(me.get_state(&mut s), Status::Ok);
    refused(&cs, || cs.set_state(s), &["Model Exchange", "Co-Simulation"]);
    // Serialized, it is refused already when deserialized: it could never be set.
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
    let _ = &mut x;
}
