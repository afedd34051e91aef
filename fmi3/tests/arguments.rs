//! Bad arguments to the FMI 3.0 functions: each refused with fmi3Error and a message naming
//! the problem, the instance left exactly as it was.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::cell::Cell;
use std::ptr::{null, null_mut};

use common::*;
use fmi3::api;
use fmi3::state::Function as F;
use fmu_core::api as shared;
use fmu_core::Status;

/// Counts the refused cases of one test.
#[derive(Default)]
struct Cases(Cell<usize>);

impl Cases {
    /// `call` must return fmi3Error, log exactly one error "<function>: ..." containing
    /// `fragment`, and change nothing (serialized state and white-box view before == after).
    fn refused<S: Subject>(
        &self,
        inst: &Inst<S>,
        function: &str,
        fragment: &str,
        call: impl FnOnce() -> Status,
    ) {
        self.0.set(self.0.get() + 1);
        let before = inst.fingerprint();
        let state = inst.state();
        inst.take();
        let status = call();
        let records = inst.take();
        let what = format!("{}: {function} ({fragment})", S::LABEL);
        assert_eq!(status, Status::Error, "{what}: {records:?}");
        assert_eq!(records.len(), 1, "{what}: {records:?}");
        let e = &records[0];
        assert_eq!(
            (e.status, e.category.as_str()),
            (Status::Error, "logStatusError"),
            "{what}"
        );
        assert!(
            e.message.starts_with(&format!("{function}: ")) && e.message.contains(fragment),
            "{what}: got \"{}\"",
            e.message
        );
        assert_eq!(inst.state(), state, "{what}: changed the state");
        assert!(inst.fingerprint() == before, "{what}: changed the instance");
    }

    fn report<S: Subject>(&self, what: &str) {
        println!("{}: {what}: {} refused calls", S::LABEL, self.0.get());
        assert!(self.0.get() > 0);
    }
}

fn running<S: Subject>() -> Inst<S> {
    let inst = Inst::<S>::new();
    drive(&inst, Column::StepMode);
    inst
}

/// A pointer that is not NULL but not aligned for `T` either.
fn misaligned<T>() -> *mut T {
    let p = Box::leak(Box::new([0u64; 4])) as *mut [u64; 4] as *mut u8;
    p.wrapping_add(1).cast()
}

for_each_subject!(
    pointers_and_counts,
    value_references_and_types,
    values,
    fmu_state_arguments,
    step_arguments,
    null_and_foreign_instances,
);

fn pointers_and_counts<S: Subject>() {
    let k = Cases::default();
    let inst = running::<S>();
    let c = inst.c();
    let out = vr::<S>(S::real_output());
    let input = vr::<S>(S::real_input().0);
    unsafe {
        k.refused(&inst, "fmi3GetFloat64", "valueReferences", || {
            api::get_float64::<S>(c, null(), 1, [0.0].as_mut_ptr(), 1)
        });
        k.refused(&inst, "fmi3GetFloat64", "values", || {
            api::get_float64::<S>(c, [out].as_ptr(), 1, null_mut(), 1)
        });
        k.refused(&inst, "fmi3SetFloat64", "values", || {
            api::set_float64::<S>(c, [input].as_ptr(), 1, null(), 1)
        });
        k.refused(&inst, "fmi3GetFloat64", "values", || {
            api::get_float64::<S>(c, [out].as_ptr(), 1, misaligned(), 1)
        });
        k.refused(&inst, "fmi3SetFloat64", "valueReferences", || {
            api::set_float64::<S>(c, misaligned(), 1, [1.0].as_ptr(), 1)
        });
        k.refused(&inst, "fmi3GetInt64", "values", || {
            api::get_int64::<S>(c, [out].as_ptr(), 1, misaligned(), 1)
        });
        for (n_vr, n) in [(1, 2), (2, 1), (0, 1), (1, 0)] {
            let fragment = format!("nValues = {n} differs from nValueReferences = {n_vr}");
            k.refused(&inst, "fmi3GetFloat64", &fragment, || {
                api::get_float64::<S>(c, [out, out].as_ptr(), n_vr, [0.0, 0.0].as_mut_ptr(), n)
            });
            k.refused(&inst, "fmi3SetFloat64", &fragment, || {
                api::set_float64::<S>(c, [input, input].as_ptr(), n_vr, [1.0, 1.0].as_ptr(), n)
            });
            k.refused(&inst, "fmi3GetBoolean", &fragment, || {
                api::get_boolean::<S>(c, [out, out].as_ptr(), n_vr, [0, 0].as_mut_ptr(), n)
            });
            k.refused(&inst, "fmi3GetFloat32", &fragment, || {
                api::get_none::<S, f32>(
                    F::GetFloat32,
                    "Float32",
                    c,
                    [out, out].as_ptr(),
                    n_vr,
                    [0.0f32; 2].as_mut_ptr(),
                    n,
                )
            });
        }
        k.refused(&inst, "fmi3GetBinary", "valueSizes", || {
            api::get_binary::<S>(c, [out].as_ptr(), 1, null_mut(), [null(); 1].as_mut_ptr(), 1)
        });
        k.refused(&inst, "fmi3SetDebugLogging", "categories", || {
            shared::set_debug_logging::<S>(F::SetDebugLogging, c, true, 2, null())
        });
    }
    k.report::<S>("pointers and counts");
}

