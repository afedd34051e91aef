//! Exact derivatives of the plant: the Jacobian of its state derivatives and outputs with respect to its states and inputs, by forward-mode automatic differentiation of the model code itself.
//!
//! The knowns are the ten states, `u` and `w_ext` ([`Known`]); the unknowns ([`Unknown`]) are
//! the state derivatives, the outputs that are states, the tips, the load position, the contact
//! forces and the disturbance outputs `w` (`load.m` depends on the time alone). Everything is
//! evaluated at the plant's current state and inputs, at a time `t` that fixes the disturbance
//! sample and the load mass, grasped or free as the plant is. The function differentiated is
//! [`Plant::derivatives_at`], the one the RK4 integrator steps, evaluated on dual numbers
//! ([`planar_arm::Dual`]): the derivatives are exact to rounding, with no step size. At the
//! contact-force kink (a_x = 0) they are those of the branch the model takes there (a_x >= 0).

use planar_arm::{Dual, Real};

use crate::dynamics::{poses_at, ContactForces, Segment};
use crate::{Plant, STATES};

/// The names of the states, as the FMU's outputs call them.
const STATE_NAMES: [&str; STATES] = [
    "theta[1]", "theta[2]", "theta[3]", "theta[4]", "omega[1]", "omega[2]", "omega[3]", "omega[4]",
    "load.ax", "load.ay",
];

/// The names of the tip outputs.
const TIP_NAMES: [&str; 4] = ["tip1.x", "tip1.y", "tip2.x", "tip2.y"];

/// A variable the derivatives are taken with respect to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Known {
    /// State `i` (0-based: theta 0..4, omega 4..8, load.ax 8, load.ay 9).
    State(usize),
    /// Motor torque `u[i + 1]`.
    U(usize),
    /// External disturbance torque `w_ext[i + 1]`.
    WExt(usize),
}

/// A variable whose derivatives are taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Unknown {
    /// The derivative of state `i`, `der(theta[1])` ...
    Derivative(usize),
    /// State `i` as an output, `theta[1]` ... `load.ay`.
    State(usize),
    /// `tip1.x`, `tip1.y`, `tip2.x`, `tip2.y` (0..4).
    Tip(usize),
    /// `load.x` (0) and `load.y` (1).
    Load(usize),
    /// `F1`.
    F1,
    /// `F2`.
    F2,
    /// `Fs_y`.
    FsY,
    /// `w[i + 1]`.
    W(usize),
}

/// Number of knowns: the states, `u` and `w_ext`.
pub const KNOWNS: usize = STATES + 8;

/// Number of unknowns: the state derivatives, the states, the tips, the load position, three
/// forces, `w`.
pub const UNKNOWNS: usize = 2 * STATES + 4 + 2 + 3 + 4;

/// The dense Jacobian d(unknowns)/d(knowns), by rows: `j[Unknown::index][Known::index]`.
pub type Jacobian = [[f64; KNOWNS]; UNKNOWNS];

impl Known {
    /// Every known, in the order of [`Known::index`].
    pub fn all() -> impl Iterator<Item = Known> {
        (0..KNOWNS).filter_map(Known::from_index)
    }

    /// The column of this known, 0..[`KNOWNS`]; `None` for an element out of range.
    pub fn index(self) -> Option<usize> {
        match self {
            Known::State(i) if i < STATES => Some(i),
            Known::U(i) if i < 4 => Some(STATES + i),
            Known::WExt(i) if i < 4 => Some(STATES + 4 + i),
            _ => None,
        }
    }

    /// The known of column `i`.
    pub fn from_index(i: usize) -> Option<Known> {
        match i {
            _ if i < STATES => Some(Known::State(i)),
            _ if i < STATES + 4 => Some(Known::U(i - STATES)),
            _ if i < KNOWNS => Some(Known::WExt(i - STATES - 4)),
            _ => None,
        }
    }

    /// The FMU variable's name: `theta[1]`, `load.ax`, `u[1]`, `w_ext[1]` ...
    pub fn name(self) -> String {
        match self {
            Known::State(i) => STATE_NAMES.get(i).map_or_else(String::new, |n| n.to_string()),
            Known::U(i) => format!("u[{}]", i + 1),
            Known::WExt(i) => format!("w_ext[{}]", i + 1),
        }
    }

