//! The FMI 3.0 Model Exchange calls on an instance (FMI 3.0.2, 3.2 and 3.3): the safe wrappers
//! of the ME functions, and [`ModelExchange`] for FMI 3.0 instances. The numbers of continuous
//! states and event indicators are asked of the instance (`fmi3GetNumberOf*`).

use crate::fmi3::ffi::{self, Boolean, MeFunctions, RawStatus};
use crate::fmi3::Instance;
use crate::model_exchange::{not_declared, EventUpdate, ModelExchange, StepEnd};
use crate::Result;

type Fill = unsafe extern "C" fn(ffi::Instance, *mut f64, usize) -> RawStatus;

impl Instance {
    /// Runs an ME call: its status as a result, or a usage error if the FMU has no ME.
    fn me_call(
        &mut self,
        function: &'static str,
        call: impl FnOnce(&MeFunctions, ffi::Instance) -> RawStatus,
    ) -> Result<()> {
        let me = *self.shared.me.as_ref().ok_or_else(|| not_declared(function))?;
        self.call(function, |_, c| call(&me, c))
    }

    /// A call that fills `out` with `out.len()` values.
    fn me_fill(
        &mut self,
        function: &'static str,
        pick: fn(&MeFunctions) -> Fill,
        out: &mut [f64],
    ) -> Result<()> {
        // SAFETY: `out` has `out.len()` elements.
        self.me_call(function, |f, c| unsafe {
            pick(f)(c, out.as_mut_ptr(), out.len())
        })
    }

    /// `fmi3GetNumberOfContinuousStates`.
    pub fn get_number_of_continuous_states(&mut self) -> Result<usize> {
        let mut n = usize::MAX;
        // SAFETY: `n` is a valid out-parameter.
        self.me_call("fmi3GetNumberOfContinuousStates", |f, c| unsafe {
            (f.get_number_of_continuous_states)(c, &mut n)
        })?;
        Ok(n)
    }

    /// `fmi3GetNumberOfEventIndicators`.
    pub fn get_number_of_event_indicators(&mut self) -> Result<usize> {
        let mut n = usize::MAX;
        // SAFETY: `n` is a valid out-parameter.
        self.me_call("fmi3GetNumberOfEventIndicators", |f, c| unsafe {
            (f.get_number_of_event_indicators)(c, &mut n)
        })?;
        Ok(n)
    }

    /// `fmi3EnterEventMode`.
    pub fn enter_event_mode(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.me_call("fmi3EnterEventMode", |f, c| unsafe { (f.enter_event_mode)(c) })
    }

    /// `fmi3UpdateDiscreteStates`.
    pub fn update_discrete_states(&mut self) -> Result<EventUpdate> {
        let mut flags: [Boolean; 5] = [0; 5];
        let mut next = f64::NAN;
        let [need, terminate, nominals, values, defined] = &mut flags;
        // SAFETY: valid out-parameters.
        self.me_call("fmi3UpdateDiscreteStates", |f, c| unsafe {
            (f.update_discrete_states)(c, need, terminate, nominals, values, defined, &mut next)
        })?;
        let [need, terminate, nominals, values, defined] = flags.map(|b| b != 0);
        Ok(EventUpdate {
            discrete_states_need_update: need,
            terminate_simulation: terminate,
            nominals_changed: nominals,
            values_changed: values,
            next_event_time: defined.then_some(next),
        })
    }

    /// `fmi3EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) -> Result<()> {
        // SAFETY: a live instance.
        self.me_call("fmi3EnterContinuousTimeMode", |f, c| unsafe {
            (f.enter_continuous_time_mode)(c)
        })
    }

    /// `fmi3CompletedIntegratorStep`.
    pub fn completed_integrator_step(&mut self, no_set_fmu_state_prior: bool) -> Result<StepEnd> {
        let (mut event, mut terminate): (Boolean, Boolean) = (0, 0);
        // SAFETY: valid out-parameters.
        self.me_call("fmi3CompletedIntegratorStep", |f, c| unsafe {
            (f.completed_integrator_step)(c, no_set_fmu_state_prior.into(), &mut event, &mut terminate)
        })?;
        Ok(StepEnd {
            enter_event_mode: event != 0,
            terminate_simulation: terminate != 0,
        })
    }

    /// `fmi3SetTime`.
    pub fn set_time(&mut self, time: f64) -> Result<()> {
        // SAFETY: a plain value.
        self.me_call("fmi3SetTime", |f, c| unsafe { (f.set_time)(c, time) })
    }

    /// `fmi3SetContinuousStates`.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<()> {
        // SAFETY: `x` has `x.len()` elements.
        self.me_call("fmi3SetContinuousStates", |f, c| unsafe {
            (f.set_continuous_states)(c, x.as_ptr(), x.len())
        })
    }

    /// `fmi3GetContinuousStates` into `x`.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<()> {
        self.me_fill("fmi3GetContinuousStates", |f| f.get_continuous_states, x)
    }

    /// `fmi3GetContinuousStateDerivatives` into `dx`.
    pub fn get_continuous_state_derivatives(&mut self, dx: &mut [f64]) -> Result<()> {
        self.me_fill(
            "fmi3GetContinuousStateDerivatives",
            |f| f.get_continuous_state_derivatives,
            dx,
        )
    }

    /// `fmi3GetEventIndicators` into `z`.
    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<()> {
        self.me_fill("fmi3GetEventIndicators", |f| f.get_event_indicators, z)
    }

    /// `fmi3GetNominalsOfContinuousStates` into `nominals`.
    pub fn get_nominals_of_continuous_states(&mut self, nominals: &mut [f64]) -> Result<()> {
        self.me_fill(
            "fmi3GetNominalsOfContinuousStates",
            |f| f.get_nominals_of_continuous_states,
            nominals,
        )
    }
}

impl ModelExchange for Instance {
    fn number_of_continuous_states(&mut self) -> Result<usize> {
        self.get_number_of_continuous_states()
    }
    fn number_of_event_indicators(&mut self) -> Result<usize> {
        self.get_number_of_event_indicators()
    }
    fn enter_event_mode(&mut self) -> Result<()> {
        Instance::enter_event_mode(self)
    }
    fn update_discrete_states(&mut self) -> Result<EventUpdate> {
        Instance::update_discrete_states(self)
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
        self.get_continuous_state_derivatives(dx)
    }
    fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<()> {
        Instance::get_event_indicators(self, z)
    }
    fn get_nominals(&mut self, nominals: &mut [f64]) -> Result<()> {
        self.get_nominals_of_continuous_states(nominals)
    }
}
