//! Tests of the controller: each law and the reference against hand computations of the paper's
//! equations, the filter's exact discretisation, the inverse kinematics, the parameter checks.

// Index loops over joints read like the equations they check.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::{FRAC_PI_2, PI};

use super::*;
use fmu_core::call::State;
use fmu_core::testing::{
    configured, get, get_boolean, get_elements, initialized, set, set_elements, step, try_set, vr, DEFAULTS,
};
use fmu_core::{Instance, Kind, Status};
use planar_arm::Pose;
use trajectory::{blend, joint_reference, Plan};

/// The paper's initial joint angles.
const THETA0: [f64; 4] = [0.0, FRAC_PI_2, PI, -FRAC_PI_2];

fn get4(inst: &mut Instance<Controller>, name: &str) -> [f64; 4] {
    get_elements(inst, name)
}

/// Every Real output, in value-reference order.
fn real_outputs(inst: &mut Instance<Controller>) -> Vec<f64> {
    let vrs: Vec<u32> = Controller::variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            v.causality == model_description::Causality::Output && matches!(v.kind, Kind::Real { .. })
        })
        .map(|(i, _)| i as u32)
        .collect();
    let mut out = vec![f64::NAN; vrs.len()];
    inst.get_real(&vrs, &mut out)
        .unwrap_or_else(|e| panic!("get outputs: {}", e.message));
    out
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

fn assert_close4(what: &str, got: [f64; 4], want: [f64; 4], tol: f64) {
    for j in 0..4 {
        assert!(
            close(got[j], want[j], tol),
            "{what}[{}]: got {}, want {} (all: {got:?} vs {want:?})",
            j + 1,
            got[j],
            want[j]
        );
    }
}

fn paper_plan() -> Plan {
    Plan {
        tip1: [1.5, 1.0, 0.1, 1.5],
        tip2: [-1.5, 1.0, -0.1, 1.5],
        load: [0.0, 1.5, 0.5, 1.75],
        t_grasp: 2.0,
    }
}

fn paper_arms() -> [Arm; 2] {
    let links = |base_x: f64| Links {
        base: [base_x, 0.0],
        mass: [1.0, 1.0],
        inertia: [0.0833, 0.0833],
        length: [1.0, 1.0],
        com: [0.5, 0.5],
    };
    [Arm::new(links(0.5)), Arm::new(links(-0.5))]
}

/// Sample times over the paper's 5 s run, away from its start and from the grasp instant (where
/// the blends begin and difference quotients straddle a change of formula) by more than `gap`.
fn run_times(n: usize, gap: f64) -> impl Iterator<Item = f64> {
    (0..=n)
        .map(move |i| 5.0 * i as f64 / n as f64)
        .filter(move |t| *t > gap && (t - 2.0).abs() > gap)
}

// ---------------------------------------------------------------------------------------------
// The trajectory planner.

#[test]
fn blend_derivatives_match_central_differences() {
    let eps = 1e-6;
    for i in 1..300 {
        let t = 0.005 * i as f64;
        let [_, ds, dds] = blend(t);
        let fd1 = (blend(t + eps)[0] - blend(t - eps)[0]) / (2.0 * eps);
        let fd2 = (blend(t + eps)[1] - blend(t - eps)[1]) / (2.0 * eps);
        assert!(close(ds, fd1, 1e-7), "s'({t}) = {ds}, difference quotient {fd1}");
        assert!(
            close(dds, fd2, 1e-7),
            "s''({t}) = {dds}, difference quotient {fd2}"
        );
    }
    // Held before the start, and joined smoothly at t = 0.
    assert_eq!(blend(-0.3), [1.0, 0.0, 0.0]);
    assert_eq!(blend(0.0), [1.0, 0.0, 0.0]);
    let [s, ds, dds] = blend(1e-4);
    assert!((s - 1.0).abs() < 1e-10 && ds.abs() < 1e-5 && dds.abs() < 1e-1);
}

#[test]
fn tip_reference_derivatives_match_central_differences() {
    let plan = paper_plan();
    let eps = 1e-6;
    for t in run_times(2500, 1e-5) {
        let (before, now, after) = (
            plan.task(t - eps, 0.2),
            plan.task(t, 0.2),
            plan.task(t + eps, 0.2),
        );
        for a in 0..2 {
            let fd_v = (after.tips[a].p - before.tips[a].p) / (2.0 * eps);
            let fd_a = (after.tips[a].v - before.tips[a].v) / (2.0 * eps);
            for c in 0..2 {
                assert!(
                    close(now.tips[a].v[c], fd_v[c], 1e-6),
                    "t = {t}, tip {a} velocity {c}"
                );
                assert!(
                    close(now.tips[a].a[c], fd_a[c], 1e-6),
                    "t = {t}, tip {a} acceleration {c}"
                );
            }
        }
    }
}

