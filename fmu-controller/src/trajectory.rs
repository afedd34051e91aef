//! The reference trajectory: tip and load paths of Eqs. (40)-(45), and the joint reference that
//! the controller's nominal arms need to follow them (inverse kinematics, then the Jacobian for
//! the rates and accelerations).

use nalgebra::{Matrix2, Vector2};
use planar_arm::{Arm, Elbow, IkError, Pose};
use serde::{Deserialize, Serialize};

/// The blend s(t) = exp(-50 t^3) of Eqs. (40)-(45) and its first and second time derivatives,
/// `[s, s', s'']`.
///
/// s' = -150 t^2 s and s'' = (22500 t^4 - 300 t) s. Before the blend starts (t < 0) the path holds
/// its initial point (s = 1): the formula would grow without bound there, and since s'(0) =
/// s''(0) = 0 the held point joins it with continuous velocity and acceleration.
pub fn blend(t: f64) -> [f64; 3] {
    if t <= 0.0 {
        return [1.0, 0.0, 0.0];
    }
    // The libm crate's exp, compiled into the FMU like the arms' trigonometry, so that the
    // reference is the same whatever C library the host has (glibc's exp differs from it in the
    // last bit for a few per cent of arguments, and has changed between glibc versions).
    let s = libm::exp(-50.0 * t * t * t);
    let t2 = t * t;
    [s, -150.0 * t2 * s, (22500.0 * t2 * t2 - 300.0 * t) * s]
}

/// Position, velocity and acceleration of a point of the plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Position, m.
    pub p: Vector2<f64>,
    /// Velocity, m/s.
    pub v: Vector2<f64>,
    /// Acceleration, m/s^2.
    pub a: Vector2<f64>,
}

impl Motion {
    /// The blended motion from `start` to `end`, `t` after the blend began: p = end + (start -
    /// end) s(t), Eqs. (40)-(45).
    pub fn blended(start: [f64; 2], end: [f64; 2], t: f64) -> Self {
        Self::blended_by(start, end, blend(t))
    }

    /// As [`Motion::blended`] for the blend values `[s, s', s'']` of [`blend`], so that paths
    /// blended at the same time share one evaluation.
    pub fn blended_by(start: [f64; 2], end: [f64; 2], [s, ds, dds]: [f64; 3]) -> Self {
        let from = Vector2::from(start);
        let to = Vector2::from(end);
        let span = from - to;
        Motion {
            p: to + span * s,
            v: span * ds,
            a: span * dds,
        }
    }

    /// A point at rest at `p`.
    pub fn at(p: [f64; 2]) -> Self {
        Motion {
            p: Vector2::from(p),
            v: Vector2::zeros(),
            a: Vector2::zeros(),
        }
    }

    /// The same motion shifted by `dx` along x.
    pub fn shifted_x(&self, dx: f64) -> Self {
        Motion {
            p: self.p + Vector2::new(dx, 0.0),
            ..*self
        }
    }
}

/// The planned task: the two tip paths of the approach and the load path of the transport, each
/// as (x_initial, y_initial, x_final, y_final) like the FMU parameters, and the grasp time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Tip of arm 1 during the approach, Eqs. (40)-(41).
    pub tip1: [f64; 4],
    /// Tip of arm 2 during the approach, Eqs. (42)-(43).
    pub tip2: [f64; 4],
    /// Load centre during the transport, Eqs. (44)-(45).
    pub load: [f64; 4],
    /// End of the approach, start of the transport, s.
    pub t_grasp: f64,
}

/// The task-space reference at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskReference {
    /// Whether the tips hold the load (transport phase).
    pub grasp: bool,
    /// Load centre reference, Eqs. (44)-(45), m.
    pub load: Vector2<f64>,
    /// Tip motions of arm 1 and arm 2.
    pub tips: [Motion; 2],
}

/// Start and end point of a path given as (xi, yi, xf, yf).
fn ends(path: &[f64; 4]) -> ([f64; 2], [f64; 2]) {
    ([path[0], path[1]], [path[2], path[3]])
}

impl Plan {
    /// Whether `t` is in the transport phase: t >= t_grasp, where a time within the same instant
    /// as t_grasp ([`facts::reached`]) counts as t_grasp, so that a time summed from
    /// communication steps does not miss the grasp by a rounding error.
    pub fn grasp_at(&self, t: f64) -> bool {
        facts::reached(t, self.t_grasp)
    }

    /// The reference at time `t` for a load of width `d1`. Approach: each tip on its own path,
    /// blended from t = 0, with the load reference at its initial point. Transport: the load
    /// centre blended from t_grasp, tip 1 at +d1/2 and tip 2 at -d1/2 from it along x.
    pub fn task(&self, t: f64, d1: f64) -> TaskReference {
        if self.grasp_at(t) {
            let load = self.load_motion(t);
            TaskReference {
                grasp: true,
                load: load.p,
                tips: Self::held_tips(&load, d1),
            }
        } else {
            TaskReference {
                grasp: false,
                load: Vector2::new(self.load[0], self.load[1]),
                tips: self.approach_tips(t),
            }
        }
    }

    /// The approach paths of the tips, Eqs. (40)-(43).
    fn approach_tips(&self, t: f64) -> [Motion; 2] {
        let (s1, e1) = ends(&self.tip1);
        let (s2, e2) = ends(&self.tip2);
        let b = blend(t);
        [Motion::blended_by(s1, e1, b), Motion::blended_by(s2, e2, b)]
    }

    /// The load path of the transport, Eqs. (44)-(45).
    fn load_motion(&self, t: f64) -> Motion {
        let (start, end) = ends(&self.load);
        Motion::blended(start, end, t - self.t_grasp)
    }

