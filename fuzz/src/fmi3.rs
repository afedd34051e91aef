//! The FMI 3.0 targets: `fmi3_call_sequence` ([`call_sequence`], its calls in [`calls`]),
//! `fmi3_me_call_sequence` (the same driver on Model Exchange instances,
//! [`me_call_sequence`], its Model Exchange calls in [`me_calls`]) and `fmi3_deserialize`
//! ([`deserialize`]), through `fmi3::api` and the shared functions that `fmi3::export_fmu!`
//! calls, with the recording host of `fmi3::testing`.

pub(crate) mod call_sequence;
mod calls;
pub(crate) mod deserialize;
pub mod me_call_sequence;
mod me_calls;