#[test]
fn joint_reference_derivatives_match_central_differences() {
    let plan = paper_plan();
    let arms = paper_arms();
    let eps = 1e-6;
    let mut near = THETA0;
    let mut largest_rate: f64 = 0.0;
    for t in run_times(2500, 1e-5) {
        let at = |t: f64, near: &[f64; 4]| {
            joint_reference(&arms, &plan.task(t, 0.2).tips, near).unwrap_or_else(|e| panic!("t = {t}: {e}"))
        };
        let now = at(t, &near);
        let (before, after) = (at(t - eps, &now.q), at(t + eps, &now.q));
        for j in 0..4 {
            let fd_qd = (after.q[j] - before.q[j]) / (2.0 * eps);
            let fd_qdd = (after.qd[j] - before.qd[j]) / (2.0 * eps);
            assert!(
                close(now.qd[j], fd_qd, 1e-6),
                "t = {t}: qd[{j}] = {} vs {fd_qd}",
                now.qd[j]
            );
            assert!(
                close(now.qdd[j], fd_qdd, 1e-6),
                "t = {t}: qdd[{j}] = {} vs {fd_qdd}",
                now.qdd[j]
            );
            largest_rate = largest_rate.max(now.qd[j].abs());
        }
        near = now.q;
    }
    // The check is not vacuous: the joints do move.
    assert!(largest_rate > 0.5, "largest reference rate {largest_rate} rad/s");
}

#[test]
fn forward_kinematics_of_the_reference_is_the_target_over_the_whole_path() {
    let plan = paper_plan();
    let arms = paper_arms();
    let mut near = THETA0;
    for i in 0..=50_000 {
        let t = 1e-4 * i as f64;
        let task = plan.task(t, 0.2);
        let r = joint_reference(&arms, &task.tips, &near).unwrap_or_else(|e| panic!("t = {t}: {e}"));
        for a in 0..2 {
            let q = Vector2::new(r.q[2 * a], r.q[2 * a + 1]);
            let tip = arms[a].tip(&Pose::new(&q));
            assert!(
                (tip - task.tips[a].p).norm() < 1e-12,
                "t = {t}: arm {} tip {tip} for target {}",
                a + 1,
                task.tips[a].p
            );
        }
        // Elbow branches and continuity (arm 2's shoulder stays near pi).
        assert!(
            r.q[1] > 0.0 && r.q[3] < 0.0,
            "t = {t}: elbows {} {}",
            r.q[1],
            r.q[3]
        );
        for j in 0..4 {
            assert!((r.q[j] - near[j]).abs() < 0.01, "t = {t}: joint {} jumps", j + 1);
        }
        assert!(r.q[2] > 0.0, "t = {t}: theta3 = {}", r.q[2]);
        if task.grasp {
            assert!((task.tips[0].p[0] - task.load[0] - 0.1).abs() < 1e-15);
            assert!((task.tips[1].p[0] - task.load[0] + 0.1).abs() < 1e-15);
            assert!(task.tips[0].p[1] == task.load[1] && task.tips[1].p[1] == task.load[1]);
        }
        near = r.q;
    }
}

#[test]
fn reference_starts_at_the_plant_initial_angles() {
    // The plant's start values of theta0, read from its own table.
    let plant_theta0: [f64; 4] = std::array::from_fn(|j| {
        let name = format!("theta0[{}]", j + 1);
        fmu_plant::Plant::variables()
            .iter()
            .find(|v| v.name == name)
            .and_then(|v| match v.kind {
                Kind::Real { start, .. } => start,
                _ => None,
            })
            .unwrap_or_else(|| panic!("plant has no Real {name}"))
    });
    assert_eq!(plant_theta0, THETA0);
    for law in [1.0, 2.0, 3.0] {
        let mut inst = initialized::<Controller>(0.0, &[("law", law)]);
        assert_eq!(
            get4(&mut inst, "theta"),
            plant_theta0,
            "start values of the inputs"
        );
        assert_close4("theta_ref", get4(&mut inst, "theta_ref"), plant_theta0, 1e-15);
        assert_close4("omega_ref", get4(&mut inst, "omega_ref"), [0.0; 4], 1e-15);
        // On the reference, every law asks for (almost) nothing.
        for u in get4(&mut inst, "u") {
            assert!(u.abs() < 1e-9, "law {law}: u = {u}");
        }
        assert!(!get_boolean(&mut inst, "grasp"));
        assert_eq!(
            [get(&mut inst, "load_ref.x"), get(&mut inst, "load_ref.y")],
            [0.0, 1.5]
        );
        assert_eq!(get(&mut inst, "tip1_ref.x"), 1.5);
        assert_eq!(get(&mut inst, "tip2_ref.x"), -1.5);
    }
}

