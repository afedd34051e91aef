//! The FMI 2.0 Model Exchange calls on an instance (FMI 2.0.4, 3.2): the safe wrappers of the
//! ten ME functions, and [`ModelExchange`] for FMI 2.0 instances. The number of continuous
//! states is that of ModelStructure's `<Derivatives>`, the number of event indicators the
//! `numberOfEventIndicators` attribute (FMI 2.0 has no function that tells them).

use crate::fmi2::ffi::{Boolean, Component, EventInfo, MeFunctions, RawStatus};
use crate::fmi2::Instance;
use crate::model_exchange::{not_declared, EventUpdate, ModelExchange, StepEnd};
use crate::Result;

impl Instance {
    /// Runs an ME call: its status as a result, or a usage error if the FMU has no ME.
    fn me_call(
        &mut self,
        function: &'static str,
        call: impl FnOnce(&MeFunctions, Component) -> RawStatus,
    ) -> Result<()> {
        let me = *self.shared.me.as_ref().ok_or_else(|| not_declared(function))?;
        self.call(function, |_, c| call(&me, c))
    }

    /// A call that fills `out` with `out.len()` values.
    fn me_fill(
        &mut self,
        function: &'static str,
        pick: fn(&MeFunctions) -> unsafe extern "C" fn(Component, *mut f64, usize) -> RawStatus,
        out: &mut [f64],
    ) -> Result<()> {
        // SAFETY: `out` has `out.len()` elements.
        self.me_call(function, |f, c| unsafe {
            pick(f)(c, out.as_mut_ptr(), out.len())
        })
    }

    /// The number of continuous states the modelDescription declares.
    pub fn continuous_states(&self) -> usize {
        self.shared.description.number_of_continuous_states
    }

    /// The `numberOfEventIndicators` of the modelDescription.
    pub fn event_indicators(&self) -> usize {
        self.shared.description.number_of_event_indicators
    }

    /// `fmi2EnterEventMode`.
    pub fn enter_event_mode(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.me_call("fmi2EnterEventMode", |f, c| unsafe { (f.enter_event_mode)(c) })
    }

    /// `fmi2NewDiscreteStates`: the raw `fmi2EventInfo`.
    pub fn new_discrete_states(&mut self) -> Result<EventInfo> {
        let mut info = EventInfo::default();
        // SAFETY: `info` is a valid out-parameter.
        self.me_call("fmi2NewDiscreteStates", |f, c| unsafe {
            (f.new_discrete_states)(c, &mut info)
        })?;
        Ok(info)
    }

    /// `fmi2EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.me_call("fmi2EnterContinuousTimeMode", |f, c| unsafe {
            (f.enter_continuous_time_mode)(c)
        })
    }

    /// `fmi2CompletedIntegratorStep`.
    pub fn completed_integrator_step(&mut self, no_set_fmu_state_prior: bool) -> Result<StepEnd> {
        let (mut event, mut terminate): (Boolean, Boolean) = (0, 0);
        // SAFETY: valid out-parameters.
        self.me_call("fmi2CompletedIntegratorStep", |f, c| unsafe {
            (f.completed_integrator_step)(c, no_set_fmu_state_prior.into(), &mut event, &mut terminate)
        })?;
        Ok(StepEnd {
            enter_event_mode: event != 0,
            terminate_simulation: terminate != 0,
        })
    }

    /// `fmi2SetTime`.
    pub fn set_time(&mut self, time: f64) -> Result<()> {
        // SAFETY: a plain value.
        self.me_call("fmi2SetTime", |f, c| unsafe { (f.set_time)(c, time) })
    }

    /// `fmi2SetContinuousStates`.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<()> {
        // SAFETY: `x` has `x.len()` elements.
        self.me_call("fmi2SetContinuousStates", |f, c| unsafe {
            (f.set_continuous_states)(c, x.as_ptr(), x.len())
        })
    }

    /// `fmi2GetContinuousStates` into `x`.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<()> {
        self.me_fill("fmi2GetContinuousStates", |f| f.get_continuous_states, x)
    }

    /// `fmi2GetDerivatives` into `dx`.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<()> {
        self.me_fill("fmi2GetDerivatives", |f| f.get_derivatives, dx)
    }

    /// `fmi2GetEventIndicators` into `z`.
    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<()> {
        self.me_fill("fmi2GetEventIndicators", |f| f.get_event_indicators, z)
    }

    /// `fmi2GetNominalsOfContinuousStates` into `nominals`.
    pub fn get_nominals_of_continuous_states(&mut self, nominals: &mut [f64]) -> Result<()> {
        self.me_fill(
            "fmi2GetNominalsOfContinuousStates",
            |f| f.get_nominals_of_continuous_states,
            nominals,
        )
    }
}

impl ModelExchange for Instance {
    fn number_of_continuous_states(&mut self) -> Result<usize> {
        Ok(self.continuous_states())
    }
    fn number_of_event_indicators(&mut self) -> Result<usize> {
        Ok(self.event_indicators())
    }
    fn enter_event_mode(&mut self) -> Result<()> {
        Instance::enter_event_mode(self)
    }
    fn update_discrete_states(&mut self) -> Result<EventUpdate> {
        let i = self.new_discrete_states()?;
        Ok(EventUpdate {
            discrete_states_need_update: i.new_discrete_states_needed != 0,
            terminate_simulation: i.terminate_simulation != 0,
            nominals_changed: i.nominals_of_continuous_states_changed != 0,
            values_changed: i.values_of_continuous_states_changed != 0,
            next_event_time: (i.next_event_time_defined != 0).then_some(i.next_event_time),
        })
    }
    fn enter_continuous_time_mode(&mut self) -> Result<()> {
        Instance::enter_continuous_time_mode(self)
    }
    fn completed_integrator_step(&mut self, no_set_fmu_state_prior: bool) -> Result<StepEnd> {
        Instance::completed_integrator_step(self, no_set_fmu_state_prior)
    }
    fn set_time(&mut self, time: f64) -> Result<()> {
        Instance::set_time(self, time)
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<()> {
        Instance::set_continuous_states(self, x)
    }
    fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<()> {
        Instance::get_continuous_states(self, x)
    }
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<()> {
        Instance::get_derivatives(self, dx)
    }
    fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<()> {
        Instance::get_event_indicators(self, z)
    }
    fn get_nominals(&mut self, nominals: &mut [f64]) -> Result<()> {
        self.get_nominals_of_continuous_states(nominals)
    }
}