    /// The known named `name` (as [`Known::name`] writes it). Parsed without allocating: the
    /// directional derivatives resolve every known and unknown by name on each call.
    pub fn from_name(name: &str) -> Option<Known> {
        position(&STATE_NAMES, name)
            .map(Known::State)
            .or_else(|| element(name, "u").map(Known::U))
            .or_else(|| element(name, "w_ext").map(Known::WExt))
    }
}

impl Unknown {
    /// Every unknown, in the order of [`Unknown::index`].
    pub fn all() -> impl Iterator<Item = Unknown> {
        (0..UNKNOWNS).filter_map(Unknown::from_index)
    }

    /// The row of this unknown, 0..[`UNKNOWNS`]; `None` for an element out of range.
    pub fn index(self) -> Option<usize> {
        let s = STATES;
        match self {
            Unknown::Derivative(i) if i < s => Some(i),
            Unknown::State(i) if i < s => Some(s + i),
            Unknown::Tip(i) if i < 4 => Some(2 * s + i),
            Unknown::Load(i) if i < 2 => Some(2 * s + 4 + i),
            Unknown::F1 => Some(2 * s + 6),
            Unknown::F2 => Some(2 * s + 7),
            Unknown::FsY => Some(2 * s + 8),
            Unknown::W(i) if i < 4 => Some(2 * s + 9 + i),
            _ => None,
        }
    }

    /// The unknown of row `i`.
    pub fn from_index(i: usize) -> Option<Unknown> {
        let s = STATES;
        Some(match i {
            _ if i < s => Unknown::Derivative(i),
            _ if i < 2 * s => Unknown::State(i - s),
            _ if i < 2 * s + 4 => Unknown::Tip(i - 2 * s),
            _ if i < 2 * s + 6 => Unknown::Load(i - 2 * s - 4),
            _ if i == 2 * s + 6 => Unknown::F1,
            _ if i == 2 * s + 7 => Unknown::F2,
            _ if i == 2 * s + 8 => Unknown::FsY,
            _ if i < UNKNOWNS => Unknown::W(i - 2 * s - 9),
            _ => return None,
        })
    }

    /// The FMU variable's name: `der(theta[1])`, `theta[1]`, `tip1.x`, `load.x`, `F1`, `w[1]` ...
    pub fn name(self) -> String {
        let state = |i: usize| STATE_NAMES.get(i).copied().unwrap_or("");
        match self {
            Unknown::Derivative(i) => format!("der({})", state(i)),
            Unknown::State(i) => state(i).to_string(),
            Unknown::Tip(i) => TIP_NAMES.get(i).copied().unwrap_or("").to_string(),
            Unknown::Load(i) => ["load.x", "load.y"].get(i).copied().unwrap_or("").to_string(),
            Unknown::F1 => "F1".to_string(),
            Unknown::F2 => "F2".to_string(),
            Unknown::FsY => "Fs_y".to_string(),
            Unknown::W(i) => format!("w[{}]", i + 1),
        }
    }

    /// The unknown named `name` (as [`Unknown::name`] writes it), parsed as [`Known::from_name`].
    pub fn from_name(name: &str) -> Option<Unknown> {
        if let Some(state) = name.strip_prefix("der(").and_then(|r| r.strip_suffix(')')) {
            return position(&STATE_NAMES, state).map(Unknown::Derivative);
        }
        position(&STATE_NAMES, name)
            .map(Unknown::State)
            .or_else(|| position(&TIP_NAMES, name).map(Unknown::Tip))
            .or_else(|| position(&["load.x", "load.y"], name).map(Unknown::Load))
            .or_else(|| match name {
                "F1" => Some(Unknown::F1),
                "F2" => Some(Unknown::F2),
                "Fs_y" => Some(Unknown::FsY),
                _ => element(name, "w").map(Unknown::W),
            })
    }
}

/// The position of `name` in `names`.
fn position(names: &[&str], name: &str) -> Option<usize> {
    names.iter().position(|n| *n == name)
}