#[test]
fn grasp_is_true_from_t_grasp_on_despite_summed_steps() {
    let mut inst = initialized::<Controller>(0.0, DEFAULTS);
    let mut t = 0.0;
    for k in 1..=50 {
        step(&mut inst, t, 0.1);
        t += 0.1;
        assert_eq!(
            get_boolean(&mut inst, "grasp"),
            k >= 20,
            "after {k} steps, t = {t}"
        );
        let load = [get(&mut inst, "load_ref.x"), get(&mut inst, "load_ref.y")];
        if k >= 20 {
            assert!((get(&mut inst, "tip1_ref.x") - (load[0] + 0.1)).abs() < 1e-15);
            assert!((get(&mut inst, "tip2_ref.x") - (load[0] - 0.1)).abs() < 1e-15);
            assert_eq!(get(&mut inst, "tip1_ref.y"), load[1]);
        } else {
            assert_eq!(load, [0.0, 1.5]);
        }
    }
    // At the end of the run the load reference is at its final point.
    assert!((get(&mut inst, "load_ref.x") - 0.5).abs() < 1e-6);
    assert!((get(&mut inst, "load_ref.y") - 1.75).abs() < 1e-6);
}

// ---------------------------------------------------------------------------------------------
// The laws, against the equations written out here.

/// Mass matrix of a two-link arm, from (A.1)-(A.3): [m_a, m_b], [I_a, I_b], L_a, k_a, k_b, q2.
fn hand_mass_matrix(m: [f64; 2], i: [f64; 2], la: f64, k: [f64; 2], q2: f64) -> [[f64; 2]; 2] {
    let a1 = m[0] * k[0] * k[0] + m[1] * la * la + i[0];
    let a2 = m[1] * k[1] * k[1] + i[1];
    let a3 = m[1] * la * k[1];
    let off = a2 + a3 * q2.cos();
    [[a1 + a2 + 2.0 * a3 * q2.cos(), off], [off, a2]]
}

/// Measurements for sample k: off the reference by amounts that differ per joint.
fn measurement(k: usize, theta_ref: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    let kf = k as f64;
    let dtheta = [0.01 - 0.002 * kf, -0.02 + 0.003 * kf, 0.015, -0.005 * (1.0 + kf)];
    let omega = [0.1 * kf, -0.2, 0.05 - 0.01 * kf, 0.3];
    (std::array::from_fn(|j| theta_ref[j] - dtheta[j]), omega)
}

/// What a sample's torque is computed from: the step that led to it (`None` for the initial
/// sample), the measurements and the published reference.
struct Measured {
    h: Option<f64>,
    theta: [f64; 4],
    omega: [f64; 4],
    theta_ref: [f64; 4],
    omega_ref: [f64; 4],
}

/// Runs a few samples with steps `hs` (the first sample is the initial one) and checks the torque
/// of each against `expect`.
fn check_samples(params: &[(&str, f64)], hs: &[f64], mut expect: impl FnMut(&Measured) -> [f64; 4]) {
    let mut inst = configured::<Controller>(0.0, params);
    let (theta, omega) = measurement(0, THETA0);
    set_elements(&mut inst, "theta", theta);
    set_elements(&mut inst, "omega", omega);
    inst.exit_initialization_mode().unwrap();
    let mut t = 0.0;
    let (mut ise_e, mut ise_u) = ([0.0; 4], [0.0; 4]);
    for k in 0..=hs.len() {
        let h = k.checked_sub(1).map(|i| hs[i]);
        let (theta, omega) = if let Some(h) = h {
            // The measurement at t + h; the reference there is the one this step publishes.
            let (theta, omega) = measurement(k, get4(&mut inst, "theta_ref"));
            set_elements(&mut inst, "theta", theta);
            set_elements(&mut inst, "omega", omega);
            step(&mut inst, t, h);
            t += h;
            (theta, omega)
        } else {
            (theta, omega)
        };
        let (theta_ref, omega_ref) = (get4(&mut inst, "theta_ref"), get4(&mut inst, "omega_ref"));
        let u = expect(&Measured {
            h,
            theta,
            omega,
            theta_ref,
            omega_ref,
        });
        assert_close4(&format!("sample {k}: u"), get4(&mut inst, "u"), u, 1e-12);
        let e: [f64; 4] = std::array::from_fn(|j| theta_ref[j] - theta[j]);
        assert_close4(&format!("sample {k}: e"), get4(&mut inst, "e"), e, 1e-14);
        if let Some(h) = h {
            for j in 0..4 {
                ise_e[j] += e[j] * e[j] * h;
                ise_u[j] += u[j] * u[j] * h;
            }
        }
        assert_close4(
            &format!("sample {k}: ise_e"),
            get4(&mut inst, "ise_e"),
            ise_e,
            1e-12,
        );
        assert_close4(
            &format!("sample {k}: ise_u"),
            get4(&mut inst, "ise_u"),
            ise_u,
            1e-12,
        );
    }
}

