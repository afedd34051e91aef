//! Bad arguments: each refused with fmi2Error and a message that names the problem, and the
//! instance left exactly as it was. fmi2Instantiate's arguments, and the logger's categories.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::cell::Cell;
use std::ffi::{c_char, CString};
use std::ptr::{null, null_mut};

use common::*;
use fmi2::api;
use fmi2::ffi::{
    CallbackFunctions, FmiString, CO_SIMULATION, DO_STEP_STATUS, LAST_SUCCESSFUL_TIME, MODEL_EXCHANGE,
    TERMINATED, TRUE,
};
use fmi2::state::State;
use fmi2::Status;

/// Counts the cases of one test.
#[derive(Default)]
struct Cases {
    refused: Cell<usize>,
    accepted: Cell<usize>,
}

impl Cases {
    /// `call` must return fmi2Error, log exactly one error "<function>: ..." that contains
    /// `fragment`, and change nothing.
    fn refused<M: Toy>(&self, inst: &Inst<M>, function: &str, fragment: &str, call: impl FnOnce() -> Status) {
        self.refused.set(self.refused.get() + 1);
        let before = inst.fingerprint();
        let state = inst.state();
        inst.take();
        let status = call();
        let records = inst.take();
        let errors: Vec<_> = records.iter().filter(|r| r.status == Status::Error).collect();
        assert_eq!(status, Status::Error, "{function} ({fragment}): {records:?}");
        assert_eq!(errors.len(), 1, "{function} ({fragment}): {records:?}");
        let e = errors[0];
        assert_eq!(e.category, "logStatusError");
        assert_eq!(e.instance, NAME);
        assert!(
            e.message.starts_with(&format!("{function}: ")) && e.message.contains(fragment),
            "{function}: expected a message about \"{fragment}\", got \"{}\"",
            e.message
        );
        assert_eq!(inst.state(), state, "{function} ({fragment}) changed the state");
        assert!(
            inst.fingerprint() == before,
            "{function} ({fragment}) changed the instance"
        );
    }

    /// `call` must return fmi2OK and log no error.
    fn accepted<M: Toy>(&self, inst: &Inst<M>, what: &str, call: impl FnOnce() -> Status) {
        self.accepted.set(self.accepted.get() + 1);
        inst.take();
        let status = call();
        assert_eq!(status, Status::Ok, "{what}: {:?}", inst.records());
        assert!(inst.errors().is_empty(), "{what}: {:?}", inst.records());
    }

    fn report(&self, test: &str) {
        println!(
            "{test}: {} refused cases, {} accepted cases",
            self.refused.get(),
            self.accepted.get()
        );
    }
}

/// An instance in StepComplete after a few steps.
fn running() -> Inst<PointMass> {
    let inst = Inst::<PointMass>::new();
    drive(&inst, State::StepComplete);
    inst
}

fn in_initialization_mode() -> Inst<PointMass> {
    let inst = Inst::<PointMass>::new();
    drive(&inst, State::InitializationMode);
    inst
}

