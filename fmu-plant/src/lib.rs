//! DualArmPlant: two planar two-link arms that grasp a load by friction and carry it.
//!
//! The physics is the paper's Eqs. (3)-(16) with the choices of the project's model notes:
//! the contact forces of Eqs. (13)-(16) use a first-order filtered estimate of the load
//! acceleration (a continuous state), the load mass steps at `load.t_mass`, and seeded Gaussian
//! disturbance torques are held over `noise.period`. A fixed-step RK4 integrates the ten states
//! (four angles, four rates, two filtered accelerations) with steps of at most `solver.h_max`,
//! broken at every time event so that results do not depend on the communication points: to
//! rounding when the communication points lie on the internal grid, and to about 1e-6 relative
//! otherwise (the force law of Eqs. (13)-(16) has a kink at a_x = 0, which a fixed-step integrator
//! does not locate, so moving the grid moves the error there).

use fmi2::units::{KG, KG_M2, M, M_PER_S2, N, N_M, N_M_S, RAD, RAD_PER_S, S};
use fmi2::{Log, Model, ModelInfo, StepFailure, Table, Variable, VariableTable};
use nalgebra::{Matrix2, Vector2};
use planar_arm::{Arm, Links, Pose};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

mod doc;

/// Number of continuous states: theta (4), omega (4), filtered load acceleration (2).
pub const STATES: usize = 10;

/// The plant's parameters, each an FMU parameter with the paper's value as start.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Link masses m_1..m_4, kg (links 1, 2: arm 1; links 3, 4: arm 2).
    pub mass: [f64; 4],
    /// Link moments of inertia about their centres of mass, kg m^2.
    pub inertia: [f64; 4],
    /// Link lengths, m.
    pub length: [f64; 4],
    /// Joint-to-centre-of-mass distances, m.
    pub com: [f64; 4],
    /// Viscous joint friction, N m s.
    pub friction: [f64; 4],
    /// Dry friction coefficient between tips and load.
    pub mu: f64,
    /// Load width, m.
    pub d1: f64,
    /// Distance between the arm bases, m.
    pub d2: f64,
    /// Gravity (along -z, acting only through the grasp), m/s^2.
    pub g: f64,
    /// Load mass before the step, kg.
    pub load_m0: f64,
    /// Load mass after the step, kg.
    pub load_m1: f64,
    /// Time of the load-mass step, s.
    pub load_t_mass: f64,
    /// Rest position of the load before the grasp, m.
    pub load_rest0: [f64; 2],
    /// Time constant of the load-acceleration filter, s.
    pub load_t_f: f64,
    /// Standard deviation of the disturbance torques, N m.
    pub noise_sigma: f64,
    /// Hold period of each disturbance sample, s.
    pub noise_period: f64,
    /// Seed of the disturbance sequence.
    pub noise_seed: i32,
    /// Initial joint angles, rad.
    pub theta0: [f64; 4],
    /// Initial joint rates, rad/s.
    pub omega0: [f64; 4],
    /// Largest internal integration step, s.
    pub h_max: f64,
}

/// The plant's inputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Joint torques, N m.
    pub u: [f64; 4],
    /// Whether the tips hold the load.
    pub grasp: bool,
    /// Disturbance torques added by the master, N m.
    pub w_ext: [f64; 4],
}

/// The plant's outputs besides the states, as of the FMU's time.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Tip positions (x1, y1, x2, y2), m.
    pub tips: [f64; 4],
    /// Load centre, m.
    pub load: [f64; 2],
    /// Load mass, kg.
    pub load_m: f64,
    /// Squeeze forces of arm 1 and arm 2 on the load, N.
    pub f1: f64,
    /// See `f1`.
    pub f2: f64,
    /// Vertical (in-plane y) friction force of each tip, N.
    pub fs_y: f64,
    /// Total disturbance torque in effect, N m.
    pub w: [f64; 4],
}

/// The contact forces of Eqs. (13)-(16), N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForces {
    /// Squeeze force between tip 1 and the load.
    pub f1: f64,
    /// Squeeze force between tip 2 and the load.
    pub f2: f64,
    /// In-plane friction force of each tip on the load, Eq. (10).
    pub fs_y: f64,
}

