//! Physics tests of the plant: each compares the model with a truth computed independently of it
//! (first-principles kinetic energy, energy balance, finite differences, the paper's equations
//! written out, a fine reference run, the noise generator itself).

use super::*;
use crate::dynamics::Segment;
use fmu_core::call::State;
use fmu_core::testing::{configured, get, get_elements, initialized, set, step, DEFAULTS};
use fmu_core::{Instance, Kind, Log, Status};
use nalgebra::SMatrix;
use planar_arm::Elbow;
use std::f64::consts::{FRAC_PI_2, PI};

type Params = Vec<(String, f64)>;

/// Scalar parameters and inputs by name.
fn named(values: &[(&str, f64)]) -> Params {
    values.iter().map(|&(n, v)| (n.to_string(), v)).collect()
}

/// The elements `name[1]`..`name[4]`.
fn array(name: &str, values: [f64; 4]) -> Params {
    (0..4)
        .map(|i| (format!("{name}[{}]", i + 1), values[i]))
        .collect()
}

fn get_w(inst: &mut Instance<Plant>) -> [f64; 4] {
    get_elements(inst, "w")
}

fn model(inst: &Instance<Plant>) -> &Plant {
    inst.core().model()
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn max_abs(a: &[f64]) -> f64 {
    a.iter().map(|x| x.abs()).fold(0.0, f64::max)
}

/// Composite Simpson rule over equally spaced samples (an even number of intervals).
fn simpson(f: &[f64], h: f64) -> f64 {
    assert!(f.len() % 2 == 1, "Simpson needs an even number of intervals");
    let n = f.len() - 1;
    let inner: f64 = f[1..n]
        .iter()
        .enumerate()
        .map(|(i, v)| if i % 2 == 0 { 4.0 * v } else { 2.0 * v })
        .sum();
    (f[0] + f[n] + inner) * h / 3.0
}

/// The paper's grasp pose: tips at (0.1, 1.5) and (-0.1, 1.5), by the arm crate's inverse
/// kinematics on the paper's elbow branches, continuous with the initial angles.
pub(crate) fn grasp_pose() -> [f64; 4] {
    let inst = initialized::<Plant>(0.0, DEFAULTS);
    let arms = model(&inst).arms();
    let ik = |a: usize, target: [f64; 2], elbow, near: [f64; 2]| {
        arms[a]
            .inverse_kinematics(&Vector2::from(target), elbow, &Vector2::from(near))
            .unwrap_or_else(|e| panic!("grasp pose of arm {}: {e}", a + 1))
    };
    let q1 = ik(0, [0.1, 1.5], Elbow::Positive, [0.0, FRAC_PI_2]);
    let q2 = ik(1, [-0.1, 1.5], Elbow::Negative, [PI, -FRAC_PI_2]);
    [q1[0], q1[1], q2[0], q2[1]]
}

/// Forward kinematics written out from the parameters (Eqs. 7-8 without the load offset).
fn tip_of(p: &Parameters, arm: usize, q: [f64; 2]) -> [f64; 2] {
    let (la, lb) = (p.links.length[2 * arm], p.links.length[2 * arm + 1]);
    let base = if arm == 0 { 0.5 * p.d2 } else { -0.5 * p.d2 };
    [
        base + la * q[0].cos() + lb * (q[0] + q[1]).cos(),
        la * q[0].sin() + lb * (q[0] + q[1]).sin(),
    ]
}

/// The contact terms of the right-hand sides of the paper's Eqs. (3)-(6), written out.
fn paper_contact_torques(p: &Parameters, th: &[f64], f: &ContactForces) -> [f64; 4] {
    let [l1, l2, l3, l4] = p.links.length;
    let (s1, c1, s12, c12) = (
        th[0].sin(),
        th[0].cos(),
        (th[0] + th[1]).sin(),
        (th[0] + th[1]).cos(),
    );
    let (s3, c3, s34, c34) = (
        th[2].sin(),
        th[2].cos(),
        (th[2] + th[3]).sin(),
        (th[2] + th[3]).cos(),
    );
    [
        -f.f1 * (l1 * s1 + l2 * s12) - f.fs_y * (l1 * c1 + l2 * c12),
        -f.f1 * l2 * s12 - f.fs_y * l2 * c12,
        f.f2 * (l3 * s3 + l4 * s34) - f.fs_y * (l3 * c3 + l4 * c34),
        f.f2 * l4 * s34 - f.fs_y * l4 * c34,
    ]
}

/// Links with a different value for every parameter, so a mix-up of indices shows.
fn odd_links() -> Params {
    let mut p = array("m", [1.3, 0.7, 1.9, 0.45]);
    p.extend(array("I", [0.11, 0.05, 0.17, 0.031]));
    p.extend(array("L", [1.1, 0.8, 0.95, 1.2]));
    p.extend(array("k", [0.6, 0.35, 0.4, 0.7]));
    p.extend(named(&[("d2", 0.9)]));
    p
}

// 1. Mass matrix.

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_is_the_kinetic_energy_of_the_links() {
    for params in [Params::new(), odd_links()] {
        let inst = initialized::<Plant>(0.0, &params);
        let plant = model(&inst);
        let mut worst: f64 = 0.0;
        for a in 0..2 {
            let arm = &plant.arms()[a];
            let (ma, mb) = (plant.p.links.mass[2 * a], plant.p.links.mass[2 * a + 1]);
            let (ia, ib) = (plant.p.links.inertia[2 * a], plant.p.links.inertia[2 * a + 1]);
            let (la, ka, kb) = (
                plant.p.links.length[2 * a],
                plant.p.links.com[2 * a],
                plant.p.links.com[2 * a + 1],
            );
            for i in 0..=40 {
                for j in 0..=40 {
                    let q = Vector2::new(-PI + PI * i as f64 / 20.0, -PI + PI * j as f64 / 20.0);
                    let m = arm.mass_matrix(&Pose::new(&q));
                    assert_eq!(m[(0, 1)], m[(1, 0)], "asymmetric M at {q:?}");
                    let eig = m.symmetric_eigen().eigenvalues;
                    assert!(eig.min() > 0.0, "M not positive definite at {q:?}: {eig}");
                    // 1/2 qd^T M qd against the links' kinetic energy from their centre-of-mass
                    // velocities and spins, for two independent rate vectors (fixes all of M).
                    for qd in [Vector2::new(1.0, 0.0), Vector2::new(0.3, -1.7)] {
                        let (s1, c1, s12, c12) =
                            (q[0].sin(), q[0].cos(), (q[0] + q[1]).sin(), (q[0] + q[1]).cos());
                        let w12 = qd[0] + qd[1];
                        let va = Vector2::new(-ka * s1, ka * c1) * qd[0];
                        let vb =
                            Vector2::new(-la * s1, la * c1) * qd[0] + Vector2::new(-kb * s12, kb * c12) * w12;
                        let t = 0.5 * (ma * va.norm_squared() + ia * qd[0] * qd[0])
                            + 0.5 * (mb * vb.norm_squared() + ib * w12 * w12);
                        let e = (0.5 * qd.dot(&(m * qd)) - t).abs() / t;
                        worst = worst.max(e);
                    }
                }
            }
        }
        assert!(worst < 1e-13, "kinetic energy mismatch {worst:e}");
    }
}

// 2. Energy balance.

/// Runs `t_end` in communication steps `h` and returns the samples of (T, integrand) at every
/// communication point, the integrand given by `power`.
fn energy_samples(
    params: &[(String, f64)],
    t_end: f64,
    h: f64,
    power: impl Fn(&Plant) -> f64,
) -> (Vec<f64>, Vec<f64>) {
    let mut inst = initialized::<Plant>(0.0, params);
    let n = (t_end / h).round() as usize;
    let mut te = vec![model(&inst).kinetic_energy()];
    let mut pw = vec![power(model(&inst))];
    for k in 0..n {
        step(&mut inst, k as f64 * h, h);
        te.push(model(&inst).kinetic_energy());
        pw.push(power(model(&inst)));
    }
    (te, pw)
}

// The quadrature sets the step: the friction power of the fastest mode (|lambda| about 390/s
// at the initial pose) decays like exp(-785 t), for which composite Simpson's relative error is
// about (785 h)^4 / 180: 2e-7 at h = 1e-4, 8e-10 at h = 2.5e-5. Measured at 2.5e-5: 5.4e-10, of
// which RK4's own energy error is about a tenth (the rest stays with h_max ten times smaller).
// The tolerance 3e-9 leaves a factor of 5; a 1 % error in one friction coefficient fails it.
const ENERGY_STEP: f64 = 2.5e-5;
const ENERGY_TOL: f64 = 3e-9;

#[test]
fn kinetic_energy_falls_exactly_as_the_joint_friction_dissipates_it() {
    let mut params = named(&[("noise.sigma", 0.0)]);
    params.extend(array("omega0", [1.5, -2.0, -1.0, 2.5]));
    let (te, pw) = energy_samples(&params, 0.3, ENERGY_STEP, Plant::friction_power);
    let mut worst: f64 = 0.0;
    for k in (2..te.len()).step_by(2) {
        let residual = te[k] - te[0] + simpson(&pw[..=k], ENERGY_STEP);
        worst = worst.max(residual.abs() / te[0]);
    }
    eprintln!(
        "energy balance, u = 0: T(0) = {} J, worst |residual| / T(0) = {worst:e}",
        te[0]
    );
    assert!(te[te.len() - 1] < 1e-6 * te[0], "the motion should have died out");
    assert!(worst < ENERGY_TOL, "energy residual {worst:e}");
}

#[test]
fn kinetic_energy_changes_by_the_motor_work_minus_the_friction_losses() {
    let u = [30.0, -12.0, -25.0, 8.0];
    let mut params = named(&[("noise.sigma", 0.0)]);
    params.extend(array("u", u));
    params.extend(array("omega0", [0.5, 1.0, -1.5, 0.2]));
    let net = |p: &Plant| (0..4).map(|i| p.state()[4 + i] * p.input.u[i]).sum::<f64>() - p.friction_power();
    let flow = |p: &Plant| {
        (0..4)
            .map(|i| (p.state()[4 + i] * p.input.u[i]).abs())
            .sum::<f64>()
            + p.friction_power()
    };
    let (te, pw) = energy_samples(&params, 0.3, ENERGY_STEP, net);
    let (_, scale) = energy_samples(&params, 0.3, ENERGY_STEP, flow);
    let mut worst: f64 = 0.0;
    for k in (2..te.len()).step_by(2) {
        let residual = te[k] - te[0] - simpson(&pw[..=k], ENERGY_STEP);
        worst = worst.max(residual.abs() / simpson(&scale[..=k], ENERGY_STEP));
    }
    eprintln!("power balance, constant u: worst |residual| / energy flow = {worst:e}");
    assert!(worst < ENERGY_TOL, "power residual {worst:e}");
}

// 3. Contact torques.

#[test]
fn contact_torques_are_the_finite_difference_jacobian_transposed_times_the_tip_forces() {
    let poses = [
        [0.0, FRAC_PI_2, PI, -FRAC_PI_2],
        grasp_pose(),
        [0.7, 1.1, 2.3, -0.4],
        [-1.2, 2.8, 4.0, -2.9],
        [2.5, -0.3, -0.6, 1.9],
    ];
    let forces = [
        ContactForces::new(1.0, [0.0, 0.0], 0.3, 9.81),
        ContactForces::new(2.0, [3.1, -4.2], 0.3, 9.81),
        ContactForces::new(1.4, [-2.5, 7.0], 0.5, 9.81),
    ];
    for params in [Params::new(), odd_links()] {
        let inst = initialized::<Plant>(0.0, &params);
        let plant = model(&inst);
        for pose in &poses {
            let mut x = [0.0; STATES];
            x[..4].copy_from_slice(pose);
            for f in &forces {
                let tau = plant.contact_torques(&x, f);
                let on_tips = f.on_tips();
                for a in 0..2 {
                    let q = [pose[2 * a], pose[2 * a + 1]];
                    let fk = plant.arms()[a].tip(&Pose::new(&Vector2::from(q)));
                    assert!(max_abs_diff(fk.as_slice(), &tip_of(&plant.p, a, q)) < 1e-14);
                    let eps = 1e-6;
                    for c in 0..2 {
                        let (mut qp, mut qm) = (q, q);
                        qp[c] += eps;
                        qm[c] -= eps;
                        let (tp, tm) = (tip_of(&plant.p, a, qp), tip_of(&plant.p, a, qm));
                        let jt_f = (0..2)
                            .map(|r| (tp[r] - tm[r]) / (2.0 * eps) * on_tips[a][r])
                            .sum::<f64>();
                        // Central differences: truncation ~ eps^2 L / 6, rounding ~ 1e-16 / eps,
                        // times forces of some 30 N.
                        assert!(
                            (tau[2 * a + c] - jt_f).abs() < 1e-7,
                            "joint {}: {} vs FD {jt_f} at {pose:?}",
                            2 * a + c + 1,
                            tau[2 * a + c]
                        );
                    }
                }
                let paper = paper_contact_torques(&plant.p, pose, f);
                assert!(
                    max_abs_diff(&tau, &paper) < 1e-12,
                    "{tau:?} vs Eqs. (3)-(6): {paper:?}"
                );
            }
        }
    }
}

// 4. Contact forces.

#[test]
fn contact_forces_satisfy_the_load_equations_and_the_friction_cone() {
    for m in [0.5, 1.0, 2.0] {
        for mu in [0.3, 0.8] {
            for g in [9.81, 0.0] {
                for ax in [-7.3, -0.2, 0.0, 0.2, 5.0] {
                    for ay in [-9.0, -1.0, 0.0, 3.3, 12.0] {
                        let f = ContactForces::new(m, [ax, ay], mu, g);
                        let scale = m * (ax.abs() + ay.abs() + g) / mu;
                        let ctx = format!("m {m} mu {mu} g {g} a ({ax}, {ay}): {f:?}");
                        assert!((m * ax - (f.f2 - f.f1)).abs() <= 1e-14 * scale, "Eq. (9), {ctx}");
                        assert!((m * ay - 2.0 * f.fs_y).abs() <= 1e-14 * scale, "Eq. (10), {ctx}");
                        assert!(f.f1 >= 0.0 && f.f2 >= 0.0, "negative squeeze, {ctx}");
                        let need = f.fs_y.powi(2) + (0.5 * m * g).powi(2);
                        let tol = 1e-14 * (mu * scale).powi(2);
                        for fi in [f.f1, f.f2] {
                            assert!(need <= (mu * fi).powi(2) + tol, "outside the cone, {ctx}");
                        }
                        // The side that only squeezes sits on the cone (least force that holds).
                        assert!(
                            ((mu * f.f1.min(f.f2)).powi(2) - need).abs() <= tol,
                            "squeezing side off the cone, {ctx}"
                        );
                        // Eqs. (1)-(2): both tips carry the same friction.
                        let [t1, t2] = f.on_tips();
                        assert_eq!(t1, Vector2::new(f.f1, -f.fs_y), "{ctx}");
                        assert_eq!(t2, Vector2::new(-f.f2, -f.fs_y), "{ctx}");
                    }
                }
            }
            let rest = ContactForces::new(m, [0.0, 0.0], mu, 9.81);
            let expected = m * 9.81 / (2.0 * mu);
            assert!((rest.f1 - expected).abs() < 1e-14 * expected);
            assert!((rest.f2 - expected).abs() < 1e-14 * expected);
            assert_eq!(rest.fs_y, 0.0);
        }
    }
}

#[test]
fn a_load_held_still_by_torques_cancelling_the_static_contact_stays_still_across_the_mass_step() {
    let (m0, m1, mu, g, t_mass) = (1.0, 2.0, 0.3, 9.81, 0.05);
    let q = grasp_pose();
    let mut params = named(&[("noise.sigma", 0.0), ("load.t_mass", t_mass), ("grasp", 1.0)]);
    params.extend(array("theta0", q));
    let mut inst = initialized::<Plant>(0.0, &params);
    let p = model(&inst).p.clone();
    // u = -J^T f_static from the paper's equations, not from the plant's own code.
    let cancel =
        |m: f64| paper_contact_torques(&p, &q, &ContactForces::new(m, [0.0, 0.0], mu, g)).map(|t| -t);
    let h = 1e-3;
    let mut worst_rate: f64 = 0.0;
    let mut worst_angle: f64 = 0.0;
    let mut worst_force: f64 = 0.0;
    for k in 0..100 {
        let t = k as f64 * h;
        let m = if t >= t_mass - 1e-12 { m1 } else { m0 };
        for (i, u) in cancel(m).iter().enumerate() {
            set(&mut inst, &format!("u[{}]", i + 1), *u);
        }
        step(&mut inst, t, h);
        let m = get(&mut inst, "load.m");
        let s = *model(&inst).state();
        worst_rate = worst_rate.max(max_abs(&s[4..8]));
        worst_angle = worst_angle.max(max_abs_diff(&s[..4], &q));
        let expected = m * g / (2.0 * mu);
        for name in ["F1", "F2"] {
            worst_force = worst_force.max((get(&mut inst, name) - expected).abs() / expected);
        }
        worst_force = worst_force.max(get(&mut inst, "Fs_y").abs());
    }
    assert_eq!(get(&mut inst, "load.m"), m1, "the mass step should be behind");
    let load = [get(&mut inst, "load.x"), get(&mut inst, "load.y")];
    assert!(max_abs_diff(&load, &[0.0, 1.5]) < 1e-12, "load at {load:?}");
    eprintln!("held at rest: max |omega| {worst_rate:e}, max angle drift {worst_angle:e}, max F error {worst_force:e}");
    assert!(worst_rate < 1e-12 && worst_angle < 1e-12, "arms moved");
    assert!(
        worst_force < 1e-12,
        "F1 = F2 = m g / (2 mu) violated by {worst_force:e}"
    );
}

#[test]
fn the_load_acceleration_is_the_filtered_mean_tip_acceleration() {
    // T_f da/dt + a = a_tips, with a_tips the second time derivative of the held load's position
    // (the mean of the tips, Eqs. 7-8) and da/dt taken from the output a, both by central
    // differences of the outputs at communication steps of 1e-5 s: truncation about
    // (h |lambda|)^2 / 12 = 7e-6 for |lambda| = 900/s, rounding about 1e-16 m / h^2 = 1e-6 m/s^2.
    let (h, t_f, d1) = (1e-5, 0.005, 0.2);
    let mut params = named(&[("noise.sigma", 0.0), ("grasp", 1.0), ("solver.h_max", h)]);
    params.extend(array("theta0", grasp_pose()));
    params.extend(array("u", [30.0, -12.0, 25.0, 8.0]));
    let mut inst = initialized::<Plant>(0.0, &params);
    let mut pos = vec![];
    let mut acc = vec![];
    for k in 0..3000 {
        if k > 0 {
            step(&mut inst, (k - 1) as f64 * h, h);
        }
        let tips = ["tip1.x", "tip1.y", "tip2.x", "tip2.y"].map(|n| get(&mut inst, n));
        let load = [get(&mut inst, "load.x"), get(&mut inst, "load.y")];
        let expected = [
            0.5 * ((tips[0] - 0.5 * d1) + (tips[2] + 0.5 * d1)),
            0.5 * (tips[1] + tips[3]),
        ];
        assert!(
            max_abs_diff(&load, &expected) < 1e-15,
            "load {load:?} vs the tips' {expected:?}"
        );
        pos.push(Vector2::new(0.5 * (tips[0] + tips[2]), 0.5 * (tips[1] + tips[3])));
        acc.push(Vector2::new(get(&mut inst, "load.ax"), get(&mut inst, "load.ay")));
    }
    let mut worst: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for k in 1..pos.len() - 1 {
        let a_tips = (pos[k + 1] - 2.0 * pos[k] + pos[k - 1]) / (h * h);
        let da = (acc[k + 1] - acc[k - 1]) / (2.0 * h);
        worst = worst.max((t_f * da + acc[k] - a_tips).norm());
        scale = scale.max(a_tips.norm());
    }
    eprintln!("load-acceleration filter: worst residual {worst:e} m/s^2 of {scale} m/s^2");
    assert!(
        worst < 1e-4 * scale,
        "filter residual {worst:e} m/s^2 of {scale} m/s^2"
    );
}

// 5. Order of convergence.

/// The state after `t_end` in communication steps that are multiples of every h_max used.
fn final_state(params: &[(String, f64)], h_max: f64, t_end: f64) -> [f64; STATES] {
    let mut p = params.to_vec();
    p.push(("solver.h_max".to_string(), h_max));
    let hc = 8e-3;
    let mut inst = initialized::<Plant>(0.0, &p);
    // a_x starts at 0 (the filter is reset at the grasp); RK4 then samples one branch only.
    let mut ax_sign = 0.0;
    for k in 0..(t_end / hc).round() as usize {
        step(&mut inst, k as f64 * hc, hc);
        let ax = model(&inst).state()[8];
        if model(&inst).grasped() && ax != 0.0 {
            // Eqs. (13)-(16) switch branch at a_x = 0: a kink that would hide the order.
            assert!(
                ax_sign == 0.0 || ax.signum() == ax_sign,
                "a_x changed sign at {}",
                (k + 1) as f64 * hc
            );
            ax_sign = ax.signum();
        }
    }
    *model(&inst).state()
}

// The paper's friction b = 100 and filter T_f = 5 ms give eigenvalues down to about -390/s
// free and -900/s grasped: at h = 4e-3 that is |lambda| h = 1.6 and 3.6, outside RK4's
// asymptotic range and, grasped, beyond its stability limit of 2.79. b = 10 and T_f = 50 ms bring
// |lambda| h to 0.4 or less, where the error constant of the h^4 term dominates.
fn convergence_ratios(grasp: bool) -> [f64; 2] {
    let mut params = named(&[
        ("noise.sigma", 0.0),
        ("noise.period", 10.0),
        ("load.T_f", 0.05),
        ("grasp", if grasp { 1.0 } else { 0.0 }),
    ]);
    params.extend(array("b", [10.0; 4]));
    // Torques under which the held load keeps a_x < 0 for the whole run.
    params.extend(array("u", [30.0, -12.0, 25.0, 8.0]));
    params.extend(array("theta0", grasp_pose()));
    let t_end = 0.2;
    // The reference at h = 1.25e-4 is 4096 times more accurate than the h = 1e-3 run.
    let reference = final_state(&params, 1.25e-4, t_end);
    let errors = [4e-3, 2e-3, 1e-3].map(|h| max_abs_diff(&final_state(&params, h, t_end), &reference));
    let ratios = [errors[0] / errors[1], errors[1] / errors[2]];
    eprintln!("RK4, grasp {grasp}: errors {}, ratios {ratios:?}", sci(&errors));
    ratios
}

#[test]
fn rk4_converges_at_fourth_order() {
    for grasp in [false, true] {
        for r in convergence_ratios(grasp) {
            assert!(
                (12.0..=20.0).contains(&r),
                "grasp {grasp}: error ratio {r} per halving of h_max"
            );
        }
    }
}

// 6. Independence of the communication points.

fn irregular_steps(t0: f64, t1: f64) -> Vec<f64> {
    const PATTERN: [f64; 6] = [0.37e-4, 1.7e-3, 0.53e-3, 2.3e-4, 0.91e-3, 0.13e-4];
    let mut steps = vec![];
    let mut t = t0;
    for &h in PATTERN.iter().cycle() {
        if t1 - t < 1e-12 {
            break;
        }
        let h = h.min(t1 - t);
        steps.push(h);
        t += h;
    }
    steps
}

fn regular_steps(h: f64) -> impl Fn(f64, f64) -> Vec<f64> {
    move |t0, t1| {
        let n = ((t1 - t0) / h).round() as usize;
        vec![(t1 - t0) / n as f64; n]
    }
}

/// At every checkpoint (multiples of 5 ms, which are noise boundaries): state, w, F1, F2.
type Trace = Vec<([f64; STATES], [f64; 4], [f64; 2])>;

fn trace(params: &[(String, f64)], steps: &dyn Fn(f64, f64) -> Vec<f64>) -> Trace {
    let mut inst = initialized::<Plant>(0.0, params);
    let mut out = vec![];
    let mut t0 = 0.0;
    for k in 1..=10 {
        let t1 = k as f64 * 5e-3;
        let mut t = t0;
        for h in steps(t0, t1) {
            step(&mut inst, t, h);
            t += h;
        }
        t0 = t1;
        let f = [get(&mut inst, "F1"), get(&mut inst, "F2")];
        out.push((*model(&inst).state(), get_w(&mut inst), f));
    }
    out
}

fn noisy_params(grasp: bool, h_max: f64) -> Params {
    let mut params = named(&[
        ("noise.sigma", 10.0),
        ("noise.period", 1e-3),
        ("noise.seed", 3.0),
        ("load.t_mass", 0.0305),
        ("grasp", if grasp { 1.0 } else { 0.0 }),
        ("solver.h_max", h_max),
    ]);
    params.extend(array("theta0", grasp_pose()));
    params
}

/// The largest difference between two traces per state group (angles, rates, filtered
/// acceleration), relative to the largest magnitude of that group in `a`; asserts that w is
/// identical.
fn trace_difference(a: &Trace, b: &Trace) -> [f64; 3] {
    let mut d = [0.0f64; 3];
    let groups = [0..4, 4..8, 8..10];
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.1, y.1, "w differs at a common time");
        for (g, r) in groups.iter().enumerate() {
            let scale = a.iter().map(|s| max_abs(&s.0[r.clone()])).fold(1e-300, f64::max);
            d[g] = d[g].max(max_abs_diff(&x.0[r.clone()], &y.0[r.clone()]) / scale);
        }
    }
    d
}