#[test]
fn null_arrays_and_zero_counts() {
    let k = Cases::default();
    let inst = running();
    let c = inst.c;
    let one = [vr::X];
    let mut r = [0.0];
    let mut i = [0];
    let mut b = [0];
    let mut s: [FmiString; 1] = [null()];
    let vs: [FmiString; 1] = [c"text".as_ptr()];
    unsafe {
        k.refused(&inst, "fmi2GetReal", "vr is NULL", || {
            api::get_real::<PointMass>(c, null(), 1, r.as_mut_ptr())
        });
        k.refused(&inst, "fmi2GetReal", "value is NULL", || {
            api::get_real::<PointMass>(c, one.as_ptr(), 1, null_mut())
        });
        k.refused(&inst, "fmi2GetInteger", "vr is NULL", || {
            api::get_integer::<PointMass>(c, null(), 1, i.as_mut_ptr())
        });
        k.refused(&inst, "fmi2GetInteger", "value is NULL", || {
            api::get_integer::<PointMass>(c, [vr::SUBSTEPS].as_ptr(), 1, null_mut())
        });
        k.refused(&inst, "fmi2GetBoolean", "vr is NULL", || {
            api::get_boolean::<PointMass>(c, null(), 1, b.as_mut_ptr())
        });
        k.refused(&inst, "fmi2GetBoolean", "value is NULL", || {
            api::get_boolean::<PointMass>(c, [vr::MOVING].as_ptr(), 1, null_mut())
        });
        k.refused(&inst, "fmi2GetString", "vr is NULL", || {
            api::get_string::<PointMass>(c, null(), 1, s.as_mut_ptr())
        });
        k.refused(&inst, "fmi2GetString", "value is NULL", || {
            api::get_string::<PointMass>(c, one.as_ptr(), 1, null_mut())
        });
        k.refused(&inst, "fmi2SetReal", "vr is NULL", || {
            api::set_real::<PointMass>(c, null(), 1, [1.0].as_ptr())
        });
        k.refused(&inst, "fmi2SetReal", "value is NULL", || {
            api::set_real::<PointMass>(c, [vr::F].as_ptr(), 1, null())
        });
        k.refused(&inst, "fmi2SetInteger", "vr is NULL", || {
            api::set_integer::<PointMass>(c, null(), 1, [3].as_ptr())
        });
        k.refused(&inst, "fmi2SetInteger", "value is NULL", || {
            api::set_integer::<PointMass>(c, [vr::SUBSTEPS].as_ptr(), 1, null())
        });
        k.refused(&inst, "fmi2SetBoolean", "vr is NULL", || {
            api::set_boolean::<PointMass>(c, null(), 1, [TRUE].as_ptr())
        });
        k.refused(&inst, "fmi2SetBoolean", "value is NULL", || {
            api::set_boolean::<PointMass>(c, [vr::FAIL].as_ptr(), 1, null())
        });
        k.refused(&inst, "fmi2SetString", "vr is NULL", || {
            api::set_string::<PointMass>(c, null(), 1, vs.as_ptr())
        });
        k.refused(&inst, "fmi2SetString", "value is NULL", || {
            api::set_string::<PointMass>(c, one.as_ptr(), 1, null())
        });

        // nvr = 0: nothing to read or write, the pointers are not looked at.
        let before = inst.fingerprint();
        k.accepted(&inst, "fmi2GetReal nvr=0", || {
            api::get_real::<PointMass>(c, null(), 0, null_mut())
        });
        k.accepted(&inst, "fmi2GetInteger nvr=0", || {
            api::get_integer::<PointMass>(c, null(), 0, null_mut())
        });
        k.accepted(&inst, "fmi2GetBoolean nvr=0", || {
            api::get_boolean::<PointMass>(c, null(), 0, null_mut())
        });
        k.accepted(&inst, "fmi2GetString nvr=0", || {
            api::get_string::<PointMass>(c, null(), 0, null_mut())
        });
        k.accepted(&inst, "fmi2SetReal nvr=0", || {
            api::set_real::<PointMass>(c, null(), 0, null())
        });
        k.accepted(&inst, "fmi2SetInteger nvr=0", || {
            api::set_integer::<PointMass>(c, null(), 0, null())
        });
        k.accepted(&inst, "fmi2SetBoolean nvr=0", || {
            api::set_boolean::<PointMass>(c, null(), 0, null())
        });
        k.accepted(&inst, "fmi2SetString nvr=0", || {
            api::set_string::<PointMass>(c, null(), 0, null())
        });
        assert!(inst.fingerprint() == before);
    }
    k.report("NULL arrays");
}