const STEPS: [f64; 4] = [1e-3, 2e-3, 5e-4, 1.5e-3];

#[test]
fn pid_matches_the_equations() {
    let kp = [30000.0, 20000.0, 10000.0, 5000.0];
    let tau_i = [0.1, 0.2, 0.05, 0.1];
    let tau_d = [0.01, 0.02, 0.005, 0.01];
    let mut params = vec![("law", 1.0)];
    let names: Vec<String> = (1..=4)
        .flat_map(|j| [format!("Kp[{j}]"), format!("tau_i[{j}]"), format!("tau_d[{j}]")])
        .collect();
    for j in 0..4 {
        params.push((&names[3 * j], kp[j]));
        params.push((&names[3 * j + 1], tau_i[j]));
        params.push((&names[3 * j + 2], tau_d[j]));
    }
    let mut integral = [0.0; 4];
    check_samples(
        &params,
        &STEPS,
        |&Measured {
             h,
             theta,
             omega,
             theta_ref,
             omega_ref,
         }| {
            std::array::from_fn(|j| {
                let e = theta_ref[j] - theta[j];
                let edot = omega_ref[j] - omega[j];
                // I_0 = 0; I_k = I_{k-1} + e_k h.
                if let Some(h) = h {
                    integral[j] += e * h;
                }
                kp[j] * (e + tau_d[j] * edot + integral[j] / tau_i[j])
            })
        },
    );
}

/// Nominal model and gains for the SMC checks, away from the defaults (the plant's values) so
/// that a mix-up of joints or of nominal and default parameters shows.
fn smc_params(law: f64) -> Vec<(&'static str, f64)> {
    vec![
        ("law", law),
        ("m[1]", 1.2),
        ("m[2]", 1.5),
        ("m[3]", 0.9),
        ("m[4]", 0.8),
        ("I[1]", 0.1),
        ("I[2]", 0.07),
        ("I[3]", 0.09),
        ("I[4]", 0.06),
        ("L[1]", 1.05),
        ("L[3]", 1.02),
        ("k[2]", 0.45),
        ("k[4]", 0.55),
        ("lambda[1]", 2.0),
        ("lambda[2]", 3.0),
        ("lambda[3]", 1.5),
        ("lambda[4]", 2.5),
        ("Gamma[1]", 1000.0),
        ("Gamma[2]", 800.0),
        ("Gamma[3]", 1200.0),
        ("Gamma[4]", 70.0),
        ("tau[1]", 1e-3),
        ("tau[2]", 2e-3),
        ("tau[3]", 1e-3),
        ("tau[4]", 5e-4),
    ]
}

fn smc_expectation(sign: bool) -> impl FnMut(&Measured) -> [f64; 4] {
    let lambda = [2.0, 3.0, 1.5, 2.5];
    let gamma = [1000.0, 800.0, 1200.0, 70.0];
    let tau = [1e-3, 2e-3, 1e-3, 5e-4];
    let mut uhat = [0.0; 4];
    let mut u_prev = [0.0; 4];
    move |&Measured {
              h,
              theta,
              omega,
              theta_ref,
              omega_ref,
          }| {
        if let Some(h) = h {
            for j in 0..4 {
                uhat[j] += (1.0 - (-h / tau[j]).exp()) * (u_prev[j] - uhat[j]);
            }
        }
        let drive: [f64; 4] = std::array::from_fn(|j| {
            let sigma = lambda[j] * (theta_ref[j] - theta[j]) + (omega_ref[j] - omega[j]);
            let x = if sign {
                if sigma > 0.0 {
                    1.0
                } else if sigma < 0.0 {
                    -1.0
                } else {
                    0.0
                }
            } else {
                sigma
            };
            gamma[j] * x
        });
        let m1 = hand_mass_matrix([1.2, 1.5], [0.1, 0.07], 1.05, [0.5, 0.45], theta[1]);
        let m2 = hand_mass_matrix([0.9, 0.8], [0.09, 0.06], 1.02, [0.5, 0.55], theta[3]);
        let u = [
            uhat[0] + m1[0][0] * drive[0] + m1[0][1] * drive[1],
            uhat[1] + m1[1][0] * drive[0] + m1[1][1] * drive[1],
            uhat[2] + m2[0][0] * drive[2] + m2[0][1] * drive[3],
            uhat[3] + m2[1][0] * drive[2] + m2[1][1] * drive[3],
        ];
        u_prev = u;
        u
    }
}

#[test]
fn smc_matches_the_equations() {
    check_samples(&smc_params(2.0), &STEPS, smc_expectation(false));
}

#[test]
fn smc_sign_matches_the_equations() {
    check_samples(&smc_params(3.0), &STEPS, smc_expectation(true));
}

#[test]
fn sign_of_zero_is_zero() {
    assert_eq!(sign(0.0), 0.0);
    assert_eq!(sign(-0.0), 0.0);
    assert_eq!(sign(1e-300), 1.0);
    assert_eq!(sign(-2.0), -1.0);
}

