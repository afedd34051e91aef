//! What an instance does alike in both FMI versions, written once as the macro
//! `instance_methods!` over each version's types and C names: construction, the accessors, turning
//! a call's status into a result, the FMU-state calls, and freeing it all when dropped.

/// The methods alike in both versions of an instance type with the fields `shared` (with the
/// library's `functions`), `c` (the instance pointer of C type `$handle`), `env` and `states`
/// ([`crate::states::States`]): `new`, the accessors, `call`, `SetDebugLogging` (a C call's status, read by
/// `$status`, as a result with the messages it logged), the FMU-state calls for the C names of
/// the version (`get`, `set`, `free`, `size`, `serialize`, `deserialize`) and its byte type;
/// and its `Drop`, which frees the states still held and then the instance.
macro_rules! instance_methods {
    ($instance:ty, $handle:ty, $status:path, $debug:literal, $byte:ty, $get:literal, $set:literal,
     $free:literal, $size:literal, $serialize:literal, $deserialize:literal) => {
        impl $instance {
            /// Takes over the instance `c` that the library's instantiate function returned,
            /// with the environment it was given.
            pub(crate) fn new(shared: Arc<Shared>, c: $handle, env: Box<Environment>) -> Self {
                Self {
                    shared,
                    c,
                    env,
                    states: crate::states::States::new(),
                }
            }

            /// The resolved C functions.
            pub fn functions(&self) -> &Functions {
                &self.shared.functions
            }

            /// This instance's logger environment.
            pub fn environment(&self) -> &Environment {
                &self.env
            }

            /// The recent messages (the last 64).
            pub fn messages(&self) -> Vec<crate::logger::Message> {
                self.env.messages_since(0)
            }

            /// Runs a call and turns its status into a result with the messages it logged.
            pub(crate) fn call(
                &mut self,
                function: &'static str,
                call: impl FnOnce(&Functions, $handle) -> RawStatus,
            ) -> Result<()> {
                let seq = self.env.count();
                let status = $status(call(&self.shared.functions, self.c));
                status.check(function, || self.env.texts_since(seq))
            }

            #[doc = concat!("`", $debug, "`.")]
            pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<()> {
                let names = categories
                    .iter()
                    .map(|c| {
                        std::ffi::CString::new(*c)
                            .map_err(|_| Error::Usage("a category contains a NUL byte".into()))
                    })
                    .collect::<Result<Vec<_>>>()?;
                let ptrs: Vec<*const std::ffi::c_char> = names.iter().map(|n| n.as_ptr()).collect();
                // SAFETY: `ptrs` holds `ptrs.len()` valid strings.
                self.call($debug, |f, c| unsafe {
                    (f.set_debug_logging)(c, on.into(), ptrs.len(), ptrs.as_ptr())
                })
            }

            #[doc = concat!("`", $get, "` into a new state.")]
            pub fn get_fmu_state(&mut self) -> Result<crate::FmuState> {
                let mut p: *mut std::ffi::c_void = std::ptr::null_mut();
                // SAFETY: `p` is a valid out-parameter, NULL asks for a new state.
                self.call($get, |f, c| unsafe { (f.get_fmu_state)(c, &mut p) })?;
                Ok(self.states.track(p))
            }

            #[doc = concat!("`", $get, "` into an existing state (the FMU may reuse its memory).")]
            pub fn update_fmu_state(&mut self, state: &crate::FmuState) -> Result<()> {
                let mut p = self.states.get(state)?;
                // SAFETY: `p` is a live state of this instance.
                self.call($get, |f, c| unsafe { (f.get_fmu_state)(c, &mut p) })?;
                self.states.update(state, p);
                Ok(())
            }

            #[doc = concat!("`", $set, "`.")]
            pub fn set_fmu_state(&mut self, state: &crate::FmuState) -> Result<()> {
                let p = self.states.get(state)?;
                // SAFETY: `p` is a live state of this instance.
                self.call($set, |f, c| unsafe { (f.set_fmu_state)(c, p) })
            }

            #[doc = concat!("`", $free, "`. If the FMU refuses, the state stays with the instance")]
            /// and is tried again when the instance is dropped.
            pub fn free_fmu_state(&mut self, state: crate::FmuState) -> Result<()> {
                let mut p = self.states.get(&state)?;
                // SAFETY: `p` is a live state of this instance.
                self.call($free, |f, c| unsafe { (f.free_fmu_state)(c, &mut p) })?;
                self.states.remove(state);
                Ok(())
            }

            #[doc = concat!("`", $size, "`, then `", $serialize, "`.")]
            pub fn serialize_fmu_state(&mut self, state: &crate::FmuState) -> Result<Vec<u8>> {
                let p = self.states.get(state)?;
                let mut size = 0usize;
                // SAFETY: `size` is a valid out-parameter.
                self.call($size, |f, c| unsafe {
                    (f.serialized_fmu_state_size)(c, p, &mut size)
                })?;
                let mut bytes = vec![0u8; size];
                // SAFETY: `bytes` has `size` bytes.
                self.call($serialize, |f, c| unsafe {
                    (f.serialize_fmu_state)(c, p, bytes.as_mut_ptr() as *mut $byte, size)
                })?;
                Ok(bytes)
            }

            #[doc = concat!("`", $deserialize, "` into a new state.")]
            pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<crate::FmuState> {
                let mut p: *mut std::ffi::c_void = std::ptr::null_mut();
                // SAFETY: `bytes` has `bytes.len()` bytes; `p` is a valid out-parameter.
                self.call($deserialize, |f, c| unsafe {
                    (f.deserialize_fmu_state)(c, bytes.as_ptr() as *const $byte, bytes.len(), &mut p)
                })?;
                Ok(self.states.track(p))
            }

            /// The FMU states this instance still holds.
            pub fn live_fmu_states(&self) -> usize {
                self.states.len()
            }
        }

        impl Drop for $instance {
            fn drop(&mut self) {
                let f = self.shared.functions;
                for mut p in self.states.drain() {
                    // SAFETY: a live state of this live instance.
                    unsafe { (f.free_fmu_state)(self.c, &mut p) };
                }
                // SAFETY: the instance is live and freed once; the environment is dropped after
                // this.
                unsafe { (f.free_instance)(self.c) };
            }
        }
    };
}

pub(crate) use instance_methods;
