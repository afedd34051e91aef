//! Instances in different threads are independent: no state is shared between them.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::*;

const STEPS: usize = 1000;
const THREADS: usize = 8;

#[test]
fn threads_give_the_serial_results() {
    let serial = run(&scenario_instance::<PointMass>(), 0..STEPS);
    let results: Vec<Vec<Outputs>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..THREADS)
            .map(|_| s.spawn(|| run(&scenario_instance::<PointMass>(), 0..STEPS)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (i, r) in results.iter().enumerate() {
        assert!(*r == serial, "thread {i} differs from the serial run");
    }
}

/// Two model types in parallel, one of which panics, do not disturb each other.
#[test]
fn a_panic_in_one_thread_leaves_the_others_alone() {
    let serial = run(&scenario_instance::<PointMass>(), 0..STEPS);
    let results: Vec<Vec<Outputs>> = std::thread::scope(|s| {
        let panicking = s.spawn(|| {
            for _ in 0..50 {
                let inst = Inst::<OtherMass>::new();
                drive(&inst, fmi2::state::State::Fatal);
            }
        });
        let handles: Vec<_> = (0..3)
            .map(|_| s.spawn(|| run(&scenario_instance::<PointMass>(), 0..STEPS)))
            .collect();
        panicking.join().unwrap();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for r in &results {
        assert!(*r == serial);
    }
}