fn value_references_and_types<S: Subject>() {
    let k = Cases::default();
    let inst = running::<S>();
    let unknown = fmi3::dialect::of_index(S::variables().len());
    let input = vr::<S>(S::real_input().0);
    let out = vr::<S>(S::real_output());
    let boolean = vr::<S>(S::boolean());
    let unknown_fragment = format!("unknown value reference {unknown}");
    k.refused(&inst, "fmi3GetFloat64", &unknown_fragment, || {
        inst.get_f64(&[unknown]).0
    });
    k.refused(&inst, "fmi3SetFloat64", &unknown_fragment, || {
        inst.set_f64(&[unknown], &[1.0])
    });
    k.refused(&inst, "fmi3GetBoolean", &unknown_fragment, || {
        inst.get_bool(&[unknown]).0
    });
    k.refused(&inst, "fmi3SetInt64", "4294967295", || {
        inst.set_i64(&[u32::MAX], &[1])
    });
    // A valid reference with an unknown one after it: nothing is written.
    k.refused(&inst, "fmi3SetFloat64", &unknown_fragment, || {
        inst.set_f64(&[input, unknown], &[3.0, 1.0])
    });

    // Wrong types: a Float64 to fmi3GetInt32, a Boolean to fmi3GetFloat64, a Float64 to a type
    // without variables.
    k.refused(
        &inst,
        "fmi3GetInt32",
        &format!("value reference {out} is a Float64"),
        || inst.get_i32(&[out]).0,
    );
    k.refused(
        &inst,
        "fmi3SetInt32",
        &format!("value reference {input} is a Float64"),
        || inst.set_i32(&[input], &[1]),
    );
    k.refused(
        &inst,
        "fmi3GetFloat64",
        &format!("value reference {boolean} is a Boolean"),
        || inst.get_f64(&[boolean]).0,
    );
    k.refused(
        &inst,
        "fmi3GetBoolean",
        &format!("value reference {out} is a Float64"),
        || inst.get_bool(&[out]).0,
    );
    k.refused(
        &inst,
        "fmi3GetInt64",
        &format!("value reference {out} is a Float64"),
        || inst.get_i64(&[out]).0,
    );
    k.refused(
        &inst,
        "fmi3GetUInt16",
        &format!("value reference {out} is a Float64"),
        || unsafe {
            api::get_none::<S, u16>(
                F::GetUInt16,
                "UInt16",
                inst.c(),
                [out].as_ptr(),
                1,
                [0u16].as_mut_ptr(),
                1,
            )
        },
    );
    k.refused(&inst, "fmi3GetString", "has no String variable", || unsafe {
        api::get_string::<S>(inst.c(), [out].as_ptr(), 1, [null()].as_mut_ptr(), 1)
    });
    // The independent variable: read as Float64, never written (3.0.2, 2.4.7.4).
    let (s, t) = inst.get_f64(&[fmi3::dialect::TIME]);
    assert_eq!((s, t[0].to_bits()), (Status::Ok, inst.time().to_bits()));
    k.refused(&inst, "fmi3SetFloat64", "time", || {
        inst.set_f64(&[fmi3::dialect::TIME], &[1.0])
    });
    k.refused(&inst, "fmi3GetInt32", "time", || {
        inst.get_i32(&[fmi3::dialect::TIME]).0
    });
    // An Enumeration is read and written with fmi3GetInt64 / fmi3SetInt64 only.
    if let Some((name, _)) = S::enumeration() {
        let e = vr::<S>(name);
        k.refused(
            &inst,
            "fmi3GetInt32",
            &format!("value reference {e} is an Enumeration"),
            || inst.get_i32(&[e]).0,
        );
        k.refused(
            &inst,
            "fmi3SetInt32",
            &format!("value reference {e} is an Enumeration"),
            || inst.set_i32(&[e], &[1]),
        );
    }
    if let Some((name, _)) = S::int32() {
        let i = vr::<S>(name);
        k.refused(
            &inst,
            "fmi3GetInt64",
            &format!("value reference {i} is an Int32"),
            || inst.get_i64(&[i]).0,
        );
    }
    // Outputs cannot be set.
    k.refused(&inst, "fmi3SetFloat64", S::real_output(), || {
        inst.set_f64(&[out], &[1.0])
    });
    k.report::<S>("value references and types");
}

