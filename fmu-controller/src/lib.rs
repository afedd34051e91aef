//! DualArmController: the trajectory planner and the joint controllers of the dual-arm robot.
//!
//! A discrete controller sampled at the communication points. In each fmi2DoStep(t, h) it reads
//! the measured joint angles and rates as the values at t + h, computes the reference of
//! Eqs. (40)-(45) at t + h through the inverse kinematics of its own nominal arm model, updates
//! its discrete state (the PID integral, the SMC equivalent-control estimate) and publishes the
//! torques for t + h. The law is chosen by the Enumeration parameter `law`: PID (Eq. 37), the
//! chattering-free SMC (Eqs. 22, 35, 36) or the SMC with sign(sigma) (Eqs. 38, 39).

use fmi2::units::{KG, KG_M2, M, N2_M2_S, N_M, N_M_PER_RAD, PER_S, RAD, RAD2_S, RAD_PER_S, RAD_PER_S2, S};
use fmi2::{
    Checks, EnumType, Log, Model, ModelInfo, ParameterError, StepFailure, Table, Variable, VariableTable,
};
use nalgebra::Vector2;
use planar_arm::{Arm, Links, Pose};
use serde::{Deserialize, Serialize};

mod doc;
pub mod trajectory;

use trajectory::{arm_reference, joint_reference, Motion, Plan};

/// The declared type of `law`.
pub static CONTROL_LAW: EnumType = EnumType {
    name: "ControlLaw",
    description: "Joint control law of the DualArmController",
    items: &[
        ("PID", 1, "PID, Eq. (37)"),
        (
            "SMC",
            2,
            "Chattering-free sliding mode control: filtered equivalent control plus M Gamma sigma, Eqs. (22), (35), (36)",
        ),
        (
            "SMC_sign",
            3,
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
        match value {
            1 => Some(Law::Pid),
            2 => Some(Law::Smc),
            3 => Some(Law::SmcSign),
            _ => None,
        }
    }
}

/// Per-joint gains of the three laws (joints 1..4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    /// PID proportional gain, N m/rad.
    pub kp: [f64; 4],
    /// PID integral time, s.
    pub tau_i: [f64; 4],
    /// PID derivative time, s.
    pub tau_d: [f64; 4],
    /// Sliding-surface slope of Eq. (22), 1/s.
    pub lambda: [f64; 4],
    /// Reaching gain of Eqs. (36), (39).
    pub gamma: [f64; 4],
    /// Time constant of the equivalent-control filter of Eq. (35), s.
    pub tau: [f64; 4],
}

/// The controller's own model of the arms: nominal values, which may differ from the plant's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Nominal {
    /// Link masses, kg (links 1, 2: arm 1; links 3, 4: arm 2).
    pub mass: [f64; 4],
    /// Link moments of inertia about their centres of mass, kg m^2.
    pub inertia: [f64; 4],
    /// Link lengths, m.
    pub length: [f64; 4],
    /// Joint-to-centre-of-mass distances, m.
    pub com: [f64; 4],
    /// Load width, m.
    pub d1: f64,
    /// Distance between the arm bases, m.
    pub d2: f64,
}

/// The controller's parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Item value of [`CONTROL_LAW`].
    pub law: i32,
    /// Gains.
    pub gains: Gains,
    /// Nominal arm model.
    pub nominal: Nominal,
    /// Trajectory points and grasp time.
    pub plan: Plan,
}

/// The measured joint state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Joint angles, rad.
    pub theta: [f64; 4],
    /// Joint rates, rad/s.
    pub omega: [f64; 4],
}

/// Everything the controller computes at a sampling instant t_k: the outputs and the discrete
/// state carried to the next sample.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Reference angles theta_ref(t_k), rad; also the continuity anchor of the next sample.
    pub theta_ref: [f64; 4],
    /// Reference rates, rad/s.
    pub omega_ref: [f64; 4],
    /// Reference accelerations, rad/s^2.
    pub alpha_ref: [f64; 4],
    /// e_k = theta_ref - theta, rad.
    pub e: [f64; 4],
    /// edot_k = omega_ref - omega, rad/s.
    pub edot: [f64; 4],
    /// sigma_k = lambda e_k + edot_k, rad/s.
    pub sigma: [f64; 4],
    /// PID integral I_k = I_{k-1} + e_k h, rad s.
    pub integral: [f64; 4],
    /// Equivalent-control estimate uhat_k of Eq. (35), N m.
    pub u_eq: [f64; 4],
    /// Torque u_k, N m.
    pub u: [f64; 4],
    /// Sum of e^2 h over the steps, rad^2 s.
    pub ise_e: [f64; 4],
    /// Sum of u^2 h over the steps, N^2 m^2 s.
    pub ise_u: [f64; 4],
    /// Largest |e| over the steps, rad.
    pub e_max: [f64; 4],
    /// Transport phase: t_k >= t_grasp.
    pub grasp: bool,
    /// Load centre reference, m.
    pub load_ref: [f64; 2],
    /// Tip references (x1, y1, x2, y2), m.
    pub tips_ref: [f64; 4],
}

