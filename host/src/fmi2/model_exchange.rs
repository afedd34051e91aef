//! The FMI 2.0 Model Exchange calls on an instance (FMI 2.0.4, 3.2): what is FMI 2.0's own
//! beside the wrappers both versions share (`me_methods!`). The number of continuous states is
//! that of ModelStructure's `<Derivatives>`, the number of event indicators the
//! `numberOfEventIndicators` attribute (FMI 2.0 has no function that tells them); the event
//! update `fmi2NewDiscreteStates` fills one `fmi2EventInfo`.

use crate::fmi2::ffi::{Boolean, Component, EventInfo, MeFunctions, RawStatus};
use crate::fmi2::Instance;
use crate::me_methods::me_methods;
use crate::model_exchange::EventUpdate;
use crate::Result;

impl Instance {
    /// The number of continuous states the modelDescription declares.
    pub fn continuous_states(&self) -> usize {
        self.shared.description.number_of_continuous_states
    }

    /// The `numberOfEventIndicators` of the modelDescription.
    pub fn event_indicators(&self) -> usize {
        self.shared.description.number_of_event_indicators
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
}

me_methods! {
    Instance, Component, Boolean, "fmi2", get_derivatives, "GetDerivatives";
    impl ModelExchange {
        fn number_of_continuous_states(&mut self) -> Result<usize> {
            Ok(self.continuous_states())
        }
        fn number_of_event_indicators(&mut self) -> Result<usize> {
            Ok(self.event_indicators())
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
    }
}