#[test]
fn value_references() {
    let k = Cases::default();
    let inst = running();
    k.refused(&inst, "fmi2SetReal", "unknown value reference 13", || {
        inst.set_real(&[vr::COUNT], &[1.0])
    });
    k.refused(&inst, "fmi2SetReal", "unknown value reference 4294967295", || {
        inst.set_real(&[u32::MAX], &[1.0])
    });
    k.refused(&inst, "fmi2GetReal", "unknown value reference 9999", || {
        inst.get_real(&[9999]).0
    });
    k.refused(&inst, "fmi2GetInteger", "unknown value reference 13", || {
        inst.get_integer(&[vr::COUNT]).0
    });
    k.refused(&inst, "fmi2GetBoolean", "unknown value reference 13", || {
        inst.get_boolean(&[vr::COUNT]).0
    });
    k.refused(&inst, "fmi2SetBoolean", "unknown value reference 13", || {
        inst.set_boolean(&[vr::COUNT], &[true])
    });
    k.refused(&inst, "fmi2SetInteger", "unknown value reference 13", || {
        inst.set_integer(&[vr::COUNT], &[1])
    });

    // Wrong types.
    k.refused(&inst, "fmi2SetInteger", "value reference 0 is a Real", || {
        inst.set_integer(&[vr::F], &[1])
    });
    k.refused(&inst, "fmi2SetReal", "value reference 5 is an Integer", || {
        inst.set_real(&[vr::SUBSTEPS], &[4.0])
    });
    k.refused(
        &inst,
        "fmi2SetReal",
        "value reference 6 is an Enumeration",
        || inst.set_real(&[vr::METHOD], &[1.0]),
    );
    k.refused(&inst, "fmi2SetBoolean", "value reference 0 is a Real", || {
        inst.set_boolean(&[vr::F], &[true])
    });
    k.refused(&inst, "fmi2SetReal", "value reference 1 is a Boolean", || {
        inst.set_real(&[vr::FAIL], &[1.0])
    });
    k.refused(&inst, "fmi2GetReal", "value reference 12 is a Boolean", || {
        inst.get_real(&[vr::MOVING]).0
    });
    k.refused(&inst, "fmi2GetInteger", "value reference 8 is a Real", || {
        inst.get_integer(&[vr::X]).0
    });
    k.refused(&inst, "fmi2GetBoolean", "value reference 9 is a Real", || {
        inst.get_boolean(&[vr::V]).0
    });
    k.refused(
        &inst,
        "fmi2GetString",
        "value reference 8 is not a String",
        || unsafe {
            let mut s: [FmiString; 1] = [null()];
            api::get_string::<PointMass>(inst.c, [vr::X].as_ptr(), 1, s.as_mut_ptr())
        },
    );
    k.refused(
        &inst,
        "fmi2SetString",
        "value reference 8 is not a String",
        || unsafe { api::set_string::<PointMass>(inst.c, [vr::X].as_ptr(), 1, [c"abc".as_ptr()].as_ptr()) },
    );
    // An Enumeration is read and written as an Integer.
    assert_eq!(inst.integer(vr::METHOD), 2);

    // Outputs cannot be set.
    k.refused(&inst, "fmi2SetReal", "cannot set output x", || {
        inst.set_real(&[vr::X], &[1.0])
    });
    k.refused(&inst, "fmi2SetReal", "cannot set output energy", || {
        inst.set_real(&[vr::ENERGY], &[1.0])
    });
    k.refused(&inst, "fmi2SetBoolean", "cannot set output moving", || {
        inst.set_boolean(&[vr::MOVING], &[true])
    });
    k.report("value references");
}

