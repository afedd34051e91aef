//! The fuzz harnesses of the FMI 2.0 and FMI 3.0 layers, generic over the model.
//!
//! Each target runs them for every model of the project, so a new model is one more line in
//! each entry point of [`targets`]. The two versions are siblings, [`fmi2`] and [`fmi3`], with
//! the same file for the same idea (`call_sequence.rs`, `deserialize.rs`); what both use sits
//! here: the reading of the fuzzer's bytes ([`input`]), the pools of arguments, a fresh core to
//! compare with, the release of what a run leaves, and the handling of a model panic.
//!
//! Everything goes through `fmi2::api::*::<M>`, the exact functions behind the C ABI, with the
//! C logger of `fmu-host` (which runs every message through `vsnprintf`, as fmpy does). After
//! each call the harness checks what the layer promises, reading the instance's core directly
//! (the `fmi2Component` is a `*mut fmi2::Instance<M>`: `fmi2::testing::white_box`) and comparing
//! it through its serialized form, which covers every field bit for bit.
//!
//! The FMI 2.0 call-sequence target reads its input as operations ([`fmi2::op::Op`], one byte
//! each, decoded in [`fmi2::op`]), each followed by the instance it is called on and its
//! arguments; the programs it runs on purpose are written with the same operations in
//! [`fmi2::regressions`].
//!
//! The FMI 3.0 targets (`fmi3_call_sequence`, [`fmi3::call_sequence`]; `fmi3_me_call_sequence`,
//! the same driver on Model Exchange instances, [`fmi3::me_call_sequence`]; `fmi3_deserialize`,
//! [`fmi3::deserialize`]) go through `fmi3::api` and the fmi2 functions the FMI 3.0 macro
//! calls, with the recording host of `fmi3::testing`.

pub mod fmi2;
pub mod fmi3;
mod input;
mod inspect;
mod me_choice;
mod model_panic;
mod pools;
mod release;
pub mod targets;

pub use fmi2::call_sequence::CallSequence;
pub use fmi2::host::logger;
pub use fmi3::call_sequence::Fmi3Sequence;
pub use input::{Encode, Encoder, Input};