#[test]
fn filter_converges_to_a_constant_torque_with_time_constant_tau() {
    let (u, h, tau) = (123.0, 1e-4, 1e-3);
    let mut uhat = 0.0;
    for n in 1..=100 {
        uhat = filter_step(uhat, u, h, tau);
        let want = u * (1.0 - (-(n as f64) * h / tau).exp());
        assert!(close(uhat, want, 1e-13), "n = {n}: {uhat} vs {want}");
    }
    assert!((uhat - u).abs() < 1e-4 * u);
}

#[test]
fn filter_estimate_tracks_a_constant_applied_torque_in_the_fmu() {
    // After the approach the reference is constant to the last bit, so with theta = theta_ref and
    // a constant rate error the PID torque is the constant Kp tau_d edot (I stays 0), and u_eq
    // follows it as u (1 - exp(-n h / tau)).
    let tau = [1e-3, 2e-3, 5e-4, 1e-3];
    let mut inst = configured::<Controller>(
        1.5,
        &[
            ("law", 1.0),
            ("t_grasp", 10.0),
            ("tau[1]", tau[0]),
            ("tau[2]", tau[1]),
            ("tau[3]", tau[2]),
            ("tau[4]", tau[3]),
        ],
    );
    let theta_ref = get4(&mut inst, "theta_ref");
    set_elements(&mut inst, "theta", theta_ref);
    set_elements(&mut inst, "omega", [-0.1, 0.2, -0.05, 0.3]);
    inst.exit_initialization_mode().unwrap();
    let u = get4(&mut inst, "u");
    assert_close4(
        "u_0",
        u,
        std::array::from_fn(|j| 30000.0 * 0.01 * [0.1, -0.2, 0.05, -0.3][j]),
        1e-12,
    );
    let (mut t, h) = (1.5, 1e-4);
    for n in 1..=40 {
        step(&mut inst, t, h);
        t += h;
        assert_close4("u", get4(&mut inst, "u"), u, 1e-12);
        let want = std::array::from_fn(|j| u[j] * (1.0 - (-(n as f64) * h / tau[j]).exp()));
        assert_close4(
            &format!("u_eq after {n} steps"),
            get4(&mut inst, "u_eq"),
            want,
            1e-11,
        );
    }
}

#[test]
fn law_selects_the_torque_as_the_equations_say() {
    // Same measurements, three laws: u_0 by hand for each.
    let theta = [0.01, FRAC_PI_2 - 0.02, PI + 0.03, -FRAC_PI_2 + 0.01];
    let omega = [0.2, -0.1, 0.3, -0.4];
    let e: [f64; 4] = std::array::from_fn(|j| THETA0[j] - theta[j]);
    let edot: [f64; 4] = std::array::from_fn(|j| -omega[j]);
    let sigma: [f64; 4] = std::array::from_fn(|j| 2.0 * e[j] + edot[j]);
    let m1 = hand_mass_matrix([1.0, 1.0], [0.0833, 0.0833], 1.0, [0.5, 0.5], theta[1]);
    let m2 = hand_mass_matrix([1.0, 1.0], [0.0833, 0.0833], 1.0, [0.5, 0.5], theta[3]);
    let smc = |x: [f64; 4]| {
        [
            m1[0][0] * x[0] + m1[0][1] * x[1],
            m1[1][0] * x[0] + m1[1][1] * x[1],
            m2[0][0] * x[2] + m2[0][1] * x[3],
            m2[1][0] * x[2] + m2[1][1] * x[3],
        ]
    };
    let expected = [
        std::array::from_fn(|j| 30000.0 * (e[j] + 0.01 * edot[j])),
        smc(sigma.map(|s| 1000.0 * s)),
        smc(sigma.map(|s| 1000.0 * s.signum())),
    ];
    let mut torques = vec![];
    for (law, want) in [1.0, 2.0, 3.0].into_iter().zip(expected) {
        let mut inst = configured::<Controller>(0.0, &[("law", law)]);
        set_elements(&mut inst, "theta", theta);
        set_elements(&mut inst, "omega", omega);
        inst.exit_initialization_mode().unwrap();
        let mut v = [0];
        inst.get_integer(&[vr::<Controller>("law")], &mut v).unwrap();
        assert_eq!(v[0], law as i32);
        let u = get4(&mut inst, "u");
        assert_close4(&format!("law {law}: u"), u, want, 1e-10);
        torques.push(u);
    }
    assert!(torques[0] != torques[1] && torques[1] != torques[2]);
    // Not an item: refused, nothing changes.
    let mut inst = configured::<Controller>(0.0, DEFAULTS);
    assert!(try_set(&mut inst, "law", 4.0).is_err());
    assert!(try_set(&mut inst, "law", 0.0).is_err());
    let mut v = [0];
    inst.get_integer(&[vr::<Controller>("law")], &mut v).unwrap();
    assert_eq!(v[0], 2);
}