#[test]
fn parameters_after_initialization() {
    let k = Cases::default();
    let inst = running();
    k.refused(&inst, "fmi2SetReal", "fixed parameter m", || {
        inst.set_real(&[vr::M], &[2.0])
    });
    k.refused(&inst, "fmi2SetReal", "fixed parameter x0", || {
        inst.set_real(&[vr::X0], &[2.0])
    });
    k.refused(&inst, "fmi2SetInteger", "fixed parameter method", || {
        inst.set_integer(&[vr::METHOD], &[1])
    });
    // Tunable parameters can be set between steps, and take effect.
    k.accepted(&inst, "tunable gain", || inst.set_real(&[vr::GAIN], &[2.5]));
    assert_eq!(inst.real(vr::GAIN), 2.5);
    k.accepted(&inst, "tunable substeps", || {
        inst.set_integer(&[vr::SUBSTEPS], &[7])
    });
    assert_eq!(inst.integer(vr::SUBSTEPS), 7);
    // ... but not to a value the model refuses.
    k.refused(
        &inst,
        "fmi2SetInteger",
        "substeps = 0 is invalid: must be >= 1",
        || inst.set_integer(&[vr::SUBSTEPS], &[0]),
    );
    // A refused tunable value in a multi-value set leaves the other values alone too.
    k.refused(&inst, "fmi2SetInteger", "substeps = -3", || {
        inst.set_integer(&[vr::SUBSTEPS], &[-3])
    });
    assert_eq!(inst.step(inst.time(), 0.1), Status::Ok);

    // Range rules and the model's checks are applied at fmi2ExitInitializationMode; the
    // instance stays in initialization mode so the host can correct the value.
    let inst = in_initialization_mode();
    k.accepted(&inst, "m = -1 before initialization", || {
        inst.set_real(&[vr::M], &[-1.0])
    });
    k.accepted(&inst, "c = -0.5 before initialization", || {
        inst.set_real(&[vr::C], &[-0.5])
    });
    k.refused(
        &inst,
        "fmi2ExitInitializationMode",
        "m = -1 is invalid: must be > 0",
        || inst.exit(),
    );
    k.refused(
        &inst,
        "fmi2ExitInitializationMode",
        "c = -0.5 is invalid: must be >= 0",
        || inst.exit(),
    );
    assert_eq!(inst.set_real(&[vr::M, vr::C], &[2.0, 0.0]), Status::Ok);
    k.accepted(&inst, "exit after correction", || inst.exit());
    assert_eq!(inst.real(vr::M), 2.0);
    k.report("parameters");
}

#[test]
fn values() {
    let k = Cases::default();
    for inst in [in_initialization_mode(), running()] {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::NAN] {
            k.refused(&inst, "fmi2SetReal", "is not a finite number", || {
                inst.set_real(&[vr::F], &[bad])
            });
            k.refused(&inst, "fmi2SetReal", "gain = ", || {
                inst.set_real(&[vr::GAIN], &[bad])
            });
        }
    }
    // Enumeration values outside the declared items (a fixed parameter: settable until
    // fmi2ExitInitializationMode).
    let fresh = Inst::<PointMass>::new();
    for inst in [&fresh, &in_initialization_mode()] {
        for bad in [0, 4, -1, i32::MIN, i32::MAX] {
            let fragment = format!("method = {bad} is not an item of Toy.Method");
            k.refused(inst, "fmi2SetInteger", &fragment, || {
                inst.set_integer(&[vr::METHOD], &[bad])
            });
        }
        for good in [1, 2, 3] {
            k.accepted(inst, "method item", || inst.set_integer(&[vr::METHOD], &[good]));
        }
    }
    k.report("values");
}

