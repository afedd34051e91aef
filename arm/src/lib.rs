//! The planar two-link arm of the dual-arm load-transport model.
//!
//! One arm is two rigid links in the horizontal plane, joints at the base and the elbow, driven by
//! joint torques. Its equations of motion are the left-hand sides of the paper's Eqs. (3)-(6),
//!
//! ```text
//! M(q) q'' + c(q, q') + b q' = tau,
//! M = [A1 + A2 + 2 A3 cos q2,  A2 + A3 cos q2;  A2 + A3 cos q2,  A2],
//! c = [-A3 sin q2 (q2'^2 + 2 q1' q2'),  A3 sin q2 q1'^2],
//! ```
//!
//! with the coefficients (A.1)-(A.3) (arm 2 uses (A.4)-(A.6), the same formulas with its own links),
//! and its tip is the forward kinematics of Eqs. (7)-(8). The plant integrates this model with the
//! true parameters, the controller uses it with nominal ones: both call this one implementation.
//!
//! Every quantity that needs the joint angles' sines and cosines takes a [`Pose`], which computes
//! them once per evaluation: two `sincos` calls for a new configuration, none for the small move
//! of an integration stage ([`Pose::moved`]) or for an inverse-kinematics solution
//! ([`Arm::inverse_kinematics_posed`]). The trigonometric functions are the `libm` crate's,
//! compiled into each FMU: the results do not depend on the C library of the host that loads
//! it, and the calls are cheaper than glibc's (which save and restore the rounding mode).

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

mod links;
mod pose;
mod real;
#[cfg(feature = "table")]
pub mod variables;

pub use links::{DualArmLinks, Links};
pub use pose::{sin_cos_small, Pose, SMALL_ANGLE};
pub use real::{Dual, Real};

/// Which of the two inverse-kinematics solutions to take: the sign of the elbow angle q2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Elbow {
    /// q2 >= 0 (arm 1 of the paper).
    Positive,
    /// q2 <= 0 (arm 2 of the paper).
    Negative,
}

/// Why an inverse-kinematics target has no solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkError {
    /// The target is farther than L_a + L_b or closer than |L_a - L_b| to the base.
    OutOfReach {
        /// Distance from the base to the target, m.
        distance: f64,
        /// Smallest reachable distance, m.
        min: f64,
        /// Largest reachable distance, m.
        max: f64,
    },
    /// The target or the continuity anchor is not a finite number.
    NotFinite,
}

impl std::fmt::Display for IkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            IkError::OutOfReach { distance, min, max } => write!(
                f,
                "target at distance {distance} m from the base is out of reach (reachable: {min} m to {max} m)"
            ),
            IkError::NotFinite => write!(f, "target is not a finite number"),
        }
    }
}

impl std::error::Error for IkError {}

/// A two-link arm with its constant dynamic coefficients precomputed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Arm {
    links: Links,
    /// A1 (or A4): m_a k_a^2 + m_b L_a^2 + I_a.
    a1: f64,
    /// A2 (or A5): m_b k_b^2 + I_b.
    a2: f64,
    /// A3 (or A6): m_b L_a k_b.
    a3: f64,
}

impl Arm {
    /// Builds the arm and its coefficients (A.1)-(A.3) from the link data.
    pub fn new(links: Links) -> Self {
        let [ma, mb] = links.mass;
        let [ia, ib] = links.inertia;
        let [la, _] = links.length;
        let [ka, kb] = links.com;
        Arm {
            links,
            a1: ma * ka * ka + mb * la * la + ia,
            a2: mb * kb * kb + ib,
            a3: mb * la * kb,
        }
    }

    /// The link data the arm was built from.
    pub fn links(&self) -> &Links {
        &self.links
    }

    /// The coefficients (A1, A2, A3) of the equations of motion.
    pub fn coefficients(&self) -> [f64; 3] {
        [self.a1, self.a2, self.a3]
    }

    // The quantities below are generic over the scalar (see [`Real`]); each product and sum of a
    // parameter and a variable is written variable first (`p.c2 * a3` for `a3 * c2`), which is
    // the same IEEE operation (both are commutative), so the `f64` instantiation keeps its bits.

