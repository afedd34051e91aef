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
//!
//! The same model is a Model Exchange FMU too (`model_exchange.rs`): the ten states are then the
//! master's to integrate, with the derivative function the RK4 steps.
//!
//! The variables (what each parameter, input and output means, its unit and range) are declared
//! in [`variables`]; the structs below hold their values.

use facts::same_instant_tolerance as same_time_tolerance;
use fmu_core::{Log, Memo, Model, ModelInfo, StepFailure, VariableTable};
use nalgebra::Vector2;
use planar_arm::variables::WithLinks;
use planar_arm::{Arm, DualArmLinks, Links, Pose};
use serde::{Deserialize, Serialize};

mod disturbances;
mod doc;
mod dynamics;
mod integrator;
mod load;
mod model_exchange;
pub mod variables;

pub use disturbances::standard_noise;
pub use dynamics::{contact_torques, ContactForces};
pub use integrator::MAX_INTERNAL_STEPS;

/// Number of continuous states: theta (4), omega (4), filtered load acceleration (2).
pub const STATES: usize = 10;

/// The plant's parameters: the FMU parameters of the same names in [`variables`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// `m`, `I`, `L`, `k`.
    pub links: DualArmLinks,
    /// `b`.
    pub friction: [f64; 4],
    pub mu: f64,
    pub d1: f64,
    pub d2: f64,
    pub g: f64,
    pub load_m0: f64,
    pub load_m1: f64,
    pub load_t_mass: f64,
    /// `load.x0`, `load.y0`.
    pub load_rest0: [f64; 2],
    pub load_t_f: f64,
    pub noise_sigma: f64,
    pub noise_period: f64,
    pub noise_seed: i32,
    pub theta0: [f64; 4],
    pub omega0: [f64; 4],
    /// `solver.h_max`.
    pub h_max: f64,
}

/// The plant's inputs `u`, `grasp`, `w_ext`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    pub u: [f64; 4],
    pub grasp: bool,
    pub w_ext: [f64; 4],
}

/// The plant's outputs besides the states, as of the FMU's time.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// `tip1.x`, `tip1.y`, `tip2.x`, `tip2.y`.
    pub tips: [f64; 4],
    /// `load.x`, `load.y`.
    pub load: [f64; 2],
    pub load_m: f64,
    pub f1: f64,
    pub f2: f64,
    pub fs_y: f64,
    pub w: [f64; 4],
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
    /// The poses of the angles in `x`.
    #[serde(skip)]
    poses: Memo<4, [Pose; 2]>,
}

impl WithLinks for Plant {
    fn links(&self) -> &DualArmLinks {
        &self.p.links
    }
    fn links_mut(&mut self) -> &mut DualArmLinks {
        &mut self.p.links
    }
}

impl Plant {
    fn links(&self, arm: usize) -> Links {
        self.p.links.arm(arm, self.p.d2)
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

    /// Outputs for the state at time `t`.
    fn update_outputs(&mut self, t: f64) {
        self.refresh_noise(t);
        self.update_outputs_with(self.load_mass(t));
    }

    /// Outputs for the state, the disturbance sample held and the load mass `load_m`.
    fn update_outputs_with(&mut self, load_m: f64) {
        let poses = self.state_poses();
        let tips: [Vector2<f64>; 2] = std::array::from_fn(|a| self.arms[a].tip(&poses[a]));
        self.out.tips = [tips[0][0], tips[0][1], tips[1][0], tips[1][1]];
        self.out.load_m = load_m;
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
        stop_time: facts::PAPER_STOP_TIME,
        step_size: facts::PAPER_STEP,
        documentation: doc::HTML,
    };

    fn variable_table() -> &'static VariableTable<Self> {
        &variables::VARIABLES
    }

    fn new() -> Self {
        let zero = [0.0; 4];
        let p = Parameters {
            links: DualArmLinks::ZERO,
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
            poses: Memo::default(),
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
        self.advance(t, h, log)
    }
}

#[cfg(test)]
mod tests;