#[test]
fn multi_value_sets_are_atomic() {
    let k = Cases::default();
    let init = in_initialization_mode();
    k.refused(&init, "fmi2SetReal", "not a finite number", || {
        init.set_real(&[vr::F, vr::GAIN, vr::X0], &[1.0, f64::NAN, 0.3])
    });
    k.refused(&init, "fmi2SetReal", "cannot set output", || {
        init.set_real(&[vr::F, vr::X, vr::GAIN], &[1.0, 2.0, 3.0])
    });
    k.refused(&init, "fmi2SetReal", "unknown value reference 99", || {
        init.set_real(&[vr::F, vr::GAIN, 99], &[1.0, 2.0, 3.0])
    });
    k.refused(&init, "fmi2SetReal", "is an Integer", || {
        init.set_real(&[vr::F, vr::SUBSTEPS], &[1.0, 2.0])
    });
    k.refused(&init, "fmi2SetInteger", "method = 7", || {
        init.set_integer(&[vr::SUBSTEPS, vr::METHOD, vr::SUBSTEPS], &[3, 7, 9])
    });
    k.refused(&init, "fmi2SetBoolean", "cannot set output", || {
        init.set_boolean(&[vr::FAIL, vr::MOVING], &[true, true])
    });
    let run = running();
    k.refused(&run, "fmi2SetReal", "fixed parameter m", || {
        run.set_real(&[vr::F, vr::GAIN, vr::M], &[1.0, 2.0, 3.0])
    });
    k.refused(&run, "fmi2SetInteger", "substeps = 0", || {
        // The refused value comes after a legal one of the same variable.
        run.set_integer(&[vr::SUBSTEPS, vr::SUBSTEPS], &[6, 0])
    });
    // The same sets without the bad element work.
    k.accepted(&init, "good multi-set", || {
        init.set_real(&[vr::F, vr::GAIN, vr::X0], &[1.0, 2.0, 0.3])
    });
    k.accepted(&run, "good multi-set", || {
        run.set_real(&[vr::F, vr::GAIN], &[1.0, 2.0])
    });
    assert_eq!(run.get_real(&[vr::F, vr::GAIN]), (Status::Ok, vec![1.0, 2.0]));
    k.report("atomic sets");
}

#[test]
fn strings() {
    let k = Cases::default();
    let inst = running();
    let bad: [u8; 4] = [0xC3, 0x28, 0xFF, 0];
    let overlong: [u8; 3] = [0xC0, 0xAF, 0];
    for bytes in [&bad[..], &overlong[..]] {
        k.refused(&inst, "fmi2SetString", "not valid UTF-8", || unsafe {
            let v = [bytes.as_ptr() as *const c_char];
            api::set_string::<PointMass>(inst.c, [vr::F].as_ptr(), 1, v.as_ptr())
        });
    }
    k.refused(&inst, "fmi2SetString", "a string value is NULL", || unsafe {
        let v: [FmiString; 1] = [null()];
        api::set_string::<PointMass>(inst.c, [vr::F].as_ptr(), 1, v.as_ptr())
    });
    k.report("strings");
}

#[test]
fn fmu_state_pointers() {
    let k = Cases::default();
    let inst = running();
    let c = inst.c;
    let mut saved = null_mut();
    assert_eq!(inst.get_state(&mut saved), Status::Ok);
    let bytes = inst.serialize(saved);
    unsafe {
        k.refused(&inst, "fmi2SetFMUstate", "FMUstate is NULL", || {
            api::set_fmu_state::<PointMass>(c, null_mut())
        });
        k.refused(&inst, "fmi2GetFMUstate", "FMUstate is NULL", || {
            api::get_fmu_state::<PointMass>(c, null_mut())
        });
        k.refused(&inst, "fmi2FreeFMUstate", "FMUstate is NULL", || {
            api::free_fmu_state::<PointMass>(c, null_mut())
        });
        k.refused(&inst, "fmi2SerializedFMUstateSize", "FMUstate is NULL", || {
            let mut size = 0;
            api::serialized_fmu_state_size::<PointMass>(c, null_mut(), &mut size)
        });
        k.refused(&inst, "fmi2SerializedFMUstateSize", "size is NULL", || {
            api::serialized_fmu_state_size::<PointMass>(c, saved, null_mut())
        });
        k.refused(&inst, "fmi2SerializeFMUstate", "FMUstate is NULL", || {
            let mut buf = vec![0u8; bytes.len()];
            api::serialize_fmu_state::<PointMass>(c, null_mut(), buf.as_mut_ptr().cast(), buf.len())
        });
        k.refused(&inst, "fmi2SerializeFMUstate", "serializedState is NULL", || {
            api::serialize_fmu_state::<PointMass>(c, saved, null_mut(), bytes.len())
        });
        k.refused(&inst, "fmi2DeSerializeFMUstate", "FMUstate is NULL", || {
            api::deserialize_fmu_state::<PointMass>(c, bytes.as_ptr().cast(), bytes.len(), null_mut())
        });
        k.refused(
            &inst,
            "fmi2DeSerializeFMUstate",
            "serializedState is NULL",
            || {
                let mut s = null_mut();
                api::deserialize_fmu_state::<PointMass>(c, null(), bytes.len(), &mut s)
            },
        );
        // fmi2FreeFMUstate with *FMUstate == NULL: "the call is ignored" (FMI 2.0.4, 2.1.8).
        let mut none = null_mut();
        k.accepted(&inst, "fmi2FreeFMUstate(&NULL)", || inst.free_state(&mut none));
        assert!(none.is_null());
    }
    // A state of another FMU is not one of this FMU.
    let other = Inst::<OtherMass>::new();
    drive(&other, State::StepComplete);
    let mut foreign = null_mut();
    assert_eq!(other.get_state(&mut foreign), Status::Ok);
    k.refused(&inst, "fmi2SetFMUstate", "not a live state of this FMU", || {
        inst.set_state(foreign)
    });
    k.refused(
        &inst,
        "fmi2SerializedFMUstateSize",
        "not a live state of this FMU",
        || inst.state_size(foreign).0,
    );
    k.refused(&inst, "fmi2FreeFMUstate", "not a live state of this FMU", || {
        inst.free_state(&mut foreign)
    });
    assert!(!foreign.is_null());
    assert_eq!(other.free_state(&mut foreign), Status::Ok);
    assert_eq!(inst.free_state(&mut saved), Status::Ok);
    k.report("FMU state pointers");
}

