//! Refused calls through the packaged libraries' C ABI, as any master can make them, on every
//! platform the host runs on (Linux natively, Windows under Wine): bad parameters named with
//! their value when initialization ends, unknown value references, calls in the wrong state, NULL pointers and an
//! enumeration value that is no item; each refused with fmi2Error and a logged reason, and each
//! leaving the instance as it was (its serialized FMU state unchanged) and usable.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use fmu_host::fmi2::{Instance, Library};
use fmu_host::Status;

fn load(identifier: &str) -> Library {
    Library::load_packaged(identifier).unwrap_or_else(|e| panic!("{e}"))
}

/// The instance's FMU state, serialized: what a refused call must leave alone.
fn snapshot(inst: &mut Instance) -> Vec<u8> {
    let state = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&state).unwrap();
    inst.free_fmu_state(state).unwrap();
    bytes
}

/// Asserts that `call` is refused with fmi2Error and a message holding every one of `words`,
/// and that the instance's state is what it was before.
fn refused(inst: &mut Instance, words: &[&str], call: impl FnOnce(&mut Instance) -> fmu_host::Result<()>) {
    let before = snapshot(inst);
    let e = call(inst).expect_err("the call was accepted");
    common::assert_refused(&e, words);
    assert_eq!(
        snapshot(inst),
        before,
        "a refused call changed the instance ({e})"
    );
}

#[test]
fn bad_parameters_are_refused_naming_the_variable_and_the_value() {
    let lib = load("DualArmPlant");
    for (name, value, shown) in [("m[1]", -1.0, "-1"), ("mu", 0.0, "0"), ("L[2]", 0.0, "0")] {
        let mut inst = lib.instantiate("plant").unwrap();
        inst.setup_experiment(None, 0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        let vr = lib.vrs(&[name]).unwrap();
        let good = inst.get_real(&vr).unwrap();
        // Parameters are checked together when initialization ends.
        inst.set_real(&vr, &[value]).unwrap();
        refused(&mut inst, &[name, shown], |i| i.exit_initialization_mode());
        // Still in initialization: with the value mended it initializes and steps.
        inst.set_real(&vr, &good).unwrap();
        inst.exit_initialization_mode().unwrap();
        inst.do_step(0.0, 1e-3).unwrap();
    }
}

#[test]
fn unknown_references_wrong_states_and_non_items_are_refused() {
    let lib = load("DualArmController");
    let mut inst = lib.instantiate("controller").unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    let law = lib.vrs(&["law"]).unwrap();
    refused(&mut inst, &["law", "99"], |i| i.set_integer(&law, &[99]));
    refused(&mut inst, &["999999"], |i| i.get_real(&[999_999]).map(drop));
    refused(&mut inst, &["illegal call sequence"], |i| i.do_step(0.0, 1e-3));
    inst.exit_initialization_mode().unwrap();
    refused(&mut inst, &["illegal call sequence"], |i| {
        i.exit_initialization_mode()
    });
    inst.do_step(0.0, 1e-3).unwrap();
}

#[test]
fn null_pointers_are_refused() {
    let lib = load("DualArmPlant");
    let mut inst = lib.instantiate("plant").unwrap();
    inst.initialize(0.0, None).unwrap();
    let before = snapshot(&mut inst);
    let (f, c) = (*inst.functions(), inst.component());
    // SAFETY: the FMU must check its pointers (FMI 2.0, 2.1.4): these are the calls under test.
    let statuses = unsafe {
        [
            (f.get_real)(c, std::ptr::null(), 1, std::ptr::null_mut()),
            (f.set_real)(c, std::ptr::null(), 1, std::ptr::null()),
            (f.get_fmu_state)(c, std::ptr::null_mut()),
        ]
    };
    for (i, s) in statuses.into_iter().enumerate() {
        assert_eq!(Status::from_raw(s), Status::Error, "call {i}");
    }
    assert!(inst.messages().len() >= 3, "every refusal is logged");
    assert_eq!(snapshot(&mut inst), before);
    inst.do_step(0.0, 1e-3).unwrap();
}
