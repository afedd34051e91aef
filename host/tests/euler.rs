//! The host's Model Exchange import of both versions and its Euler loop (`fmu_host::euler`)
//! against a toy ME FMU in C, as FMI 2.0 and as FMI 3.0 (`tests/toy/`, compiled here with the
//! system's C compiler: Linux only): x' = -x from 1, a state event where x falls through 0.995,
//! a time event at t = 0.0105 that doubles x. The truth is the same explicit Euler recurrence
//! written out here, with the step cut at the time event, bit for bit; the events handled are
//! the two the toy has.

#![cfg(target_os = "linux")]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};

use fmu_host::euler::Euler;
use fmu_host::{fmi2, fmi3, Error, Fmu, ModelExchange, Slave, Version};

/// The toy FMU built into a scratch directory, removed at the end of the test.
struct Toy(PathBuf);

impl Toy {
    fn build(version: Version, name: &str) -> Toy {
        let here = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("toy");
        let dir =
            std::env::temp_dir().join(format!("fmu-host-toy-{name}-{version:?}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let (so, description, source) = match version {
            Version::Fmi2 => (
                fmi2::binary_path(&dir, "ToyMe"),
                "modelDescription.xml",
                "toy_me.c",
            ),
            Version::Fmi3 => (
                fmi3::binary_path(&dir, "ToyMe"),
                "modelDescription3.xml",
                "toy_me3.c",
            ),
        };
        std::fs::create_dir_all(so.parent().unwrap()).unwrap();
        std::fs::copy(here.join(description), dir.join("modelDescription.xml")).unwrap();
        let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
        let status = std::process::Command::new(cc)
            .args(["-std=gnu11", "-shared", "-fPIC", "-O1", "-w", "-o"])
            .arg(&so)
            .arg(here.join(source))
            .status()
            .unwrap();
        assert!(status.success(), "the toy FMU did not compile");
        Toy(dir)
    }
}

impl Drop for Toy {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

const H: f64 = 1e-3;
const TIME_EVENT: f64 = 0.0105;

/// The toy's x after each of `steps` Euler steps of `H`, with the step cut at the time event and
/// x doubled there.
fn truth(steps: usize) -> Vec<(f64, f64)> {
    let (mut t, mut x, mut pending) = (0.0f64, 1.0f64, true);
    let mut out = Vec::new();
    for _ in 0..steps {
        let mut end = t + H;
        let event = pending && TIME_EVENT <= end;
        if event {
            end = TIME_EVENT;
        }
        let dx = -x;
        x += (end - t) * dx;
        t = end;
        if event {
            x *= 2.0;
            pending = false;
        }
        out.push((t, x));
    }
    out
}

fn euler_equals_the_recurrence<L: Fmu>() {
    let toy = Toy::build(L::VERSION, "euler");
    let lib = L::load(&toy.0).unwrap();
    assert!(lib.has_model_exchange());
    let mut inst = lib.instantiate_model_exchange("toy").unwrap();
    let counts = (
        inst.number_of_continuous_states().unwrap(),
        inst.number_of_event_indicators().unwrap(),
    );
    assert_eq!(counts, (1, 1));
    let mut euler = Euler::initialize(&mut inst, 0.0, None).unwrap();
    assert_eq!(
        (euler.x.clone(), euler.next_event_time),
        (vec![1.0], Some(TIME_EVENT))
    );
    let expected = truth(30);
    for (k, (t, x)) in expected.iter().enumerate() {
        euler.step(&mut inst, H).unwrap();
        assert_eq!(
            (euler.time.to_bits(), euler.x[0].to_bits()),
            (t.to_bits(), x.to_bits()),
            "step {k}: {euler:?}, expected t = {t}, x = {x}"
        );
        assert_eq!(inst.get_real(&[1]).unwrap()[0].to_bits(), x.to_bits());
    }
    // The state event (x through 0.995 in the sixth step) and the time event; no more announced.
    assert_eq!((euler.events, euler.next_event_time), (2, None));
    // A master's event: nothing changes.
    euler.event(&mut inst, |_| Ok(())).unwrap();
    assert_eq!(
        (euler.events, euler.x[0].to_bits()),
        (3, expected[29].1.to_bits())
    );
}

fn refusals_name_the_call<L: Fmu>(instantiate_co_simulation: &str) {
    let toy = Toy::build(L::VERSION, "refusals");
    let lib = L::load(&toy.0).unwrap();
    // Co-Simulation: the toy returns NULL.
    let Err(Error::Call { function, .. }) = lib.instantiate("cs") else {
        panic!("a Co-Simulation instance of an ME-only FMU")
    };
    assert_eq!(function, instantiate_co_simulation);
    let mut inst = lib.instantiate_model_exchange("toy").unwrap();
    inst.initialize(0.0, None).unwrap();
    let Err(Error::Call { function, .. }) = inst.set_continuous_states(&[1.0, 2.0]) else {
        panic!("two states into a toy of one")
    };
    assert_eq!(&function[4..], "SetContinuousStates");
    let Err(e) = inst.get_derivatives(&mut []) else {
        panic!("no derivatives into a toy of one state")
    };
    assert_eq!(e.status(), Some(fmu_host::Status::Error));
}

#[test]
fn fmi2_euler_over_the_toy_equals_the_recurrence_bit_for_bit_with_both_events() {
    euler_equals_the_recurrence::<fmi2::Library>();
}

#[test]
fn fmi3_euler_over_the_toy_equals_the_recurrence_bit_for_bit_with_both_events() {
    euler_equals_the_recurrence::<fmi3::Library>();
}

#[test]
fn fmi2_the_toy_refuses_what_it_lacks_and_the_host_says_which_call() {
    refusals_name_the_call::<fmi2::Library>("fmi2Instantiate");
}

#[test]
fn fmi3_the_toy_refuses_what_it_lacks_and_the_host_says_which_call() {
    refusals_name_the_call::<fmi3::Library>("fmi3InstantiateCoSimulation");
}