    /// Tip 1 at +d1/2, tip 2 at -d1/2 from the load centre along x.
    fn held_tips(load: &Motion, d1: f64) -> [Motion; 2] {
        [load.shifted_x(0.5 * d1), load.shifted_x(-0.5 * d1)]
    }

    /// How far (m) the tip references jump at t_grasp, from the end of the approach to the start
    /// of the transport: zero when the approach ends where the transport begins.
    pub fn grasp_jump(&self, d1: f64) -> f64 {
        let before = self.approach_tips(self.t_grasp);
        let after = Self::held_tips(&self.load_motion(self.t_grasp), d1);
        (0..2)
            .map(|a| (before[a].p - after[a].p).norm())
            .fold(0.0, f64::max)
    }
}

/// The elbow branch of each arm: arm 1 with theta2 > 0, arm 2 with theta4 < 0 (the paper's
/// initial pose (0, pi/2, pi, -pi/2) is on these branches).
pub const ELBOWS: [Elbow; 2] = [Elbow::Positive, Elbow::Negative];

/// A Jacobian with |det J| below this fraction of L_a L_b (that is |sin q2| below it: the arm
/// stretched or folded) is singular: J^-1 would amplify the tip rates a millionfold or more.
pub const SINGULAR: f64 = 1e-6;

/// The joint-space reference of both arms: angles, rates and accelerations of joints 1..4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointReference {
    /// theta_ref, rad.
    pub q: [f64; 4],
    /// omega_ref = J^-1 xd, rad/s.
    pub qd: [f64; 4],
    /// J^-1 (xdd - J'qd), rad/s^2.
    pub qdd: [f64; 4],
    /// The nominal arms' poses at `q`.
    pub poses: [Pose; 2],
}

/// Why the joint reference does not exist.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ReferenceError {
    /// The tip target is outside the nominal arm's workspace.
    OutOfReach {
        /// 0 for arm 1, 1 for arm 2.
        arm: usize,
        /// The tip target, m.
        target: Vector2<f64>,
        /// The inverse kinematics' reason.
        cause: IkError,
    },
    /// The target is reachable, but only with a singular Jacobian.
    Singular {
        /// 0 for arm 1, 1 for arm 2.
        arm: usize,
        /// The tip target, m.
        target: Vector2<f64>,
        /// The joint angles that reach it, rad.
        q: Vector2<f64>,
        /// det J there, m^2.
        det: f64,
    },
}

impl std::fmt::Display for ReferenceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReferenceError::OutOfReach { arm, target, cause } => write!(
                f,
                "tip {} target ({}, {}) m is not reachable by nominal arm {}: {cause}",
                arm + 1,
                target[0],
                target[1],
                arm + 1
            ),
            ReferenceError::Singular { arm, target, q, det } => write!(
                f,
                "tip {} target ({}, {}) m needs joint angles ({}, {}) rad where the Jacobian of nominal \
                 arm {} is singular (det J = {det:e} m2)",
                arm + 1,
                target[0],
                target[1],
                q[0],
                q[1],
                arm + 1
            ),
        }
    }
}

/// The reference of one arm (`arm`: 0 or 1) whose tip follows `tip`: inverse kinematics on the
/// arm's branch of [`ELBOWS`], each angle within pi of `near`, then qd = J^-1 xd and
/// qdd = J^-1 (xdd - J'qd). Returns (q, qd, qdd) and the pose at q.
pub fn arm_reference(
    arm: usize,
    model: &Arm,
    tip: &Motion,
    near: &Vector2<f64>,
) -> Result<([Vector2<f64>; 3], Pose), ReferenceError> {
    let elbow = if arm == 0 { ELBOWS[0] } else { ELBOWS[1] };
    let (q, pose) = model
        .inverse_kinematics_posed(&tip.p, elbow, near)
        .map_err(|cause| ReferenceError::OutOfReach {
            arm,
            target: tip.p,
            cause,
        })?;
    let jac = model.jacobian(&pose);
    let det = jac[(0, 0)] * jac[(1, 1)] - jac[(0, 1)] * jac[(1, 0)];
    let [la, lb] = model.links().length;
    if det.is_nan() || det.abs() <= SINGULAR * la * lb {
        return Err(ReferenceError::Singular {
            arm,
            target: tip.p,
            q,
            det,
        });
    }
    let inverse = Matrix2::new(jac[(1, 1)], -jac[(0, 1)], -jac[(1, 0)], jac[(0, 0)]) * (1.0 / det);
    let qd = inverse * tip.v;
    let qdd = inverse * (tip.a - model.jacobian_dot_qdot(&pose, &qd));
    Ok(([q, qd, qdd], pose))
}

/// The joint reference that puts both nominal arms' tips on `tips`, each angle within pi of
/// `near` (the previous reference, or the measured angles at the first sample) so that the
/// reference is continuous; see [`arm_reference`].
pub fn joint_reference(
    arms: &[Arm; 2],
    tips: &[Motion; 2],
    near: &[f64; 4],
) -> Result<JointReference, ReferenceError> {
    let mut r = JointReference {
        q: [0.0; 4],
        qd: [0.0; 4],
        qdd: [0.0; 4],
        poses: [Pose::new(&Vector2::zeros()); 2],
    };
    for (a, (model, tip)) in arms.iter().zip(tips).enumerate() {
        let (i, j) = (2 * a, 2 * a + 1);
        let ([q, qd, qdd], pose) = arm_reference(a, model, tip, &Vector2::new(near[i], near[j]))?;
        r.poses[a] = pose;
        (r.q[i], r.q[j]) = (q[0], q[1]);
        (r.qd[i], r.qd[j]) = (qd[0], qd[1]);
        (r.qdd[i], r.qdd[j]) = (qdd[0], qdd[1]);
    }
    Ok(r)
}
