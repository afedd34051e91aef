//! A directional or adjoint derivative that the model refuses writes nothing into the host's
//! sensitivity array and changes nothing, in both interfaces, in Initialization Mode too.
//!
//! Found by the fuzz target fmi3_me_call_sequence (its input kept in
//! fuzz/regressions/fmi3_me_call_sequence/): a seed of f64::MAX, finite and so accepted, gives
//! a derivative that is not finite, which the plant refuses, but it had already written the
//! sensitivities into the array it was given, which was the host's; and the adjoint, a sum of
//! such products, returned them as fmi3OK. In Initialization Mode the refused call also kept the
//! initial model it had computed first.

// Test code: a failed unwrap or expect is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::*;
use fmi3::api;
use fmu_core::{Model, Status};
use fmu_plant::Plant;

/// The plant's state derivatives and continuous states, as value references.
fn jacobian() -> (Vec<u32>, Vec<u32>) {
    let vars = Plant::variables();
    let vr = |i: usize| fmi3::dialect::of_index(i);
    let unknowns = (0..vars.len())
        .filter(|&i| vars[i].derivative_of.is_some())
        .map(vr)
        .collect();
    let knowns = vars.iter().filter_map(|v| v.derivative_of).map(vr).collect();
    (unknowns, knowns)
}

/// Both Jacobian functions with a seed of f64::MAX on every entry: refused (the product is not
/// finite), with the sensitivity array as it was and the instance unchanged.
fn refused_untouched(inst: &Inst<Plant>) {
    let (unknowns, knowns) = jacobian();
    for adjoint in [false, true] {
        let (n_seed, n_out) = if adjoint {
            (unknowns.len(), knowns.len())
        } else {
            (knowns.len(), unknowns.len())
        };
        let seed = vec![f64::MAX; n_seed];
        let mut out = vec![f64::NAN; n_out];
        let j = api::Jacobian {
            unknowns: (unknowns.as_ptr(), unknowns.len()),
            knowns: (knowns.as_ptr(), knowns.len()),
            seed: (seed.as_ptr(), seed.len()),
            sensitivity: (out.as_mut_ptr(), out.len()),
        };
        let before = inst.fingerprint();
        // SAFETY: a live instance; arrays of the lengths passed.
        let status = unsafe {
            if adjoint {
                api::get_adjoint_derivative::<Plant>(inst.c(), j)
            } else {
                api::get_directional_derivative::<Plant>(inst.c(), j)
            }
        };
        assert_eq!(status, Status::Error, "adjoint {adjoint}: {:?}", inst.records());
        assert!(
            out.iter().all(|v| v.is_nan()),
            "adjoint {adjoint}: refused, but wrote {out:?}"
        );
        assert!(
            inst.fingerprint() == before,
            "adjoint {adjoint}: the instance changed"
        );
        let messages = inst.take();
        assert!(
            messages
                .iter()
                .any(|r| r.status == Status::Error && r.message.contains("derivative")),
            "adjoint {adjoint}: {messages:?}"
        );
    }
}

#[test]
fn a_refused_derivative_writes_nothing_in_model_exchange() {
    let inst = Inst::<Plant>::model_exchange();
    drive_me(&inst, MeColumn::ContinuousTimeMode);
    refused_untouched(&inst);
}

#[test]
fn a_refused_derivative_writes_nothing_in_co_simulation() {
    let inst = Inst::<Plant>::new();
    inst.init(0.0, None);
    refused_untouched(&inst);
}

/// In Initialization Mode the derivatives are those of the model brought up to date, which a
/// refused call must not keep.
#[test]
fn a_refused_derivative_in_initialization_mode_changes_nothing() {
    let me = Inst::<Plant>::model_exchange();
    drive_me(&me, MeColumn::InitializationMode);
    refused_untouched(&me);
    let cs = Inst::<Plant>::new();
    assert_eq!(cs.enter(0.0, None), Status::Ok);
    refused_untouched(&cs);
}
