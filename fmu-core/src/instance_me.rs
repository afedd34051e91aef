//! The Model Exchange operations of an instance: time, continuous states, derivatives, event
//! indicators, nominals and the event update, as both versions' ME functions call them.
//!
//! Each checks its arguments (counts, finite values) before it changes anything, so a refused
//! call leaves the instance as it was; the state machine is the caller's table.

use model_description::Causality;

use crate::call::State;
use crate::dialect::Dialect;
use crate::instance::{Instance, Interface};
use crate::instance_core::Core;
use crate::model_exchange::EventInfo;
use crate::outcome::{Failure, Outcome};
use crate::Model;

/// The number of continuous states of `M`: its `der(...)` variables.
pub fn number_of_states<M: Model>() -> usize {
    M::variables()
        .iter()
        .filter(|v| v.derivative_of.is_some())
        .count()
}

impl<M: Model> Instance<M> {
    /// Refuses a Model Exchange call on an instance made for Co-Simulation.
    pub fn check_model_exchange(&self) -> Outcome {
        if self.interface == Interface::ModelExchange {
            Ok(())
        } else {
            Err(Failure::refused(
                "the instance was made for Co-Simulation, not for Model Exchange",
            ))
        }
    }

    /// Refuses restoring `core` if its state belongs to the other interface type's state
    /// machine.
    pub(crate) fn check_interface_of(&self, core: &Core<M>) -> Outcome {
        let (me_only, cs_only) = (
            matches!(core.state, State::EventMode | State::ContinuousTimeMode),
            matches!(
                core.state,
                State::StepComplete | State::StepFailed | State::StepCanceled | State::StepInProgress
            ),
        );
        match self.interface {
            Interface::CoSimulation if me_only => Err(Failure::refused(format!(
                "the FMU state is one of a Model Exchange instance (state {}), this instance is Co-Simulation",
                core.state.name()
            ))),
            Interface::ModelExchange if cs_only => Err(Failure::refused(format!(
                "the FMU state is one of a Co-Simulation instance (state {}), this instance is Model Exchange",
                core.state.name()
            ))),
            _ => Ok(()),
        }
    }

    /// Refuses a count `n` of `what` that is not the model's `expected`.
    fn check_count(n: usize, expected: usize, what: &str) -> Outcome {
        if n == expected {
            Ok(())
        } else {
            Err(Failure::refused(format!(
                "{what}: {n} given, but the FMU has {expected}"
            )))
        }
    }

    /// In Event Mode and Continuous-Time Mode, brings the outputs up to date with the time,
    /// the states and the inputs if any of them changed since.
    pub(crate) fn refresh_model_exchange_outputs(&mut self) {
        if matches!(self.core.state, State::EventMode | State::ContinuousTimeMode) && self.core.outputs_stale
        {
            self.core.outputs_stale = false;
            let t = self.core.time;
            self.core.model.update_outputs(t);
        }
    }

    /// fmi2EnterEventMode, fmi3EnterEventMode.
    pub fn enter_event_mode(&mut self) -> Outcome {
        self.check_model_exchange()?;
        self.core.state = State::EventMode;
        Ok(())
    }

    /// fmi2EnterContinuousTimeMode, fmi3EnterContinuousTimeMode.
    pub fn enter_continuous_time_mode(&mut self) -> Outcome {
        self.check_model_exchange()?;
        self.core.state = State::ContinuousTimeMode;
        Ok(())
    }

    /// fmi2NewDiscreteStates, fmi3UpdateDiscreteStates: the event update at the current time.
    /// A failed update leaves the instance as it was.
    pub fn update_discrete_states(&mut self) -> Outcome<EventInfo> {
        self.check_model_exchange()?;
        let t = self.core.time;
        let before = self.core.model.clone();
        match self.core.model.update_discrete_states(t, &self.log) {
            Ok(info) => {
                self.core.outputs_stale = true;
                self.core.last_successful_time = t;
                Ok(info)
            }
            Err(e) => {
                self.core.model = before;
                Err(Failure::refused(format!("event update at t = {t} failed: {e}")))
            }
        }
    }

    /// fmi2CompletedIntegratorStep, fmi3CompletedIntegratorStep: the model has no step events,
    /// so it never asks for Event Mode nor to terminate. Returns (enter event mode, terminate).
    pub fn completed_integrator_step(&mut self) -> Outcome<(bool, bool)> {
        self.check_model_exchange()?;
        self.core.last_successful_time = self.core.time;
        Ok((false, false))
    }

    /// fmi2SetTime, fmi3SetTime.
    pub fn set_time(&mut self, t: f64) -> Outcome {
        self.check_model_exchange()?;
        if !t.is_finite() {
            return Err(Failure::refused(format!("time = {t} is not a finite number")));
        }
        self.core.time = t;
        self.core.outputs_stale = true;
        Ok(())
    }