impl ContactForces {
    /// Eqs. (10), (13)-(16) for load mass `m` and load acceleration `a`: the smallest squeeze
    /// that keeps the load in the friction cone, plus the push that accelerates it along x.
    pub fn new(m: f64, a: [f64; 2], mu: f64, g: f64) -> Self {
        let fs_y = 0.5 * m * a[1];
        let squeeze = (fs_y * fs_y + (0.5 * m * g).powi(2)).sqrt() / mu;
        let push = m * a[0];
        if push >= 0.0 {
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
    pub fn on_tips(&self) -> [Vector2<f64>; 2] {
        [
            Vector2::new(self.f1, -self.fs_y),
            Vector2::new(-self.f2, -self.fs_y),
        ]
    }
}

/// Everything held constant over one integration segment (between two time events).
#[derive(Debug, Clone, Copy)]
struct Segment {
    load_m: f64,
    torque: [f64; 4],
    /// 1 / load.T_f, so that the stages multiply rather than divide.
    filter_rate: f64,
}

/// The DualArmPlant model: parameters, inputs, states and outputs in one value.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Plant {
    /// Parameters.
    pub p: Parameters,
    /// Inputs.
    pub input: Inputs,
    x: [f64; STATES],
    grasped: bool,
    load_rest: [f64; 2],
    noise_origin: f64,
    /// Index and values (sigma included) of the disturbance sample held now.
    noise_index: Option<u64>,
    noise: [f64; 4],
    mass_stepped: bool,
    arms: [Arm; 2],
    out: Outputs,
    /// The poses of the angles in `x` with those angles, as last computed: the state a step
    /// ends in is where its outputs and the next step's first RK4 stage are evaluated, so its
    /// sines and cosines are computed once for both. Derived data, not part of the FMU state.
    #[serde(skip)]
    poses: Option<([f64; 4], [Pose; 2])>,
}

/// The trigonometry of both arms' joint angles in state `x`.
fn poses_at(x: &[f64; STATES]) -> [Pose; 2] {
    std::array::from_fn(|a| Pose::new(&Vector2::new(x[2 * a], x[2 * a + 1])))
}

static VARIABLES: VariableTable<Plant> = VariableTable::new(variables);

fn variables() -> Vec<Variable<Plant>> {
    let mut t = Table::<Plant>::new();
    let joint = |what: &'static str| move |j: usize| format!("{what} of joint {j}");
    let link =
        |what: &'static str| move |j: usize| format!("{what} of link {j} (links 1, 2: arm 1; 3, 4: arm 2)");
    t.real_inputs(
        "u",
        joint("Motor torque"),
        Some(&N_M),
        [0.0; 4],
        |m, i| m.input.u[i],
        |m, i, v| m.input.u[i] = v,
    )
    .boolean_input(
        "grasp",
        "True while the tips hold the load (wire from the controller's grasp output)",
        false,
        |m, _| m.input.grasp,
        |m, _, v| m.input.grasp = v,
    )
    .real_inputs(
        "w_ext",
        joint("External disturbance torque added to the generated noise"),
        Some(&N_M),
        [0.0; 4],
        |m, i| m.input.w_ext[i],
        |m, i, v| m.input.w_ext[i] = v,
    );
    t.real_outputs("theta", 4, joint("Angle"), Some(&RAD), |m, i| m.x[i])
        .real_outputs("omega", 4, joint("Angular velocity"), Some(&RAD_PER_S), |m, i| {
            m.x[4 + i]
        })
        .real_output("tip1.x", "Tip of arm 1, x", Some(&M), |m, _| m.out.tips[0])
        .real_output("tip1.y", "Tip of arm 1, y", Some(&M), |m, _| m.out.tips[1])
        .real_output("tip2.x", "Tip of arm 2, x", Some(&M), |m, _| m.out.tips[2])
        .real_output("tip2.y", "Tip of arm 2, y", Some(&M), |m, _| m.out.tips[3])
        .real_output(
            "load.x",
            "Load centre, x (mean of Eq. (7)'s two estimates while grasped)",
            Some(&M),
            |m, _| m.out.load[0],
        )
        .real_output(
            "load.y",
            "Load centre, y (mean of Eq. (8)'s two estimates while grasped)",
            Some(&M),
            |m, _| m.out.load[1],
        )
        .real_output(
            "load.ax",
            "Filtered load acceleration along x used by the contact forces",
            Some(&M_PER_S2),
            |m, _| m.x[8],
        )
        .real_output(
            "load.ay",
            "Filtered load acceleration along y used by the contact forces",
            Some(&M_PER_S2),
            |m, _| m.x[9],
        )
        .real_output("load.m", "Load mass m(t)", Some(&KG), |m, _| m.out.load_m)
        .real_output(
            "F1",
            "Squeeze force between tip 1 and the load, Eqs. (13), (15)",
            Some(&N),
            |m, _| m.out.f1,
        )
        .real_output(
            "F2",
            "Squeeze force between tip 2 and the load, Eqs. (14), (16)",
            Some(&N),
            |m, _| m.out.f2,
        )
        .real_output(
            "Fs_y",
            "In-plane friction force of each tip on the load, Eq. (10)",
            Some(&N),
            |m, _| m.out.fs_y,
        )
        // Closing the grasp in initialization mode puts the load at the tips and loads it.
        .depending_on(8, &["grasp"])
        .real_outputs(
            "w",
            4,
            joint("Total disturbance torque in effect (generated noise plus w_ext)"),
            Some(&N_M),
            |m, i| m.out.w[i],
        )
        .depending_on(4, &["w_ext[1]", "w_ext[2]", "w_ext[3]", "w_ext[4]"]);
    t.real_parameters(
        "m",
        link("Mass"),
        Some(&KG),
        [1.0; 4],
        |m, i| m.p.mass[i],
        |m, i, v| m.p.mass[i] = v,
    )
    .non_negative(4)
    .real_parameters(
        "I",
        link("Moment of inertia about the centre of mass"),
        Some(&KG_M2),
        [0.0833; 4],
        |m, i| m.p.inertia[i],
        |m, i, v| m.p.inertia[i] = v,
    )
    .positive(4)
    .real_parameters(
        "L",
        link("Length"),
        Some(&M),
        [1.0; 4],
        |m, i| m.p.length[i],
        |m, i, v| m.p.length[i] = v,
    )
    .positive(4)
    .real_parameters(
        "k",
        link("Distance from the preceding joint to the centre of mass"),
        Some(&M),
        [0.5; 4],
        |m, i| m.p.com[i],
        |m, i, v| m.p.com[i] = v,
    )
    .non_negative(4)
    .real_parameters(
        "b",
        joint("Viscous friction coefficient"),
        Some(&N_M_S),
        [100.0; 4],
        |m, i| m.p.friction[i],
        |m, i, v| m.p.friction[i] = v,
    )
    .non_negative(4)
    .real_parameter(
        "mu",
        "Dry friction coefficient between the tips and the load",
        None,
        0.3,
        |m, _| m.p.mu,
        |m, _, v| m.p.mu = v,
    )
    .positive(1)
    .real_parameter(
        "d1",
        "Load width",
        Some(&M),
        0.2,
        |m, _| m.p.d1,
        |m, _, v| m.p.d1 = v,
    )
    .non_negative(1)
    .real_parameter(
        "d2",
        "Distance between the arm bases (arm 1 at +d2/2, arm 2 at -d2/2)",
        Some(&M),
        1.0,
        |m, _| m.p.d2,
        |m, _, v| m.p.d2 = v,
    )
    .real_parameter(
        "g",
        "Gravity along -z (enters only through the friction grasp)",
        Some(&M_PER_S2),
        9.81,
        |m, _| m.p.g,
        |m, _, v| m.p.g = v,
    )
    .non_negative(1)
    .real_parameter(
        "load.m0",
        "Load mass before the mass step",
        Some(&KG),
        1.0,
        |m, _| m.p.load_m0,
        |m, _, v| m.p.load_m0 = v,
    )
    .non_negative(1)
    .real_parameter(
        "load.m1",
        "Load mass from load.t_mass on",
        Some(&KG),
        2.0,
        |m, _| m.p.load_m1,
        |m, _, v| m.p.load_m1 = v,
    )
    .non_negative(1)
    .real_parameter(
        "load.t_mass",
        "Time of the load-mass step",
        Some(&S),
        2.1,
        |m, _| m.p.load_t_mass,
        |m, _, v| m.p.load_t_mass = v,
    )
    .real_parameter(
        "load.x0",
        "Load centre at rest before the grasp, x",
        Some(&M),
        0.0,
        |m, _| m.p.load_rest0[0],
        |m, _, v| m.p.load_rest0[0] = v,
    )
    .real_parameter(
        "load.y0",
        "Load centre at rest before the grasp, y",
        Some(&M),
        1.5,
        |m, _| m.p.load_rest0[1],
        |m, _, v| m.p.load_rest0[1] = v,
    )
    .real_parameter(
        "load.T_f",
        "Time constant of the first-order filter on the load acceleration",
        Some(&S),
        0.005,
        |m, _| m.p.load_t_f,
        |m, _, v| m.p.load_t_f = v,
    )
    .positive(1)
    .real_parameter(
        "noise.sigma",
        "Standard deviation of the Gaussian disturbance torque on each joint",
        Some(&N_M),
        10.0,
        |m, _| m.p.noise_sigma,
        |m, _, v| m.p.noise_sigma = v,
    )
    .non_negative(1)
    .real_parameter(
        "noise.period",
        "Hold period of each disturbance sample",
        Some(&S),
        0.001,
        |m, _| m.p.noise_period,
        |m, _, v| m.p.noise_period = v,
    )
    .positive(1)
    .integer_parameter(
        "noise.seed",
        "Seed of the disturbance sequence (same seed, same sequence, whatever the step size)",
        1,
        |m, _| m.p.noise_seed,
        |m, _, v| m.p.noise_seed = v,
    )
    .real_parameters(
        "theta0",
        joint("Initial angle"),
        Some(&RAD),
        [
            0.0,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::PI,
            -std::f64::consts::FRAC_PI_2,
        ],
        |m, i| m.p.theta0[i],
        |m, i, v| m.p.theta0[i] = v,
    )
    .real_parameters(
        "omega0",
        joint("Initial angular velocity"),
        Some(&RAD_PER_S),
        [0.0; 4],
        |m, i| m.p.omega0[i],
        |m, i, v| m.p.omega0[i] = v,
    )
    .real_parameter(
        "solver.h_max",
        "Largest internal RK4 step; steps are shortened to land on communication points and time events",
        Some(&S),
        1e-4,
        |m, _| m.p.h_max,
        |m, _, v| m.p.h_max = v,
    )
    .positive(1);
    t.build()
}

/// The most internal RK4 steps one doStep takes (a fraction of a second of work): a communication
/// step that would need more (a tiny `solver.h_max` or `noise.period` next to the step) is
/// refused rather than left to run for hours inside the host's call.
pub const MAX_INTERNAL_STEPS: f64 = 1e6;

/// A disturbance time within this fraction of a sample period of a boundary is on it.
const EVENT_SLACK: f64 = 1e-7;

use facts::same_instant_tolerance as same_time_tolerance;

/// Disturbance sample `k` for all four joints, N(0, 1) each: a pure function of the seed and
/// the sample index (ChaCha8 with the index as stream), so any step size, any restart and any
/// platform see the same sequence. One caveat, to the last bit: rand_distr's ziggurat takes `exp`
/// and `log` from the host's C library in its slow paths; `exp` only decides between two
/// candidates against a uniform draw (a rounding difference cannot change the outcome but with
/// a probability of order 1e-16), `log` gives the value of a tail draw (about 6 of the 20,000
/// draws of a 5 s run), which a C library that rounds `log` differently changes in the last bit.
pub fn standard_noise(seed: i32, k: u64) -> [f64; 4] {
    let mut rng = ChaCha8Rng::seed_from_u64(seed as i64 as u64);
    rng.set_stream(k);
    std::array::from_fn(|_| StandardNormal.sample(&mut rng))
}

impl Plant {
    fn links(&self, arm: usize) -> Links {
        let p = &self.p;
        Links::of_dual_arm(arm, &p.mass, &p.inertia, &p.length, &p.com, p.d2)
    }