#[test]
fn law_and_gains_are_tunable_between_steps() {
    let mut inst = initialized::<Controller>(0.0, &[("law", 2.0)]);
    let h = 1e-3;
    let mut t = 0.0;
    for _ in 0..5 {
        let (theta, omega) = measurement(1, get4(&mut inst, "theta_ref"));
        set_elements(&mut inst, "theta", theta);
        set_elements(&mut inst, "omega", omega);
        step(&mut inst, t, h);
        t += h;
    }
    // Switch to PID: the integral has run since the start.
    let integral = model(&inst).s.integral;
    let (u_prev, uhat_prev) = (get4(&mut inst, "u"), get4(&mut inst, "u_eq"));
    set(&mut inst, "law", 1.0);
    set(&mut inst, "Kp[3]", 12000.0);
    let (theta, omega) = measurement(2, get4(&mut inst, "theta_ref"));
    set_elements(&mut inst, "theta", theta);
    set_elements(&mut inst, "omega", omega);
    step(&mut inst, t, h);
    t += h;
    let (theta_ref, omega_ref) = (get4(&mut inst, "theta_ref"), get4(&mut inst, "omega_ref"));
    let kp = [30000.0, 30000.0, 12000.0, 30000.0];
    let want = std::array::from_fn(|j| {
        let e = theta_ref[j] - theta[j];
        kp[j] * (e + 0.01 * (omega_ref[j] - omega[j]) + (integral[j] + e * h) / 0.1)
    });
    assert_close4("PID after the switch", get4(&mut inst, "u"), want, 1e-12);
    // The estimate kept filtering the applied torque.
    let uhat: [f64; 4] =
        std::array::from_fn(|j| uhat_prev[j] + (1.0 - (-h / 0.001f64).exp()) * (u_prev[j] - uhat_prev[j]));
    assert_close4("u_eq", get4(&mut inst, "u_eq"), uhat, 1e-12);
    // An invalid tunable value is refused and changes nothing.
    let before = model(&inst).clone();
    assert!(try_set(&mut inst, "tau[1]", 0.0).is_err());
    assert!(try_set(&mut inst, "Kp[2]", -1.0).is_err());
    assert_eq!(model(&inst), &before);
    // Fixed parameters cannot change during the run.
    assert!(try_set(&mut inst, "m[1]", 2.0).is_err());
    assert!(try_set(&mut inst, "t_grasp", 1.0).is_err());
    step(&mut inst, t, h);
    t += h;
    // A new tau, then a new step size, take effect at the next step: the filter weights kept
    // from the last step are recomputed, not reused.
    for (tau2, h) in [(0.004, h), (0.004, 5e-4)] {
        set(&mut inst, "tau[2]", tau2);
        let (u_prev, uhat_prev) = (get4(&mut inst, "u"), get4(&mut inst, "u_eq"));
        step(&mut inst, t, h);
        t += h;
        let taus = [0.001, tau2, 0.001, 0.001];
        let uhat: [f64; 4] =
            std::array::from_fn(|j| uhat_prev[j] + (1.0 - (-h / taus[j]).exp()) * (u_prev[j] - uhat_prev[j]));
        assert_close4(
            &format!("u_eq with tau[2] = {tau2}, h = {h}"),
            get4(&mut inst, "u_eq"),
            uhat,
            1e-12,
        );
    }
}

fn model(inst: &Instance<Controller>) -> &Controller {
    inst.core().model()
}

// ---------------------------------------------------------------------------------------------
// Failures.