/// `i` (0-based) for the name `base[i + 1]` of an element of one of the four-element arrays,
/// written exactly as the variable table writes it (`u[1]` .. `u[4]`; not `u[01]` or `u[+1]`).
fn element(name: &str, base: &str) -> Option<usize> {
    let digit = name.strip_prefix(base)?.strip_prefix('[')?.strip_suffix(']')?;
    match digit.as_bytes() {
        [d @ b'1'..=b'4'] => Some(usize::from(d - b'1')),
        _ => None,
    }
}

/// Whether `unknown` depends on `known` while the load is `grasped` (or free): the structure of
/// the equations, written from the physics. Each arm's joint accelerations depend on its own
/// torques and rates and, through M(q) and c(q, q'), on its elbow angle; while grasped also on its
/// shoulder angle and the filtered accelerations (through J^T f). The filter's derivatives then
/// depend on everything; a free plant holds them at zero. The tips depend on their arm's angles,
/// the held load on all four, the forces on the filtered accelerations (`Fs_y` on a_y alone).
pub fn depends(unknown: Unknown, known: Known, grasped: bool) -> bool {
    let arm_of = |joint: usize| joint / 2;
    match (unknown, known) {
        (Unknown::Derivative(i), _) if i < 4 => known == Known::State(4 + i),
        (Unknown::Derivative(i), _) if i < 8 => {
            let arm = arm_of(i - 4);
            match known {
                Known::State(s) if s < 4 => arm_of(s) == arm && (grasped || s % 2 == 1),
                Known::State(s) if s < 8 => arm_of(s - 4) == arm,
                Known::State(s) => grasped && s < STATES,
                Known::U(k) | Known::WExt(k) => arm_of(k) == arm,
            }
        }
        (Unknown::Derivative(i), _) => grasped && i < STATES && known.index().is_some(),
        (Unknown::State(i), _) => known == Known::State(i),
        (Unknown::Tip(i), Known::State(s)) => s < 4 && arm_of(s) == i / 2,
        (Unknown::Load(_), Known::State(s)) => grasped && s < 4,
        (Unknown::F1 | Unknown::F2, Known::State(s)) => grasped && (s == 8 || s == 9),
        (Unknown::FsY, Known::State(s)) => grasped && s == 9,
        (Unknown::W(i), Known::WExt(k)) => i == k,
        _ => false,
    }
}

/// Whether `unknown` can depend on `known` at all, grasped or free: the dependencies a
/// `ModelStructure` declares.
pub fn depends_structurally(unknown: Unknown, known: Known) -> bool {
    depends(unknown, known, true) || depends(unknown, known, false)
}

/// What the unknowns hold constant between two events: the disturbance sample and the load mass.
#[derive(Debug, Clone, Copy)]
struct Held {
    noise: [f64; 4],
    load_m: f64,
}

impl Plant {
    /// The disturbance sample and the load mass at time `t`.
    fn held_at(&self, t: f64) -> Held {
        Held {
            noise: self.noise_at(t),
            load_m: self.load_mass(t),
        }
    }

    /// The disturbance sample and the load mass the plant's outputs were last computed with: at
    /// an instant of either interface, what its derivatives and outputs take (Model Exchange holds
    /// them from the last event update, which a time `t` within rounding of an event could not
    /// tell).
    fn held_now(&self) -> Held {
        Held {
            noise: self.noise,
            load_m: self.out.load_m,
        }
    }