#[test]
fn results_do_not_depend_on_the_communication_points() {
    // With the grasp closed, noise on and the mass step at 30.5 ms (a communication point of the
    // 1e-4 run, inside a step of the others). Steps of 1e-4 and 1e-3 share the RK4 grid (every
    // segment between time events is cut into steps of exactly h_max), so they agree to rounding.
    let params = noisy_params(true, 1e-4);
    let fine = trace(&params, &regular_steps(1e-4));
    let coarse = trace(&params, &regular_steps(1e-3));
    let irregular = trace(&params, &irregular_steps);
    let d = trace_difference(&fine, &coarse);
    eprintln!(
        "grasped, 1e-4 vs 1e-3 steps: relative differences (theta, omega, a) {}",
        sci(&d)
    );
    assert!(d.iter().all(|&e| e < 1e-12), "{d:?}");
    for (x, y) in fine.iter().zip(&coarse) {
        assert!(max_abs_diff(&x.2, &y.2) < 1e-12 * max_abs(&x.2));
    }
    // Irregular points move the RK4 grid, so the runs differ by the integration error. Grasped,
    // that error is set by the branch switch of Eqs. (13)-(16) at a_x = 0, a kink in the
    // right-hand side that the noise makes the load cross some 20 times here and where RK4 is
    // only first order. Against an h_max = 1e-6 reference both runs are off by 1.5e-6 in omega
    // and 6e-6 in a (relative), and halving h_max gains only 2-4 times (16 times with a smooth
    // force law in place of Eqs. 13-16). A noise boundary or the mass step misplaced by even
    // the smallest step here (1.3e-5 s) would change omega by some 4e-4 rad/s, 40 times over.
    let d = trace_difference(&fine, &irregular);
    eprintln!(
        "grasped, 1e-4 vs irregular steps: relative differences (theta, omega, a) {}",
        sci(&d)
    );
    assert!(d[0] < 1e-7 && d[1] < 1e-5 && d[2] < 5e-5, "{d:?}");
    // Without the kink (grasp open) and with h_max = 1e-5, RK4's error is below 1e-13 whatever
    // the grid, and all three runs agree to rounding: the time events are placed the same.
    let params = noisy_params(false, 1e-5);
    let fine = trace(&params, &regular_steps(1e-4));
    for other in [
        trace(&params, &regular_steps(1e-3)),
        trace(&params, &irregular_steps),
    ] {
        let d = trace_difference(&fine, &other);
        eprintln!(
            "free, h_max 1e-5: relative differences (theta, omega) {}",
            sci(&d[..2])
        );
        assert!(d[0] < 1e-12 && d[1] < 1e-12, "{d:?}");
    }
}

