//! Bad arguments: each refused with fmi2Error and a message that names the problem, and the
//! instance left exactly as it was. fmi2Instantiate's arguments, and the logger's categories.
//! The argument suites run against the toy, the plant and the controller; the logging tests
//! against the toy.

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
    fn refused<M: Subject>(
        &self,
        inst: &Inst<M>,
        function: &str,
        fragment: &str,
        call: impl FnOnce() -> Status,
    ) {
        self.refused.set(self.refused.get() + 1);
        let before = inst.fingerprint();
        let state = inst.state();
        inst.take();
        let status = call();
        let records = inst.take();
        let errors: Vec<_> = records.iter().filter(|r| r.status == Status::Error).collect();
        let label = M::LABEL;
        assert_eq!(
            status,
            Status::Error,
            "{label}: {function} ({fragment}): {records:?}"
        );
        assert_eq!(errors.len(), 1, "{label}: {function} ({fragment}): {records:?}");
        let e = errors[0];
        assert_eq!(e.category, "logStatusError");
        assert_eq!(e.instance, INSTANCE_NAME);
        assert!(
            e.message.starts_with(&format!("{function}: ")) && e.message.contains(fragment),
            "{label}: {function}: expected a message about \"{fragment}\", got \"{}\"",
            e.message
        );
        assert_eq!(
            inst.state(),
            state,
            "{label}: {function} ({fragment}) changed the state"
        );
        assert!(
            inst.fingerprint() == before,
            "{label}: {function} ({fragment}) changed the instance"
        );
    }

    /// `call` must return fmi2OK and log no error.
    fn accepted<M: Subject>(&self, inst: &Inst<M>, what: &str, call: impl FnOnce() -> Status) {
        self.accepted.set(self.accepted.get() + 1);
        inst.take();
        let status = call();
        let label = M::LABEL;
        assert_eq!(status, Status::Ok, "{label}: {what}: {:?}", inst.records());
        assert!(inst.errors().is_empty(), "{label}: {what}: {:?}", inst.records());
    }

    fn report<M: Subject>(&self, test: &str) {
        println!(
            "{test}, {}: {} refused cases, {} accepted cases",
            M::LABEL,
            self.refused.get(),
            self.accepted.get()
        );
    }
}

/// An instance in StepComplete after a few steps.
fn running<S: Subject>() -> Inst<S> {
    let inst = Inst::<S>::new();
    drive(&inst, State::StepComplete);
    inst
}

fn in_initialization_mode<S: Subject>() -> Inst<S> {
    let inst = Inst::<S>::new();
    drive(&inst, State::InitializationMode);
    inst
}

for_each_subject!(
    null_arrays_and_zero_counts,
    value_references,
    parameters_after_initialization,
    values,
    multi_value_sets_are_atomic,
    strings,
    fmu_state_pointers,
    step_arguments,
    setup_experiment_arguments,
    status_arguments,
    debug_logging_categories,
    instantiate_arguments,
    free_instance_null_is_harmless,
    null_instance_is_refused,
    instance_of_another_model_is_refused,
);

