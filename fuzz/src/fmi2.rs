//! The FMI 2.0 targets: `fmi2_call_sequence` ([`call_sequence`], its operations in [`op`] and
//! `ops/`, its programs in [`regressions`]), `fmi2_me_call_sequence` (the same driver on Model
//! Exchange instances, [`me_call_sequence`]) and `fmi2_deserialize` ([`deserialize`]), through
//! `fmi2::api` with the C logger of [`host`].

pub(crate) mod call_sequence;
pub(crate) mod deserialize;
pub(crate) mod host;
pub mod me_call_sequence;
pub mod op;
mod ops;
pub mod regressions;
