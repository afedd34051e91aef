//! The control laws: PID (Eq. 37), chattering-free SMC (Eqs. 22, 35, 36) and SMC with sign(sigma) (Eqs. 38, 39).

use fmu_core::EnumType;
use nalgebra::Vector2;
use planar_arm::{Arm, Pose};

use crate::{Gains, Sample};

/// The declared type of `law`.
pub static CONTROL_LAW: EnumType = EnumType {
    name: "ControlLaw",
    description: "Joint control law of the DualArmController",
    items: &[
        ("PID", Law::Pid as i32, "PID, Eq. (37)"),
        (
            "SMC",
            Law::Smc as i32,
            "Chattering-free sliding mode control: filtered equivalent control plus M Gamma sigma, Eqs. (22), (35), (36)",
        ),
        (
            "SMC_sign",
            Law::SmcSign as i32,
            "Sliding mode control with M Gamma sign(sigma), Eqs. (38), (39)",
        ),
    ],
};

/// The control law, as the items of [`CONTROL_LAW`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Law {
    /// Eq. (37).
    Pid = 1,
    /// Eqs. (22), (35), (36).
    Smc = 2,
    /// Eqs. (38), (39).
    SmcSign = 3,
}

impl Law {
    /// The law with this item value, if any.
    pub fn from_item(value: i32) -> Option<Law> {
        [Law::Pid, Law::Smc, Law::SmcSign]
            .into_iter()
            .find(|law| *law as i32 == value)
    }
}

/// The signum function with sign(0) = 0, so that a zero sliding variable asks for no torque.
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// The filter of Eq. (35), tau duhat/dt + uhat = u, discretized exactly for u held over a step h:
/// uhat_k = uhat_{k-1} + alpha (u_{k-1} - uhat_{k-1}), alpha = 1 - exp(-h / tau).
pub fn filter_step(u_eq: f64, u_prev: f64, h: f64, tau: f64) -> f64 {
    filter_update(u_eq, u_prev, filter_weight(h, tau))
}

/// The weight alpha = 1 - exp(-h / tau) of [`filter_step`] (as -expm1(-h / tau), accurate
/// also for small h / tau, where 1 - exp would cancel).
pub fn filter_weight(h: f64, tau: f64) -> f64 {
    -libm::expm1(-h / tau)
}

pub(crate) fn filter_update(u_eq: f64, u_prev: f64, alpha: f64) -> f64 {
    u_eq + alpha * (u_prev - u_eq)
}

/// The torques of one sample, from the errors and the discrete state already updated to t_k;
/// `poses` are the nominal arms' poses at the reference angles.
///
/// - PID, Eq. (37): u = Kp (e + tau_d edot + I / tau_i).
/// - SMC, Eq. (36): u = uhat + M_nom(theta) Gamma sigma, per arm with its 2x2 mass matrix.
/// - SMC_sign, Eq. (39): u = uhat + M_nom(theta) Gamma sign(sigma).
///
/// M_nom is taken at the measured angles theta = theta_ref - e, reached from the reference's
/// poses by a move of -e (no trigonometric call while the error is small).
pub fn torque(law: Law, g: &Gains, arms: &[Arm; 2], poses: &[Pose; 2], s: &Sample) -> [f64; 4] {
    match law {
        Law::Pid => {
            std::array::from_fn(|j| g.kp[j] * (s.e[j] + g.tau_d[j] * s.edot[j] + s.integral[j] / g.tau_i[j]))
        }
        Law::Smc | Law::SmcSign => {
            let drive = |j: usize| {
                let x = if law == Law::Smc {
                    s.sigma[j]
                } else {
                    sign(s.sigma[j])
                };
                g.gamma[j] * x
            };
            let mut u = [0.0; 4];
            for (a, arm) in arms.iter().enumerate() {
                let (i, j) = (2 * a, 2 * a + 1);
                let measured = poses[a].moved(&Vector2::new(-s.e[i], -s.e[j]));
                let m = arm.mass_matrix(&measured);
                let reach = m * Vector2::new(drive(i), drive(j));
                u[i] = s.u_eq[i] + reach[0];
                u[j] = s.u_eq[j] + reach[1];
            }
            u
        }
    }
}