fn null_arrays_and_zero_counts<S: Subject>() {
    let k = Cases::default();
    let inst = running::<S>();
    let c = inst.c();
    let one = [S::real_outputs()[0].vr];
    let input = S::real_input().var.vr;
    let int = integer_var::<S>().vr;
    let b = boolean_var::<S>().vr;
    let mut r = [0.0];
    let mut i = [0];
    let mut bv = [0];
    let mut s: [FmiString; 1] = [null()];
    let vs: [FmiString; 1] = [c"text".as_ptr()];
    unsafe {
        k.refused(&inst, "fmi2GetReal", "vr is NULL", || {
            api::get_real::<S>(c, null(), 1, r.as_mut_ptr())
        });
        k.refused(&inst, "fmi2GetReal", "value is NULL", || {
            api::get_real::<S>(c, one.as_ptr(), 1, null_mut())
        });
        k.refused(&inst, "fmi2GetInteger", "vr is NULL", || {
            api::get_integer::<S>(c, null(), 1, i.as_mut_ptr())
        });
        k.refused(&inst, "fmi2GetInteger", "value is NULL", || {
            api::get_integer::<S>(c, [int].as_ptr(), 1, null_mut())
        });
        k.refused(&inst, "fmi2GetBoolean", "vr is NULL", || {
            api::get_boolean::<S>(c, null(), 1, bv.as_mut_ptr())
        });
        k.refused(&inst, "fmi2GetBoolean", "value is NULL", || {
            api::get_boolean::<S>(c, [b].as_ptr(), 1, null_mut())
        });
        k.refused(&inst, "fmi2GetString", "vr is NULL", || {
            api::get_string::<S>(c, null(), 1, s.as_mut_ptr())
        });
        k.refused(&inst, "fmi2GetString", "value is NULL", || {
            api::get_string::<S>(c, one.as_ptr(), 1, null_mut())
        });
        k.refused(&inst, "fmi2SetReal", "vr is NULL", || {
            api::set_real::<S>(c, null(), 1, [1.0].as_ptr())
        });
        k.refused(&inst, "fmi2SetReal", "value is NULL", || {
            api::set_real::<S>(c, [input].as_ptr(), 1, null())
        });
        k.refused(&inst, "fmi2SetInteger", "vr is NULL", || {
            api::set_integer::<S>(c, null(), 1, [3].as_ptr())
        });
        k.refused(&inst, "fmi2SetInteger", "value is NULL", || {
            api::set_integer::<S>(c, [int].as_ptr(), 1, null())
        });
        k.refused(&inst, "fmi2SetBoolean", "vr is NULL", || {
            api::set_boolean::<S>(c, null(), 1, [TRUE].as_ptr())
        });
        k.refused(&inst, "fmi2SetBoolean", "value is NULL", || {
            api::set_boolean::<S>(c, [b].as_ptr(), 1, null())
        });
        k.refused(&inst, "fmi2SetString", "vr is NULL", || {
            api::set_string::<S>(c, null(), 1, vs.as_ptr())
        });
        k.refused(&inst, "fmi2SetString", "value is NULL", || {
            api::set_string::<S>(c, one.as_ptr(), 1, null())
        });
        // The length says how many elements the arrays hold: NULL with nvr = 3 is named.
        k.refused(&inst, "fmi2GetReal", "its length is 3", || {
            api::get_real::<S>(c, one.as_ptr(), 3, null_mut())
        });

        // nvr = 0: nothing to read or write, the pointers are not looked at.
        let before = inst.fingerprint();
        k.accepted(&inst, "fmi2GetReal nvr=0", || {
            api::get_real::<S>(c, null(), 0, null_mut())
        });
        k.accepted(&inst, "fmi2GetInteger nvr=0", || {
            api::get_integer::<S>(c, null(), 0, null_mut())
        });
        k.accepted(&inst, "fmi2GetBoolean nvr=0", || {
            api::get_boolean::<S>(c, null(), 0, null_mut())
        });
        k.accepted(&inst, "fmi2GetString nvr=0", || {
            api::get_string::<S>(c, null(), 0, null_mut())
        });
        k.accepted(&inst, "fmi2SetReal nvr=0", || {
            api::set_real::<S>(c, null(), 0, null())
        });
        k.accepted(&inst, "fmi2SetInteger nvr=0", || {
            api::set_integer::<S>(c, null(), 0, null())
        });
        k.accepted(&inst, "fmi2SetBoolean nvr=0", || {
            api::set_boolean::<S>(c, null(), 0, null())
        });
        k.accepted(&inst, "fmi2SetString nvr=0", || {
            api::set_string::<S>(c, null(), 0, null())
        });
        assert!(inst.fingerprint() == before);
    }
    k.report::<S>("NULL arrays");
}

