//! The controller as Model Exchange: a sampled-data controller whose laws run at time events
//! every `sample.period`, with the same law code as Co-Simulation.
//!
//! It has no continuous states: the PID integral and the SMC filter state are discrete states,
//! updated at each sample event from the inputs the master set for that instant, and the
//! torques are held between samples. Sample k is at t_0 + k * `sample.period` (a product, not a
//! sum of periods, so the grid does not drift), and the first one, at t_0, is the one
//! initialization computes.

use facts::same_instant_tolerance;
use fmu_core::{EventInfo, Log, ModelExchange};
use serde::{Deserialize, Serialize};

use crate::Controller;

/// The sampling grid of Model Exchange: its origin and the index of the last sample taken.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Samples {
    origin: f64,
    last: u64,
}

impl Samples {
    /// A grid starting at `t0`, whose sample 0 has been taken.
    pub fn starting_at(t0: f64) -> Self {
        Samples { origin: t0, last: 0 }
    }

    /// The time of sample `k`.
    fn time(&self, k: u64, period: f64) -> f64 {
        self.origin + k as f64 * period
    }

    /// The index of the last sample at or before `t` (within the time tolerance).
    fn index_at(&self, t: f64, period: f64) -> u64 {
        let k = ((t - self.origin) / period).floor();
        let k = if k > 0.0 { k as u64 } else { 0 };
        if self.time(k + 1, period) - t <= same_instant_tolerance(t) {
            k + 1
        } else {
            k
        }
    }
}

impl ModelExchange for Controller {
    const MODEL_EXCHANGE: bool = true;

    fn update_discrete_states(&mut self, t: f64, _log: &Log) -> Result<EventInfo, String> {
        let period = self.p.sample_period;
        let k = self.samples.index_at(t, period);
        if k > self.samples.last {
            let before = self.samples.time(self.samples.last, period);
            let at = self.samples.time(k, period);
            self.s = self.sample_after(before, at - before)?;
            self.samples.last = k;
        }
        Ok(EventInfo {
            next_event_time: Some(self.samples.time(self.samples.last + 1, period)),
            ..EventInfo::default()
        })
    }
}
