//! The FMI 2.0 targets: `fmi2_call_sequence` ([`call_sequence`], its operations in [`op`] and
//! `ops/`, its programs in [`regressions`]) and `fmi2_deserialize` ([`deserialize`]), through
//! `fmi2::api` with the C logger of [`host`].

pub(crate) mod call_sequence;
pub(crate) mod deserialize;
pub(crate) mod host;
pub mod op;
mod ops;
pub mod regressions;