fn value_references<S: Subject>() {
    let k = Cases::default();
    let inst = running::<S>();
    let unknown = unknown_vr::<S>();
    let input = S::real_input().var.vr;
    let outs = S::real_outputs();
    // A Boolean to write (an input where there is one) and one to read (an output where there
    // is one).
    let b_in = S::boolean_input()
        .map(|s| s.var)
        .unwrap_or_else(boolean_var::<S>)
        .vr;
    let b_out = boolean_var::<S>().vr;
    let fragment = format!("unknown value reference {unknown}");
    k.refused(&inst, "fmi2SetReal", &fragment, || {
        inst.set_real(&[unknown], &[1.0])
    });
    k.refused(&inst, "fmi2SetReal", "unknown value reference 4294967295", || {
        inst.set_real(&[u32::MAX], &[1.0])
    });
    k.refused(&inst, "fmi2GetReal", "unknown value reference 9999", || {
        inst.get_real(&[9999]).0
    });
    k.refused(&inst, "fmi2GetInteger", &fragment, || {
        inst.get_integer(&[unknown]).0
    });
    k.refused(&inst, "fmi2GetBoolean", &fragment, || {
        inst.get_boolean(&[unknown]).0
    });
    k.refused(&inst, "fmi2SetBoolean", &fragment, || {
        inst.set_boolean(&[unknown], &[true])
    });
    k.refused(&inst, "fmi2SetInteger", &fragment, || {
        inst.set_integer(&[unknown], &[1])
    });

    // Wrong types.
    k.refused(
        &inst,
        "fmi2SetInteger",
        &format!("value reference {input} is a Real"),
        || inst.set_integer(&[input], &[1]),
    );
    if let Some(int) = S::integer() {
        k.refused(
            &inst,
            "fmi2SetReal",
            &format!("value reference {} is an Integer", int.vr),
            || inst.set_real(&[int.vr], &[4.0]),
        );
    }
    if let Some(e) = S::enumeration() {
        k.refused(
            &inst,
            "fmi2SetReal",
            &format!("value reference {} is an Enumeration", e.var.vr),
            || inst.set_real(&[e.var.vr], &[1.0]),
        );
    }
    k.refused(
        &inst,
        "fmi2SetBoolean",
        &format!("value reference {input} is a Real"),
        || inst.set_boolean(&[input], &[true]),
    );
    k.refused(
        &inst,
        "fmi2SetReal",
        &format!("value reference {b_in} is a Boolean"),
        || inst.set_real(&[b_in], &[1.0]),
    );
    k.refused(
        &inst,
        "fmi2GetReal",
        &format!("value reference {b_out} is a Boolean"),
        || inst.get_real(&[b_out]).0,
    );
    k.refused(
        &inst,
        "fmi2GetInteger",
        &format!("value reference {} is a Real", outs[0].vr),
        || inst.get_integer(&[outs[0].vr]).0,
    );
    k.refused(
        &inst,
        "fmi2GetBoolean",
        &format!("value reference {} is a Real", outs[1].vr),
        || inst.get_boolean(&[outs[1].vr]).0,
    );
    let not_a_string = format!("value reference {} is not a String", outs[0].vr);
    k.refused(&inst, "fmi2GetString", &not_a_string, || unsafe {
        let mut s: [FmiString; 1] = [null()];
        api::get_string::<S>(inst.c(), [outs[0].vr].as_ptr(), 1, s.as_mut_ptr())
    });
    k.refused(&inst, "fmi2SetString", &not_a_string, || unsafe {
        api::set_string::<S>(inst.c(), [outs[0].vr].as_ptr(), 1, [c"abc".as_ptr()].as_ptr())
    });
    // An Enumeration is read and written as an Integer.
    if let Some(e) = S::enumeration() {
        assert_eq!(inst.integer(e.var.vr), e.start);
    }

    // Outputs cannot be set.
    for o in outs {
        k.refused(
            &inst,
            "fmi2SetReal",
            &format!("cannot set output {}", o.name),
            || inst.set_real(&[o.vr], &[1.0]),
        );
    }
    if let Some(o) = S::boolean_output() {
        k.refused(
            &inst,
            "fmi2SetBoolean",
            &format!("cannot set output {}", o.name),
            || inst.set_boolean(&[o.vr], &[true]),
        );
    }
    k.report::<S>("value references");
}