// 7. The disturbance sequence.

#[test]
fn noise_samples_are_reproducible_and_standard_normal() {
    // Reproducible: the samples are those recorded here (ChaCha8, seed and stream as in
    // `standard_noise`, Box-Muller through libm), bit for bit on every platform; a change of the
    // generator, the seeding, the stream or the transform changes them.
    let recorded: [(i32, u64, [f64; 4]); 3] = [
        (
            1,
            0,
            [
                1.180694150218985,
                0.652803895210771,
                0.19469728747317586,
                0.9976188005194601,
            ],
        ),
        (
            1,
            17,
            [
                0.08666062240149085,
                0.5058439531094816,
                -0.41134374974717836,
                0.07833315955183874,
            ],
        ),
        (
            2,
            123_456_789,
            [
                2.289997038342957,
                1.4980135174943536,
                -0.5015695141668722,
                0.3759820323594408,
            ],
        ),
    ];
    for (seed, k, z) in recorded {
        assert_eq!(standard_noise(seed, k), z, "seed {seed}, sample {k}");
    }
    for k in [0, 1, 17, 123_456_789] {
        let (a, b) = (standard_noise(1, k), standard_noise(2, k));
        assert!(
            (0..4).all(|i| a[i] != b[i]),
            "seeds 1 and 2 share a sample at {k}"
        );
        assert_ne!(standard_noise(1, k), standard_noise(1, k + 1));
        assert_ne!(standard_noise(-1, k), standard_noise(1, k));
    }
    let n_k = 5000;
    let z: Vec<[f64; 4]> = (0..n_k).map(|k| standard_noise(1, k)).collect();
    let all: Vec<f64> = z.iter().flatten().copied().collect();
    let n = all.len() as f64;
    let mean = all.iter().sum::<f64>() / n;
    let var = all.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let within = all.iter().filter(|x| x.abs() < 1.0).count() as f64 / n;
    // Four standard errors for n = 20000: mean 1/sqrt(n) = 0.0071, std 1/sqrt(2n) = 0.005,
    // P(|z| < 1) = 0.6827 with sqrt(p (1 - p) / n) = 0.0033.
    eprintln!("noise: mean {mean}, std {}, P(|z| < 1) {within}", var.sqrt());
    assert!(mean.abs() < 4.0 / n.sqrt(), "mean {mean}");
    assert!(
        (var.sqrt() - 1.0).abs() < 4.0 / (2.0 * n).sqrt(),
        "std {}",
        var.sqrt()
    );
    assert!(
        (within - 0.6827).abs() < 4.0 * (0.6827f64 * 0.3173 / n).sqrt(),
        "P(|z| < 1) = {within}"
    );
    // The tails, which a sampler's rare paths draw: P(|z| > 2.5) = 0.01242, four standard errors.
    let tail = all.iter().filter(|x| x.abs() > 2.5).count() as f64 / n;
    assert!(
        (tail - 0.01242).abs() < 4.0 * (0.01242f64 * 0.98758 / n).sqrt(),
        "P(|z| > 2.5) = {tail}"
    );
    // Independent over time and across joints: correlations within 4 / sqrt(5000) = 0.057.
    let corr = |x: &dyn Fn(usize) -> f64, y: &dyn Fn(usize) -> f64, len: usize| {
        let (sx, sy, sxy, sxx, syy) = (0..len).fold((0.0, 0.0, 0.0, 0.0, 0.0), |s, k| {
            let (a, b) = (x(k), y(k));
            (s.0 + a, s.1 + b, s.2 + a * b, s.3 + a * a, s.4 + b * b)
        });
        let l = len as f64;
        (sxy / l - sx * sy / l / l) / ((sxx / l - (sx / l).powi(2)) * (syy / l - (sy / l).powi(2))).sqrt()
    };
    let bound = 4.0 / (n_k as f64).sqrt();
    for i in 0..4 {
        let r = corr(&|k| z[k][i], &|k| z[k + 1][i], n_k as usize - 1);
        assert!(r.abs() < bound, "lag-1 correlation {r} on joint {}", i + 1);
        let r = corr(&|k| z[k][i], &|k| z[k][(i + 1) % 4], n_k as usize);
        assert!(
            r.abs() < bound,
            "correlation {r} of joints {} and {}",
            i + 1,
            (i + 1) % 4 + 1
        );
    }
}

