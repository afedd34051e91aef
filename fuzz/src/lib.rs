//! The fuzz harnesses of the FMI 2.0 layer, generic over the model.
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

mod call_sequence;
mod deserialize;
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
pub use host::logger;
pub use input::{Encode, Encoder, Input};