    /// The two arms as currently parameterized.
    pub fn arms(&self) -> &[Arm; 2] {
        &self.arms
    }

    /// The continuous state: theta (4), omega (4), filtered load acceleration (2).
    pub fn state(&self) -> &[f64; STATES] {
        &self.x
    }

    /// The outputs besides the states.
    pub fn outputs(&self) -> &Outputs {
        &self.out
    }

    /// Whether the tips hold the load.
    pub fn grasped(&self) -> bool {
        self.grasped
    }

    /// Kinetic energy of both arms, J (the load's is not included).
    pub fn kinetic_energy(&self) -> f64 {
        (0..2)
            .map(|a| {
                let q = Vector2::new(self.x[2 * a], self.x[2 * a + 1]);
                let qd = Vector2::new(self.x[4 + 2 * a], self.x[5 + 2 * a]);
                self.arms[a].kinetic_energy(&Pose::new(&q), &qd)
            })
            .sum()
    }

    /// Power dissipated by the joint friction, sum of b_i omega_i^2, W.
    pub fn friction_power(&self) -> f64 {
        (0..4)
            .map(|i| self.p.friction[i] * self.x[4 + i] * self.x[4 + i])
            .sum()
    }

    /// Load mass at time `t`.
    pub fn load_mass(&self, t: f64) -> f64 {
        if t >= self.p.load_t_mass - same_time_tolerance(self.p.load_t_mass) {
            self.p.load_m1
        } else {
            self.p.load_m0
        }
    }

