//! Tests of the plant's exact derivatives against independent truths: central finite differences of the model's values, the FMU's own outputs, the unit-seed and transpose identities, and the measured sparsity.

use super::*;
use crate::tests::grasp_pose;
use fmu_core::testing::{get, initialized, step, vr};
use fmu_core::Instance;
use nalgebra::SMatrix;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Open01};
use std::f64::consts::PI;

/// A plant at the paper's grasp pose with the load grasped or not, noise on (the defaults).
fn instance(grasp: bool, sigma: f64) -> Instance<Plant> {
    let pose = grasp_pose();
    let mut params = vec![
        ("grasp".to_string(), if grasp { 1.0 } else { 0.0 }),
        ("noise.sigma".to_string(), sigma),
    ];
    params.extend((0..4).map(|i| (format!("theta0[{}]", i + 1), pose[i])));
    initialized::<Plant>(0.0, &params)
}

fn plant(grasp: bool) -> Plant {
    instance(grasp, 5.0).core().model().clone()
}

/// A uniform draw on (lo, hi).
fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    let u: f64 = Open01.sample(rng);
    lo + (hi - lo) * u
}

/// Puts `plant` at a random state and inputs, its load acceleration a_x of the sign `ax_sign`
/// and at least 0.5 m/s^2 away from the kink at 0 (the finite-difference steps below move it by
/// 1e-5 at most, so they never cross it).
fn randomize(plant: &mut Plant, rng: &mut ChaCha8Rng, ax_sign: f64) {
    for i in 0..4 {
        plant.x[i] = uniform(rng, -PI, PI);
        plant.x[4 + i] = uniform(rng, -3.0, 3.0);
        plant.input.u[i] = uniform(rng, -60.0, 60.0);
        plant.input.w_ext[i] = uniform(rng, -10.0, 10.0);
    }
    plant.x[8] = ax_sign * uniform(rng, 0.5, 8.0);
    plant.x[9] = uniform(rng, -8.0, 8.0);
}

/// The four kinds of point: free (either sign of a_x), grasped with a_x > 0 and with a_x < 0.
const CASES: [(bool, f64); 4] = [(false, 1.0), (false, -1.0), (true, 1.0), (true, -1.0)];

/// Central difference of the unknowns' values along `seed` with step `h`.
fn central_difference(plant: &Plant, t: f64, seed: &[f64; KNOWNS], h: f64) -> [f64; UNKNOWNS] {
    let k = plant.known_values();
    let plus: [f64; KNOWNS] = std::array::from_fn(|i| k[i] + h * seed[i]);
    let minus: [f64; KNOWNS] = std::array::from_fn(|i| k[i] - h * seed[i]);
    let (fp, fm) = (
        plant.unknowns(plant.held_at(t), &plus),
        plant.unknowns(plant.held_at(t), &minus),
    );
    std::array::from_fn(|r| (fp[r] - fm[r]) / (2.0 * h))
}

// The step: a central difference errs by h^2 |f'''| / 6 (truncation) plus about eps |f| / h
// (rounding), smallest at h = (3 eps)^(1/3) = 8.7e-6 for a function and derivatives of order one
// along a seed of unit size; the knowns here are of order 1 to 60, the seeds' elements at most 1.
const FD_STEP: f64 = 8.7e-6;

/// A seed whose elements are of either sign and of sizes 0.5 to 1: every known contributes (a
/// near-zero element would leave a row's derivative smaller than the differences' rounding).
fn random_seed(rng: &mut ChaCha8Rng) -> [f64; KNOWNS] {
    std::array::from_fn(|_| {
        let size = uniform(rng, 0.5, 1.0);
        if uniform(rng, -1.0, 1.0) < 0.0 {
            -size
        } else {
            size
        }
    })
}

/// The error of `fd` against the exact `ad`, each row relative to the size of the terms that make
/// its directional derivative, sum_k |J_rk seed_k| (what the rounding of the differences scales
/// with), or 1e-3 where all are zero.
fn relative_errors(
    j: &Jacobian,
    seed: &[f64; KNOWNS],
    ad: &[f64; UNKNOWNS],
    fd: &[f64; UNKNOWNS],
) -> [f64; UNKNOWNS] {
    std::array::from_fn(|r| {
        let terms: f64 = (0..KNOWNS).map(|c| (j[r][c] * seed[c]).abs()).sum();
        (ad[r] - fd[r]).abs() / terms.max(1e-3)
    })
}

#[test]
fn directional_derivatives_match_central_differences_at_random_points() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    for (grasp, sign) in CASES {
        let mut p = plant(grasp);
        let mut worst = (0.0, String::new());
        for n in 0..1000 {
            randomize(&mut p, &mut rng, sign);
            let t = uniform(&mut rng, 0.0, 5.0);
            let seed = random_seed(&mut rng);
            let ad = p.directional_derivative(t, &seed);
            let fd = central_difference(&p, t, &seed, FD_STEP);
            let err = relative_errors(&p.jacobian(t), &seed, &ad, &fd);
            for (r, e) in err.iter().enumerate() {
                if *e > worst.0 {
                    worst = (
                        *e,
                        format!(
                            "{} at point {n}",
                            Unknown::from_index(r).map_or_else(String::new, |u| u.name())
                        ),
                    );
                }
            }
        }
        eprintln!(
            "grasped {grasp}, a_x sign {sign}: largest relative error {:.2e} ({})",
            worst.0, worst.1
        );
        assert!(
            worst.0 < 1e-6,
            "grasped {grasp}, a_x sign {sign}: {:e} in {}",
            worst.0,
            worst.1
        );
    }
}

