//! FMU states: saving and restoring reproduce a run bit for bit, serialized states survive a
//! trip through bytes and into another instance, bad bytes are refused; and fmi2Reset.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::ptr::null_mut;

use common::*;
use fmi2::ffi::FmuState;
use fmi2::state::State;
use fmi2::Status;

const STEPS: usize = 100;
const SAVE_AT: usize = 40;

fn reference() -> Vec<Outputs> {
    let inst = scenario_instance::<PointMass>();
    run(&inst, 0..STEPS)
}

#[test]
fn get_and_set_restore_a_run_bit_for_bit() {
    let expected = reference();
    let inst = scenario_instance::<PointMass>();
    let mut out = run(&inst, 0..SAVE_AT);
    let mut saved = null_mut();
    assert_eq!(inst.get_state(&mut saved), Status::Ok);
    out.extend(run(&inst, SAVE_AT..STEPS));
    assert_eq!(out, expected, "a saved state must not disturb the run");

    assert_eq!(inst.set_state(saved), Status::Ok);
    assert_eq!(inst.state(), State::StepComplete);
    assert_eq!(run(&inst, SAVE_AT..STEPS), expected[SAVE_AT..]);

    // The state can be restored more than once, also after the instance was terminated.
    assert_eq!(inst.terminate(), Status::Ok);
    assert_eq!(inst.set_state(saved), Status::Ok);
    assert_eq!(run(&inst, SAVE_AT..STEPS), expected[SAVE_AT..]);

    assert_eq!(inst.free_state(&mut saved), Status::Ok);
    assert!(saved.is_null(), "fmi2FreeFMUstate sets the pointer to NULL");
}

#[test]
fn serialized_states_restore_bit_for_bit_in_any_instance() {
    let expected = reference();
    let inst = scenario_instance::<PointMass>();
    run(&inst, 0..SAVE_AT);
    let mut saved = null_mut();
    assert_eq!(inst.get_state(&mut saved), Status::Ok);
    let bytes = inst.serialize(saved);
    assert_eq!(inst.free_state(&mut saved), Status::Ok);
    run(&inst, SAVE_AT..STEPS);

    // Back into the same instance.
    let mut restored = null_mut();
    assert_eq!(inst.deserialize(&bytes, &mut restored), Status::Ok);
    assert_eq!(inst.set_state(restored), Status::Ok);
    assert_eq!(run(&inst, SAVE_AT..STEPS), expected[SAVE_AT..]);
    assert_eq!(inst.free_state(&mut restored), Status::Ok);

    // Into a fresh instance, which then continues the run as the original did.
    let second = Inst::<PointMass>::new();
    let mut s = null_mut();
    assert_eq!(second.deserialize(&bytes, &mut s), Status::Ok);
    assert_eq!(
        second.state(),
        State::Instantiated,
        "deserializing does not change the instance"
    );
    assert_eq!(second.set_state(s), Status::Ok);
    assert_eq!(second.state(), State::StepComplete);
    assert_eq!(second.serialize(s), bytes, "serialize(deserialize(b)) == b");
    assert_eq!(second.free_state(&mut s), Status::Ok);
    assert_eq!(run(&second, SAVE_AT..STEPS), expected[SAVE_AT..]);
    // Its messages still go to its own logger.
    assert_eq!(second.step(99.0, 0.1), Status::Error);
    assert_eq!(second.errors().len(), 1);
    assert!(inst.errors().is_empty());
}

#[test]
fn get_into_an_existing_state_overwrites_it() {
    let inst = scenario_instance::<PointMass>();
    run(&inst, 0..10);
    let mut s = null_mut();
    assert_eq!(inst.get_state(&mut s), Status::Ok);
    let at10 = inst.serialize(s);
    run(&inst, 10..20);
    let at20 = inst.snapshot();
    assert_eq!(inst.get_state(&mut s), Status::Ok);
    assert!(!s.is_null());
    assert_eq!(inst.serialize(s), at20);
    assert_ne!(at10, at20);
    run(&inst, 20..30);
    assert_eq!(inst.set_state(s), Status::Ok);
    assert_eq!(inst.snapshot(), at20);
    assert_eq!(inst.free_state(&mut s), Status::Ok);
    assert!(s.is_null());
}

/// A tiny deterministic generator, so that the "random" bytes are the same in every run.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