    /// Joint-space mass matrix M(q), the q'' coefficients of Eqs. (3)-(4).
    pub fn mass_matrix<T: Real>(&self, p: &Pose<T>) -> Matrix2<T> {
        let off = p.c2 * self.a3 + self.a2;
        Matrix2::new(
            p.c2 * (2.0 * self.a3) + (self.a1 + self.a2),
            off,
            off,
            T::constant(self.a2),
        )
    }

    /// Coriolis and centrifugal torques c(q, q') of Eqs. (3)-(4).
    pub fn coriolis<T: Real>(&self, p: &Pose<T>, qd: &Vector2<T>) -> Vector2<T> {
        let h = p.s2 * self.a3;
        Vector2::new(-h * (qd[1] * qd[1] + qd[0] * 2.0 * qd[1]), h * qd[0] * qd[0])
    }

    /// Kinetic energy 1/2 q'^T M(q) q', J.
    pub fn kinetic_energy(&self, p: &Pose, qd: &Vector2<f64>) -> f64 {
        0.5 * qd.dot(&(self.mass_matrix(p) * qd))
    }

    /// Tip position (forward kinematics, Eqs. (7)-(8) without the load offset), m.
    pub fn tip<T: Real>(&self, p: &Pose<T>) -> Vector2<T> {
        let [la, lb] = self.links.length;
        Vector2::new(
            p.c1 * la + self.links.base[0] + p.c12 * lb,
            p.s1 * la + self.links.base[1] + p.s12 * lb,
        )
    }

    /// Tip Jacobian d(tip)/dq.
    pub fn jacobian<T: Real>(&self, p: &Pose<T>) -> Matrix2<T> {
        let [la, lb] = self.links.length;
        Matrix2::new(
            p.s1 * -la - p.s12 * lb,
            p.s12 * -lb,
            p.c1 * la + p.c12 * lb,
            p.c12 * lb,
        )
    }

    /// The velocity-product part of the tip acceleration, J'(q, q') q', so that the tip
    /// acceleration is J q'' + J' q'.
    pub fn jacobian_dot_qdot<T: Real>(&self, p: &Pose<T>, qd: &Vector2<T>) -> Vector2<T> {
        let [la, lb] = self.links.length;
        let w1 = qd[0] * qd[0];
        let w12 = (qd[0] + qd[1]) * (qd[0] + qd[1]);
        Vector2::new(
            p.c1 * -la * w1 - p.c12 * lb * w12,
            p.s1 * -la * w1 - p.s12 * lb * w12,
        )
    }

    /// Joint angles that put the tip at `target`, on the given elbow branch, each angle shifted by
    /// a multiple of 2 pi to lie within pi of `near` (so a trajectory of solutions is continuous:
    /// arm 2's shoulder starting at pi stays near pi instead of wrapping to -pi).
    pub fn inverse_kinematics(
        &self,
        target: &Vector2<f64>,
        elbow: Elbow,
        near: &Vector2<f64>,
    ) -> Result<Vector2<f64>, IkError> {
        self.inverse_kinematics_posed(target, elbow, near).map(|(q, _)| q)
    }

