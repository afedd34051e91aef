//! What a run records: the signals to record, by FMU and name, and the recording itself.

use crate::closed_loop::TORQUES;

/// Which FMU a recorded variable belongs to (both have a `theta[1]`: the plant's output and the
/// controller's input).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Plant,
    Controller,
}

/// A variable to record at every communication point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Signal<'a> {
    pub side: Side,
    pub name: &'a str,
}

impl<'a> Signal<'a> {
    pub const fn plant(name: &'a str) -> Self {
        Self {
            side: Side::Plant,
            name,
        }
    }

    pub const fn controller(name: &'a str) -> Self {
        Self {
            side: Side::Controller,
            name,
        }
    }
}

/// Recorded trajectories: `time[k]` and `values[k][i]` for `names[i]`, k = 0..=n_steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    pub names: Vec<String>,
    pub time: Vec<f64>,
    pub values: Vec<Vec<f64>>,
}

impl Recording {
    /// The trajectory of one recorded variable.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(self.values.iter().map(|row| row[i]).collect())
    }
}

/// The signals the command-line master prints: the plant's angles and the controller's
/// torques, errors and running integrals.
pub fn default_signals() -> Vec<Signal<'static>> {
    const THETA: [&str; 4] = ["theta[1]", "theta[2]", "theta[3]", "theta[4]"];
    const E: [&str; 4] = ["e[1]", "e[2]", "e[3]", "e[4]"];
    const ISE_E: [&str; 4] = ["ise_e[1]", "ise_e[2]", "ise_e[3]", "ise_e[4]"];
    const ISE_U: [&str; 4] = ["ise_u[1]", "ise_u[2]", "ise_u[3]", "ise_u[4]"];
    THETA
        .into_iter()
        .map(Signal::plant)
        .chain(
            TORQUES
                .into_iter()
                .chain(E)
                .chain(ISE_E)
                .chain(ISE_U)
                .map(Signal::controller),
        )
        .collect()
}