fn values<S: Subject>() {
    let k = Cases::default();
    let inst = running::<S>();
    let input = vr::<S>(S::real_input().0);
    for bad in [f64::NAN, f64::INFINITY, -f64::INFINITY] {
        k.refused(&inst, "fmi3SetFloat64", S::real_input().0, || {
            inst.set_f64(&[input], &[bad])
        });
    }
    // The enumeration: values outside Int32, and Int32 values that are no item.
    if let Some((name, good)) = S::enumeration() {
        let e = vr::<S>(name);
        for bad in [i64::MAX, i64::MIN, i64::from(i32::MAX) + 1, 0, 4, -1] {
            k.refused(&inst, "fmi3SetInt64", name, || inst.set_i64(&[e], &[bad]));
        }
        assert_eq!(inst.set_i64(&[e], &[good]), Status::Ok);
        assert_eq!(inst.get_i64(&[e]).1, vec![good]);
    }
    // A fixed parameter in Step Mode, and a bad value of a parameter at the end of
    // initialization, named with the value.
    if let Some((name, value)) = S::int32() {
        k.refused(&inst, "fmi3SetInt32", name, || {
            inst.set_i32(&[vr::<S>(name)], &[value])
        });
    }
    k.report::<S>("values");
}

fn fmu_state_arguments<S: Subject>() {
    let k = Cases::default();
    let inst = running::<S>();
    let c = inst.c();
    let mut saved = null_mut();
    assert_eq!(inst.get_state(&mut saved), Status::Ok);
    let bytes = inst.serialize(saved);
    unsafe {
        k.refused(&inst, "fmi3SetFMUState", "NULL", || inst.set_state(null_mut()));
        k.refused(&inst, "fmi3GetFMUState", "NULL", || {
            shared::get_fmu_state::<S>(F::GetFmuState, c, null_mut())
        });
        k.refused(&inst, "fmi3FreeFMUState", "NULL", || {
            shared::free_fmu_state::<S>(F::FreeFmuState, c, null_mut())
        });
        k.refused(&inst, "fmi3SerializedFMUStateSize", "NULL", || {
            shared::serialized_fmu_state_size::<S>(F::SerializedFmuStateSize, c, saved, null_mut())
        });
        k.refused(&inst, "fmi3SerializeFMUState", "NULL", || {
            shared::serialize_fmu_state::<S>(F::SerializeFmuState, c, saved, null_mut(), bytes.len())
        });
        k.refused(&inst, "fmi3SerializeFMUState", "size", || {
            let mut buf = vec![0u8; bytes.len() - 1];
            shared::serialize_fmu_state::<S>(
                F::SerializeFmuState,
                c,
                saved,
                buf.as_mut_ptr().cast(),
                buf.len(),
            )
        });
        k.refused(&inst, "fmi3DeserializeFMUState", "NULL", || {
            let mut s = null_mut();
            shared::deserialize_fmu_state::<S>(F::DeserializeFmuState, c, null(), bytes.len(), &mut s)
        });
        k.refused(&inst, "fmi3DeserializeFMUState", "NULL", || {
            shared::deserialize_fmu_state::<S>(
                F::DeserializeFmuState,
                c,
                bytes.as_ptr().cast(),
                bytes.len(),
                null_mut(),
            )
        });
    }
    let mut s = null_mut();
    k.refused(&inst, "fmi3DeserializeFMUState", "", || {
        inst.deserialize(&bytes[..bytes.len() / 2], &mut s)
    });
    assert!(s.is_null());
    // A state of another FMU is not one of this FMU.
    let other = Inst::<S::Foreign>::new();
    let mut foreign = null_mut();
    assert_eq!(other.get_state(&mut foreign), Status::Ok);
    k.refused(&inst, "fmi3SetFMUState", "not a live state of this FMU", || {
        inst.set_state(foreign)
    });
    k.refused(&inst, "fmi3FreeFMUState", "not a live state of this FMU", || {
        inst.free_state(&mut foreign)
    });
    let foreign_bytes = other.serialize(foreign);
    k.refused(&inst, "fmi3DeserializeFMUState", "", || {
        inst.deserialize(&foreign_bytes, &mut s)
    });
    assert!(s.is_null());
    assert_eq!(other.free_state(&mut foreign), Status::Ok);
    assert_eq!(inst.free_state(&mut saved), Status::Ok);
    k.report::<S>("FMU state arguments");
}