#[test]
fn the_disturbance_output_is_held_over_each_period_and_follows_the_seed() {
    let (sigma, period, seed, w_ext) = (7.5, 1e-3, 11, 0.25);
    let run = |seed: i32, start: f64| {
        let mut params = named(&[
            ("noise.sigma", sigma),
            ("noise.period", period),
            ("noise.seed", seed as f64),
            ("w_ext[2]", w_ext),
        ]);
        params.extend(array("omega0", [0.1; 4]));
        let mut inst = initialized::<Plant>(start, &params);
        let h = 1e-4;
        let mut w = vec![get_w(&mut inst)];
        for k in 0..50 {
            step(&mut inst, start + k as f64 * h, h);
            w.push(get_w(&mut inst));
        }
        w
    };
    let w = run(seed, 0.0);
    for (k, wk) in w.iter().enumerate() {
        // Sample j = floor(t / period) holds on [j period, (j + 1) period).
        let mut expected = standard_noise(seed, (k / 10) as u64).map(|z| sigma * z);
        expected[1] += w_ext;
        assert_eq!(*wk, expected, "w at t = {k}e-4");
        if k % 10 == 0 && k > 0 {
            assert!(
                (0..4).all(|i| wk[i] != w[k - 1][i]),
                "w did not change at t = {k}e-4"
            );
        }
    }
    assert_eq!(run(seed, 0.0), w, "same seed, different sequence");
    let other = run(seed + 1, 0.0);
    assert!(
        w.iter().zip(&other).all(|(a, b)| a[0] != b[0]),
        "another seed, same sequence"
    );
    // The periods count from the start time.
    assert_eq!(run(seed, 1.2345), w);
}