#[test]
fn jacobian_columns_are_the_unit_directional_derivatives_and_the_adjoint_its_transpose() {
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    for (grasp, sign) in CASES {
        let mut p = plant(grasp);
        for _ in 0..50 {
            randomize(&mut p, &mut rng, sign);
            let t = uniform(&mut rng, 0.0, 5.0);
            let j = p.jacobian(t);
            let columns: Vec<[f64; UNKNOWNS]> = (0..KNOWNS)
                .map(|c| {
                    let mut e = [0.0; KNOWNS];
                    e[c] = 1.0;
                    p.directional_derivative(t, &e)
                })
                .collect();
            for (c, column) in columns.iter().enumerate() {
                for r in 0..UNKNOWNS {
                    // The same operations on each direction: the same bits.
                    assert_eq!(j[r][c].to_bits(), column[r].to_bits(), "row {r}, column {c}");
                }
            }
            // J^T v, column by column from the directional derivatives: (J^T v)_c = v . (J e_c).
            let v: [f64; UNKNOWNS] = std::array::from_fn(|_| uniform(&mut rng, -1.0, 1.0));
            let adjoint = p.adjoint_derivative(t, &v);
            for c in 0..KNOWNS {
                let by_columns: f64 = (0..UNKNOWNS).map(|r| columns[c][r] * v[r]).sum();
                let size: f64 = (0..UNKNOWNS).map(|r| (columns[c][r] * v[r]).abs()).sum();
                assert!(
                    (adjoint[c] - by_columns).abs() <= 1e-14 * size.max(1.0),
                    "column {c}"
                );
            }
            // And the adjoint identity v . (J s) = (J^T v) . s for a random seed.
            let s: [f64; KNOWNS] = std::array::from_fn(|_| uniform(&mut rng, -1.0, 1.0));
            let js = p.directional_derivative(t, &s);
            let lhs: f64 = (0..UNKNOWNS).map(|r| v[r] * js[r]).sum();
            let rhs: f64 = (0..KNOWNS).map(|c| adjoint[c] * s[c]).sum();
            let size: f64 = (0..UNKNOWNS).map(|r| (v[r] * js[r]).abs()).sum();
            assert!((lhs - rhs).abs() <= 1e-12 * size.max(1.0), "{lhs} vs {rhs}");
        }
    }
}

#[test]
fn declared_dependencies_are_the_measured_sparsity_pattern() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let mut structural = [[false; KNOWNS]; UNKNOWNS];
    for grasp in [false, true] {
        let mut p = plant(grasp);
        let mut measured = [[false; KNOWNS]; UNKNOWNS];
        for n in 0..400 {
            randomize(&mut p, &mut rng, if n % 2 == 0 { 1.0 } else { -1.0 });
            let j = p.jacobian(uniform(&mut rng, 0.0, 5.0));
            for r in 0..UNKNOWNS {
                for c in 0..KNOWNS {
                    measured[r][c] |= j[r][c] != 0.0;
                }
            }
        }
        for unknown in Unknown::all() {
            for known in Known::all() {
                let (r, c) = (unknown.index().unwrap_or(0), known.index().unwrap_or(0));
                assert_eq!(
                    depends(unknown, known, grasp),
                    measured[r][c],
                    "grasped {grasp}: d {} / d {}",
                    unknown.name(),
                    known.name()
                );
                structural[r][c] |= measured[r][c];
            }
        }
    }
    for unknown in Unknown::all() {
        for known in Known::all() {
            let (r, c) = (unknown.index().unwrap_or(0), known.index().unwrap_or(0));
            assert_eq!(depends_structurally(unknown, known), structural[r][c]);
        }
    }
}

