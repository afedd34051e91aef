//! A model's parameter checks as the layer applies them: the table's rules, then the model's own.

use crate::{Checks, Model, ParameterError};

/// The table's range rules, then the model's own checks.
pub(crate) fn validate<M: Model>(model: &M) -> Result<(), Vec<ParameterError>> {
    let mut checks = Checks::default();
    checks.rules(M::variables(), model);
    let mut errors = checks.finish().err().unwrap_or_default();
    if let Err(more) = model.validate() {
        errors.extend(more);
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors)
    }
}

/// The errors as one line, for a log message.
pub(crate) fn join(errors: &[ParameterError]) -> String {
    errors
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("; ")
}
