//! The plant's exact derivatives side by side: one evaluation of the derivatives and outputs, one directional derivative, the full Jacobian by dual numbers and by central finite differences.

use criterion::{criterion_group, criterion_main, Criterion};
use fmu_core::testing::{initialized, step};
use fmu_plant::sensitivity::{Jacobian, KNOWNS, UNKNOWNS};
use fmu_plant::Plant;
use std::hint::black_box;

/// The plant 0.2 s into a grasped motion under constant torques (noise on): a state off the
/// rest point, moving, the contact forces on their a_x branch of the moment.
fn moving_grasped_plant() -> (Plant, f64) {
    let mut inst = initialized::<Plant>(0.0, &[("grasp", 1.0), ("u[1]", 5.0), ("u[3]", -5.0)]);
    let h = 1e-3;
    for k in 0..200 {
        step(&mut inst, k as f64 * h, h);
    }
    (inst.core().model().clone(), 200.0 * h)
}

/// The Jacobian by central differences of the values, 2 x 18 evaluations, each step scaled to
/// its known's size (the cube root of the machine epsilon times 1 + |x|).
fn finite_difference_jacobian(plant: &Plant, t: f64) -> Jacobian {
    let k = plant.known_values();
    let mut j = [[0.0; KNOWNS]; UNKNOWNS];
    for c in 0..KNOWNS {
        let h = 6e-6 * (1.0 + k[c].abs());
        let (mut plus, mut minus) = (k, k);
        plus[c] += h;
        minus[c] -= h;
        let (fp, fm) = (plant.unknowns_at(t, &plus), plant.unknowns_at(t, &minus));
        for r in 0..UNKNOWNS {
            j[r][c] = (fp[r] - fm[r]) / (plus[c] - minus[c]);
        }
    }
    j
}

fn bench(c: &mut Criterion) {
    let (plant, t) = moving_grasped_plant();
    let seed: [f64; KNOWNS] = std::array::from_fn(|i| if i % 3 == 0 { 1.0 } else { -0.5 });
    c.bench_function("plant derivatives and outputs, one f64 evaluation", |b| {
        b.iter(|| black_box(&plant).unknown_values(black_box(t)))
    });
    c.bench_function("plant directional derivative (Dual<1>)", |b| {
        b.iter(|| black_box(&plant).directional_derivative(black_box(t), black_box(&seed)))
    });
    c.bench_function("plant Jacobian 33x18 by dual numbers (Dual<18>)", |b| {
        b.iter(|| black_box(&plant).jacobian(black_box(t)))
    });
    c.bench_function("plant Jacobian 33x18 by 18 directional derivatives", |b| {
        b.iter(|| {
            let p = black_box(&plant);
            (0..KNOWNS)
                .map(|i| {
                    let mut e = [0.0; KNOWNS];
                    e[i] = 1.0;
                    p.directional_derivative(t, &e)[0]
                })
                .sum::<f64>()
        })
    });
    c.bench_function(
        "plant Jacobian 33x18 by central differences (36 evaluations)",
        |b| b.iter(|| finite_difference_jacobian(black_box(&plant), black_box(t))),
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