    /// fmi2SetContinuousStates, fmi3SetContinuousStates.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Outcome {
        self.check_model_exchange()?;
        Self::check_count(x.len(), number_of_states::<M>(), "continuous states")?;
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            return Err(Failure::refused(format!(
                "continuous state {} ({}) = {} is not a finite number; nothing set",
                k + 1,
                state_name::<M>(k),
                x[k]
            )));
        }
        self.core.model.set_continuous_states(x);
        self.core.outputs_stale = true;
        Ok(())
    }

    /// fmi3GetNumberOfContinuousStates.
    pub fn number_of_continuous_states(&self) -> Outcome<usize> {
        self.check_model_exchange()?;
        Ok(number_of_states::<M>())
    }

    /// fmi3GetNumberOfEventIndicators.
    pub fn number_of_event_indicators(&self) -> Outcome<usize> {
        self.check_model_exchange()?;
        Ok(M::EVENT_INDICATORS)
    }

    /// fmi2GetContinuousStates, fmi3GetContinuousStates. In Initialization Mode the model is
    /// first brought up to date with the parameters and start values, as for fmi*Get*.
    pub fn continuous_states(&mut self, x: &mut [f64]) -> Outcome {
        self.check_model_exchange()?;
        Self::check_count(x.len(), number_of_states::<M>(), "continuous states")?;
        self.initial_model()?;
        self.core.model.continuous_states(x);
        Ok(())
    }

    /// fmi2GetNominalsOfContinuousStates, fmi3GetNominalsOfContinuousStates.
    pub fn nominals(&self, x: &mut [f64]) -> Outcome {
        self.check_model_exchange()?;
        Self::check_count(x.len(), number_of_states::<M>(), "nominals of continuous states")?;
        self.core.model.nominals(x);
        Ok(())
    }

    /// fmi2GetDerivatives, fmi3GetContinuousStateDerivatives (in Initialization Mode, as
    /// [`Self::continuous_states`], of the model brought up to date).
    pub fn derivatives(&mut self, dx: &mut [f64]) -> Outcome {
        self.check_model_exchange()?;
        Self::check_count(dx.len(), number_of_states::<M>(), "state derivatives")?;
        self.unchanged_unless_ok(|inst| {
            inst.initial_model()?;
            let t = inst.core.time;
            inst.core
                .model
                .derivatives(t, dx)
                .map_err(|e| Failure::refused(format!("derivatives at t = {t} not computed: {e}")))
        })
    }

    /// fmi2GetEventIndicators, fmi3GetEventIndicators (in Initialization Mode, as
    /// [`Self::continuous_states`], of the model brought up to date).
    pub fn event_indicators(&mut self, z: &mut [f64]) -> Outcome {
        self.check_model_exchange()?;
        Self::check_count(z.len(), M::EVENT_INDICATORS, "event indicators")?;
        self.unchanged_unless_ok(|inst| {
            inst.initial_model()?;
            let t = inst.core.time;
            inst.core
                .model
                .event_indicators(t, z)
                .map_err(|e| Failure::refused(format!("event indicators at t = {t} not computed: {e}")))
        })
    }

    /// `read` of the model brought up to date in Initialization Mode ([`Self::initial_model`],
    /// which keeps the initialization it computes): if `read` fails after that, the core is put
    /// back as it was, so that a refused read changes nothing. Outside Initialization Mode the
    /// reads change nothing themselves.
    fn unchanged_unless_ok<R>(&mut self, read: impl FnOnce(&mut Self) -> Outcome<R>) -> Outcome<R> {
        let saved = (self.core.state == State::InitializationMode).then(|| self.core.clone());
        let result = read(self);
        if let (Err(_), Some(core)) = (&result, saved) {
            self.core = core;
        }
        result
    }

    /// fmi2GetDirectionalDerivative, fmi3GetDirectionalDerivative: `out = J seed` for the
    /// unknowns and knowns at table positions `unknowns`, `knowns` (checked by the layer to be
    /// positions of the table).
    pub fn directional_derivative(
        &mut self,
        unknowns: &[usize],
        knowns: &[usize],
        seed: &[f64],
        out: &mut [f64],
    ) -> Outcome {
        Self::check_count(seed.len(), knowns.len(), "seed values (one per known)")?;
        Self::check_count(out.len(), unknowns.len(), "sensitivity values (one per unknown)")?;
        if let Some(k) = seed.iter().position(|v| !v.is_finite()) {
            return Err(Failure::refused(format!(
                "seed value {} (for {}) = {} is not a finite number",
                k + 1,
                knowns
                    .get(k)
                    .and_then(|&i| M::variables().get(i))
                    .map_or("?", |v| v.name.as_str()),
                seed[k]
            )));
        }
        self.unchanged_unless_ok(|inst| {
            // In Initialization Mode, of the model brought up to date, as the other reads there
            // (a model without them refuses, unchanged).
            if M::DIRECTIONAL_DERIVATIVES {
                inst.initial_model()?;
            }
            // Into an array of its own: a model that refuses may have written some values, and
            // a refused call writes nothing into the host's.
            let t = inst.core.time;
            let mut values = vec![0.0; out.len()];
            inst.core
                .model
                .directional_derivative(t, unknowns, knowns, seed, &mut values)
                .map_err(Failure::refused)?;
            out.copy_from_slice(&values);
            Ok(())
        })
    }
}

