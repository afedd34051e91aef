//! The deserialize target's driver: bytes into fmi2DeSerializeFMUstate on a live instance.
//!
//! The bytes come as given, framed with the layer's header and checksum, or as edits of a real
//! state.

use std::ffi::{c_char, CString};
use std::ptr::{null, null_mut};

use fmi2::api;
use fmi2::ffi::FmuState;
use fmi2::state::{Function, State};
use fmi2::testing::instantiate_raw;
use fmi2::testing::white_box::{encoded, instance, state_of};
use fmu_core::{Kind, Model, Status};
use fmu_host::logger::Environment;

use crate::fmi2::host::{callbacks, check_messages};
use crate::input::Input;
use crate::model_panic::{panics_caught_by_the_layer, report_model_panic, strict};

/// The deserialize harness: bytes into fmi2DeSerializeFMUstate on an initialized instance.
///
/// The first byte chooses how the bytes are built: as given (almost always refused: the layer's
/// checksum and GUID stand in the way), as the payload of a correctly framed and checksummed
/// state (so the fuzzer reaches the decoding of the instance core itself), or as edits to a real
/// state, reframed. Whatever happens the instance must be unchanged, and an accepted state must
/// be usable: it can be set, serialized back to the same bytes, stepped (or the step refused
/// cleanly) and reset.
pub fn deserialize<M: Model>(data: &[u8]) {
    let mut input = Input::new(data);
    let mode = input.byte();
    let steps = input.byte() % 4;
    let guid = fmi2::testing::guid::<M>();
    let env = Environment::new("fmu", false, None);
    let cb = callbacks(&env, true);
    // SAFETY (for every api call and white-box read below): valid pointers and a live
    // instance, no call running during a read.
    unsafe {
        let c = instantiate_raw::<M>(c"fmu".as_ptr(), 1, guid.as_ptr(), null(), &cb, false);
        assert!(!c.is_null());
        assert_eq!(api::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), Status::Ok);
        assert_eq!(api::enter_initialization_mode::<M>(c), Status::Ok);
        assert_eq!(api::exit_initialization_mode::<M>(Function::ExitInitializationMode, c), Status::Ok);
        for k in 0..steps {
            assert_eq!(api::do_step::<M>(c, f64::from(k) * 1e-3, 1e-3, 1), Status::Ok);
        }
        let real = encoded::<M>(c);
        let crafted = crafted(mode);
        let bytes = build(mode, &mut input, &guid, &real);
        let before = encoded::<M>(c);
        let mut state: FmuState = null_mut();
        let status =
            api::deserialize_fmu_state::<M>(Function::DeSerializeFmuState, c, bytes.as_ptr() as *const c_char, bytes.len(), &mut state);
        assert!(
            encoded::<M>(c) == before,
            "fmi2DeSerializeFMUstate changed the instance"
        );
        check_messages(&env, &env.messages_since(0));
        match status {
            Status::Ok => assert!(!state.is_null()),
            Status::Error => assert!(state.is_null(), "a refused state was stored"),
            other => panic!("fmi2DeSerializeFMUstate returned {other:?}"),
        }
        if !crafted && status == Status::Ok {
            // Without a recomputed checksum only the layer's own bytes get through.
            assert!(bytes == real, "damaged bytes were accepted as a state");
        }
        if status == Status::Ok {
            let mut size = 0;
            assert_eq!(
                api::serialized_fmu_state_size::<M>(Function::SerializedFmuStateSize, c, state, &mut size),
                Status::Ok
            );
            let mut again = vec![0u8; size];
            assert_eq!(
                api::serialize_fmu_state::<M>(Function::SerializeFmuState, c, state, again.as_mut_ptr() as *mut c_char, size),
                Status::Ok
            );
            // One state, one encoding: what is accepted serializes back to the same bytes.
            // postcard takes over-long varints, so a crafted state may re-serialize shorter; the
            // re-serialized form is canonical: it reads back to itself.
            if again != bytes {
                let mut state2: FmuState = null_mut();
                let s2 = api::deserialize_fmu_state::<M>(Function::DeSerializeFmuState, 
                    c,
                    again.as_ptr() as *const c_char,
                    again.len(),
                    &mut state2,
                );
                assert_eq!(s2, Status::Ok, "a re-serialized state is refused");
                let mut again2 = vec![0u8; size];
                assert_eq!(
                    api::serialize_fmu_state::<M>(Function::SerializeFmuState, c, state2, again2.as_mut_ptr() as *mut c_char, size),
                    Status::Ok
                );
                assert!(again2 == again, "serialization is not canonical");
                assert_eq!(api::free_fmu_state::<M>(Function::FreeFmuState, c, &mut state2), Status::Ok);
            }
            assert_eq!(api::set_fmu_state::<M>(Function::SetFmuState, c, state), Status::Ok);
            assert!(
                encoded::<M>(c) == again,
                "the restored instance differs from the state"
            );
            let core = instance::<M>(c).core();
            let (t, s) = (core.time(), core.state());
            let seq = env.count();
            let status = if !steppable::<M>(core.model()) {
                Status::Error
            } else if crafted && !strict() {
                panics_caught_by_the_layer(|| api::do_step::<M>(c, t, 1e-3, 1))
            } else {
                api::do_step::<M>(c, t, 1e-3, 1)
            };
            if !Function::DoStep.allowed_in(s) {
                assert_eq!(status, Status::Error);
            }
            if status == Status::Fatal {
                // A crafted state can hold what the model never produces itself; a panic the
                // model then hits must end in the layer's guard: logged, the instance Fatal,
                // everything but fmi2FreeInstance refused.
                let logged = env.messages_since(seq);
                assert!(
                    logged.iter().any(|m| m.status == fmu_host::Status::Fatal),
                    "fmi2Fatal without a message"
                );
                assert_eq!(state_of::<M>(c), State::Fatal);
                assert_eq!(api::reset::<M>(Function::Reset, c), Status::Error);
                assert!(!strict(), "a crafted state made the model panic: {logged:?}");
                report_model_panic(&logged);
                // Only a live instance frees states: a second one, as the first is Fatal.
                let c2 = instantiate_raw::<M>(c"fmu".as_ptr(), 1, guid.as_ptr(), null(), &cb, false);
                assert_eq!(api::free_fmu_state::<M>(Function::FreeFmuState, c2, &mut state), Status::Ok);
                api::free_instance::<M>(c2);
            } else {
                assert_eq!(api::reset::<M>(Function::Reset, c), Status::Ok);
                assert_eq!(api::free_fmu_state::<M>(Function::FreeFmuState, c, &mut state), Status::Ok);
            }
        }
        api::free_instance::<M>(c);
    }
}

