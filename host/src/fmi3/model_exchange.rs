//! The FMI 3.0 Model Exchange calls on an instance (FMI 3.0.2, 3.2 and 3.3): what is FMI 3.0's
//! own beside the wrappers both versions share (`me_methods!`). The numbers of continuous
//! states and event indicators are asked of the instance (`fmi3GetNumberOf*`); the event update
//! `fmi3UpdateDiscreteStates` reports through six pointers.

use crate::fmi3::ffi::{self, Boolean, MeFunctions, RawStatus};
use crate::fmi3::Instance;
use crate::me_methods::me_methods;
use crate::model_exchange::EventUpdate;
use crate::Result;

impl Instance {
    /// A call that reports a count through a pointer.
    fn me_count(
        &mut self,
        function: &'static str,
        pick: fn(&MeFunctions) -> unsafe extern "C" fn(ffi::Instance, *mut usize) -> RawStatus,
    ) -> Result<usize> {
        let mut n = usize::MAX;
        // SAFETY: `n` is a valid out-parameter.
        self.me_call(function, |f, c| unsafe { pick(f)(c, &mut n) })?;
        Ok(n)
    }

    /// `fmi3GetNumberOfContinuousStates`.
    pub fn get_number_of_continuous_states(&mut self) -> Result<usize> {
        self.me_count("fmi3GetNumberOfContinuousStates", |f| {
            f.get_number_of_continuous_states
        })
    }

    /// `fmi3GetNumberOfEventIndicators`.
    pub fn get_number_of_event_indicators(&mut self) -> Result<usize> {
        self.me_count("fmi3GetNumberOfEventIndicators", |f| {
            f.get_number_of_event_indicators
        })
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
}

me_methods! {
    Instance, ffi::Instance, Boolean, "fmi3",
    get_continuous_state_derivatives, "GetContinuousStateDerivatives";
    impl ModelExchange {
        fn number_of_continuous_states(&mut self) -> Result<usize> {
            self.get_number_of_continuous_states()
        }
        fn number_of_event_indicators(&mut self) -> Result<usize> {
            self.get_number_of_event_indicators()
        }
        fn update_discrete_states(&mut self) -> Result<EventUpdate> {
            Instance::update_discrete_states(self)
        }
    }
}