    /// As [`Arm::inverse_kinematics`], with the pose of the solution: the solution's sines and
    /// cosines fall out of the solution itself, so they cost no trigonometric function.
    pub fn inverse_kinematics_posed(
        &self,
        target: &Vector2<f64>,
        elbow: Elbow,
        near: &Vector2<f64>,
    ) -> Result<(Vector2<f64>, Pose), IkError> {
        if !(target.iter().all(|v| v.is_finite()) && near.iter().all(|v| v.is_finite())) {
            return Err(IkError::NotFinite);
        }
        let [la, lb] = self.links.length;
        let rx = target[0] - self.links.base[0];
        let ry = target[1] - self.links.base[1];
        let r2 = rx * rx + ry * ry;
        let cos_q2 = (r2 - la * la - lb * lb) / (2.0 * la * lb);
        // A target on the boundary of the workspace is reachable; allow for rounding there.
        const EDGE: f64 = 1e-12;
        if !(-1.0 - EDGE..=1.0 + EDGE).contains(&cos_q2) {
            return Err(IkError::OutOfReach {
                distance: r2.sqrt(),
                min: (la - lb).abs(),
                max: la + lb,
            });
        }
        let c2 = cos_q2.clamp(-1.0, 1.0);
        let sin_abs = (1.0 - c2 * c2).sqrt();
        let s2 = match elbow {
            Elbow::Positive => sin_abs,
            Elbow::Negative => -sin_abs,
        };
        // Seen from the base, the tip is (L_a + L_b cos q2, L_b sin q2) turned by q1, so q1 is
        // the angle from that vector to (rx, ry).
        let (k1, k2) = (la + lb * c2, lb * s2);
        let (x, y) = (rx * k1 + ry * k2, ry * k1 - rx * k2);
        let q1 = libm::atan2(y, x);
        let norm = (x * x + y * y).sqrt();
        let (s1, c1) = if norm > 0.0 {
            let inv = 1.0 / norm;
            (y * inv, x * inv)
        } else {
            // Tip on the base (L_a = L_b, folded): q1 is arbitrary, atan2(0, 0) = 0.
            (0.0, 1.0)
        };
        // acos(c2) is atan2(|s2|, c2), at half the cost.
        let q2 = match elbow {
            Elbow::Positive => libm::acos(c2),
            Elbow::Negative => -libm::acos(c2),
        };
        let q = Vector2::new(unwrap_near(q1, near[0]), unwrap_near(q2, near[1]));
        Ok((q, Pose::from_trig(s1, c1, s2, c2, [q[0], q[1]])))
    }
}