#[test]
fn step_arguments() {
    let k = Cases::default();
    let inst = running();
    let t = inst.time();
    for h in [0.0, -0.0, -0.1, f64::NAN, f64::INFINITY, -f64::INFINITY] {
        k.refused(&inst, "fmi2DoStep", "communicationStepSize", || inst.step(t, h));
    }
    for bad_t in [t + 0.5, t - 1e-6, t + 1e-6, 0.0, f64::NAN, f64::INFINITY] {
        k.refused(&inst, "fmi2DoStep", "currentCommunicationPoint", || {
            inst.step(bad_t, 0.1)
        });
    }
    k.accepted(&inst, "good step", || inst.step(t, 0.1));

    // Past the stop time.
    let inst = Inst::<PointMass>::new();
    inst.init(0.0, Some(1.0));
    k.refused(&inst, "fmi2DoStep", "stopTime", || inst.step(0.0, 1.5));
    k.accepted(&inst, "step to the stop time", || inst.step(0.0, 1.0));
    k.report("step arguments");
}

#[test]
fn setup_experiment_arguments() {
    let k = Cases::default();
    let inst = Inst::<PointMass>::new();
    let c = inst.c;
    unsafe {
        k.refused(&inst, "fmi2SetupExperiment", "stopTime", || {
            api::setup_experiment::<PointMass>(c, 0, 0.0, 2.0, TRUE, 1.0)
        });
        k.refused(&inst, "fmi2SetupExperiment", "stopTime", || {
            api::setup_experiment::<PointMass>(c, 0, 0.0, 0.0, TRUE, f64::NAN)
        });
        k.refused(&inst, "fmi2SetupExperiment", "startTime", || {
            api::setup_experiment::<PointMass>(c, 0, 0.0, f64::NAN, 0, 0.0)
        });
        k.refused(&inst, "fmi2SetupExperiment", "startTime", || {
            api::setup_experiment::<PointMass>(c, 0, 0.0, f64::INFINITY, 0, 0.0)
        });
        // An undefined stop time is not looked at; stop == start is a legal (empty) run.
        k.accepted(&inst, "stop undefined", || {
            api::setup_experiment::<PointMass>(c, 0, 0.0, 1.0, 0, f64::NAN)
        });
        k.accepted(&inst, "stop == start", || {
            api::setup_experiment::<PointMass>(c, TRUE, 1e-6, 1.0, TRUE, 1.0)
        });
    }
    k.report("setup experiment");
}