// 8. The load-mass step.

#[test]
fn the_load_mass_steps_exactly_at_t_mass() {
    let params = named(&[("load.m0", 1.25), ("load.m1", 3.5), ("noise.sigma", 0.0)]);
    let mut inst = initialized::<Plant>(2.0, &params);
    assert_eq!(get(&mut inst, "load.m"), 1.25);
    let mut t = 2.0;
    for _ in 0..10 {
        assert_eq!(get(&mut inst, "load.m"), 1.25, "before the step at t = {t}");
        step(&mut inst, t, 0.01);
        t += 0.01;
    }
    // t is 2.1 to rounding (2.0 plus ten steps of 0.01).
    assert!((t - 2.1).abs() < 1e-12);
    assert_eq!(get(&mut inst, "load.m"), 3.5, "at the step, t = {t}");
    step(&mut inst, t, 0.01);
    assert_eq!(get(&mut inst, "load.m"), 3.5);

    // Landing on 2.1 from 0 in steps of 0.3 (7 x 0.3 = 2.0999999999999996), and 1 us short.
    let mut inst = initialized::<Plant>(0.0, &params);
    for k in 0..7 {
        step(&mut inst, k as f64 * 0.3, 0.3);
    }
    assert_eq!(get(&mut inst, "load.m"), 3.5);
    let mut inst = initialized::<Plant>(2.0, &params);
    step(&mut inst, 2.0, 0.1 - 1e-6);
    assert_eq!(get(&mut inst, "load.m"), 1.25);
    step(&mut inst, 2.1 - 1e-6, 1e-6);
    assert_eq!(get(&mut inst, "load.m"), 3.5);
    // A step across the mass step, and a start on it.
    let mut inst = initialized::<Plant>(2.05, &params);
    step(&mut inst, 2.05, 0.1);
    assert_eq!(get(&mut inst, "load.m"), 3.5);
    let mut inst = initialized::<Plant>(2.1, &params);
    assert_eq!(get(&mut inst, "load.m"), 3.5);
}

