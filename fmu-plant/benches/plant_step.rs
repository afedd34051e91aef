//! One 1e-4 s plant step through the FMI layer (`fmi2::Instance::do_step`, the code behind
//! fmi2DoStep), before and after the grasp, with the paper's defaults (noise on).

use criterion::{criterion_group, criterion_main, Criterion};
use fmi2::{Fmu, Instance, Log, Model};
use fmu_plant::Plant;
use std::hint::black_box;

static FMU: Fmu<Plant> = Fmu::new();

fn vr(name: &str) -> u32 {
    Plant::variables()
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_default() as u32
}

fn instance(grasp: bool) -> Instance<Plant> {
    let guid = FMU.guid().unwrap_or_default();
    let mut inst = Instance::<Plant>::new(guid, Log::silent());
    let ok = inst.setup_experiment(None, 0.0, None).is_ok()
        && inst.enter_initialization_mode().is_ok()
        && inst.set_boolean(&[vr("grasp")], &[grasp]).is_ok()
        && inst.set_real(&[vr("u[1]"), vr("u[3]")], &[5.0, -5.0]).is_ok()
        && inst.exit_initialization_mode().is_ok();
    assert!(ok, "initialization failed");
    inst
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