/// Which side of a Jacobian a value reference is on.
#[derive(Clone, Copy, PartialEq)]
enum Side {
    Unknown,
    Known,
}

impl<M: Model> Instance<M> {
    /// The table positions of the value references `vrs` (numbered as `d` says) of the Jacobian's
    /// `side`: unknowns are outputs and state derivatives, knowns continuous states and inputs,
    /// all Real.
    fn jacobian_positions(d: &Dialect, vrs: &[u32], side: Side) -> Outcome<Vec<usize>> {
        let vars = M::variables();
        let states: Vec<usize> = vars.iter().filter_map(|v| v.derivative_of).collect();
        vrs.iter()
            .map(|&vr| {
                let i = d.index(vr).filter(|&i| i < vars.len() && d.time != Some(vr));
                let Some(i) = i else {
                    return Err(Failure::refused(format!(
                        "unknown value reference {vr} in the {}",
                        if side == Side::Unknown {
                            "unknowns"
                        } else {
                            "knowns"
                        }
                    )));
                };
                let v = &vars[i];
                let real = matches!(v.kind, crate::Kind::Real { .. });
                let fits = real
                    && match side {
                        Side::Unknown => v.causality == Causality::Output || v.derivative_of.is_some(),
                        Side::Known => v.causality == Causality::Input || states.contains(&i),
                    };
                if fits {
                    Ok(i)
                } else {
                    Err(Failure::refused(format!(
                        "{} (value reference {vr}) cannot be {}",
                        v.name,
                        if side == Side::Unknown {
                            "an unknown of a directional derivative (an output or a state derivative)"
                        } else {
                            "a known of a directional derivative (a continuous state or a Real input)"
                        }
                    )))
                }
            })
            .collect()
    }

    /// The table positions of a Jacobian's unknowns and knowns, both sides resolved and checked
    /// by [`Self::jacobian_positions`] (for the directional and the adjoint derivative alike).
    fn jacobian_sides(d: &Dialect, unknowns: &[u32], knowns: &[u32]) -> Outcome<(Vec<usize>, Vec<usize>)> {
        Ok((
            Self::jacobian_positions(d, unknowns, Side::Unknown)?,
            Self::jacobian_positions(d, knowns, Side::Known)?,
        ))
    }

    /// fmi2GetDirectionalDerivative, fmi3GetDirectionalDerivative by value references of `d`:
    /// `sensitivity = J seed`.
    pub fn directional_derivative_in(
        &mut self,
        d: &Dialect,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Outcome {
        let (u, k) = Self::jacobian_sides(d, unknowns, knowns)?;
        self.directional_derivative(&u, &k, seed, sensitivity)
    }

    /// fmi3GetAdjointDerivative: `sensitivity = J^T seed` (seed per unknown, sensitivity per
    /// known), the transpose product of the Jacobian the directional derivatives give, taken
    /// column by column.
    pub fn adjoint_derivative_in(
        &mut self,
        d: &Dialect,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Outcome {
        let (u, k) = Self::jacobian_sides(d, unknowns, knowns)?;
        Self::check_count(seed.len(), u.len(), "seed values (one per unknown)")?;
        Self::check_count(sensitivity.len(), k.len(), "sensitivity values (one per known)")?;
        if let Some(j) = seed.iter().position(|v| !v.is_finite()) {
            return Err(Failure::refused(format!(
                "seed value {} = {} is not a finite number",
                j + 1,
                seed[j]
            )));
        }
        // The columns one by one, the whole unchanged if one fails (in Initialization Mode the
        // first computes the initial model).
        let out = self.unchanged_unless_ok(|inst| {
            let mut column = vec![0.0; u.len()];
            let mut out = vec![0.0; k.len()];
            for j in 0..k.len() {
                inst.directional_derivative(&u, &k[j..=j], &[1.0], &mut column)?;
                out[j] = column.iter().zip(seed).map(|(a, b)| a * b).sum();
            }
            // As the directional derivative: a product that is not finite (a finite seed can
            // make one) is refused.
            if let Some(j) = out.iter().position(|v| !v.is_finite()) {
                return Err(Failure::refused(format!(
                    "the adjoint derivative for {} is {}",
                    M::variables().get(k[j]).map_or("?", |v| v.name.as_str()),
                    out[j]
                )));
            }
            Ok(out)
        })?;
        sensitivity.copy_from_slice(&out);
        Ok(())
    }
}

/// The name of continuous state `k` (for messages).
fn state_name<M: Model>(k: usize) -> &'static str {
    let vars = M::variables();
    vars.iter()
        .filter_map(|v| v.derivative_of)
        .nth(k)
        .and_then(|i| vars.get(i))
        .map_or("?", |v| v.name.as_str())
}