    /// Index of the disturbance sample in effect at `t`.
    fn noise_index_at(&self, t: f64) -> u64 {
        let k = (t - self.noise_origin) / self.p.noise_period + EVENT_SLACK;
        // The conversion truncates, which is the floor for k > 0 (and saturates), without the
        // library call that floor is on the baseline x86-64 target.
        if k > 0.0 {
            k as u64
        } else {
            0
        }
    }

    fn refresh_noise(&mut self, t: f64) {
        let k = self.noise_index_at(t);
        if self.noise_index != Some(k) {
            self.noise_index = Some(k);
            self.noise = if self.p.noise_sigma == 0.0 {
                [0.0; 4]
            } else {
                standard_noise(self.p.noise_seed, k).map(|z| self.p.noise_sigma * z)
            };
        }
    }

    /// Contact torques J^T f of both arms for the given contact forces, N m.
    pub fn contact_torques(&self, x: &[f64; STATES], forces: &ContactForces) -> [f64; 4] {
        let f = forces.on_tips();
        let mut tau = [0.0; 4];
        for a in 0..2 {
            let q = Vector2::new(x[2 * a], x[2 * a + 1]);
            let jt = self.arms[a].jacobian(&Pose::new(&q)).transpose() * f[a];
            tau[2 * a] = jt[0];
            tau[2 * a + 1] = jt[1];
        }
        tau
    }

