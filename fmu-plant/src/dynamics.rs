//! The plant's dynamics: the contact forces of Eqs. (10), (13)-(16) and the state derivative of Eqs. (3)-(6).

use nalgebra::{Matrix2, Vector2};
use planar_arm::{Arm, Pose, Real};

use crate::{Plant, STATES};

/// The contact forces of Eqs. (13)-(16), N, in the scalar `T` of the evaluation (see [`Real`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForces<T = f64> {
    /// Squeeze force between tip 1 and the load.
    pub f1: T,
    /// Squeeze force between tip 2 and the load.
    pub f2: T,
    /// In-plane friction force of each tip on the load, Eq. (10).
    pub fs_y: T,
}

impl<T: Real> ContactForces<T> {
    /// Eqs. (10), (13)-(16) for load mass `m` and load acceleration `a`: the smallest squeeze
    /// that keeps the load in the friction cone, plus the push that accelerates it along x (the
    /// branch by the sign of the push's value; a dual's derivatives are those of that branch).
    pub fn new(m: f64, a: [T; 2], mu: f64, g: f64) -> Self {
        let fs_y = a[1] * (0.5 * m);
        let squeeze = (fs_y * fs_y + (0.5 * m * g).powi(2)).sqrt() / mu;
        let push = a[0] * m;
        if push.value() >= 0.0 {
            ContactForces {
                f1: squeeze,
                f2: squeeze + push,
                fs_y,
            }
        } else {
            ContactForces {
                f1: squeeze - push,
                f2: squeeze,
                fs_y,
            }
        }
    }

    /// The forces the load exerts on tip 1 and tip 2: (+F1, -Fs_y) and (-F2, -Fs_y).
    pub fn on_tips(&self) -> [Vector2<T>; 2] {
        [
            Vector2::new(self.f1, -self.fs_y),
            Vector2::new(-self.f2, -self.fs_y),
        ]
    }
}

/// The joint torques J^T f that the contact forces put on each arm, N m: the contact terms of
/// Eqs. (3)-(6).
pub fn contact_torques<T: Real>(
    arms: &[Arm; 2],
    poses: &[Pose<T>; 2],
    forces: &ContactForces<T>,
) -> [Vector2<T>; 2] {
    jacobian_transposed_times(&std::array::from_fn(|a| arms[a].jacobian(&poses[a])), forces)
}

/// J^T f for each arm's tip Jacobian `jacobians[a]` and the forces on its tip.
fn jacobian_transposed_times<T: Real>(
    jacobians: &[Matrix2<T>; 2],
    forces: &ContactForces<T>,
) -> [Vector2<T>; 2] {
    let f = forces.on_tips();
    std::array::from_fn(|a| jacobians[a].transpose() * f[a])
}

/// Everything held constant over one integration segment (between two time events); the
/// torques in the scalar of the evaluation, as they are inputs the derivatives are taken along.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Segment<T = f64> {
    pub(crate) load_m: f64,
    pub(crate) torque: [T; 4],
    /// 1 / load.T_f, so that the stages multiply rather than divide.
    pub(crate) filter_rate: f64,
}

impl<T: Real> Segment<T> {
    /// The segment of load mass `load_m` and filter time constant `load_t_f`, the joint torques
    /// being the motor torques `u` plus the disturbances `noise` and `w_ext`.
    pub(crate) fn new(load_m: f64, u: &[T; 4], noise: &[f64; 4], w_ext: &[T; 4], load_t_f: f64) -> Self {
        Segment {
            load_m,
            torque: std::array::from_fn(|i| u[i] + noise[i] + w_ext[i]),
            filter_rate: 1.0 / load_t_f,
        }
    }
}

/// The trigonometry of both arms' joint angles in state `x`.
pub(crate) fn poses_at<T: Real>(x: &[T; STATES]) -> [Pose<T>; 2] {
    std::array::from_fn(|a| Pose::new(&Vector2::new(x[2 * a], x[2 * a + 1])))
}