// 9. Numerical failure.

fn all_reals(inst: &mut Instance<Plant>) -> Vec<(String, f64)> {
    Plant::variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| matches!(v.kind, Kind::Real { .. }))
        .map(|(i, v)| {
            let mut x = [f64::NAN];
            inst.get_real(&[i as u32], &mut x)
                .unwrap_or_else(|e| panic!("get {}: {}", v.name, e.message));
            (v.name.clone(), x[0])
        })
        .collect()
}

#[test]
fn absurd_torques_discard_the_step_and_keep_every_output_finite() {
    for grasp in [false, true] {
        let mut params = named(&[("grasp", if grasp { 1.0 } else { 0.0 })]);
        params.extend(array("theta0", grasp_pose()));
        let mut inst = initialized::<Plant>(0.0, &params);
        let h = 1e-3;
        for k in 0..5 {
            step(&mut inst, k as f64 * h, h);
        }
        let t = 5.0 * h;
        let before = *model(&inst).state();
        set(&mut inst, "u[2]", 1e300);
        let failure = inst
            .do_step(t, h)
            .err()
            .unwrap_or_else(|| panic!("u = 1e300 accepted"));
        assert_eq!(failure.status, Status::Discard, "{}", failure.message);
        assert_eq!(inst.core().state(), State::StepFailed);
        // The first RK4 stage already overflows: the plant stays at t with its state.
        let reached = inst.core().time();
        assert!((reached - t).abs() < 1e-15, "reached {reached}");
        assert_eq!(inst.last_successful_time(), reached);
        assert_eq!(*model(&inst).state(), before);
        assert!(failure.message.contains("non-finite"), "{}", failure.message);
        for (name, v) in all_reals(&mut inst) {
            assert!(v.is_finite(), "{name} = {v} after the discarded step");
        }
    }
}