    /// The state derivative of Eqs. (3)-(6) with the filtered load acceleration.
    #[cfg(test)]
    fn derivatives(&self, x: &[f64; STATES], seg: &Segment) -> [f64; STATES] {
        self.derivatives_at(x, &poses_at(x), seg)
    }

    /// As `derivatives`, with the poses of `x`'s angles.
    #[inline(never)]
    fn derivatives_at(&self, x: &[f64; STATES], poses: &[Pose; 2], seg: &Segment) -> [f64; STATES] {
        let forces = self
            .grasped
            .then(|| ContactForces::new(seg.load_m, [x[8], x[9]], self.p.mu, self.p.g).on_tips());
        let mut dx = [0.0; STATES];
        let mut tip_acc = Vector2::zeros();
        for a in 0..2 {
            let (i, j) = (2 * a, 2 * a + 1);
            let qd = Vector2::new(x[4 + i], x[4 + j]);
            let arm = &self.arms[a];
            let pose = &poses[a];
            let jac = arm.jacobian(pose);
            let mut tau = Vector2::new(seg.torque[i], seg.torque[j])
                - arm.coriolis(pose, &qd)
                - Vector2::new(self.p.friction[i] * qd[0], self.p.friction[j] * qd[1]);
            if let Some(f) = &forces {
                tau += jac.transpose() * f[a];
            }
            let qdd = solve_spd(&arm.mass_matrix(pose), &tau);
            dx[i] = qd[0];
            dx[j] = qd[1];
            dx[4 + i] = qdd[0];
            dx[4 + j] = qdd[1];
            tip_acc += jac * qdd + arm.jacobian_dot_qdot(pose, &qd);
        }
        if self.grasped {
            dx[8] = (0.5 * tip_acc[0] - x[8]) * seg.filter_rate;
            dx[9] = (0.5 * tip_acc[1] - x[9]) * seg.filter_rate;
        }
        dx
    }