#[test]
fn unreachable_target_discards_the_step_and_changes_nothing() {
    // Nominal arm 1 with L2 = 0.5 reaches 0.5 m to 1.5 m from its base (0.5, 0); tip 1's approach
    // runs from (1.5, 0.3) to (-0.4, 0.3), both reachable, through the unreachable disc around
    // the base.
    let params = [
        ("L[2]", 0.5),
        ("tip1.xi", 1.5),
        ("tip1.yi", 0.3),
        ("tip1.xf", -0.4),
        ("tip1.yf", 0.3),
        ("load.xi", 0.3),
        ("load.yi", 1.0),
        ("load.xf", 0.4),
        ("load.yf", 1.1),
    ];
    let mut inst = initialized::<Controller>(0.0, &params);
    let (mut t, h) = (0.0, 1e-3);
    let failure = loop {
        assert!(t < 1.0, "no failure before t = {t}");
        let before = model(&inst).clone();
        let outputs = real_outputs(&mut inst);
        let grasp_before = get_boolean(&mut inst, "grasp");
        match inst.do_step(t, h) {
            Ok(()) => t += h,
            Err(failure) => {
                assert_eq!(model(&inst), &before, "the model changed");
                assert_eq!(
                    real_outputs(&mut inst)
                        .iter()
                        .map(|v| v.to_bits())
                        .collect::<Vec<_>>(),
                    outputs.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
                );
                assert_eq!(get_boolean(&mut inst, "grasp"), grasp_before);
                break failure;
            }
        }
        assert!(real_outputs(&mut inst).iter().all(|v| v.is_finite()));
    };
    assert_eq!(failure.status, Status::Discard);
    assert_eq!(inst.core().state(), State::StepFailed);
    assert_eq!(inst.last_successful_time(), t);
    assert!(real_outputs(&mut inst).iter().all(|v| v.is_finite()));
    // The message names the time and the target.
    let m = &failure.message;
    assert!(m.contains(&format!("t = {}", t + h)), "{m}");
    assert!(m.contains("tip 1 target ("), "{m}");
    assert!(m.contains("nominal arm 1"), "{m}");
    // The straight path enters the disc of radius 0.5 around the base at x = 0.9, where
    // s = 1.3 / 1.9, that is t = (ln(1.9 / 1.3) / 50)^(1/3) = 0.197 s.
    assert!((0.15..0.25).contains(&t), "failed at t = {t}");
}

#[test]
fn singular_reference_discards_the_step() {
    // Arm 1 folded back onto its base (L1 = L2, target at the base): reachable, singular.
    let arms = paper_arms();
    let base = Motion::at([0.5, 0.0]);
    let tips = [base, Motion::at([-0.1, 1.5])];
    match joint_reference(&arms, &tips, &THETA0) {
        Err(e @ trajectory::ReferenceError::Singular { arm: 0, .. }) => {
            assert!(e.to_string().contains("singular"), "{e}");
        }
        other => panic!("expected a singular Jacobian, got {other:?}"),
    }
}

#[test]
fn parameters_are_checked_with_names_and_values() {
    let refused = |params: &[(&str, f64)]| {
        let mut inst = configured::<Controller>(0.0, params);
        let e = inst
            .exit_initialization_mode()
            .expect_err("invalid parameters accepted");
        assert_eq!(inst.core().state(), State::InitializationMode);
        e.message
    };
    let m = refused(&[("tip1.xf", 3.0)]);
    assert!(m.contains("tip1.xf, tip1.yf = (3, 1.5)"), "{m}");
    let m = refused(&[("load.xf", 5.0)]);
    assert!(
        m.contains("load.xf, load.yf = (5, 1.75) (tip 1 target (5.1, 1.75) m"),
        "{m}"
    );
    let m = refused(&[("tip2.xi", -0.5), ("tip2.yi", 0.0)]);
    assert!(m.contains("tip2.xi, tip2.yi = (-0.5, 0)"), "{m}");
    let m = refused(&[("tau_i[2]", 0.0), ("tau[3]", -1.0), ("I[4]", 0.0), ("L[1]", 0.0)]);
    for name in ["tau_i[2] = 0", "tau[3] = -1", "I[4] = 0", "L[1] = 0"] {
        assert!(m.contains(name), "{name} not in {m}");
    }
    let m = refused(&[
        ("Kp[1]", -1.0),
        ("tau_d[2]", -1.0),
        ("lambda[3]", -1.0),
        ("Gamma[4]", -1.0),
    ]);
    for name in ["Kp[1] = -1", "tau_d[2] = -1", "lambda[3] = -1", "Gamma[4] = -1"] {
        assert!(m.contains(name), "{name} not in {m}");
    }
    let m = refused(&[("m[2]", -1.0), ("k[3]", -0.1), ("d1", -0.2)]);
    for name in ["m[2] = -1", "k[3] = -0.1", "d1 = -0.2"] {
        assert!(m.contains(name), "{name} not in {m}");
    }
    // Zero gains and masses are legal.
    initialized::<Controller>(
        0.0,
        &[
            ("Kp[1]", 0.0),
            ("Gamma[2]", 0.0),
            ("m[1]", 0.0),
            ("lambda[4]", 0.0),
        ],
    );
}

// ---------------------------------------------------------------------------------------------
// Co-simulation behaviour.

