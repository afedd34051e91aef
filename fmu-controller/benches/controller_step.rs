//! One 1e-4 s controller step through the FMI layer (`fmu_core::Instance::do_step`, the code behind
//! fmi2DoStep) for each law, in the approach (from t = 1 s) and in the transport (from t = 3 s),
//! with the paper's gains (Gamma = 70 for SMC_sign), fed measured angles and rates that follow
//! the reference a little behind, as the closed loop's do.

use criterion::{criterion_group, criterion_main, Criterion};
use fmu_controller::{Controller, Law};
use fmu_core::testing::{initialized, vr};
use fmu_core::{Core, Instance};
use std::hint::black_box;

/// The value references of the four-element arrays `names`, in order.
fn arrays(names: &[&str]) -> Vec<u32> {
    names
        .iter()
        .flat_map(|p| (1..=4).map(move |j| vr::<Controller>(&format!("{p}[{j}]"))))
        .collect()
}

/// An instance initialized at `start`, with `law` set through the Instance API.
fn instance(law: Law, start: f64) -> Instance<Controller> {
    let gamma = if law == Law::SmcSign { 70.0 } else { 1000.0 };
    let mut values = vec![("law".to_string(), f64::from(law as i32))];
    values.extend((1..=4).map(|j| (format!("Gamma[{j}]"), gamma)));
    initialized(start, &values)
}

/// The reference angles and rates (theta_ref, omega_ref) of the `steps` samples after `start`.
fn reference(law: Law, start: f64, h: f64, steps: u64) -> Vec<[f64; 8]> {
    let mut probe = instance(law, start);
    let outputs = arrays(&["theta_ref", "omega_ref"]);
    let inputs = arrays(&["theta", "omega"]);
    (0..steps)
        .map(|k| {
            let mut r = [0.0; 8];
            let ok = probe.do_step(start + k as f64 * h, h).is_ok()
                && probe.get_real(&outputs, &mut r).is_ok()
                && probe.set_real(&inputs, &r).is_ok();
            assert!(ok, "probe run failed");
            r
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let h = 1e-4;
    // Restored (a copy of plain data, no allocation) every so many steps, so that the run stays
    // in the phase being measured.
    const WINDOW: u64 = 2_000;
    // The measured angles lag the reference by about what the closed loop's do (its largest
    // errors are a few mrad), so the law sees the errors it works with.
    const LAG: f64 = 2e-3;
    let inputs = arrays(&["theta", "omega"]);
    for (law, law_name) in [(Law::Pid, "PID"), (Law::Smc, "SMC"), (Law::SmcSign, "SMC_sign")] {
        for (phase, start) in [("approach", 1.0), ("transport", 3.0)] {
            let measured: Vec<[f64; 8]> = reference(law, start, h, WINDOW)
                .iter()
                .map(|r| r.map(|v| v - LAG))
                .collect();
            let mut inst = instance(law, start);
            let origin: Core<Controller> = inst.save();
            let mut k = 0u64;
            let name = format!("controller doStep 1e-4 s, {law_name}, {phase}");
            c.bench_function(&name, |b| {
                b.iter(|| {
                    if k == WINDOW {
                        inst.restore(&origin);
                        k = 0;
                    }
                    // Set as a master sets them, then the step (the set is a few ns of it).
                    let ok = inst.set_real(&inputs, &measured[k as usize]).is_ok();
                    let t = start + k as f64 * h;
                    let r = inst.do_step(black_box(t), black_box(h));
                    debug_assert!(ok && r.is_ok());
                    k += 1;
                })
            });
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