    /// One RK4 step from `x`, whose poses are `poses`.
    fn rk4(&self, x: &[f64; STATES], poses: &[Pose; 2], dt: f64, seg: &Segment) -> [f64; STATES] {
        let add = |a: &[f64; STATES], k: &[f64; STATES], s: f64| std::array::from_fn(|i| a[i] + s * k[i]);
        // Each stage's poses are the step's own moved by the stage's angle change, which needs
        // no trigonometric call for the small moves of a stage. The change is taken as the
        // difference of the rounded angles, so the poses are those of the angles the stage
        // evaluates (exactly, by Fast2Sum, whenever the change is smaller than the angle).
        let stage = |xs: [f64; STATES]| {
            let moved = std::array::from_fn(|a| {
                let (i, j) = (2 * a, 2 * a + 1);
                poses[a].moved(&Vector2::new(xs[i] - x[i], xs[j] - x[j]))
            });
            self.derivatives_at(&xs, &moved, seg)
        };
        let k1 = self.derivatives_at(x, poses, seg);
        let k2 = stage(add(x, &k1, 0.5 * dt));
        let k3 = stage(add(x, &k2, 0.5 * dt));
        let k4 = stage(add(x, &k3, dt));
        std::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    }

    /// Tip positions of both arms for state `x`.
    fn tips(&self, x: &[f64; STATES]) -> [Vector2<f64>; 2] {
        let poses = poses_at(x);
        std::array::from_fn(|a| self.arms[a].tip(&poses[a]))
    }

    /// The poses of the current angles, computed only if the cache does not hold them.
    fn state_poses(&mut self) -> [Pose; 2] {
        let q = [self.x[0], self.x[1], self.x[2], self.x[3]];
        match self.poses {
            Some((key, poses)) if key.map(f64::to_bits) == q.map(f64::to_bits) => poses,
            _ => {
                let poses = poses_at(&self.x);
                self.poses = Some((q, poses));
                poses
            }
        }
    }

    /// Load centre while grasped: the mean of the two estimates of Eqs. (7)-(8).
    fn held_load_position(&self, tips: &[Vector2<f64>; 2]) -> [f64; 2] {
        let half = 0.5 * self.p.d1;
        [
            0.5 * ((tips[0][0] - half) + (tips[1][0] + half)),
            0.5 * (tips[0][1] + tips[1][1]),
        ]
    }

    /// Applies the grasp input at time `t` (sampled at communication points).
    fn apply_grasp(&mut self, t: f64, log: &Log) {
        if self.input.grasp == self.grasped {
            return;
        }
        let tips = self.tips(&self.x);
        if self.input.grasp {
            self.grasped = true;
            self.x[8] = 0.0;
            self.x[9] = 0.0;
            let gap = tips[0][0] - tips[1][0];
            log.event_with(|| {
                format!(
                    "t = {t}: grasp closed, load at ({:.4}, {:.4}) m, tip gap {gap:.4} m for a load of width {} m",
                    self.held_load_position(&tips)[0],
                    self.held_load_position(&tips)[1],
                    self.p.d1
                )
            });
            if (gap - self.p.d1).abs() > 0.01 || (tips[0][1] - tips[1][1]).abs() > 0.01 {
                log.warning_with(|| {
                    format!(
                        "t = {t}: grasp closed with the tips {gap:.4} m apart and {:.4} m offset in y; \
                         the load (width {} m) is assumed held anyway",
                        tips[0][1] - tips[1][1],
                        self.p.d1
                    )
                });
            }
        } else {
            self.load_rest = self.held_load_position(&tips);
            self.grasped = false;
            self.x[8] = 0.0;
            self.x[9] = 0.0;
            log.event_with(|| {
                format!(
                    "t = {t}: grasp opened, load left at ({:.4}, {:.4}) m",
                    self.load_rest[0], self.load_rest[1]
                )
            });
        }
    }