/// Deserializing `bytes` is refused with a message containing `fragment`, and neither the
/// instance nor an existing state passed in changes.
fn refused(inst: &Inst<PointMass>, existing: &mut FmuState, bytes: &[u8], fragment: &str, what: &str) {
    let before = inst.fingerprint();
    let kept = *existing;
    let kept_bytes = inst.serialize(kept);
    inst.take();
    assert_eq!(inst.deserialize(bytes, existing), Status::Error, "{what}");
    let errors = inst.errors();
    assert_eq!(errors.len(), 1, "{what}: {errors:?}");
    assert!(
        errors[0].starts_with("fmi2DeSerializeFMUstate: ") && errors[0].contains(fragment),
        "{what}: expected \"{fragment}\" in {errors:?}"
    );
    assert_eq!(*existing, kept, "{what}");
    assert_eq!(
        inst.serialize(kept),
        kept_bytes,
        "{what}: the existing state changed"
    );
    assert!(inst.fingerprint() == before, "{what}: the instance changed");
    // A NULL slot stays NULL.
    let mut none = null_mut();
    assert_eq!(inst.deserialize(bytes, &mut none), Status::Error, "{what}");
    assert!(none.is_null(), "{what}");
}

#[test]
fn bad_bytes_are_refused() {
    let inst = scenario_instance::<PointMass>();
    run(&inst, 0..25);
    let good = inst.snapshot();
    run(&inst, 25..30);
    let mut existing = null_mut();
    assert_eq!(inst.get_state(&mut existing), Status::Ok);
    let mut cases = 0;

    for n in 0..good.len() {
        cases += 1;
        refused(&inst, &mut existing, &good[..n], "", &format!("truncated to {n}"));
    }
    for extra in [&[0u8][..], &[1, 2, 3], &[0; 64]] {
        cases += 1;
        let mut b = good.clone();
        b.extend_from_slice(extra);
        refused(&inst, &mut existing, &b, "after its end", "extended");
    }
    for bit in 0..good.len() * 8 {
        cases += 1;
        let mut b = good.clone();
        b[bit / 8] ^= 1 << (bit % 8);
        refused(&inst, &mut existing, &b, "", &format!("bit {bit} flipped"));
    }
    let mut rng = XorShift(0x9E37_79B9_7F4A_7C15);
    for trial in 0..200 {
        cases += 1;
        let len = (rng.next() % (2 * good.len() as u64)) as usize;
        let mut b: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
        // Half of them keep the format tag, to get past the first check.
        if trial % 2 == 0 && b.len() >= 10 {
            b[..10].copy_from_slice(&good[..10]);
        }
        refused(&inst, &mut existing, &b, "", &format!("random bytes #{trial}"));
    }
    // The version after this layer's, with the checksum made right.
    cases += 1;
    let mut b = good.clone();
    b[10..14].copy_from_slice(&(fmu_core::snapshot::FORMAT_VERSION + 1).to_le_bytes());
    let n = b.len();
    let crc = crc32fast::hash(&b[..n - 4]);
    b[n - 4..].copy_from_slice(&crc.to_le_bytes());
    refused(&inst, &mut existing, &b, "version 3", "wrong version");

    // Well-formed bytes of an instance in a state no FMU state may hold (Fatal, or a step in
    // progress). White box: the payload starts with the FMI state as a postcard enum index.
    let guid_len = u32::from_le_bytes(good[14..18].try_into().unwrap()) as usize;
    let payload = 18 + guid_len + 8;
    assert_eq!(
        good[payload], 2,
        "StepComplete is variant 2 of fmi2::state::State"
    );
    for (variant, name) in [(8u8, "Fatal"), (3, "StepInProgress")] {
        cases += 1;
        let mut b = good.clone();
        b[payload] = variant;
        let n = b.len();
        let crc = crc32fast::hash(&b[..n - 4]);
        b[n - 4..].copy_from_slice(&crc.to_le_bytes());
        refused(&inst, &mut existing, &b, &format!("in state {name}"), name);
    }

    // A state of another FMU (another model type).
    cases += 1;
    let other = Inst::<OtherMass>::new();
    drive(&other, State::StepComplete);
    refused(&inst, &mut existing, &other.snapshot(), "GUID", "other FMU");
    // ... and of the same model with another interface (a start value changed).
    cases += 1;
    let heavy = Inst::<PointMassHeavy>::new();
    drive(&heavy, State::StepComplete);
    refused(&inst, &mut existing, &heavy.snapshot(), "GUID", "other GUID");

    // The good bytes still work.
    let mut s = null_mut();
    assert_eq!(inst.deserialize(&good, &mut s), Status::Ok);
    assert_eq!(inst.set_state(s), Status::Ok);
    assert_eq!(inst.snapshot(), good);
    assert_eq!(inst.free_state(&mut s), Status::Ok);
    assert_eq!(inst.free_state(&mut existing), Status::Ok);
    println!("deserialization: {cases} bad inputs refused");
}

