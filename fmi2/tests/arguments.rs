//! Bad arguments: each refused with fmi2Error and a message that names the problem, and the
//! instance left exactly as it was; NULL and foreign instances refused. The suites run against
//! the toy, the plant and the controller.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::ffi::c_char;
use std::ptr::{null, null_mut};

use common::*;
use fmi2::api;
use fmi2::ffi::{FmiString, DO_STEP_STATUS, LAST_SUCCESSFUL_TIME, TERMINATED, TRUE};
use fmi2::state::State;
use fmi2::Status;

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