    /// Outputs for the state at time `t`.
    fn update_outputs(&mut self, t: f64) {
        self.refresh_noise(t);
        let poses = self.state_poses();
        let tips: [Vector2<f64>; 2] = std::array::from_fn(|a| self.arms[a].tip(&poses[a]));
        self.out.tips = [tips[0][0], tips[0][1], tips[1][0], tips[1][1]];
        self.out.load_m = self.load_mass(t);
        if self.grasped {
            self.out.load = self.held_load_position(&tips);
            let f = ContactForces::new(self.out.load_m, [self.x[8], self.x[9]], self.p.mu, self.p.g);
            (self.out.f1, self.out.f2, self.out.fs_y) = (f.f1, f.f2, f.fs_y);
        } else {
            self.out.load = self.load_rest;
            (self.out.f1, self.out.f2, self.out.fs_y) = (0.0, 0.0, 0.0);
        }
        self.out.w = std::array::from_fn(|i| self.noise[i] + self.input.w_ext[i]);
    }

    /// The refusal of a step whose next RK4 step from `reached` would leave the finite numbers;
    /// out of line, so that the step's hot path stays small.
    #[cold]
    #[inline(never)]
    fn diverged(&mut self, reached: f64, dt: f64) -> StepFailure {
        self.update_outputs(reached);
        StepFailure::Discard {
            reached,
            message: format!(
                "t = {reached}: the state would become non-finite in the next {dt} s \
                 (torques u = {:?} N m); the plant keeps its state at t = {reached}",
                self.input.u
            ),
        }
    }

    /// The refusal of a communication step that would take more than [`MAX_INTERNAL_STEPS`],
    /// the plant having reached `reached`.
    #[cold]
    #[inline(never)]
    fn too_many_steps(&self, reached: f64, h: f64, needed: f64) -> StepFailure {
        StepFailure::Discard {
            reached,
            message: format!(
                "t = {reached}: a communication step of {h} s would take at least {needed:e} internal \
                 steps (solver.h_max = {} s, noise.period = {} s), more than the {MAX_INTERNAL_STEPS:e} \
                 one doStep takes: raise solver.h_max or noise.period, or take shorter communication \
                 steps; the plant keeps its state at t = {reached}",
                self.p.h_max, self.p.noise_period
            ),
        }
    }