impl Sample {
    fn all_finite(&self) -> bool {
        [
            &self.theta_ref,
            &self.omega_ref,
            &self.alpha_ref,
            &self.e,
            &self.edot,
            &self.sigma,
            &self.integral,
            &self.u_eq,
            &self.u,
            &self.ise_e,
            &self.ise_u,
            &self.e_max,
            &self.tips_ref,
        ]
        .iter()
        .all(|v| v.iter().all(|x| x.is_finite()))
            && self.load_ref.iter().all(|x| x.is_finite())
    }
}

/// The DualArmController model: parameters, inputs, the last sample and the nominal arms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    /// Parameters.
    pub p: Parameters,
    /// Inputs.
    pub input: Inputs,
    s: Sample,
    arms: [Arm; 2],
    #[serde(skip)]
    weights: FilterWeights,
}

/// The filter weights alpha_j = 1 - exp(-h / tau_j) of the last step and the (h, tau) they are
/// for, kept so that a run of equal steps computes them once. Derived data: not part of the FMU
/// state, and any two compare equal.
#[derive(Debug, Clone, Copy, Default)]
struct FilterWeights {
    key: Option<(u64, [u64; 4])>,
    alpha: [f64; 4],
}

impl PartialEq for FilterWeights {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl FilterWeights {
    /// The weights for a step `h` with time constants `tau`: these if they are for them.
    fn for_step(&self, h: f64, tau: &[f64; 4]) -> FilterWeights {
        let key = Some((h.to_bits(), tau.map(f64::to_bits)));
        if self.key == key {
            *self
        } else {
            FilterWeights {
                key,
                alpha: std::array::from_fn(|j| filter_weight(h, tau[j])),
            }
        }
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

fn filter_update(u_eq: f64, u_prev: f64, alpha: f64) -> f64 {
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

static VARIABLES: VariableTable<Controller> = VariableTable::new(variables);

/// A Real parameter for one coordinate of a trajectory point, `plan.$path[$i]`.
macro_rules! point_parameter {
    ($t:expr, $name:literal, $description:literal, $start:expr, $path:ident[$i:literal]) => {
        $t.real_parameter(
            $name,
            $description,
            Some(&M),
            $start,
            |m, _| m.p.plan.$path[$i],
            |m, _, v| m.p.plan.$path[$i] = v,
        )
    };
}

fn variables() -> Vec<Variable<Controller>> {
    let mut t = Table::<Controller>::new();
    // "<what> of joint j<note>".
    let joint = |what: &'static str, note: &'static str| move |j: usize| format!("{what} of joint {j}{note}");
    let link = |what: &'static str| {
        move |j: usize| format!("Nominal {what} of link {j} (links 1, 2: arm 1; 3, 4: arm 2)")
    };
    t.real_inputs(
        "theta",
        joint(
            "Measured angle",
            " (wire from the plant's theta; the start values are the paper's initial angles)",
        ),
        Some(&RAD),
        [
            0.0,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::PI,
            -std::f64::consts::FRAC_PI_2,
        ],
        |m, i| m.input.theta[i],
        |m, i, v| m.input.theta[i] = v,
    )
    .real_inputs(
        "omega",
        joint("Measured angular velocity", " (wire from the plant's omega)"),
        Some(&RAD_PER_S),
        [0.0; 4],
        |m, i| m.input.omega[i],
        |m, i, v| m.input.omega[i] = v,
    );
    t.real_outputs(
        "u",
        4,
        joint(
            "Control torque",
            " (wire to the plant's u), Eqs. (36), (37), (39)",
        ),
        Some(&N_M),
        |m, i| m.s.u[i],
    )
    .depending_on_inputs(4)
    .real_outputs(
        "theta_ref",
        4,
        joint(
            "Reference angle",
            ", from the inverse kinematics of the nominal arm",
        ),
        Some(&RAD),
        |m, i| m.s.theta_ref[i],
    )
    // At initialization the reference is unwrapped next to the measured angles.
    .depending_on_inputs(4)
    .real_outputs(
        "omega_ref",
        4,
        joint("Reference angular velocity", ", J^-1 xd"),
        Some(&RAD_PER_S),
        |m, i| m.s.omega_ref[i],
    )
    .real_outputs(
        "e",
        4,
        joint("Tracking error theta_ref - theta", ""),
        Some(&RAD),
        |m, i| m.s.e[i],
    )
    .depending_on_inputs(4)
    .real_outputs(
        "sigma",
        4,
        joint("Sliding variable lambda e + edot", ", Eq. (22)"),
        Some(&RAD_PER_S),
        |m, i| m.s.sigma[i],
    )
    .depending_on_inputs(4)
    .boolean_output(
        "grasp",
        "True from t_grasp on (transport phase): wire to the plant's grasp input",
        |m, _| m.s.grasp,
    )
    .real_output(
        "load_ref.x",
        "Load centre reference, x, Eq. (44)",
        Some(&M),
        |m, _| m.s.load_ref[0],
    )
    .real_output(
        "load_ref.y",
        "Load centre reference, y, Eq. (45)",
        Some(&M),
        |m, _| m.s.load_ref[1],
    )
    .real_outputs(
        "ise_e",
        4,
        joint(
            "ISE of the tracking error",
            ", sum of e^2 h over the steps (Table 1)",
        ),
        Some(&RAD2_S),
        |m, i| m.s.ise_e[i],
    )
    .real_outputs(
        "ise_u",
        4,
        joint("ISE of the torque", ", sum of u^2 h over the steps (Table 2)"),
        Some(&N2_M2_S),
        |m, i| m.s.ise_u[i],
    )
    .real_outputs(
        "alpha_ref",
        4,
        joint("Reference angular acceleration", ", J^-1 (xdd - J'qd)"),
        Some(&RAD_PER_S2),
        |m, i| m.s.alpha_ref[i],
    )
    .real_outputs(
        "u_eq",
        4,
        joint(
            "Equivalent-control estimate uhat",
            ", Eq. (35) (tracks the applied torque under every law)",
        ),
        Some(&N_M),
        |m, i| m.s.u_eq[i],
    )
    .real_outputs(
        "e_max",
        4,
        joint("Largest |e| over the steps", ""),
        Some(&RAD),
        |m, i| m.s.e_max[i],
    )
    .real_output(
        "tip1_ref.x",
        "Tip reference of arm 1, x, Eq. (40) or load_ref.x + d1/2",
        Some(&M),
        |m, _| m.s.tips_ref[0],
    )
    .real_output(
        "tip1_ref.y",
        "Tip reference of arm 1, y, Eq. (41) or load_ref.y",
        Some(&M),
        |m, _| m.s.tips_ref[1],
    )
    .real_output(
        "tip2_ref.x",
        "Tip reference of arm 2, x, Eq. (42) or load_ref.x - d1/2",
        Some(&M),
        |m, _| m.s.tips_ref[2],
    )
    .real_output(
        "tip2_ref.y",
        "Tip reference of arm 2, y, Eq. (43) or load_ref.y",
        Some(&M),
        |m, _| m.s.tips_ref[3],
    );
    t.enumeration_parameter(
        "law",
        "Control law: 1 = PID (Eq. 37), 2 = SMC (Eqs. 35, 36), 3 = SMC_sign (Eq. 39); tunable",
        &CONTROL_LAW,
        Law::Smc as i32,
        |m, _| m.p.law,
        |m, _, v| m.p.law = v,
    )
    .tunable(1)
    .real_parameters(
        "Kp",
        joint("PID proportional gain Kp", ", Eq. (37); tunable"),
        Some(&N_M_PER_RAD),
        [30000.0; 4],
        |m, i| m.p.gains.kp[i],
        |m, i, v| m.p.gains.kp[i] = v,
    )
    .non_negative(4)
    .tunable(4)
    .real_parameters(
        "tau_i",
        joint("PID integral time tau_i", ", Eq. (37); tunable"),
        Some(&S),
        [0.1; 4],
        |m, i| m.p.gains.tau_i[i],
        |m, i, v| m.p.gains.tau_i[i] = v,
    )
    .positive(4)
    .tunable(4)
    .real_parameters(
        "tau_d",
        joint("PID derivative time tau_d", ", Eq. (37); tunable"),
        Some(&S),
        [0.01; 4],
        |m, i| m.p.gains.tau_d[i],
        |m, i, v| m.p.gains.tau_d[i] = v,
    )
    .non_negative(4)
    .tunable(4)
    .real_parameters(
        "lambda",
        joint("Sliding-surface slope lambda", ", Eq. (22); tunable"),
        Some(&PER_S),
        [2.0; 4],
        |m, i| m.p.gains.lambda[i],
        |m, i, v| m.p.gains.lambda[i] = v,
    )
    .non_negative(4)
    .tunable(4)
    .real_parameters(
        "Gamma",
        joint(
            "Reaching gain Gamma",
            ", Eqs. (36), (39): the paper uses 1000 (1/s) for SMC, the start value, and 70 (rad/s2) \
             for SMC_sign, which a scenario must set; tunable",
        ),
        None,
        [1000.0; 4],
        |m, i| m.p.gains.gamma[i],
        |m, i, v| m.p.gains.gamma[i] = v,
    )
    .non_negative(4)
    .tunable(4)
    .real_parameters(
        "tau",
        joint(
            "Time constant tau of the equivalent-control filter",
            ", Eq. (35); tunable",
        ),
        Some(&S),
        [0.001; 4],
        |m, i| m.p.gains.tau[i],
        |m, i, v| m.p.gains.tau[i] = v,
    )
    .positive(4)
    .tunable(4)
    .real_parameters(
        "m",
        link("mass"),
        Some(&KG),
        [1.0; 4],
        |m, i| m.p.nominal.mass[i],
        |m, i, v| m.p.nominal.mass[i] = v,
    )
    .non_negative(4)
    .real_parameters(
        "I",
        link("moment of inertia about the centre of mass"),
        Some(&KG_M2),
        [0.0833; 4],
        |m, i| m.p.nominal.inertia[i],
        |m, i, v| m.p.nominal.inertia[i] = v,
    )
    .positive(4)
    .real_parameters(
        "L",
        link("length"),
        Some(&M),
        [1.0; 4],
        |m, i| m.p.nominal.length[i],
        |m, i, v| m.p.nominal.length[i] = v,
    )
    .positive(4)
    .real_parameters(
        "k",
        link("distance from the preceding joint to the centre of mass"),
        Some(&M),
        [0.5; 4],
        |m, i| m.p.nominal.com[i],
        |m, i, v| m.p.nominal.com[i] = v,
    )
    .non_negative(4)
    .real_parameter(
        "d1",
        "Nominal load width: the tips are held at load_ref.x +/- d1/2",
        Some(&M),
        0.2,
        |m, _| m.p.nominal.d1,
        |m, _, v| m.p.nominal.d1 = v,
    )
    .non_negative(1)
    .real_parameter(
        "d2",
        "Nominal distance between the arm bases (arm 1 at +d2/2, arm 2 at -d2/2)",
        Some(&M),
        1.0,
        |m, _| m.p.nominal.d2,
        |m, _, v| m.p.nominal.d2 = v,
    );
    point_parameter!(
        t,
        "tip1.xi",
        "Tip of arm 1 at the start of the approach, x",
        1.5,
        tip1[0]
    );
    point_parameter!(
        t,
        "tip1.yi",
        "Tip of arm 1 at the start of the approach, y",
        1.0,
        tip1[1]
    );
    point_parameter!(
        t,
        "tip1.xf",
        "Tip of arm 1 at the end of the approach, x",
        0.1,
        tip1[2]
    );
    point_parameter!(
        t,
        "tip1.yf",
        "Tip of arm 1 at the end of the approach, y",
        1.5,
        tip1[3]
    );
    point_parameter!(
        t,
        "tip2.xi",
        "Tip of arm 2 at the start of the approach, x",
        -1.5,
        tip2[0]
    );
    point_parameter!(
        t,
        "tip2.yi",
        "Tip of arm 2 at the start of the approach, y",
        1.0,
        tip2[1]
    );
    point_parameter!(
        t,
        "tip2.xf",
        "Tip of arm 2 at the end of the approach, x",
        -0.1,
        tip2[2]
    );
    point_parameter!(
        t,
        "tip2.yf",
        "Tip of arm 2 at the end of the approach, y",
        1.5,
        tip2[3]
    );
    point_parameter!(
        t,
        "load.xi",
        "Load centre at the start of the transport, x",
        0.0,
        load[0]
    );
    point_parameter!(
        t,
        "load.yi",
        "Load centre at the start of the transport, y",
        1.5,
        load[1]
    );
    point_parameter!(
        t,
        "load.xf",
        "Load centre at the end of the transport, x",
        0.5,
        load[2]
    );
    point_parameter!(
        t,
        "load.yf",
        "Load centre at the end of the transport, y",
        1.75,
        load[3]
    );
    t.real_parameter(
        "t_grasp",
        "End of the approach and start of the transport (grasp output true from then on)",
        Some(&S),
        2.0,
        |m, _| m.p.plan.t_grasp,
        |m, _, v| m.p.plan.t_grasp = v,
    );
    t.build()
}

impl Nominal {
    /// The links of nominal arm `arm` (0 or 1), with its base at (+d2/2, 0) or (-d2/2, 0).
    fn links(&self, arm: usize) -> Links {
        Links::of_dual_arm(arm, &self.mass, &self.inertia, &self.length, &self.com, self.d2)
    }

    fn arms(&self) -> [Arm; 2] {
        [Arm::new(self.links(0)), Arm::new(self.links(1))]
    }
}

impl Controller {
    /// The nominal arms as built at initialization.
    pub fn arms(&self) -> &[Arm; 2] {
        &self.arms
    }

    /// The last sample: outputs and discrete state.
    pub fn sample(&self) -> &Sample {
        &self.s
    }

    /// The sample at time `t`: the first one (k = 0) when `step` is `None`, else the one a step
    /// of `h` after the current sample, with the filter weights for `h`. Computed aside, so a
    /// failure changes nothing.
    fn compute(&self, t: f64, step: Option<(f64, &FilterWeights)>) -> Result<Sample, String> {
        let h = step.map(|(h, _)| h);
        let law =
            Law::from_item(self.p.law).ok_or_else(|| format!("law = {} is not a ControlLaw", self.p.law))?;
        let g = &self.p.gains;
        let task = self.p.plan.task(t, self.p.nominal.d1);
        let near = if h.is_some() {
            self.s.theta_ref
        } else {
            self.input.theta
        };
        let r = joint_reference(&self.arms, &task.tips, &near).map_err(|e| {
            let phase = if task.grasp {
                format!(
                    " (transport, load reference ({}, {}) m)",
                    task.load[0], task.load[1]
                )
            } else {
                " (approach)".to_string()
            };
            format!("t = {t}: no joint reference: {e}{phase}")
        })?;
        let (theta, omega) = (&self.input.theta, &self.input.omega);
        let mut s = Sample {
            theta_ref: r.q,
            omega_ref: r.qd,
            alpha_ref: r.qdd,
            e: std::array::from_fn(|j| r.q[j] - theta[j]),
            edot: std::array::from_fn(|j| r.qd[j] - omega[j]),
            grasp: task.grasp,
            load_ref: [task.load[0], task.load[1]],
            tips_ref: [
                task.tips[0].p[0],
                task.tips[0].p[1],
                task.tips[1].p[0],
                task.tips[1].p[1],
            ],
            ..Sample::default()
        };
        s.sigma = std::array::from_fn(|j| g.lambda[j] * s.e[j] + s.edot[j]);
        let prev = &self.s;
        if let Some((h, w)) = step {
            s.integral = std::array::from_fn(|j| prev.integral[j] + s.e[j] * h);
            s.u_eq = std::array::from_fn(|j| filter_update(prev.u_eq[j], prev.u[j], w.alpha[j]));
        }
        s.u = torque(law, g, &self.arms, &r.poses, &s);
        if let Some(h) = h {
            s.ise_e = std::array::from_fn(|j| prev.ise_e[j] + s.e[j] * s.e[j] * h);
            s.ise_u = std::array::from_fn(|j| prev.ise_u[j] + s.u[j] * s.u[j] * h);
            s.e_max = std::array::from_fn(|j| prev.e_max[j].max(s.e[j].abs()));
        }
        if !s.all_finite() {
            return Err(format!(
                "t = {t}: the control law gives non-finite values (u = {:?} N m, e = {:?} rad)",
                s.u, s.e
            ));
        }
        Ok(s)
    }

    /// Checks that nominal arm `arm` reaches `target` away from a singular pose; `names` and
    /// `point` are the parameters that place the target.
    fn check_reach(&self, checks: &mut Checks, names: &str, point: [f64; 2], arm: usize, target: [f64; 2]) {
        let arms = self.p.nominal.arms();
        if !arms[arm].links().length.iter().all(|l| *l > 0.0) {
            // The table's rules already report the length.
            return;
        }
        if let Err(e) = arm_reference(arm, &arms[arm], &Motion::at(target), &Vector2::zeros()) {
            checks.require(
                false,
                names,
                format!("({}, {}) ({e})", point[0], point[1]),
                "must be reachable by the nominal arm away from its singular (stretched or folded) poses",
            );
        }
    }
}

impl Model for Controller {
    const INFO: ModelInfo = ModelInfo {
        model_name: "DualArmController",
        model_identifier: "DualArmController",
        description: "Trajectory planner and PID / sliding-mode joint controllers of a dual-arm robot transporting a load (controller of the dual-arm SMC load-transport study)",
        author: facts::AUTHOR,
        copyright: facts::COPYRIGHT,
        license: env!("CARGO_PKG_LICENSE"),
        version: env!("CARGO_PKG_VERSION"),
        start_time: 0.0,
        stop_time: 5.0,
        step_size: 1e-4,
        documentation: doc::HTML,
    };

    fn variable_table() -> &'static VariableTable<Self> {
        &VARIABLES
    }

    fn new() -> Self {
        let zero = [0.0; 4];
        let nominal = Nominal {
            mass: zero,
            inertia: zero,
            length: zero,
            com: zero,
            d1: 0.0,
            d2: 0.0,
        };
        Controller {
            p: Parameters {
                law: Law::Smc as i32,
                gains: Gains {
                    kp: zero,
                    tau_i: zero,
                    tau_d: zero,
                    lambda: zero,
                    gamma: zero,
                    tau: zero,
                },
                nominal: nominal.clone(),
                plan: Plan {
                    tip1: zero,
                    tip2: zero,
                    load: zero,
                    t_grasp: 0.0,
                },
            },
            input: Inputs {
                theta: zero,
                omega: zero,
            },
            s: Sample::default(),
            arms: nominal.arms(),
            weights: FilterWeights::default(),
        }
    }

    fn validate(&self) -> Result<(), Vec<ParameterError>> {
        let mut checks = Checks::default();
        checks.require(
            Law::from_item(self.p.law).is_some(),
            "law",
            self.p.law,
            "must be 1 (PID), 2 (SMC) or 3 (SMC_sign)",
        );
        let plan = &self.p.plan;
        let half = 0.5 * self.p.nominal.d1;
        for (names, arm, path) in [("tip1", 0, &plan.tip1), ("tip2", 1, &plan.tip2)] {
            for (which, point) in [("i", [path[0], path[1]]), ("f", [path[2], path[3]])] {
                let names = format!("{names}.x{which}, {names}.y{which}");
                self.check_reach(&mut checks, &names, point, arm, point);
            }
        }
        for (names, point) in [
            ("load.xi, load.yi", [plan.load[0], plan.load[1]]),
            ("load.xf, load.yf", [plan.load[2], plan.load[3]]),
        ] {
            self.check_reach(&mut checks, names, point, 0, [point[0] + half, point[1]]);
            self.check_reach(&mut checks, names, point, 1, [point[0] - half, point[1]]);
        }
        checks.finish()
    }

    fn initialize(&mut self, start_time: f64, log: &Log) -> Result<(), String> {
        self.arms = self.p.nominal.arms();
        self.s = self.compute(start_time, None)?;
        let jump = self.p.plan.grasp_jump(self.p.nominal.d1);
        if jump > 1e-6 {
            log.warning(&format!(
                "the tip references jump by {jump} m at t_grasp = {} s: the approach does not end where \
                 the transport begins (tip1.xf, tip1.yf should be load.xi + d1/2, load.yi, and tip2.xf, \
                 tip2.yf load.xi - d1/2, load.yi)",
                self.p.plan.t_grasp
            ));
        }
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &Log) -> Result<(), StepFailure> {
        let weights = self.weights.for_step(h, &self.p.gains.tau);
        match self.compute(t + h, Some((h, &weights))) {
            Ok(s) => {
                self.s = s;
                self.weights = weights;
                Ok(())
            }
            Err(message) => Err(StepFailure::Discard {
                reached: t,
                message: format!("{message}; step refused, the controller keeps its state at t = {t}"),
            }),
        }
    }
}

#[cfg(test)]
mod tests;
