//! The plant as Model Exchange: its ten continuous states, the derivative function the RK4
//! steps, the event indicator of the contact-force branch, and the time events.
//!
//! Between events the derivatives use what the last event update held: the disturbance sample
//! (a pure function of the seed and the sample's index, drawn at the sample's time event), the
//! load mass (stepped at its time event) and the grasp (applied in Event Mode, with the reset
//! of the filtered load acceleration to 0 that the model notes prescribe). So a solver that
//! evaluates out of order, rejects steps and evaluates again sees the same function, and a
//! segment between two events is exactly the one the Co-Simulation RK4 integrates.
//!
//! Time events: every disturbance sample boundary (`noise.period` grid from the start time;
//! none when `noise.sigma` = 0, where the samples are all 0) and the load-mass step. State
//! event: one indicator, the local variable `contact.indicator`: the filtered x-acceleration
//! `load.ax` while grasped (Eqs. (13)-(16) switch branch with its sign), the constant 1 otherwise.
//!
//! Nominals: 1 for every state. The angles are of order 1 rad, the rates of order 1 rad/s
//! and the filtered accelerations of order 1 m/s^2 in the paper's scenario, so 1 is their
//! scale and a tolerance relative to it is meaningful for each.

use fmu_core::{EventInfo, Log, ModelExchange};

use crate::dynamics::{poses_at, Segment};
use crate::sensitivity::{Known, Unknown, KNOWNS};
use crate::{same_time_tolerance, Plant, STATES};

impl Plant {
    /// The load mass the last event update holds.
    fn held_load_mass(&self) -> f64 {
        if self.mass_stepped {
            self.p.load_m1
        } else {
            self.p.load_m0
        }
    }

    /// The inputs and held values between two events, as the RK4's segments take them.
    fn held_segment(&self) -> Segment {
        Segment {
            load_m: self.held_load_mass(),
            torque: std::array::from_fn(|i| self.input.u[i] + self.noise[i] + self.input.w_ext[i]),
            filter_rate: 1.0 / self.p.load_t_f,
        }
    }

    /// The state derivative at the current state with the held values (the function the RK4
    /// of `integrator.rs` steps).
    pub fn state_derivative(&self) -> [f64; STATES] {
        self.derivatives_at(&self.x, &poses_at(&self.x), &self.held_segment())
    }

    /// Element `k` of [`Plant::state_derivative`], for the `der(...)` variables.
    pub(crate) fn state_derivative_element(&self, k: usize) -> f64 {
        self.state_derivative().get(k).copied().unwrap_or(f64::NAN)
    }

    /// The event indicator of the contact-force branch (the local `contact.indicator`): the
    /// filtered x-acceleration `load.ax` while grasped, whose sign selects the branch of Eqs.
    /// (13)-(16); the constant 1 while free, where there is no branch to switch.
    pub(crate) fn contact_indicator(&self) -> f64 {
        if self.grasped {
            self.x[8]
        } else {
            1.0
        }
    }

    /// The next time event after the event at `t`: the next disturbance sample boundary (if
    /// the disturbances are on) or the load-mass step, whichever comes first.
    fn next_time_event(&self, t: f64) -> Option<f64> {
        let sample = (self.p.noise_sigma != 0.0).then(|| {
            let next = self.noise_index_at(t).saturating_add(1);
            self.noise_origin + next as f64 * self.p.noise_period
        });
        let mass = (!self.mass_stepped).then_some(self.p.load_t_mass);
        match (sample, mass) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }
}

impl ModelExchange for Plant {
    const MODEL_EXCHANGE: bool = true;
    /// The local `contact.indicator` ([`Plant::contact_indicator`]).
    const EVENT_INDICATOR_VARIABLES: &'static [&'static str] = &["contact.indicator"];
    const DIRECTIONAL_DERIVATIVES: bool = true;

    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.x[..x.len()]);
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        self.x[..x.len()].copy_from_slice(x);
    }

    fn derivatives(&self, _t: f64, dx: &mut [f64]) -> Result<(), String> {
        let d = self.state_derivative();
        if let Some(k) = d.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "the derivative of state {} is {} (theta = {:?}, omega = {:?})",
                k + 1,
                d[k],
                &self.x[..4],
                &self.x[4..8]
            ));
        }
        dx.copy_from_slice(&d[..dx.len()]);
        Ok(())
    }

    fn event_indicators(&self, _t: f64, z: &mut [f64]) -> Result<(), String> {
        if let Some(z) = z.first_mut() {
            *z = self.contact_indicator();
        }
        Ok(())
    }

    fn update_outputs(&mut self, _t: f64) {
        self.update_outputs_with(self.held_load_mass());
    }

    fn update_discrete_states(&mut self, t: f64, log: &Log) -> Result<EventInfo, String> {
        let grasped = self.grasped;
        self.apply_grasp(t, log);
        self.refresh_noise(t);
        if !self.mass_stepped && t >= self.p.load_t_mass - same_time_tolerance(self.p.load_t_mass) {
            self.mass_stepped = true;
            log.event_with(|| {
                format!(
                    "t = {t}: load mass steps from {} kg to {} kg",
                    self.p.load_m0, self.p.load_m1
                )
            });
        }
        self.update_outputs_with(self.held_load_mass());
        Ok(EventInfo {
            values_of_continuous_states_changed: grasped != self.grasped,
            next_event_time: self.next_time_event(t),
            ..EventInfo::default()
        })
    }

    /// Exact, by dual numbers over the derivative function itself ([`crate::sensitivity`]): the
    /// knowns' seeds gathered into one seed over every state and Real input, one evaluation,
    /// and the unknowns' rows picked out. `load.m`, the one Real output that is not a row,
    /// depends on time alone, so its derivatives are 0.
    fn directional_derivative(
        &mut self,
        _t: f64,
        unknowns: &[usize],
        knowns: &[usize],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        let vars = <Plant as fmu_core::Model>::variables();
        let name = |i: usize| vars.get(i).map_or("?", |v| v.name.as_str());
        let mut full = [0.0; KNOWNS];
        for (&k, &s) in knowns.iter().zip(seed) {
            let column = Known::from_name(name(k))
                .and_then(Known::index)
                .ok_or_else(|| format!("{} is not a known of the plant's Jacobian", name(k)))?;
            full[column] += s;
        }
        let d = self.directional_derivative_now(&full);
        for (o, &u) in out.iter_mut().zip(unknowns) {
            *o = match Unknown::from_name(name(u)).and_then(Unknown::index) {
                Some(row) => d[row],
                None if name(u) == "load.m" => 0.0,
                None => return Err(format!("{} is not an unknown of the plant's Jacobian", name(u))),
            };
        }
        // Parameters not yet valid (in Initialization Mode) or a state out of the model's domain.
        if let Some(i) = out.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "the derivative of {} is {} at theta = {:?}, omega = {:?}",
                name(unknowns[i]),
                out[i],
                &self.x[..4],
                &self.x[4..8]
            ));
        }
        Ok(())
    }
}
