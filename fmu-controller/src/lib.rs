//! DualArmController: the trajectory planner and the joint controllers of the dual-arm robot.
//!
//! A discrete controller sampled at the communication points. In each fmi2DoStep(t, h) it reads
//! the measured joint angles and rates as the values at t + h, computes the reference of
//! Eqs. (40)-(45) at t + h through the inverse kinematics of its own nominal arm model, updates
//! its discrete state (the PID integral, the SMC equivalent-control estimate) and publishes the
//! torques for t + h. The law is chosen by the Enumeration parameter `law`: PID (Eq. 37), the
//! chattering-free SMC (Eqs. 22, 35, 36) or the SMC with sign(sigma) (Eqs. 38, 39).

use fmu_core::{Checks, Log, Memo, Model, ModelInfo, ParameterError, StepFailure, VariableTable};
use nalgebra::Vector2;
use planar_arm::variables::WithLinks;
use planar_arm::{Arm, DualArmLinks, Links};
use serde::{Deserialize, Serialize};

mod doc;
pub mod laws;
mod model_exchange;
pub mod trajectory;
pub mod variables;

use laws::filter_update;
pub use laws::{filter_step, filter_weight, sign, torque, Law, CONTROL_LAW};
use model_exchange::Samples;
use trajectory::{arm_reference, joint_reference, Motion, Plan};

/// Per-joint gains of the three laws (joints 1..4): the tunable parameters `Kp`, `tau_i`,
/// `tau_d`, `lambda`, `Gamma`, `tau` of [`variables`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    pub kp: [f64; 4],
    pub tau_i: [f64; 4],
    pub tau_d: [f64; 4],
    pub lambda: [f64; 4],
    pub gamma: [f64; 4],
    pub tau: [f64; 4],
}

/// The controller's own model of the arms, the parameters `m`, `I`, `L`, `k`, `d1`, `d2`:
/// nominal values, which may differ from the plant's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Nominal {
    pub links: DualArmLinks,
    pub d1: f64,
    pub d2: f64,
}

/// The controller's parameters (see [`variables`] for each one's meaning and unit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Item value of [`CONTROL_LAW`].
    pub law: i32,
    pub gains: Gains,
    pub nominal: Nominal,
    /// Trajectory points and grasp time.
    pub plan: Plan,
    /// `sample.period`: the sampling period of the laws under Model Exchange, s.
    pub sample_period: f64,
}

/// The measured joint state: the inputs `theta` and `omega`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    pub theta: [f64; 4],
    pub omega: [f64; 4],
}

/// Everything the controller computes at a sampling instant t_k: the outputs of the same names
/// in [`variables`] (`tips_ref` holds `tip1_ref.x` .. `tip2_ref.y`) and the discrete state
/// carried to the next sample: `theta_ref` is also the continuity anchor of the next inverse
/// kinematics, and two values are state only:
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub theta_ref: [f64; 4],
    pub omega_ref: [f64; 4],
    pub alpha_ref: [f64; 4],
    pub e: [f64; 4],
    /// edot_k = omega_ref - omega, rad/s.
    pub edot: [f64; 4],
    pub sigma: [f64; 4],
    /// The PID integral I_k = I_{k-1} + e_k h, rad s.
    pub integral: [f64; 4],
    pub u_eq: [f64; 4],
    pub u: [f64; 4],
    pub ise_e: [f64; 4],
    pub ise_u: [f64; 4],
    pub e_max: [f64; 4],
    pub grasp: bool,
    pub load_ref: [f64; 2],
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
    /// The filter weights alpha_j = 1 - exp(-h / tau_j) for the (h, tau) of the last step, so
    /// that a run of equal steps computes them once.
    #[serde(skip)]
    weights: Memo<5, [f64; 4]>,
    /// Model Exchange: the sampling grid and the last sample taken on it.
    samples: Samples,
}

impl WithLinks for Controller {
    fn links(&self) -> &DualArmLinks {
        &self.p.nominal.links
    }
    fn links_mut(&mut self) -> &mut DualArmLinks {
        &mut self.p.nominal.links
    }
}

impl Nominal {
    /// The links of nominal arm `arm` (0 or 1), with its base at (+d2/2, 0) or (-d2/2, 0).
    fn links(&self, arm: usize) -> Links {
        self.links.arm(arm, self.d2)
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
    fn compute(&self, t: f64, step: Option<(f64, &[f64; 4])>) -> Result<Sample, String> {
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
            s.u_eq = std::array::from_fn(|j| filter_update(prev.u_eq[j], prev.u[j], w[j]));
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

    /// The sample at `t + h`, a step of `h` after the current one (the law code of both
    /// interfaces: Co-Simulation's fmi2DoStep, Model Exchange's sample events).
    fn sample_after(&mut self, t: f64, h: f64) -> Result<Sample, String> {
        let tau = &self.p.gains.tau;
        let weights = self.weights.get_or([h, tau[0], tau[1], tau[2], tau[3]], || {
            std::array::from_fn(|j| filter_weight(h, tau[j]))
        });
        self.compute(t + h, Some((h, &weights)))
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
        stop_time: facts::PAPER_STOP_TIME,
        step_size: facts::PAPER_STEP,
        documentation: doc::HTML,
    };

    fn variable_table() -> &'static VariableTable<Self> {
        &variables::VARIABLES
    }

    fn new() -> Self {
        let zero = [0.0; 4];
        let nominal = Nominal {
            links: DualArmLinks::ZERO,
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
                sample_period: 0.0,
            },
            input: Inputs {
                theta: zero,
                omega: zero,
            },
            s: Sample::default(),
            arms: nominal.arms(),
            weights: Memo::default(),
            samples: Samples::default(),
        }
    }

    fn validate(&self) -> Result<(), Vec<ParameterError>> {
        let mut checks = Checks::default();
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
        self.samples = Samples::starting_at(start_time);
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
        match self.sample_after(t, h) {
            Ok(s) => {
                self.s = s;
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
