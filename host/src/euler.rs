//! A Model Exchange master's solver loop for the host's programs: explicit Euler at a fixed
//! step over an ME instance of either version, with the event handling the standard prescribes
//! (FMI 2.0.4 3.2.3, FMI 3.0.2 3.2.4): a step ends at a time event when one comes sooner, a state
//! event is a sign change of an event indicator over a step (taken at the step's end, without
//! root finding), and a step event is what `CompletedIntegratorStep` asks for; each event runs
//! the event iteration in Event Mode and takes the states back if the FMU changed them.
//!
//! Fixed steps and no root finding make a run a pure function of the FMU and the inputs, so two
//! platforms' runs can be compared bit for bit.

use crate::{EventUpdate, ModelExchange, Result};

/// The most event updates one event may take before the run fails.
pub const EVENT_ITERATION_LIMIT: usize = 100;

/// What the loop tracks of an ME instance in Continuous Time Mode.
#[derive(Debug, Clone)]
pub struct Euler {
    /// The time reached.
    pub time: f64,
    /// The continuous states at [`Euler::time`].
    pub x: Vec<f64>,
    /// The event indicators at [`Euler::time`].
    pub z: Vec<f64>,
    /// The next time event the FMU announced.
    pub next_event_time: Option<f64>,
    /// The events handled so far: time, state and step events, and those the master raised.
    pub events: usize,
    /// Whether the FMU asked to terminate.
    pub terminated: bool,
    dx: Vec<f64>,
    z_new: Vec<f64>,
}

impl Euler {
    /// Initializes `inst` (instantiated as ME, its parameters and start values set) from
    /// `start`, runs the event iteration of the initial event and enters Continuous Time Mode.
    pub fn initialize<I: ModelExchange>(inst: &mut I, start: f64, stop: Option<f64>) -> Result<Euler> {
        inst.enter_initialization(start, stop)?;
        Euler::after_initialization(inst, start)
    }

    /// For an instance in Initialization Mode: exits it (into Event Mode), runs the event
    /// iteration and enters Continuous Time Mode.
    pub fn after_initialization<I: ModelExchange>(inst: &mut I, start: f64) -> Result<Euler> {
        inst.exit_initialization_mode()?;
        let n = inst.number_of_continuous_states()?;
        let nz = inst.number_of_event_indicators()?;
        let mut e = Euler {
            time: start,
            x: vec![0.0; n],
            z: vec![0.0; nz],
            next_event_time: None,
            events: 0,
            terminated: false,
            dx: vec![0.0; n],
            z_new: vec![0.0; nz],
        };
        let u = inst.event_iteration(EVENT_ITERATION_LIMIT)?;
        e.resume(inst, u)?;
        Ok(e)
    }

    /// After an event iteration in Event Mode: Continuous Time Mode again, the states, the
    /// event indicators and the next time event read back.
    fn resume<I: ModelExchange>(&mut self, inst: &mut I, u: EventUpdate) -> Result<()> {
        self.terminated |= u.terminate_simulation;
        self.next_event_time = u.next_event_time;
        inst.enter_continuous_time_mode()?;
        self.read_back(inst)
    }

    /// Reads the states and event indicators back (after `SetFMUState` of a state taken at
    /// the current time in Continuous Time Mode).
    pub fn read_back<I: ModelExchange>(&mut self, inst: &mut I) -> Result<()> {
        if !self.x.is_empty() {
            inst.get_continuous_states(&mut self.x)?;
        }
        if !self.z.is_empty() {
            inst.get_event_indicators(&mut self.z)?;
        }
        Ok(())
    }

    /// An event the master raises at the current time (for an input that may change only in
    /// Event Mode): Event Mode, `change`, the event iteration, Continuous Time Mode.
    pub fn event<I: ModelExchange>(
        &mut self,
        inst: &mut I,
        change: impl FnOnce(&mut I) -> Result<()>,
    ) -> Result<()> {
        inst.enter_event_mode()?;
        change(inst)?;
        let u = inst.event_iteration(EVENT_ITERATION_LIMIT)?;
        self.events += 1;
        self.resume(inst, u)
    }

    /// One Euler step of `h`, or less if a time event comes sooner, with the event handled at
    /// its end. Returns the time reached.
    pub fn step<I: ModelExchange>(&mut self, inst: &mut I, h: f64) -> Result<f64> {
        let mut end = self.time + h;
        let time_event = match self.next_event_time {
            Some(te) if te <= end => {
                end = te.max(self.time);
                true
            }
            _ => false,
        };
        if !self.x.is_empty() {
            inst.get_derivatives(&mut self.dx)?;
            let dt = end - self.time;
            for (x, dx) in self.x.iter_mut().zip(&self.dx) {
                *x += dt * dx;
            }
        }
        inst.set_time(end)?;
        if !self.x.is_empty() {
            inst.set_continuous_states(&self.x)?;
        }
        let mut state_event = false;
        if !self.z.is_empty() {
            inst.get_event_indicators(&mut self.z_new)?;
            state_event = self
                .z
                .iter()
                .zip(&self.z_new)
                .any(|(a, b)| (*a > 0.0) != (*b > 0.0));
            self.z.copy_from_slice(&self.z_new);
        }
        let step_end = inst.completed_integrator_step(true)?;
        self.terminated |= step_end.terminate_simulation;
        self.time = end;
        if time_event || state_event || step_end.enter_event_mode {
            inst.enter_event_mode()?;
            let u = inst.event_iteration(EVENT_ITERATION_LIMIT)?;
            self.events += 1;
            self.resume(inst, u)?;
        }
        Ok(end)
    }
}