/// `angle` shifted by the multiple of 2 pi that brings it closest to `near`.
pub fn unwrap_near(angle: f64, near: f64) -> f64 {
    // Already within pi (the common case), the shift is zero: skip the rounding's library call.
    if (near - angle).abs() < std::f64::consts::PI {
        return angle;
    }
    let tau = std::f64::consts::TAU;
    angle + tau * ((near - angle) / tau).round()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn paper_arm(base_x: f64) -> Arm {
        Arm::new(Links {
            base: [base_x, 0.0],
            mass: [1.0, 1.0],
            inertia: [0.0833, 0.0833],
            length: [1.0, 1.0],
            com: [0.5, 0.5],
        })
    }

    fn odd_arm() -> Arm {
        Arm::new(Links {
            base: [0.3, -0.2],
            mass: [1.7, 0.6],
            inertia: [0.11, 0.04],
            length: [0.9, 0.7],
            com: [0.35, 0.4],
        })
    }

    #[test]
    fn coefficients_follow_appendix() {
        let arm = paper_arm(0.5);
        let [a1, a2, a3] = arm.coefficients();
        assert!((a1 - (0.25 + 1.0 + 0.0833)).abs() < 1e-15);
        assert!((a2 - (0.25 + 0.0833)).abs() < 1e-15);
        assert!((a3 - 0.5).abs() < 1e-15);
    }

    #[test]
    fn mass_matrix_symmetric_positive_definite() {
        for arm in [paper_arm(0.5), odd_arm()] {
            for i in 0..64 {
                let q = Vector2::new(0.37 * i as f64, -2.1 + 0.13 * i as f64);
                let m = arm.mass_matrix(&Pose::new(&q));
                assert_eq!(m[(0, 1)], m[(1, 0)]);
                assert!(m[(0, 0)] > 0.0 && m.determinant() > 0.0, "q = {q:?}, M = {m}");
            }
        }
    }

    #[test]
    fn paper_initial_pose_puts_tips_at_paper_points() {
        let t1 = paper_arm(0.5).tip(&Pose::new(&Vector2::new(0.0, FRAC_PI_2)));
        let t2 = paper_arm(-0.5).tip(&Pose::new(&Vector2::new(PI, -FRAC_PI_2)));
        assert!((t1 - Vector2::new(1.5, 1.0)).norm() < 1e-15);
        assert!((t2 - Vector2::new(-1.5, 1.0)).norm() < 1e-15);
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let arm = odd_arm();
        let q = Vector2::new(0.7, -1.1);
        let j = arm.jacobian(&Pose::new(&q));
        let eps = 1e-6;
        for c in 0..2 {
            let mut dq = Vector2::zeros();
            dq[c] = eps;
            let fd = (arm.tip(&Pose::new(&(q + dq))) - arm.tip(&Pose::new(&(q - dq)))) / (2.0 * eps);
            for r in 0..2 {
                assert!((j[(r, c)] - fd[r]).abs() < 1e-9, "J[{r},{c}]");
            }
        }
    }

    #[test]
    fn jacobian_dot_matches_finite_differences_along_a_motion() {
        // d/dt (J(q(t)) q') with q'' = 0 along q(t) = q0 + q' t is exactly J' q'.
        let arm = odd_arm();
        let q = Vector2::new(-0.4, 2.0);
        let qd = Vector2::new(1.3, -0.8);
        let eps = 1e-6;
        let v = |t: f64| arm.jacobian(&Pose::new(&(q + qd * t))) * qd;
        let fd = (v(eps) - v(-eps)) / (2.0 * eps);
        let exact = arm.jacobian_dot_qdot(&Pose::new(&q), &qd);
        assert!((fd - exact).norm() < 1e-8, "{fd} vs {exact}");
    }

    #[test]
    fn coriolis_is_consistent_with_the_mass_matrix() {
        // Lagrangian mechanics: c = M'(q, q') q' - 1/2 d/dq (q'^T M q'), checked numerically.
        let arm = odd_arm();
        let q = Vector2::new(0.3, 0.9);
        let qd = Vector2::new(-1.7, 2.4);
        let eps = 1e-6;
        let m = |q: Vector2<f64>| arm.mass_matrix(&Pose::new(&q));
        let mdot = (m(q + qd * eps) - m(q - qd * eps)) / (2.0 * eps);
        let mut grad = Vector2::zeros();
        for i in 0..2 {
            let mut dq = Vector2::zeros();
            dq[i] = eps;
            grad[i] = (qd.dot(&(m(q + dq) * qd)) - qd.dot(&(m(q - dq) * qd))) / (4.0 * eps);
        }
        let expected = mdot * qd - grad;
        let c = arm.coriolis(&Pose::new(&q), &qd);
        assert!((c - expected).norm() < 1e-7, "{c} vs {expected}");
    }

    #[test]
    fn inverse_kinematics_round_trips_on_both_branches() {
        let arm = odd_arm();
        for elbow in [Elbow::Positive, Elbow::Negative] {
            for i in 0..200 {
                let q2 = 0.05 + 3.0 * (i as f64) / 200.0;
                let q = Vector2::new(
                    -3.0 + 0.03 * i as f64,
                    if elbow == Elbow::Positive { q2 } else { -q2 },
                );
                let target = arm.tip(&Pose::new(&q));
                let sol = arm
                    .inverse_kinematics(&target, elbow, &q)
                    .unwrap_or_else(|e| unreachable!("reachable target refused: {e}"));
                assert!((sol - q).norm() < 1e-9, "q = {q}, solution = {sol}");
                assert!((arm.tip(&Pose::new(&sol)) - target).norm() < 1e-12);
            }
        }
    }

    #[test]
    fn inverse_kinematics_keeps_paper_initial_angles() {
        let q = paper_arm(-0.5)
            .inverse_kinematics(
                &Vector2::new(-1.5, 1.0),
                Elbow::Negative,
                &Vector2::new(PI, -FRAC_PI_2),
            )
            .unwrap_or_else(|e| unreachable!("{e}"));
        assert!((q - Vector2::new(PI, -FRAC_PI_2)).norm() < 1e-15);
        let q = paper_arm(0.5)
            .inverse_kinematics(
                &Vector2::new(1.5, 1.0),
                Elbow::Positive,
                &Vector2::new(0.0, FRAC_PI_2),
            )
            .unwrap_or_else(|e| unreachable!("{e}"));
        assert!((q - Vector2::new(0.0, FRAC_PI_2)).norm() < 1e-15);
    }

    #[test]
    fn inverse_kinematics_refuses_unreachable_targets() {
        let arm = paper_arm(0.5);
        let near = Vector2::zeros();
        assert!(matches!(
            arm.inverse_kinematics(&Vector2::new(3.0, 0.0), Elbow::Positive, &near),
            Err(IkError::OutOfReach { .. })
        ));
        assert_eq!(
            arm.inverse_kinematics(&Vector2::new(f64::NAN, 0.0), Elbow::Positive, &near),
            Err(IkError::NotFinite)
        );
        // Fully stretched is on the boundary, and reachable.
        assert!(arm
            .inverse_kinematics(&Vector2::new(2.5, 0.0), Elbow::Positive, &near)
            .is_ok());
    }

    fn max_difference(a: &Pose, b: &Pose) -> f64 {
        [
            a.s1 - b.s1,
            a.c1 - b.c1,
            a.s2 - b.s2,
            a.c2 - b.c2,
            a.s12 - b.s12,
            a.c12 - b.c12,
        ]
        .iter()
        .fold(0.0, |m, d| m.max(d.abs()))
    }

    #[test]
    fn small_angle_series_is_the_library_sine_and_cosine_to_rounding() {
        let n = 20_000;
        for i in -n..=n {
            let d = SMALL_ANGLE * i as f64 / n as f64;
            let (s, c) = sin_cos_small(d);
            let (s_ref, c_ref) = d.sin_cos();
            assert!(
                (s - s_ref).abs() <= 2.0 * f64::EPSILON * s_ref.abs(),
                "sin {d}: {s} vs {s_ref}"
            );
            assert!((c - c_ref).abs() <= f64::EPSILON, "cos {d}: {c} vs {c_ref}");
        }
        // Beyond the series' range the library answers.
        for d in [SMALL_ANGLE * 1.0001, -0.5, 2.0, 100.0] {
            assert_eq!(sin_cos_small(d), libm::sincos(d));
        }
    }

    #[test]
    fn pose_addition_formulas_agree_with_direct_trigonometry() {
        for i in 0..500 {
            let q = Vector2::new(-7.0 + 0.029 * i as f64, 5.0 - 0.023 * i as f64);
            let p = Pose::new(&q);
            let direct = {
                let (s12, c12) = (q[0] + q[1]).sin_cos();
                (s12, c12)
            };
            assert!((p.s12 - direct.0).abs() < 1e-15 && (p.c12 - direct.1).abs() < 1e-15);
            // Stage-sized moves (series) and large ones (library).
            for dq in [
                Vector2::new(1e-4 * (i as f64 - 250.0), -3e-5 * i as f64),
                Vector2::new(SMALL_ANGLE, -SMALL_ANGLE),
                Vector2::new(0.7, -2.3 + 0.01 * i as f64),
            ] {
                let moved = p.moved(&dq);
                let fresh = Pose::new(&(q + dq));
                assert!(max_difference(&moved, &fresh) < 2e-15, "q = {q}, dq = {dq}");
            }
        }
    }

    #[test]
    fn inverse_kinematics_pose_is_the_pose_of_the_solution() {
        for arm in [paper_arm(0.5), odd_arm()] {
            for elbow in [Elbow::Positive, Elbow::Negative] {
                for i in 0..300 {
                    let q2 = 0.02 + 3.1 * (i as f64) / 300.0;
                    let q = Vector2::new(
                        -3.1 + 0.021 * i as f64,
                        if elbow == Elbow::Positive { q2 } else { -q2 },
                    );
                    let target = arm.tip(&Pose::new(&q));
                    let (sol, pose) = arm
                        .inverse_kinematics_posed(&target, elbow, &q)
                        .unwrap_or_else(|e| unreachable!("reachable target refused: {e}"));
                    let d = max_difference(&pose, &Pose::new(&sol));
                    assert!(d < 2e-15, "q = {q}: pose off by {d}");
                }
            }
        }
        // The folded arm whose tip sits on its base: q1 is arbitrary and taken as 0.
        let (q, pose) = paper_arm(0.0)
            .inverse_kinematics_posed(&Vector2::zeros(), Elbow::Positive, &Vector2::zeros())
            .unwrap_or_else(|e| unreachable!("{e}"));
        assert_eq!(q[0], 0.0);
        assert!(max_difference(&pose, &Pose::new(&q)) < 1e-15);
    }

    #[test]
    fn unwrap_near_picks_the_closest_branch() {
        assert!((unwrap_near(-PI + 0.1, PI) - (PI + 0.1)).abs() < 1e-15);
        assert!((unwrap_near(0.2, 0.0) - 0.2).abs() < 1e-15);
        assert!((unwrap_near(0.2 + 4.0 * PI, 0.0) - 0.2).abs() < 1e-12);
    }
}