#[test]
fn initial_torques_follow_the_inputs_set_in_initialization_mode() {
    let mut inst = configured::<Controller>(0.0, &[("law", 1.0)]);
    assert_eq!(get4(&mut inst, "u"), [0.0; 4]);
    set(&mut inst, "theta[2]", FRAC_PI_2 + 0.001);
    let u = get4(&mut inst, "u");
    assert!(close(u[1], -30000.0 * 0.001, 1e-9), "u = {u:?}");
    set(&mut inst, "omega[4]", 0.5);
    assert!(close(get(&mut inst, "u[4]"), -30000.0 * 0.01 * 0.5, 1e-9));
    inst.exit_initialization_mode().unwrap();
    assert!(close(get(&mut inst, "u[2]"), -30.0, 1e-9));

    // ModelStructure: no output has direct feedthrough; u, theta_ref, e and sigma are initial
    // unknowns depending on the inputs, the rest on the parameters only.
    let md = fmi2::description::model_description::<Controller>();
    let vars = Controller::variables();
    let inputs: Vec<u32> = (0..vars.len())
        .filter(|&i| vars[i].causality == model_description::Causality::Input)
        .map(|i| i as u32 + 1)
        .collect();
    assert_eq!(inputs, (1..=8).collect::<Vec<_>>());
    let outputs = md.model_structure.outputs.unwrap().unknowns;
    assert!(outputs.iter().all(|u| u.dependencies == Some(vec![])));
    for unknown in md.model_structure.initial_unknowns.unwrap().unknowns {
        let name = &vars[unknown.index as usize - 1].name;
        let deps = unknown.dependencies.unwrap_or_default();
        let on_inputs = inputs.iter().all(|i| deps.contains(i));
        let base = name.split('[').next().unwrap_or_default();
        assert_eq!(
            on_inputs,
            ["u", "theta_ref", "e", "sigma"].contains(&base),
            "{name}: dependencies {deps:?}"
        );
    }
}

/// Unit and start value of the Real variable `name` of model `M`.
fn real_signature<M: Model>(name: &str) -> (Option<&'static str>, Option<f64>) {
    let v = M::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{} has no {name}", M::INFO.model_identifier));
    match v.kind {
        Kind::Real { unit, start, .. } => (unit.map(|u| u.name), start),
        _ => panic!("{name} is not Real"),
    }
}

#[test]
fn interface_value_references_are_stable() {
    let names: Vec<&str> = Controller::variables().iter().map(|v| v.name.as_str()).collect();
    let mut expected: Vec<String> = vec![];
    for base in ["theta", "omega", "u", "theta_ref", "omega_ref", "e", "sigma"] {
        expected.extend((1..=4).map(|j| format!("{base}[{j}]")));
    }
    expected.extend(["grasp", "load_ref.x", "load_ref.y"].map(String::from));
    for base in ["ise_e", "ise_u"] {
        expected.extend((1..=4).map(|j| format!("{base}[{j}]")));
    }
    assert_eq!(
        names[..expected.len()],
        expected.iter().map(String::as_str).collect::<Vec<_>>()[..]
    );
    for name in [
        "law",
        "Kp[4]",
        "tau_i[1]",
        "tau_d[2]",
        "lambda[3]",
        "Gamma[4]",
        "tau[1]",
        "m[1]",
        "I[2]",
        "L[3]",
        "k[4]",
        "d1",
        "d2",
        "tip1.xi",
        "tip1.yi",
        "tip1.xf",
        "tip1.yf",
        "tip2.xi",
        "tip2.yi",
        "tip2.xf",
        "tip2.yf",
        "load.xi",
        "load.yi",
        "load.xf",
        "load.yf",
        "t_grasp",
    ] {
        assert!(names.contains(&name), "{name} missing");
    }
    // The nominal model has the plant's names, units and start values.
    for name in ["m[1]", "I[2]", "L[3]", "k[4]", "d1", "d2"] {
        assert_eq!(
            real_signature::<Controller>(name),
            real_signature::<fmu_plant::Plant>(name),
            "{name}"
        );
    }
    let xml = fmi2::description::model_description_xml::<Controller>().unwrap();
    assert!(xml.contains("modelIdentifier=\"DualArmController\""));
    assert!(xml.contains("<Item name=\"SMC_sign\" value=\"3\""));
}

#[test]
fn variable_steps_and_restored_states_give_the_same_run() {
    let run = |hs: &[f64], restore_at: Option<usize>| {
        let mut inst = initialized::<Controller>(0.0, &[("law", 2.0)]);
        let mut t = 0.0;
        let mut saved = None;
        let mut restored = false;
        let mut k = 0;
        while k < hs.len() {
            if restore_at == Some(k) && !restored {
                saved = Some((inst.save(), t, k));
            }
            let (theta, omega) = measurement(k % 3, get4(&mut inst, "theta_ref"));
            set_elements(&mut inst, "theta", theta);
            set_elements(&mut inst, "omega", omega);
            step(&mut inst, t, hs[k]);
            t += hs[k];
            k += 1;
            if k == hs.len() {
                if let Some((core, t0, k0)) = saved.take() {
                    // Go back and run the tail again.
                    restored = true;
                    inst.restore(&core);
                    (t, k) = (t0, k0);
                }
            }
        }
        (model(&inst).s.clone(), t)
    };
    let hs = [1e-3, 2e-4, 3e-3, 1e-4, 7e-4, 1e-3];
    let (a, ta) = run(&hs, None);
    let (b, tb) = run(&hs, Some(3));
    assert_eq!((a, ta), (b, tb));
}