fn parameters_after_initialization<S: Subject>() {
    let k = Cases::default();
    let inst = running::<S>();
    let ranged = S::ranged();
    let fixed: Vec<Setting> = S::fixed()
        .into_iter()
        .chain(ranged.iter().map(|r| r.bad.with(r.good)))
        .collect();
    for s in &fixed {
        k.refused(
            &inst,
            s.value.setter(),
            &format!("fixed parameter {}", s.var.name),
            || inst.set(s),
        );
    }
    // Tunable parameters can be set between steps, and take effect.
    for s in S::tunable() {
        k.accepted(&inst, &format!("tunable {}", s.var.name), || inst.set(&s));
        assert_eq!(inst.value(&s), s.value, "{}", s.var.name);
    }
    // ... but not to a value the model refuses, which leaves the parameter as it was.
    for (s, fragment) in S::tunable_refused() {
        k.refused(&inst, s.value.setter(), fragment, || inst.set(&s));
    }
    assert_eq!(inst.step(inst.time(), S::H), Status::Ok, "{:?}", inst.records());

    // Range rules and the model's checks are applied at fmi2ExitInitializationMode; the
    // instance stays in initialization mode so the host can correct the value.
    let inst = in_initialization_mode::<S>();
    for r in &ranged {
        k.accepted(&inst, &format!("{} before initialization", r.fragment()), || {
            inst.set(&r.bad)
        });
    }
    for r in &ranged {
        k.refused(&inst, "fmi2ExitInitializationMode", &r.fragment(), || inst.exit());
    }
    for r in &ranged {
        assert_eq!(inst.set(&r.bad.with(r.good)), Status::Ok);
    }
    k.accepted(&inst, "exit after correction", || inst.exit());
    for r in &ranged {
        assert_eq!(inst.value(&r.bad), r.good);
    }
    k.report::<S>("parameters");
}

fn values<S: Subject>() {
    let k = Cases::default();
    let input = S::real_input();
    let tunable_reals: Vec<Setting> = S::tunable()
        .into_iter()
        .filter(|s| matches!(s.value, Value::Real(_)))
        .collect();
    let fixed_real = S::fixed()[0];
    for (inst, initializing) in [(in_initialization_mode::<S>(), true), (running::<S>(), false)] {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::NAN] {
            let bad = Value::Real(bad);
            k.refused(&inst, "fmi2SetReal", "is not a finite number", || {
                inst.set(&input.with(bad))
            });
            for s in &tunable_reals {
                k.refused(&inst, "fmi2SetReal", &format!("{} = ", s.var.name), || {
                    inst.set(&s.with(bad))
                });
            }
            if initializing {
                let fragment = format!("{} = {bad} is not a finite number", fixed_real.var.name);
                k.refused(&inst, "fmi2SetReal", &fragment, || {
                    inst.set(&fixed_real.with(bad))
                });
            }
        }
    }
    // Enumeration values outside the declared items: settable until
    // fmi2ExitInitializationMode, and after it where the parameter is tunable.
    if let Some(e) = S::enumeration() {
        let fresh = Inst::<S>::new();
        let init = in_initialization_mode::<S>();
        let run = e.tunable.then(running::<S>);
        for inst in [Some(&fresh), Some(&init), run.as_ref()].into_iter().flatten() {
            for bad in [0, 4, -1, i32::MIN, i32::MAX] {
                let fragment = format!("{} = {bad} is not an item of {}", e.var.name, e.type_name);
                k.refused(inst, "fmi2SetInteger", &fragment, || {
                    inst.set_integer(&[e.var.vr], &[bad])
                });
            }
            for &good in e.items {
                k.accepted(inst, "enumeration item", || {
                    inst.set_integer(&[e.var.vr], &[good])
                });
            }
        }
    }
    k.report::<S>("values");
}

