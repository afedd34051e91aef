//! The fuzz harnesses of the FMI 2.0 and FMI 3.0 layers, generic over the model.
//!
//! Each target runs them for every model of the project, so a new model is one more line in
//! each entry point of [`targets`].
//!
//! Everything goes through `fmi2::api::*::<M>`, the exact functions behind the C ABI, with the
//! C logger of `fmu-host` (which runs every message through `vsnprintf`, as fmpy does). After
//! each call the harness checks what the layer promises, reading the instance's core directly
//! (the `fmi2Component` is a `*mut fmi2::Instance<M>`: `fmi2::testing::white_box`) and comparing
//! it through its serialized form, which covers every field bit for bit.
//!
//! The call-sequence target reads its input as operations ([`op::Op`], one byte each, decoded
//! in [`op`]), each followed by the instance it is called on and its arguments; the programs it
//! runs on purpose are written with the same operations in [`regressions`].
//!
//! The FMI 3.0 targets (`fmi3_call_sequence`, [`fmi3_sequence`]; `fmi3_deserialize`,
//! [`fmi3_state`]) go through `fmi3::api` and the fmi2 functions the FMI 3.0 macro calls, with
//! the recording host of `fmi3::testing`.

mod call_sequence;
mod deserialize;
mod fmi3_calls;
mod fmi3_sequence;
pub(crate) mod fmi3_state;
mod host;
mod input;
mod inspect;
mod model_panic;
pub mod op;
mod ops;
mod pools;
pub mod regressions;
pub mod targets;

pub use call_sequence::CallSequence;
pub use deserialize::deserialize;
pub use fmi3_sequence::Fmi3Sequence;
pub use host::logger;
pub use input::{Encode, Encoder, Input};