#[test]
fn status_arguments() {
    let k = Cases::default();
    let inst = running();
    let c = inst.c;
    k.refused(&inst, "fmi2GetRealStatus", "status kind 0", || {
        inst.real_status(DO_STEP_STATUS).0
    });
    k.refused(&inst, "fmi2GetRealStatus", "status kind 99", || {
        inst.real_status(99).0
    });
    k.refused(&inst, "fmi2GetBooleanStatus", "status kind 2", || {
        inst.boolean_status(LAST_SUCCESSFUL_TIME).0
    });
    unsafe {
        k.refused(&inst, "fmi2GetRealStatus", "value is NULL", || {
            api::get_real_status::<PointMass>(c, LAST_SUCCESSFUL_TIME, null_mut())
        });
        k.refused(&inst, "fmi2GetBooleanStatus", "value is NULL", || {
            api::get_boolean_status::<PointMass>(c, TERMINATED, null_mut())
        });
        k.refused(&inst, "fmi2GetStatus", "value is NULL", || {
            api::get_status::<PointMass>(c, DO_STEP_STATUS, null_mut())
        });
    }
    k.report("status");
}

#[test]
fn debug_logging_categories() {
    let k = Cases::default();
    let inst = running();
    let c = inst.c;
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
            api::set_debug_logging::<PointMass>(c, TRUE, 2, null())
        });
        k.refused(&inst, "fmi2SetDebugLogging", "NULL", || {
            let cats: [FmiString; 2] = [c"logEvents".as_ptr(), null()];
            api::set_debug_logging::<PointMass>(c, TRUE, 2, cats.as_ptr())
        });
        k.refused(&inst, "fmi2SetDebugLogging", "UTF-8", || {
            let bad = [0xFFu8, 0];
            let cats: [FmiString; 1] = [bad.as_ptr().cast()];
            api::set_debug_logging::<PointMass>(c, TRUE, 1, cats.as_ptr())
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
    let md = fmi2::description::model_description::<PointMass>();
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
    k.report("debug logging");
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
        assert_eq!(r.instance, NAME);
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

fn attempt(name: FmiString, fmu_type: i32, guid: FmiString, resources: FmiString) -> Attempt {
    let host = HostLog::new();
    let cb = host.callbacks();
    let c = instantiate_raw::<PointMass>(name, fmu_type, guid, resources, &cb, true);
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
fn works(a: Attempt) -> Inst<PointMass> {
    assert!(!a.c.is_null(), "{:?}", a.host.records());
    let inst = Inst::adopt(a.c, a.host);
    inst.init(0.0, None);
    assert_eq!(inst.step(0.0, 0.1), Status::Ok);
    inst
}

#[test]
fn instantiate_arguments() {
    let mut cases = 0;
    let mut case = || cases += 1;
    let name = CString::new(NAME).unwrap();
    let g = guid::<PointMass>();
    let n = name.as_ptr();

    case();
    failed(
        attempt(
            n,
            CO_SIMULATION,
            c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
            null(),
        ),
        "wrong GUID",
    );
    // The GUID of the same interface with another start value.
    case();
    failed(
        attempt(n, CO_SIMULATION, guid::<PointMassHeavy>().as_ptr(), null()),
        "wrong GUID",
    );
    case();
    failed(attempt(n, CO_SIMULATION, null(), null()), "GUID");
    case();
    failed(attempt(n, CO_SIMULATION, c"".as_ptr(), null()), "wrong GUID");
    case();
    failed(
        attempt(n, MODEL_EXCHANGE, g.as_ptr(), null()),
        "fmi2ModelExchange",
    );
    case();
    failed(attempt(n, 7, g.as_ptr(), null()), "(7)");
    case();
    failed(attempt(n, -1, g.as_ptr(), null()), "(-1)");
    case();
    failed(attempt(null(), CO_SIMULATION, g.as_ptr(), null()), "instanceName");
    case();
    failed(
        attempt(c"".as_ptr(), CO_SIMULATION, g.as_ptr(), null()),
        "instanceName",
    );

    // No callbacks at all: nothing to report through, NULL.
    case();
    let c = instantiate_raw::<PointMass>(n, CO_SIMULATION, g.as_ptr(), null(), null(), true);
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
    let c = instantiate_raw::<PointMass>(n, CO_SIMULATION, g.as_ptr(), null(), &silent, true);
    assert!(!c.is_null());
    let inst = Inst::<PointMass>::adopt(c, HostLog::new());
    inst.init(0.0, None);
    assert_eq!(inst.step(3.0, 0.1), Status::Error);
    assert_eq!(inst.step(0.0, 0.1), Status::Ok);
    drop(inst);
    case();
    let c = instantiate_raw::<PointMass>(n, CO_SIMULATION, c"{bad}".as_ptr(), null(), &silent, true);
    assert!(c.is_null());

    // resourceLocation: the toy needs no resources, so any value is accepted.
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
        works(attempt(n, CO_SIMULATION, g.as_ptr(), res));
    }
    let inst = works(attempt(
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
    println!("instantiate: {cases} cases");
}

/// The layer keeps its own copy of instanceName: hosts may free theirs right away.
#[test]
fn instance_name_is_copied() {
    let host = HostLog::new();
    let cb = host.callbacks();
    let mut name = CString::new("first-name").unwrap().into_bytes_with_nul();
    let g = guid::<PointMass>();
    let c = instantiate_raw::<PointMass>(name.as_ptr().cast(), CO_SIMULATION, g.as_ptr(), null(), &cb, true);
    name.fill(b'X');
    drop(name);
    let inst = Inst::<PointMass>::adopt(c, host);
    assert_eq!(inst.step(0.0, 0.1), Status::Error);
    let r = inst.records();
    assert!(r.iter().all(|r| r.instance == "first-name"), "{r:?}");
}

#[test]
fn free_instance_null_is_harmless() {
    unsafe { api::free_instance::<PointMass>(null_mut()) };
    unsafe { api::free_instance::<OtherMass>(null_mut()) };
}

/// A NULL instance is refused by every function (there is nothing to log to).
#[test]
fn null_instance_is_refused() {
    let c = null_mut();
    unsafe {
        assert_eq!(api::do_step::<PointMass>(c, 0.0, 0.1, TRUE), Status::Error);
        assert_eq!(api::reset::<PointMass>(c), Status::Error);
        assert_eq!(
            api::get_real::<PointMass>(c, null(), 0, null_mut()),
            Status::Error
        );
        assert_eq!(
            api::set_debug_logging::<PointMass>(c, TRUE, 0, null()),
            Status::Error
        );
    }
}

/// An instance of another FMU handed to this FMU's functions: refused by the instance tag, and
/// the other instance is untouched (not even freed).
#[test]
fn instance_of_another_model_is_refused() {
    let other = Inst::<OtherMass>::new();
    drive(&other, State::StepComplete);
    other.take();
    let before = other.peek();
    let c = other.c;
    let t = other.time();
    unsafe {
        assert_eq!(api::do_step::<PointMass>(c, t, 0.1, TRUE), Status::Error);
        assert_eq!(api::reset::<PointMass>(c), Status::Error);
        assert_eq!(api::terminate::<PointMass>(c), Status::Error);
        assert_eq!(
            api::set_real::<PointMass>(c, [vr::F].as_ptr(), 1, [5.0].as_ptr()),
            Status::Error
        );
        let mut v = [0.0];
        assert_eq!(
            api::get_real::<PointMass>(c, [vr::X].as_ptr(), 1, v.as_mut_ptr()),
            Status::Error
        );
        assert_eq!(v, [0.0]);
        let mut s = null_mut();
        assert_eq!(api::get_fmu_state::<PointMass>(c, &mut s), Status::Error);
        assert!(s.is_null());
        api::free_instance::<PointMass>(c);
    }
    assert!(other.records().is_empty(), "{:?}", other.records());
    assert!(other.peek() == before);
    assert_eq!(other.step(t, 0.1), Status::Ok);
}