fn multi_value_sets_are_atomic<S: Subject>() {
    let k = Cases::default();
    let unknown = unknown_vr::<S>();
    let input = S::real_input();
    let tunable_reals: Vec<Setting> = S::tunable()
        .into_iter()
        .filter(|s| matches!(s.value, Value::Real(_)))
        .collect();
    // Reals settable in initialization mode: the input, the tunable and fixed Real parameters.
    let mut good = vec![input];
    good.extend(tunable_reals.iter().copied());
    good.extend(
        S::fixed()
            .into_iter()
            .filter(|s| matches!(s.value, Value::Real(_))),
    );
    assert!(good.len() >= 2, "{}: too few Reals", S::LABEL);
    let out = S::real_outputs()[0];
    let as_real = |v: Var| Setting {
        var: v,
        value: Value::Real(3.0),
    };

    let init = in_initialization_mode::<S>();
    let mut nan = good.clone();
    nan[1] = nan[1].with(Value::Real(f64::NAN));
    k.refused(&init, "fmi2SetReal", "not a finite number", || init.set_all(&nan));
    k.refused(&init, "fmi2SetReal", "cannot set output", || {
        init.set_all(&[input, as_real(out), good[1]])
    });
    let unknown_real = as_real(Var {
        vr: unknown,
        name: "unknown",
    });
    k.refused(
        &init,
        "fmi2SetReal",
        &format!("unknown value reference {unknown}"),
        || init.set_all(&[input, good[1], unknown_real]),
    );
    if let Some(int) = S::integer() {
        k.refused(&init, "fmi2SetReal", "is an Integer", || {
            init.set_all(&[input, as_real(int)])
        });
    }
    if let Some(e) = S::enumeration() {
        k.refused(&init, "fmi2SetReal", "is an Enumeration", || {
            init.set_all(&[input, as_real(e.var)])
        });
        // The refused value between two legal ones.
        let around = settable_integers::<S>(State::InitializationMode)
            .into_iter()
            .find(|s| s.var != e.var)
            .unwrap_or(Setting {
                var: e.var,
                value: Value::Integer(e.items[0]),
            });
        let bad = Setting {
            var: e.var,
            value: Value::Integer(7),
        };
        k.refused(&init, "fmi2SetInteger", &format!("{} = 7", e.var.name), || {
            init.set_all(&[around, bad, around])
        });
    }
    if let Some(int) = settable_integers::<S>(State::InitializationMode).first() {
        let unknown_int = Setting {
            var: Var {
                vr: unknown,
                name: "unknown",
            },
            value: Value::Integer(1),
        };
        k.refused(&init, "fmi2SetInteger", "unknown value reference", || {
            init.set_all(&[*int, unknown_int])
        });
    }
    if let Some(b) = S::boolean_input() {
        match S::boolean_output() {
            Some(o) => k.refused(&init, "fmi2SetBoolean", "cannot set output", || {
                init.set_all(&[b, b.with(Value::Boolean(true)).with_var(o)])
            }),
            None => k.refused(&init, "fmi2SetBoolean", "unknown value reference", || {
                init.set_all(&[
                    b,
                    b.with_var(Var {
                        vr: unknown,
                        name: "unknown",
                    }),
                ])
            }),
        }
    }

    let run = running::<S>();
    let fixed = S::ranged()[0].bad;
    let mut with_fixed = vec![input];
    with_fixed.extend(tunable_reals.iter().copied());
    with_fixed.push(fixed.with(Value::Real(3.0)));
    k.refused(
        &run,
        "fmi2SetReal",
        &format!("fixed parameter {}", fixed.var.name),
        || run.set_all(&with_fixed),
    );
    for (bad, fragment) in S::tunable_refused() {
        // The refused value comes after a legal one of the same variable.
        if let Some(legal) = S::tunable().into_iter().find(|s| s.var == bad.var) {
            k.refused(&run, bad.value.setter(), fragment, || run.set_all(&[legal, bad]));
        }
    }
    // The same sets without the bad element work.
    k.accepted(&init, "good multi-set", || init.set_all(&good));
    let mut good_run = vec![input];
    good_run.extend(tunable_reals.iter().copied());
    k.accepted(&run, "good multi-set", || run.set_all(&good_run));
    for s in &good_run {
        assert_eq!(run.value(s), s.value, "{}", s.var.name);
    }
    k.report::<S>("atomic sets");
}

fn strings<S: Subject>() {
    let k = Cases::default();
    let inst = running::<S>();
    let vr = S::real_input().var.vr;
    let bad: [u8; 4] = [0xC3, 0x28, 0xFF, 0];
    let overlong: [u8; 3] = [0xC0, 0xAF, 0];
    for bytes in [&bad[..], &overlong[..]] {
        k.refused(&inst, "fmi2SetString", "not valid UTF-8", || unsafe {
            let v = [bytes.as_ptr() as *const c_char];
            api::set_string::<S>(inst.c(), [vr].as_ptr(), 1, v.as_ptr())
        });
    }
    k.refused(&inst, "fmi2SetString", "a string value is NULL", || unsafe {
        let v: [FmiString; 1] = [null()];
        api::set_string::<S>(inst.c(), [vr].as_ptr(), 1, v.as_ptr())
    });
    k.report::<S>("strings");
}