/// Whether the bytes of `mode` are framed with a recomputed checksum (so that they may be
/// accepted without being the layer's own).
pub(crate) fn crafted(mode: u8) -> bool {
    matches!(mode % 4, 1 | 2)
}

/// The bytes to deserialize, by `mode`: the input as given, the input framed as a state of
/// `guid`, the payload of `real` edited and framed, or `real` edited.
pub(crate) fn build(mode: u8, input: &mut Input, guid: &CString, real: &[u8]) -> Vec<u8> {
    let mut edit = |mut bytes: Vec<u8>| {
        while !input.is_empty() {
            let at = (input.byte() as usize) << 8 | input.byte() as usize;
            let n = bytes.len().max(1);
            match input.byte() % 4 {
                0 => bytes.truncate(at % (n + 1)),
                1 => bytes.insert(at % (bytes.len() + 1), input.byte()),
                _ => {
                    if let Some(x) = bytes.get_mut(at % n) {
                        *x = input.byte();
                    }
                }
            }
        }
        bytes
    };
    match mode % 4 {
        0 => input.rest().to_vec(),
        1 => frame(guid, input.rest()),
        2 => frame(guid, &edit(payload_of(real).to_vec())),
        _ => edit(real.to_vec()),
    }
}

/// Whether a step of 1e-3 s costs what it normally does: every Real parameter with a positive
/// start value is within three decades of it (see [`crate::pools::PARAMETER_FACTORS`]).
pub(crate) fn steppable<M: Model>(model: &M) -> bool {
    M::variables().iter().all(|v| match (&v.kind, v.causality) {
        (
            Kind::Real {
                start: Some(s), get, ..
            },
            model_description::Causality::Parameter,
        ) if *s > 0.0 => {
            let x = get(model, v.index);
            x >= s * 1e-3 && x <= s * 1e3
        }
        _ => true,
    })
}

/// The layer's framing (fmu_core::snapshot) around `payload`, with the right checksum.
fn frame(guid: &CString, payload: &[u8]) -> Vec<u8> {
    let guid = guid.as_bytes();
    let mut out = Vec::with_capacity(payload.len() + guid.len() + 30);
    out.extend_from_slice(fmu_core::snapshot::MAGIC);
    out.extend_from_slice(&fmu_core::snapshot::FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid);
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

/// The payload of a framed state (empty if the bytes are too short to hold one).
fn payload_of(bytes: &[u8]) -> &[u8] {
    let guid_len = bytes
        .get(14..18)
        .map_or(0, |b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
    let start = 18 + guid_len + 8;
    bytes.get(start..bytes.len().saturating_sub(4)).unwrap_or(&[])
}