impl Plant {
    /// Contact torques J^T f of both arms in state `x` for the given contact forces, N m.
    pub fn contact_torques(&self, x: &[f64; STATES], forces: &ContactForces) -> [f64; 4] {
        let [t1, t2] = contact_torques(&self.arms, &poses_at(x), forces);
        [t1[0], t1[1], t2[0], t2[1]]
    }

    /// The state derivative of Eqs. (3)-(6) with the filtered load acceleration.
    #[cfg(test)]
    pub(crate) fn derivatives(&self, x: &[f64; STATES], seg: &Segment) -> [f64; STATES] {
        self.derivatives_at(x, &poses_at(x), seg)
    }

    /// The state derivative in state `x`, whose angles have the poses `poses`: per arm
    /// M(q) q'' = u + w - c(q, q') - b q' + J^T f, and while grasped the load-acceleration filter
    /// T_f a' = (mean tip acceleration) - a.
    pub(crate) fn derivatives_at<T: Real>(
        &self,
        x: &[T; STATES],
        poses: &[Pose<T>; 2],
        seg: &Segment<T>,
    ) -> [T; STATES] {
        // The tip Jacobians serve the contact torques and the tip accelerations.
        let jacobians: [Matrix2<T>; 2] = std::array::from_fn(|a| self.arms[a].jacobian(&poses[a]));
        let contact = self.grasped.then(|| {
            let forces = ContactForces::new(seg.load_m, [x[8], x[9]], self.p.mu, self.p.g);
            jacobian_transposed_times(&jacobians, &forces)
        });
        let mut dx = [T::zero(); STATES];
        let mut tip_acc = Vector2::zeros();
        for a in 0..2 {
            let (i, j) = (2 * a, 2 * a + 1);
            let qd = Vector2::new(x[4 + i], x[4 + j]);
            let arm = &self.arms[a];
            let pose = &poses[a];
            let mut tau = Vector2::new(seg.torque[i], seg.torque[j])
                - arm.coriolis(pose, &qd)
                - Vector2::new(qd[0] * self.p.friction[i], qd[1] * self.p.friction[j]);
            if let Some(contact) = &contact {
                tau += contact[a];
            }
            let qdd = solve_spd(&arm.mass_matrix(pose), &tau);
            dx[i] = qd[0];
            dx[j] = qd[1];
            dx[4 + i] = qdd[0];
            dx[4 + j] = qdd[1];
            tip_acc += jacobians[a] * qdd + arm.jacobian_dot_qdot(pose, &qd);
        }
        if self.grasped {
            dx[8] = (tip_acc[0] * 0.5 - x[8]) * seg.filter_rate;
            dx[9] = (tip_acc[1] * 0.5 - x[9]) * seg.filter_rate;
        }
        dx
    }

    /// Tip positions of both arms for state `x`.
    pub(crate) fn tips<T: Real>(&self, x: &[T; STATES]) -> [Vector2<T>; 2] {
        let poses = poses_at(x);
        std::array::from_fn(|a| self.arms[a].tip(&poses[a]))
    }

    /// Kinetic energy of both arms, J (the load's is not included).
    pub fn kinetic_energy(&self) -> f64 {
        let poses = poses_at(&self.x);
        (0..2)
            .map(|a| {
                let qd = Vector2::new(self.x[4 + 2 * a], self.x[5 + 2 * a]);
                self.arms[a].kinetic_energy(&poses[a], &qd)
            })
            .sum()
    }

    /// Power dissipated by the joint friction, sum of b_i omega_i^2, W.
    pub fn friction_power(&self) -> f64 {
        (0..4)
            .map(|i| self.p.friction[i] * self.x[4 + i] * self.x[4 + i])
            .sum()
    }
}

/// Solves M x = b for a symmetric positive definite 2x2 M.
fn solve_spd<T: Real>(m: &Matrix2<T>, b: &Vector2<T>) -> Vector2<T> {
    let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    // One division: a division costs several multiplications.
    Vector2::new(
        m[(1, 1)] * b[0] - m[(0, 1)] * b[1],
        m[(0, 0)] * b[1] - m[(1, 0)] * b[0],
    ) * (T::one() / det)
}