#[test]
fn a_step_that_would_take_too_many_internal_steps_is_refused_at_once() {
    // Positive, so accepted as parameters, but a 1e-3 s step would take 1e9 internal steps.
    for (name, value) in [("solver.h_max", 1e-12), ("noise.period", 1e-12)] {
        let mut inst = initialized::<Plant>(0.0, &named(&[(name, value)]));
        let before = model(&inst).state().to_owned();
        let failure = inst
            .do_step(0.0, 1e-3)
            .err()
            .unwrap_or_else(|| panic!("{name} = {value}: the step was taken"));
        assert_eq!(failure.status, Status::Discard, "{}", failure.message);
        assert!(failure.message.contains(name), "{}", failure.message);
        assert_eq!(inst.core().time(), 0.0);
        assert_eq!(model(&inst).state(), &before);
    }
    // At the limit's side of reasonable: 1e5 internal steps are taken.
    let mut inst = initialized::<Plant>(0.0, &named(&[("solver.h_max", 1e-8)]));
    step(&mut inst, 0.0, 1e-3);
}

#[test]
fn a_failure_inside_a_step_reports_the_time_reached() {
    // 1e20 N m survives the first internal RK4 step (the Coriolis terms grow like the eighth
    // power of u over its stages) and overflows in the next: the plant keeps the last finite
    // state, on its internal grid.
    let mut inst = initialized::<Plant>(0.0, &array("u", [1e20, 0.0, 0.0, 0.0]));
    let mut plant = model(&inst).clone();
    let direct = Model::do_step(&mut plant, 0.0, 1e-3, &Log::silent());
    let failure = inst
        .do_step(0.0, 1e-3)
        .err()
        .unwrap_or_else(|| panic!("u = 1e20 accepted"));
    match direct {
        Err(StepFailure::Discard { reached, .. }) => assert_eq!(reached, inst.core().time()),
        other => panic!("expected a Discard, got {other:?}"),
    }
    assert_eq!(failure.status, Status::Discard);
    let reached = inst.core().time();
    eprintln!("u = 1e20: discarded at {reached} ({})", failure.message);
    assert!(reached > 0.0 && reached < 1e-3, "reached {reached}");
    let grid = reached / 1e-4;
    assert!(
        (grid - grid.round()).abs() < 1e-9,
        "reached {reached} is off the RK4 grid"
    );
    assert!(
        failure.message.contains(&format!("t = {reached}")),
        "{}",
        failure.message
    );
    for (name, v) in all_reals(&mut inst) {
        assert!(v.is_finite(), "{name} = {v} after the discarded step");
    }
}