    /// The end of the integration segment that starts at `t`: the next time event or `t_end`.
    fn segment_end(&self, t: f64, t_end: f64) -> f64 {
        let mut end = t_end;
        // Saturating: a restored state with an absurd time must not overflow the sample index.
        let next = self.noise_index_at(t).saturating_add(1);
        let boundary = self.noise_origin + next as f64 * self.p.noise_period;
        end = end.min(boundary);
        if t < self.p.load_t_mass - same_time_tolerance(self.p.load_t_mass) {
            end = end.min(self.p.load_t_mass);
        }
        // An event within rounding of the step's end is at its end.
        if t_end - end <= same_time_tolerance(t_end) {
            t_end
        } else {
            end
        }
    }
}

/// Solves M x = b for a symmetric positive definite 2x2 M.
fn solve_spd(m: &Matrix2<f64>, b: &Vector2<f64>) -> Vector2<f64> {
    let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    // One division: a division costs several multiplications.
    Vector2::new(
        m[(1, 1)] * b[0] - m[(0, 1)] * b[1],
        m[(0, 0)] * b[1] - m[(1, 0)] * b[0],
    ) * (1.0 / det)
}

impl Model for Plant {
    const INFO: ModelInfo = ModelInfo {
        model_name: "DualArmPlant",
        model_identifier: "DualArmPlant",
        description: "Two planar two-link arms carrying a friction-held load (plant of the dual-arm SMC load-transport study)",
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
        let p = Parameters {
            mass: zero,
            inertia: zero,
            length: zero,
            com: zero,
            friction: zero,
            mu: 0.0,
            d1: 0.0,
            d2: 0.0,
            g: 0.0,
            load_m0: 0.0,
            load_m1: 0.0,
            load_t_mass: 0.0,
            load_rest0: [0.0; 2],
            load_t_f: 0.0,
            noise_sigma: 0.0,
            noise_period: 0.0,
            noise_seed: 0,
            theta0: zero,
            omega0: zero,
            h_max: 0.0,
        };
        let arm = Arm::new(Links {
            base: [0.0; 2],
            mass: [0.0; 2],
            inertia: [0.0; 2],
            length: [0.0; 2],
            com: [0.0; 2],
        });
        Plant {
            p,
            input: Inputs {
                u: zero,
                grasp: false,
                w_ext: zero,
            },
            x: [0.0; STATES],
            grasped: false,
            load_rest: [0.0; 2],
            noise_origin: 0.0,
            noise_index: None,
            noise: zero,
            mass_stepped: false,
            arms: [arm, arm],
            out: Outputs::default(),
            poses: None,
        }
    }

    fn initialize(&mut self, start_time: f64, log: &Log) -> Result<(), String> {
        self.arms = [Arm::new(self.links(0)), Arm::new(self.links(1))];
        self.x = [0.0; STATES];
        self.x[..4].copy_from_slice(&self.p.theta0);
        self.x[4..8].copy_from_slice(&self.p.omega0);
        self.grasped = false;
        self.load_rest = self.p.load_rest0;
        self.noise_origin = start_time;
        self.noise_index = None;
        self.mass_stepped = start_time >= self.p.load_t_mass - same_time_tolerance(self.p.load_t_mass);
        self.apply_grasp(start_time, log);
        self.update_outputs(start_time);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &Log) -> Result<(), StepFailure> {
        // At least one RK4 step per h_max and per disturbance sample, plus a mass step.
        let needed = (h / self.p.h_max).ceil() + (h / self.p.noise_period).ceil() + 2.0;
        if needed.is_nan() || needed > MAX_INTERNAL_STEPS {
            return Err(self.too_many_steps(t, h, needed));
        }
        let t_end = t + h;
        self.apply_grasp(t, log);
        let mut now = t;
        // The estimate above bounds the work for any state the plant reaches itself; a restored
        // state can hold times where rounding makes the segments make no progress, so the steps
        // are also counted.
        let mut taken = 0.0;
        while t_end - now > same_time_tolerance(t_end) {
            let end = self.segment_end(now, t_end);
            self.refresh_noise(now);
            let load_m = self.load_mass(now);
            if !self.mass_stepped && now >= self.p.load_t_mass - same_time_tolerance(self.p.load_t_mass) {
                self.mass_stepped = true;
                log.event_with(|| {
                    format!(
                        "t = {now}: load mass steps from {} kg to {} kg",
                        self.p.load_m0, load_m
                    )
                });
            }
            let seg = Segment {
                load_m,
                torque: std::array::from_fn(|i| self.input.u[i] + self.noise[i] + self.input.w_ext[i]),
                filter_rate: 1.0 / self.p.load_t_f,
            };
            let n = ((end - now) / self.p.h_max * (1.0 - 1e-12)).ceil().max(1.0);
            taken += n;
            if taken > MAX_INTERNAL_STEPS {
                self.update_outputs(now);
                return Err(self.too_many_steps(now, h, taken));
            }
            let dt = (end - now) / n;
            for i in 0..n as u64 {
                let poses = self.state_poses();
                let x = self.rk4(&self.x, &poses, dt, &seg);
                if !x.iter().all(|v| v.is_finite()) {
                    return Err(self.diverged(now + i as f64 * dt, dt));
                }
                self.x = x;
            }
            now = end;
        }
        self.update_outputs(t_end);
        Ok(())
    }
}

#[cfg(test)]
mod tests;