#[test]
fn serialize_needs_room() {
    let inst = running_instance();
    let mut s = null_mut();
    assert_eq!(inst.get_state(&mut s), Status::Ok);
    let good = inst.serialize(s);
    for size in [0, 1, good.len() / 2, good.len() - 1] {
        let mut buf = vec![0xA5u8; good.len() + 8];
        inst.take();
        let status = unsafe {
            fmi2::api::serialize_fmu_state::<PointMass>(
                fmi2::state::Function::SerializeFmuState,
                inst.c(),
                s,
                buf.as_mut_ptr().cast(),
                size,
            )
        };
        assert_eq!(status, Status::Error, "size {size}");
        let e = inst.errors();
        assert!(
            e.len() == 1 && e[0].contains(&format!("size = {size} is too small")),
            "{e:?}"
        );
        assert!(buf.iter().all(|&b| b == 0xA5), "size {size}: bytes written");
    }
    // More room than needed is fine; only the state's bytes are written.
    let mut buf = vec![0xA5u8; good.len() + 8];
    let status = unsafe {
        fmi2::api::serialize_fmu_state::<PointMass>(
            fmi2::state::Function::SerializeFmuState,
            inst.c(),
            s,
            buf.as_mut_ptr().cast(),
            buf.len(),
        )
    };
    assert_eq!(status, Status::Ok);
    assert_eq!(&buf[..good.len()], &good[..]);
    assert!(buf[good.len()..].iter().all(|&b| b == 0xA5));
    assert_eq!(inst.free_state(&mut s), Status::Ok);
}

fn running_instance() -> Inst<PointMass> {
    let inst = Inst::<PointMass>::new();
    drive(&inst, State::StepComplete);
    inst
}

/// States taken in every state where that is allowed restore that state.
#[test]
fn states_from_every_state_restore_it() {
    for state in REACHABLE {
        if state == State::Fatal {
            continue;
        }
        let inst = Inst::<PointMass>::new();
        drive(&inst, state);
        let expected = inst.snapshot();
        let mut s = null_mut();
        assert_eq!(inst.get_state(&mut s), Status::Ok);
        assert_eq!(inst.reset(), Status::Ok);
        assert_eq!(inst.set_state(s), Status::Ok, "{state:?}");
        assert_eq!(inst.state(), state);
        assert_eq!(inst.snapshot(), expected);
        assert_eq!(inst.free_state(&mut s), Status::Ok);
    }
}

#[test]
fn reset_gives_a_new_run_identical_to_a_fresh_instance() {
    let expected = reference();
    let fresh = Inst::<PointMass>::new();
    let fresh_bytes = fresh.snapshot();

    let inst = Inst::<PointMass>::new();
    assert_eq!(inst.setup(1.0, Some(9.0)), Status::Ok);
    assert_eq!(inst.enter(), Status::Ok);
    assert_eq!(
        inst.set_real(&[vr::M, vr::C, vr::GAIN, vr::X0], &[3.0, 0.9, 0.7, 2.0]),
        Status::Ok
    );
    assert_eq!(inst.set_integer(&[vr::SUBSTEPS, vr::METHOD], &[9, 1]), Status::Ok);
    assert_eq!(inst.exit(), Status::Ok);
    for k in 0..20 {
        assert_eq!(inst.set_real(&[vr::F], &[force(k)]), Status::Ok);
        assert_eq!(inst.step(1.0 + k as f64 * 0.1, 0.1), Status::Ok);
    }
    assert_eq!(inst.terminate(), Status::Ok);

    assert_eq!(inst.reset(), Status::Ok);
    assert_eq!(inst.state(), State::Instantiated);
    assert_eq!(inst.snapshot(), fresh_bytes, "reset == freshly instantiated");
    // Instantiated again: reading is not allowed yet, setting up is.
    assert_eq!(inst.get_real(&[vr::X]).0, Status::Error);
    assert_eq!(inst.setup(0.0, None), Status::Ok);
    assert_eq!(inst.enter(), Status::Ok);
    // Parameters are back at their start values (written here from the table, not read from
    // the layer).
    assert_eq!(
        inst.get_real(&[vr::M, vr::C, vr::GAIN, vr::X0, vr::F]),
        (Status::Ok, vec![1.0, 0.5, 1.0, 0.1, 0.0])
    );
    assert_eq!(
        inst.get_integer(&[vr::SUBSTEPS, vr::METHOD]),
        (Status::Ok, vec![4, 2])
    );
    assert_eq!(inst.get_boolean(&[vr::FAIL]), (Status::Ok, vec![0]));
    assert_eq!(
        inst.set_real(&[vr::M, vr::C, vr::X0], &[1.5, 0.3, -0.2]),
        Status::Ok
    );
    assert_eq!(inst.set_integer(&[vr::METHOD], &[3]), Status::Ok);
    assert_eq!(inst.exit(), Status::Ok);
    assert_eq!(run(&inst, 0..STEPS), expected);

    // Reset works from every state but Fatal, each time giving a fresh instance.
    for state in REACHABLE {
        if state == State::Fatal {
            continue;
        }
        let inst = Inst::<PointMass>::new();
        drive(&inst, state);
        assert_eq!(inst.reset(), Status::Ok, "reset in {state:?}");
        assert_eq!(inst.snapshot(), fresh_bytes, "reset in {state:?}");
    }
}
