//! FMI 3.0 instances in different threads are independent: each gives the lone instance's
//! values bit for bit, also beside a thread whose instances panic into fmi3Fatal.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::*;
use fmu_core::Status;
use fmu_plant::Plant;

const STEPS: usize = 300;
const THREADS: usize = 6;

/// The plant driven by a constant torque: the bits of theta[1] and F1 after each step.
fn plant_run() -> Vec<[u64; 2]> {
    let inst = Inst::<Plant>::new();
    inst.init(0.0, None);
    assert_eq!(inst.set_f64(&[vr::<Plant>("u[1]")], &[2.0]), Status::Ok);
    let outs = [vr::<Plant>("theta[1]"), vr::<Plant>("F1")];
    (0..STEPS)
        .map(|k| {
            assert_eq!(inst.step(k as f64 * Plant::H, Plant::H), Status::Ok);
            let (s, v) = inst.get_f64(&outs);
            assert_eq!(s, Status::Ok);
            [v[0].to_bits(), v[1].to_bits()]
        })
        .collect()
}

#[test]
fn threads_give_the_lone_instance_results() {
    let lone = plant_run();
    let results: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..THREADS).map(|_| s.spawn(plant_run)).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (i, r) in results.iter().enumerate() {
        assert!(*r == lone, "thread {i} differs from the lone run");
    }
}

#[test]
fn a_panic_in_one_thread_leaves_the_others_alone() {
    let lone = plant_run();
    let results: Vec<_> = std::thread::scope(|s| {
        let panicking = s.spawn(|| {
            for _ in 0..50 {
                let inst = Inst::<Toy3>::new();
                drive(&inst, Column::Fatal);
            }
        });
        let handles: Vec<_> = (0..3).map(|_| s.spawn(plant_run)).collect();
        panicking.join().unwrap();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for r in &results {
        assert!(*r == lone);
    }
}