#[test]
fn unknown_values_are_the_fmus_outputs_and_the_integrators_derivatives() {
    for grasp in [false, true] {
        let mut inst = instance(grasp, 5.0);
        for (name, value) in [("u[1]", 7.0), ("u[4]", -3.0), ("w_ext[2]", 1.5)] {
            fmu_core::testing::set(&mut inst, name, value);
        }
        let h = 1e-3;
        for k in 0..20 {
            step(&mut inst, k as f64 * h, h);
        }
        let t = 20.0 * h;
        let p = inst.core().model().clone();
        let values = p.unknown_values(t);
        for unknown in Unknown::all() {
            let r = unknown.index().unwrap_or(0);
            match unknown {
                Unknown::Derivative(_) => {}
                _ => assert_eq!(
                    values[r].to_bits(),
                    get(&mut inst, &unknown.name()).to_bits(),
                    "{}",
                    unknown.name()
                ),
            }
        }
        let seg = Segment::new(
            p.load_mass(t),
            &p.input.u,
            &p.noise_at(t),
            &p.input.w_ext,
            p.p.load_t_f,
        );
        let dx = p.derivatives(&p.x, &seg);
        assert_eq!(values[..STATES], dx[..], "the derivatives the integrator steps");
        // The dual evaluation computes the same values beside its derivatives.
        let k = p.known_values();
        let duals: [Dual<2>; KNOWNS] = std::array::from_fn(|i| Dual::new(k[i], [1.0, -0.5]));
        for (d, v) in p.unknowns(p.held_at(t), &duals).iter().zip(values) {
            assert_eq!(d.re.to_bits(), v.to_bits());
        }
    }
}

#[test]
fn names_and_indices_are_the_fmus_variables_one_to_one() {
    for (i, known) in Known::all().enumerate() {
        assert_eq!(known.index(), Some(i));
        assert_eq!(Known::from_name(&known.name()), Some(known));
        vr::<Plant>(&known.name());
    }
    for (i, unknown) in Unknown::all().enumerate() {
        assert_eq!(unknown.index(), Some(i));
        assert_eq!(Unknown::from_name(&unknown.name()), Some(unknown));
        if let Unknown::Derivative(s) = unknown {
            assert_eq!(unknown.name(), format!("der({})", Known::State(s).name()));
        } else {
            vr::<Plant>(&unknown.name());
        }
    }
    assert_eq!(Known::all().count(), KNOWNS);
    assert_eq!(Unknown::all().count(), UNKNOWNS);
    assert_eq!(Known::State(STATES).index(), None);
    assert_eq!(Unknown::W(4).index(), None);
    assert_eq!(Known::from_index(KNOWNS), None);
    assert_eq!(Unknown::from_index(UNKNOWNS), None);
    // Only the names the table writes: no near miss resolves.
    for name in [
        "u[0]",
        "u[5]",
        "u[01]",
        "u[+1]",
        "u[1",
        "u1]",
        "w_ext[]",
        "der(u[1])",
        "der(theta[1]",
    ] {
        assert_eq!(Known::from_name(name), None, "{name}");
    }
    for name in [
        "w[0]",
        "w[5]",
        "der()",
        "der(F1)",
        "der(der(theta[1]))",
        "f1",
        "load.z",
        "tip3.x",
    ] {
        assert_eq!(Unknown::from_name(name), None, "{name}");
    }
    assert_eq!(Known::from_name("der(theta[1])"), None);
}

/// Eigenvalues sorted by real part, then imaginary part.
fn eigenvalues(a: &SMatrix<f64, STATES, STATES>) -> Vec<nalgebra::Complex<f64>> {
    let mut e: Vec<_> = a.complex_eigenvalues().iter().copied().collect();
    e.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    e
}

#[test]
fn state_jacobian_eigenvalues_at_the_grasped_pose_at_rest_are_those_of_finite_differences() {
    // The paper's grasped pose at rest, no torque and no noise: a_x = 0 sits on the kink of the
    // force law, where the model takes its a_x >= 0 branch; the finite differences of the a_x
    // column are therefore one-sided from above (second order, (-3 f0 + 4 f1 - f2) / 2h), the
    // others central.
    let p = instance(true, 0.0).core().model().clone();
    assert!(p.grasped() && p.x[4..].iter().all(|v| *v == 0.0));
    let t = 0.0;
    let j = p.jacobian(t);
    let exact = SMatrix::<f64, STATES, STATES>::from_fn(|r, c| j[r][c]);
    let h = FD_STEP;
    let k = p.known_values();
    let at = |c: usize, d: f64| {
        let mut kk = k;
        kk[c] += d;
        p.unknowns(p.held_at(t), &kk)
    };
    let mut fd = SMatrix::<f64, STATES, STATES>::zeros();
    for c in 0..STATES {
        let column: [f64; STATES] = if c == 8 {
            let (f0, f1, f2) = (at(c, 0.0), at(c, h), at(c, 2.0 * h));
            std::array::from_fn(|r| (-3.0 * f0[r] + 4.0 * f1[r] - f2[r]) / (2.0 * h))
        } else {
            let (fp, fm) = (at(c, h), at(c, -h));
            std::array::from_fn(|r| (fp[r] - fm[r]) / (2.0 * h))
        };
        for r in 0..STATES {
            fd[(r, c)] = column[r];
        }
    }
    let (e_exact, e_fd) = (eigenvalues(&exact), eigenvalues(&fd));
    eprintln!("eigenvalues at rest, grasped: {e_exact:?}");
    let radius = e_exact.iter().map(|e| e.norm()).fold(0.0, f64::max);
    for (a, b) in e_exact.iter().zip(&e_fd) {
        assert!(
            (a - b).norm() <= 1e-6 * a.norm().max(1.0),
            "{a} vs {b} (spectral radius {radius})"
        );
    }
}