fn fmu_state_pointers<S: Subject>() {
    let k = Cases::default();
    let inst = running::<S>();
    let c = inst.c();
    let mut saved = null_mut();
    assert_eq!(inst.get_state(&mut saved), Status::Ok);
    let bytes = inst.serialize(saved);
    unsafe {
        k.refused(&inst, "fmi2SetFMUstate", "FMUstate is NULL", || {
            api::set_fmu_state::<S>(fmi2::state::Function::SetFmuState, c, null_mut())
        });
        k.refused(&inst, "fmi2GetFMUstate", "FMUstate is NULL", || {
            api::get_fmu_state::<S>(fmi2::state::Function::GetFmuState, c, null_mut())
        });
        k.refused(&inst, "fmi2FreeFMUstate", "FMUstate is NULL", || {
            api::free_fmu_state::<S>(fmi2::state::Function::FreeFmuState, c, null_mut())
        });
        k.refused(&inst, "fmi2SerializedFMUstateSize", "FMUstate is NULL", || {
            let mut size = 0;
            api::serialized_fmu_state_size::<S>(
                fmi2::state::Function::SerializedFmuStateSize,
                c,
                null_mut(),
                &mut size,
            )
        });
        k.refused(&inst, "fmi2SerializedFMUstateSize", "size is NULL", || {
            api::serialized_fmu_state_size::<S>(
                fmi2::state::Function::SerializedFmuStateSize,
                c,
                saved,
                null_mut(),
            )
        });
        k.refused(&inst, "fmi2SerializeFMUstate", "FMUstate is NULL", || {
            let mut buf = vec![0u8; bytes.len()];
            api::serialize_fmu_state::<S>(
                fmi2::state::Function::SerializeFmuState,
                c,
                null_mut(),
                buf.as_mut_ptr().cast(),
                buf.len(),
            )
        });
        k.refused(&inst, "fmi2SerializeFMUstate", "serializedState is NULL", || {
            api::serialize_fmu_state::<S>(
                fmi2::state::Function::SerializeFmuState,
                c,
                saved,
                null_mut(),
                bytes.len(),
            )
        });
        k.refused(&inst, "fmi2DeSerializeFMUstate", "FMUstate is NULL", || {
            api::deserialize_fmu_state::<S>(
                fmi2::state::Function::DeSerializeFmuState,
                c,
                bytes.as_ptr().cast(),
                bytes.len(),
                null_mut(),
            )
        });
        k.refused(
            &inst,
            "fmi2DeSerializeFMUstate",
            "serializedState is NULL",
            || {
                let mut s = null_mut();
                api::deserialize_fmu_state::<S>(
                    fmi2::state::Function::DeSerializeFmuState,
                    c,
                    null(),
                    bytes.len(),
                    &mut s,
                )
            },
        );
        // fmi2FreeFMUstate with *FMUstate == NULL: "the call is ignored" (FMI 2.0.4, 2.1.8).
        let mut none = null_mut();
        k.accepted(&inst, "fmi2FreeFMUstate(&NULL)", || inst.free_state(&mut none));
        assert!(none.is_null());
    }
    // A state of another FMU is not one of this FMU.
    let other = Inst::<S::Foreign>::new();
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
    k.report::<S>("FMU state pointers");
}

fn step_arguments<S: Subject>() {
    let k = Cases::default();
    let inst = running::<S>();
    let t = inst.time();
    for h in [0.0, -0.0, -0.1, f64::NAN, f64::INFINITY, -f64::INFINITY] {
        k.refused(&inst, "fmi2DoStep", "communicationStepSize", || inst.step(t, h));
    }
    for bad_t in [t + 0.5, t - 1e-6, t + 1e-6, 0.0, f64::NAN, f64::INFINITY] {
        k.refused(&inst, "fmi2DoStep", "currentCommunicationPoint", || {
            inst.step(bad_t, S::H)
        });
    }
    k.accepted(&inst, "good step", || inst.step(t, S::H));

    // Past the stop time.
    let stop = 10.0 * S::H;
    let inst = Inst::<S>::new();
    inst.init(0.0, Some(stop));
    k.refused(&inst, "fmi2DoStep", "stopTime", || inst.step(0.0, 15.0 * S::H));
    k.accepted(&inst, "step to the stop time", || inst.step(0.0, stop));
    k.report::<S>("step arguments");
}

