//! The `fmi3_deserialize` target's driver: bytes into fmi3DeserializeFMUState on a live
//! instance, built as the FMI 2.0 target builds them (`crate::fmi2::deserialize::build`) around the
//! FMI 3.0 instantiationToken.
//!
//! The instance must be unchanged whatever the bytes; only the layer's own bytes pass without a
//! recomputed checksum; an accepted state serializes back to a canonical form, restores to
//! exactly itself, steps (or refuses the step, or, crafted, ends in the layer's guard) and
//! resets.

use std::ptr::null_mut;

use fmu_core::call::State as Core;
use fmu_core::testing::white_box::{encoded, instance, peek};
use fmu_core::{Model, Status};
use fmi3::testing::{Inst, Recorded};

use crate::fmi2::deserialize::{build, crafted, steppable};
use crate::input::Input;
use crate::model_panic::{panics_caught_by_the_layer, strict};

pub fn deserialize<M: Model>(data: &[u8]) {
    let mut input = Input::new(data);
    let mode = input.byte();
    let steps = input.byte() % 4;
    let token = fmi3::testing::token::<M>();
    let inst = Inst::<M>::with_logging(false);
    inst.init(0.0, None);
    for k in 0..steps {
        assert_eq!(inst.step(f64::from(k) * 1e-3, 1e-3), Status::Ok);
    }
    let c = inst.c();
    // SAFETY (every white-box read): a live instance, no call running.
    let real = unsafe { encoded::<M>(c) };
    let crafted = crafted(mode);
    let bytes = build(mode, &mut input, &token, &real);
    let before = unsafe { peek::<M>(c) };
    let mut state = null_mut();
    let status = inst.deserialize(&bytes, &mut state);
    assert!(
        unsafe { peek::<M>(c) } == before,
        "fmi3DeserializeFMUState changed the instance"
    );
    match status {
        Status::Ok => assert!(!state.is_null()),
        Status::Error => {
            assert!(state.is_null(), "a refused state was stored");
            assert!(!inst.errors().is_empty(), "refused without a message");
            return;
        }
        other => panic!("fmi3DeserializeFMUState returned {other:?}"),
    }
    if !crafted {
        assert!(bytes == real, "damaged bytes were accepted as a state");
    }
    // One state, one encoding: what is accepted serializes back to a form that reads back to
    // itself (postcard takes over-long varints, so a crafted state may come back shorter).
    let again = inst.serialize(state);
    if again != bytes {
        let mut state2 = null_mut();
        assert_eq!(
            inst.deserialize(&again, &mut state2),
            Status::Ok,
            "a re-serialized state is refused"
        );
        assert!(inst.serialize(state2) == again, "serialization is not canonical");
        assert_eq!(inst.free_state(&mut state2), Status::Ok);
    }
    assert_eq!(inst.set_state(state), Status::Ok);
    assert!(
        unsafe { encoded::<M>(c) } == again,
        "the restored instance differs from the state"
    );
    let core = unsafe { instance::<M>(c) }.core();
    let (t, s) = (core.time(), core.state());
    let status = if !steppable::<M>(core.model()) {
        Status::Error
    } else if crafted && !strict() {
        panics_caught_by_the_layer(|| inst.step(t, 1e-3))
    } else {
        inst.step(t, 1e-3)
    };
    if s != Core::StepComplete {
        assert_eq!(status, Status::Error, "fmi3DoStep allowed in {s:?}");
    }
    if status == Status::Fatal {
        // A crafted state can hold what the model never produces itself: the layer's guard
        // catches the panic, the instance is Fatal, only fmi3FreeInstance is accepted.
        assert!(!strict(), "a crafted state made the model panic (fmi3DoStep returned fmi3Fatal)");
        assert_eq!(inst.core_state(), Core::Fatal);
        assert_eq!(inst.reset(), Status::Error);
        let other = Inst::<M>::with_logging(false);
        assert_eq!(other.free_state(&mut state), Status::Ok);
    } else {
        assert_eq!(inst.reset(), Status::Ok);
        assert_eq!(inst.free_state(&mut state), Status::Ok);
    }
}
