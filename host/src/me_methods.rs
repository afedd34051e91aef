//! What an instance's Model Exchange calls are alike in both FMI versions, written once as the
//! macro `me_methods!` over each version's types and C names: the safe wrappers of the ME
//! functions of the same shape, and the [`crate::model_exchange::ModelExchange`] methods that
//! only forward to them.

/// The Model Exchange methods alike in both versions of an instance type whose `shared` holds
/// the library's `me` functions (`Option<MeFunctions>`) and that has `call` (see
/// `instance_methods!`): `me_call`, `me_fill`, and the wrappers of `EnterEventMode`,
/// `EnterContinuousTimeMode`, `CompletedIntegratorStep`, `SetTime`, `SetContinuousStates`,
/// `GetContinuousStates`, the derivatives (`$derivatives`, its C name `$derivatives_name` after
/// the version's prefix `$prefix`), `GetEventIndicators` and `GetNominalsOfContinuousStates`.
/// `$handle` is the C type of the instance pointer and `$boolean` the version's boolean.
///
/// The `impl ModelExchange { ... }` given holds what differs between the versions (the counts
/// and the event update); the macro adds the methods that forward to the wrappers.
macro_rules! me_methods {
    ($instance:ty, $handle:ty, $boolean:ty, $prefix:literal,
     $derivatives:ident, $derivatives_name:literal;
     impl ModelExchange { $($own:tt)* }) => {
        impl $instance {
            /// Runs an ME call: its status as a result, or a usage error if the FMU has no ME.
            fn me_call(
                &mut self,
                function: &'static str,
                call: impl FnOnce(&MeFunctions, $handle) -> RawStatus,
            ) -> crate::Result<()> {
                let me = *self
                    .shared
                    .me
                    .as_ref()
                    .ok_or_else(|| crate::model_exchange::not_declared(function))?;
                self.call(function, |_, c| call(&me, c))
            }

            /// A call that fills `out` with `out.len()` values.
            fn me_fill(
                &mut self,
                function: &'static str,
                pick: fn(&MeFunctions) -> unsafe extern "C" fn($handle, *mut f64, usize) -> RawStatus,
                out: &mut [f64],
            ) -> crate::Result<()> {
                // SAFETY: `out` has `out.len()` elements.
                self.me_call(function, |f, c| unsafe {
                    pick(f)(c, out.as_mut_ptr(), out.len())
                })
            }

            #[doc = concat!("`", $prefix, "EnterEventMode`.")]
            pub fn enter_event_mode(&mut self) -> crate::Result<()> {
                // SAFETY: a live instance.
                self.me_call(concat!($prefix, "EnterEventMode"), |f, c| unsafe {
                    (f.enter_event_mode)(c)
                })
            }

            #[doc = concat!("`", $prefix, "EnterContinuousTimeMode`.")]
            pub fn enter_continuous_time_mode(&mut self) -> crate::Result<()> {
                // SAFETY: a live instance.
                self.me_call(concat!($prefix, "EnterContinuousTimeMode"), |f, c| unsafe {
                    (f.enter_continuous_time_mode)(c)
                })
            }

            #[doc = concat!("`", $prefix, "CompletedIntegratorStep`.")]
            pub fn completed_integrator_step(
                &mut self,
                no_set_fmu_state_prior: bool,
            ) -> crate::Result<crate::model_exchange::StepEnd> {
                let (mut event, mut terminate): ($boolean, $boolean) = (0, 0);
                // SAFETY: valid out-parameters.
                self.me_call(concat!($prefix, "CompletedIntegratorStep"), |f, c| unsafe {
                    (f.completed_integrator_step)(c, no_set_fmu_state_prior.into(), &mut event, &mut terminate)
                })?;
                Ok(crate::model_exchange::StepEnd {
                    enter_event_mode: event != 0,
                    terminate_simulation: terminate != 0,
                })
            }

            #[doc = concat!("`", $prefix, "SetTime`.")]
            pub fn set_time(&mut self, time: f64) -> crate::Result<()> {
                // SAFETY: a plain value.
                self.me_call(concat!($prefix, "SetTime"), |f, c| unsafe { (f.set_time)(c, time) })
            }

            #[doc = concat!("`", $prefix, "SetContinuousStates`.")]
            pub fn set_continuous_states(&mut self, x: &[f64]) -> crate::Result<()> {
                // SAFETY: `x` has `x.len()` elements.
                self.me_call(concat!($prefix, "SetContinuousStates"), |f, c| unsafe {
                    (f.set_continuous_states)(c, x.as_ptr(), x.len())
                })
            }

            #[doc = concat!("`", $prefix, "GetContinuousStates` into `x`.")]
            pub fn get_continuous_states(&mut self, x: &mut [f64]) -> crate::Result<()> {
                self.me_fill(concat!($prefix, "GetContinuousStates"), |f| f.get_continuous_states, x)
            }

            #[doc = concat!("`", $prefix, $derivatives_name, "` into `dx`.")]
            pub fn $derivatives(&mut self, dx: &mut [f64]) -> crate::Result<()> {
                self.me_fill(concat!($prefix, $derivatives_name), |f| f.$derivatives, dx)
            }

            #[doc = concat!("`", $prefix, "GetEventIndicators` into `z`.")]
            pub fn get_event_indicators(&mut self, z: &mut [f64]) -> crate::Result<()> {
                self.me_fill(concat!($prefix, "GetEventIndicators"), |f| f.get_event_indicators, z)
            }

            #[doc = concat!("`", $prefix, "GetNominalsOfContinuousStates` into `nominals`.")]
            pub fn get_nominals_of_continuous_states(&mut self, nominals: &mut [f64]) -> crate::Result<()> {
                self.me_fill(
                    concat!($prefix, "GetNominalsOfContinuousStates"),
                    |f| f.get_nominals_of_continuous_states,
                    nominals,
                )
            }
        }

        impl crate::model_exchange::ModelExchange for $instance {
            $($own)*

            fn enter_event_mode(&mut self) -> crate::Result<()> {
                <$instance>::enter_event_mode(self)
            }
            fn enter_continuous_time_mode(&mut self) -> crate::Result<()> {
                <$instance>::enter_continuous_time_mode(self)
            }
            fn completed_integrator_step(
                &mut self,
                no_set_fmu_state_prior: bool,
            ) -> crate::Result<crate::model_exchange::StepEnd> {
                <$instance>::completed_integrator_step(self, no_set_fmu_state_prior)
            }
            fn set_time(&mut self, time: f64) -> crate::Result<()> {
                <$instance>::set_time(self, time)
            }
            fn set_continuous_states(&mut self, x: &[f64]) -> crate::Result<()> {
                <$instance>::set_continuous_states(self, x)
            }
            fn get_continuous_states(&mut self, x: &mut [f64]) -> crate::Result<()> {
                <$instance>::get_continuous_states(self, x)
            }
            fn get_derivatives(&mut self, dx: &mut [f64]) -> crate::Result<()> {
                <$instance>::$derivatives(self, dx)
            }
            fn get_event_indicators(&mut self, z: &mut [f64]) -> crate::Result<()> {
                <$instance>::get_event_indicators(self, z)
            }
            fn get_nominals(&mut self, nominals: &mut [f64]) -> crate::Result<()> {
                self.get_nominals_of_continuous_states(nominals)
            }
        }
    };
}

pub(crate) use me_methods;