fn setup_experiment_arguments<S: Subject>() {
    let k = Cases::default();
    let inst = Inst::<S>::new();
    let c = inst.c();
    unsafe {
        k.refused(&inst, "fmi2SetupExperiment", "stopTime", || {
            api::setup_experiment::<S>(c, 0, 0.0, 2.0, TRUE, 1.0)
        });
        k.refused(&inst, "fmi2SetupExperiment", "stopTime", || {
            api::setup_experiment::<S>(c, 0, 0.0, 0.0, TRUE, f64::NAN)
        });
        k.refused(&inst, "fmi2SetupExperiment", "startTime", || {
            api::setup_experiment::<S>(c, 0, 0.0, f64::NAN, 0, 0.0)
        });
        k.refused(&inst, "fmi2SetupExperiment", "startTime", || {
            api::setup_experiment::<S>(c, 0, 0.0, f64::INFINITY, 0, 0.0)
        });
        // An undefined stop time is not looked at; stop == start is a legal (empty) run.
        k.accepted(&inst, "stop undefined", || {
            api::setup_experiment::<S>(c, 0, 0.0, 1.0, 0, f64::NAN)
        });
        k.accepted(&inst, "stop == start", || {
            api::setup_experiment::<S>(c, TRUE, 1e-6, 1.0, TRUE, 1.0)
        });
    }
    k.report::<S>("setup experiment");
}

fn status_arguments<S: Subject>() {
    let k = Cases::default();
    let inst = running::<S>();
    let c = inst.c();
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
            api::get_real_status::<S>(c, LAST_SUCCESSFUL_TIME, null_mut())
        });
        k.refused(&inst, "fmi2GetBooleanStatus", "value is NULL", || {
            api::get_boolean_status::<S>(c, TERMINATED, null_mut())
        });
        k.refused(&inst, "fmi2GetStatus", "value is NULL", || {
            api::get_status::<S>(c, DO_STEP_STATUS, null_mut())
        });
    }
    k.report::<S>("status");
}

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
    failed(
        attempt::<S>(n, MODEL_EXCHANGE, g.as_ptr(), null()),
        "fmi2ModelExchange",
    );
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

fn free_instance_null_is_harmless<S: Subject>() {
    unsafe { api::free_instance::<S>(null_mut()) };
    unsafe { api::free_instance::<S::Foreign>(null_mut()) };
}

/// A NULL instance is refused by every function (there is nothing to log to).
fn null_instance_is_refused<S: Subject>() {
    let c = null_mut();
    unsafe {
        assert_eq!(api::do_step::<S>(c, 0.0, S::H, TRUE), Status::Error);
        assert_eq!(api::reset::<S>(fmi2::state::Function::Reset, c), Status::Error);
        assert_eq!(api::get_real::<S>(c, null(), 0, null_mut()), Status::Error);
        assert_eq!(
            api::set_debug_logging::<S>(fmi2::state::Function::SetDebugLogging, c, TRUE, 0, null()),
            Status::Error
        );
    }
}

/// An instance of another FMU handed to this FMU's functions: refused by the instance tag, and
/// the other instance is untouched (not even freed).
fn instance_of_another_model_is_refused<S: Subject>() {
    let other = Inst::<S::Foreign>::new();
    drive(&other, State::StepComplete);
    other.take();
    let before = other.peek();
    let c = other.c();
    let t = other.time();
    let input = S::real_input().var.vr;
    let out = S::real_outputs()[0].vr;
    unsafe {
        assert_eq!(api::do_step::<S>(c, t, S::H, TRUE), Status::Error);
        assert_eq!(api::reset::<S>(fmi2::state::Function::Reset, c), Status::Error);
        assert_eq!(
            api::terminate::<S>(fmi2::state::Function::Terminate, c),
            Status::Error
        );
        assert_eq!(
            api::set_real::<S>(c, [input].as_ptr(), 1, [5.0].as_ptr()),
            Status::Error
        );
        let mut v = [0.0];
        assert_eq!(
            api::get_real::<S>(c, [out].as_ptr(), 1, v.as_mut_ptr()),
            Status::Error
        );
        assert_eq!(v, [0.0]);
        let mut s = null_mut();
        assert_eq!(
            api::get_fmu_state::<S>(fmi2::state::Function::GetFmuState, c, &mut s),
            Status::Error
        );
        assert!(s.is_null());
        api::free_instance::<S>(c);
    }
    assert!(other.records().is_empty(), "{:?}", other.records());
    assert!(other.peek() == before);
    assert_eq!(other.step(t, <S::Foreign as Subject>::H), Status::Ok);
}