fn step_arguments<S: Subject>() {
    let k = Cases::default();
    let inst = running::<S>();
    let t = inst.time();
    for h in [0.0, -0.0, -0.1, f64::NAN, f64::INFINITY] {
        k.refused(&inst, "fmi3DoStep", "communicationStepSize", || inst.step(t, h));
    }
    for bad_t in [t + 0.5, t - 1e-6, 0.0, f64::NAN, f64::INFINITY] {
        k.refused(&inst, "fmi3DoStep", "currentCommunicationPoint", || {
            inst.step(bad_t, S::H)
        });
    }
    let c = inst.c();
    let (mut b1, mut b2, mut b3, mut reached) = (7u8, 7u8, 7u8, f64::NAN);
    unsafe {
        k.refused(&inst, "fmi3DoStep", "eventHandlingNeeded", || {
            api::do_step::<S>(c, t, S::H, 1, null_mut(), &mut b2, &mut b3, &mut reached)
        });
        k.refused(&inst, "fmi3DoStep", "terminateSimulation", || {
            api::do_step::<S>(c, t, S::H, 1, &mut b1, null_mut(), &mut b3, &mut reached)
        });
        k.refused(&inst, "fmi3DoStep", "earlyReturn", || {
            api::do_step::<S>(c, t, S::H, 1, &mut b1, &mut b2, null_mut(), &mut reached)
        });
        k.refused(&inst, "fmi3DoStep", "lastSuccessfulTime", || {
            api::do_step::<S>(c, t, S::H, 1, &mut b1, &mut b2, &mut b3, null_mut())
        });
        k.refused(&inst, "fmi3DoStep", "lastSuccessfulTime", || {
            api::do_step::<S>(c, t, S::H, 1, &mut b1, &mut b2, &mut b3, misaligned())
        });
    }
    assert_eq!((b1, b2, b3), (7, 7, 7), "a refused step wrote its out-arguments");
    // Past the stop time.
    let stop = 10.0 * S::H;
    let inst = Inst::<S>::new();
    inst.init(0.0, Some(stop));
    k.refused(&inst, "fmi3DoStep", "stopTime", || inst.step(0.0, 15.0 * S::H));
    assert_eq!(inst.step(0.0, stop), Status::Ok);
    k.report::<S>("step arguments");
}

/// NULL and foreign instances are refused by every function (nothing to log to), and a
/// foreign instance is left untouched, not even freed. (A freed instance is not tried: reading
/// freed memory is undefined behaviour in the test itself; the layer clears the instance's tag
/// before it frees it.)
fn null_and_foreign_instances<S: Subject>() {
    let other = Inst::<S::Foreign>::new();
    other.init(0.0, None);
    other.take();
    let before = other.peek();
    let (mut b, mut t) = (0u8, 0.0);
    for c in [null_mut(), other.c()] {
        unsafe {
            assert_eq!(
                api::do_step::<S>(c, 0.0, S::H, 1, &mut b, &mut b, &mut b, &mut t),
                Status::Error
            );
            assert_eq!(shared::reset::<S>(F::Reset, c), Status::Error);
            assert_eq!(shared::terminate::<S>(F::Terminate, c), Status::Error);
            assert_eq!(api::get_float64::<S>(c, null(), 0, null_mut(), 0), Status::Error);
            assert_eq!(api::refused::<S>(c, F::EnterEventMode), Status::Error);
            let mut s = null_mut();
            assert_eq!(
                shared::get_fmu_state::<S>(F::GetFmuState, c, &mut s),
                Status::Error
            );
            assert!(s.is_null());
            shared::free_instance::<S>(c);
        }
    }
    assert!(other.records().is_empty(), "{:?}", other.records());
    assert!(other.peek() == before);
    assert_eq!(other.step(0.0, <S::Foreign as Subject>::H), Status::Ok);
}