// 10. Parameter validation.

#[test]
fn invalid_parameters_are_refused_by_name_and_value_and_can_be_corrected() {
    let cases = [
        ("m[2]", -1.0, "m[2] = -1", 1.0),
        ("L[1]", 0.0, "L[1] = 0", 1.0),
        ("mu", 0.0, "mu = 0", 0.3),
        ("load.T_f", -1.0, "load.T_f = -1", 0.005),
        ("noise.period", 0.0, "noise.period = 0", 1e-3),
        ("solver.h_max", 0.0, "solver.h_max = 0", 1e-4),
    ];
    for (name, bad, text, good) in cases {
        let mut inst = configured::<Plant>(0.0, &named(&[(name, bad)]));
        let failure = inst
            .exit_initialization_mode()
            .err()
            .unwrap_or_else(|| panic!("{name} = {bad} accepted"));
        assert_eq!(failure.status, Status::Error);
        assert!(failure.message.contains(text), "{name}: {}", failure.message);
        assert_eq!(
            failure.message.matches("is invalid").count(),
            1,
            "{}",
            failure.message
        );
        assert_eq!(inst.core().state(), State::InitializationMode, "{name}");
        set(&mut inst, name, good);
        inst.exit_initialization_mode()
            .unwrap_or_else(|e| panic!("{name} = {good} refused: {}", e.message));
        assert_eq!(inst.core().state(), State::StepComplete);
        step(&mut inst, 0.0, 1e-3);
    }
}

// The eigenvalues quoted in the comments above, so that they stay true.
#[test]
fn stiffness_behind_the_chosen_steps() {
    let fastest = |extra: Params, grasp: bool| {
        let mut params = named(&[("noise.sigma", 0.0), ("grasp", if grasp { 1.0 } else { 0.0 })]);
        if grasp {
            params.extend(array("theta0", grasp_pose()));
        }
        params.extend(extra);
        let inst = initialized::<Plant>(0.0, &params);
        let plant = model(&inst);
        let mut x = *plant.state();
        if grasp {
            // Off the a_x = 0 kink of Eqs. (13)-(16).
            x[8..].copy_from_slice(&[3.0, -5.0]);
        }
        let seg = Segment {
            load_m: 1.0,
            torque: [0.0; 4],
            filter_rate: 1.0 / plant.p.load_t_f,
        };
        let mut jac = SMatrix::<f64, STATES, STATES>::zeros();
        for j in 0..STATES {
            let (mut xp, mut xm) = (x, x);
            xp[j] += 1e-6;
            xm[j] -= 1e-6;
            let (fp, fm) = (plant.derivatives(&xp, &seg), plant.derivatives(&xm, &seg));
            for i in 0..STATES {
                jac[(i, j)] = (fp[i] - fm[i]) / 2e-6;
            }
        }
        jac.complex_eigenvalues()
            .iter()
            .map(|c| c.norm())
            .fold(0.0, f64::max)
    };
    let mut slow = array("b", [10.0; 4]);
    slow.extend(named(&[("load.T_f", 0.05)]));
    let paper_free = fastest(Params::new(), false);
    let paper_grasped = fastest(Params::new(), true);
    let slow_free = fastest(slow.clone(), false);
    let slow_grasped = fastest(slow, true);
    eprintln!(
        "fastest |lambda|, 1/s: paper free {paper_free:.1}, grasped {paper_grasped:.1}; \
         b = 10, T_f = 50 ms: free {slow_free:.1}, grasped {slow_grasped:.1}"
    );
    assert!((380.0..400.0).contains(&paper_free), "{paper_free}");
    assert!(paper_grasped * 4e-3 > 2.79, "{paper_grasped}");
    assert!(
        slow_free.max(slow_grasped) * 4e-3 < 0.4,
        "{slow_free} {slow_grasped}"
    );
}

fn sci(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.2e}"))
        .collect::<Vec<_>>()
        .join(", ")
}
