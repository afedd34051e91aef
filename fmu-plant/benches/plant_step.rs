//! One 1e-4 s plant step through the FMI layer (`fmu_core::Instance::do_step`, the code behind
//! fmi2DoStep), before and after the grasp, with the paper's defaults (noise on).

use criterion::{criterion_group, criterion_main, Criterion};
use fmu_core::testing::initialized;
use fmu_core::Instance;
use fmu_plant::Plant;
use std::hint::black_box;

/// An instance initialized at t = 0, the load grasped or not, two joints driven.
fn instance(grasp: bool) -> Instance<Plant> {
    let grasp = if grasp { 1.0 } else { 0.0 };
    initialized(0.0, &[("grasp", grasp), ("u[1]", 5.0), ("u[3]", -5.0)])
}

fn bench(c: &mut Criterion) {
    let h = 1e-4;
    for (name, grasp) in [
        ("plant doStep 1e-4 s, free arms", false),
        ("plant doStep 1e-4 s, load grasped", true),
    ] {
        let mut inst = instance(grasp);
        let mut t = 0.0;
        let mut k = 0u64;
        c.bench_function(name, |b| {
            b.iter(|| {
                // Restart periodically so the run stays in the physical regime being measured.
                if k == 20_000 {
                    inst = instance(grasp);
                    k = 0;
                    t = 0.0;
                }
                let r = inst.do_step(black_box(t), black_box(h));
                debug_assert!(r.is_ok());
                k += 1;
                t = k as f64 * h;
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