    /// The unknowns for the knowns `knowns` (the grasp and everything else as the
    /// plant has them), in any scalar: the model code the integrator runs, once.
    fn unknowns<T: Real>(&self, held: Held, knowns: &[T; KNOWNS]) -> [T; UNKNOWNS] {
        let x: [T; STATES] = std::array::from_fn(|i| knowns[i]);
        let u: [T; 4] = std::array::from_fn(|i| knowns[STATES + i]);
        let w_ext: [T; 4] = std::array::from_fn(|i| knowns[STATES + 4 + i]);
        let Held { noise, load_m } = held;
        let seg = Segment::new(load_m, &u, &noise, &w_ext, self.p.load_t_f);
        let dx = self.derivatives_at(&x, &poses_at(&x), &seg);
        let tips = self.tips(&x);
        let (load, forces) = if self.grasped {
            let f = ContactForces::new(load_m, [x[8], x[9]], self.p.mu, self.p.g);
            (self.held_load_position(&tips), [f.f1, f.f2, f.fs_y])
        } else {
            (self.load_rest.map(T::constant), [T::zero(); 3])
        };
        let mut out = [T::zero(); UNKNOWNS];
        out[..STATES].copy_from_slice(&dx);
        out[STATES..2 * STATES].copy_from_slice(&x);
        let rest = [
            tips[0][0], tips[0][1], tips[1][0], tips[1][1], load[0], load[1], forces[0], forces[1], forces[2],
        ];
        out[2 * STATES..2 * STATES + 9].copy_from_slice(&rest);
        for i in 0..4 {
            out[2 * STATES + 9 + i] = w_ext[i] + noise[i];
        }
        out
    }

    /// The knowns' values now: the state, `u`, `w_ext` (by [`Known::index`]).
    pub fn known_values(&self) -> [f64; KNOWNS] {
        let mut k = [0.0; KNOWNS];
        k[..STATES].copy_from_slice(&self.x);
        k[STATES..STATES + 4].copy_from_slice(&self.input.u);
        k[STATES + 4..].copy_from_slice(&self.input.w_ext);
        k
    }

    /// The unknowns' values at time `t` (the values whose derivatives [`Plant::jacobian`] gives).
    pub fn unknown_values(&self, t: f64) -> [f64; UNKNOWNS] {
        self.unknowns(self.held_at(t), &self.known_values())
    }

    /// The unknowns' values at time `t` for other values `knowns` of the knowns, the rest of the
    /// plant as it is (for finite differences, or an evaluation at a state not taken).
    pub fn unknowns_at(&self, t: f64, knowns: &[f64; KNOWNS]) -> [f64; UNKNOWNS] {
        self.unknowns(self.held_at(t), knowns)
    }

    /// The directional derivative J `seed` at time `t` (`seed` by [`Known::index`], the result by
    /// [`Unknown::index`]), in one evaluation on dual numbers, without forming J.
    pub fn directional_derivative(&self, t: f64, seed: &[f64; KNOWNS]) -> [f64; UNKNOWNS] {
        self.directional_derivative_with(self.held_at(t), seed)
    }

    /// [`Plant::directional_derivative`] at the plant's instant, with the disturbance sample and
    /// load mass its outputs were computed with: what the FMI functions give.
    pub fn directional_derivative_now(&self, seed: &[f64; KNOWNS]) -> [f64; UNKNOWNS] {
        self.directional_derivative_with(self.held_now(), seed)
    }

    fn directional_derivative_with(&self, held: Held, seed: &[f64; KNOWNS]) -> [f64; UNKNOWNS] {
        let k = self.known_values();
        let duals: [Dual<1>; KNOWNS] = std::array::from_fn(|i| Dual::new(k[i], [seed[i]]));
        self.unknowns(held, &duals).map(|d| d.eps[0])
    }

    /// The dense Jacobian d(unknowns)/d(knowns) at time `t`, in one evaluation on dual numbers
    /// carrying all [`KNOWNS`] directions.
    pub fn jacobian(&self, t: f64) -> Jacobian {
        let k = self.known_values();
        let duals: [Dual<KNOWNS>; KNOWNS] = std::array::from_fn(|i| {
            let mut e = [0.0; KNOWNS];
            e[i] = 1.0;
            Dual::new(k[i], e)
        });
        self.unknowns(self.held_at(t), &duals).map(|d| d.eps)
    }

    /// The adjoint (transpose) product J^T `v` at time `t` (`v` by [`Unknown::index`], the result
    /// by [`Known::index`]), the product summed in the order of the rows.
    pub fn adjoint_derivative(&self, t: f64, v: &[f64; UNKNOWNS]) -> [f64; KNOWNS] {
        let j = self.jacobian(t);
        std::array::from_fn(|c| (0..UNKNOWNS).map(|r| j[r][c] * v[r]).sum())
    }
}

#[cfg(test)]
mod tests;
