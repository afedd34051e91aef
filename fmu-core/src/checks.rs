//! Parameter checks at the end of initialization: the table's range rules and a model's own.

use crate::variable::{EnumType, Kind, Variable};

/// A parameter value that the model refuses, with the variable it belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterError {
    /// The variable's name as in the modelDescription.
    pub name: String,
    /// Its value, as text.
    pub value: String,
    /// What a legal value is, e.g. "must be > 0".
    pub rule: String,
}

impl std::fmt::Display for ParameterError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {} is invalid: {}", self.name, self.value, self.rule)
    }
}

/// Collects the parameter checks of a model's `validate`.
#[derive(Debug, Default)]
pub struct Checks {
    errors: Vec<ParameterError>,
}

impl Checks {
    /// Records an error unless `ok`.
    pub fn require(&mut self, ok: bool, name: &str, value: impl std::fmt::Display, rule: &str) {
        if !ok {
            self.errors.push(ParameterError {
                name: name.to_string(),
                value: value.to_string(),
                rule: rule.to_string(),
            });
        }
    }

    /// Applies the variable table's range rules to `model`: each Real parameter's [`crate::Rule`], and
    /// for each Enumeration that its value is one of the declared items.
    pub fn rules<M>(&mut self, vars: &[Variable<M>], model: &M) {
        for v in vars {
            match (&v.kind, v.rule) {
                (Kind::Real { get, .. }, Some(rule)) => {
                    let value = get(model, v.index);
                    self.require(rule.holds(value), &v.name, value, rule.text());
                }
                (Kind::Enumeration { declared, get, .. }, _) => {
                    let value = get(model, v.index);
                    if declared.item(value).is_none() {
                        self.require(false, &v.name, value, &one_of(declared));
                    }
                }
                _ => {}
            }
        }
    }

    /// The errors found, or `Ok` if none.
    pub fn finish(self) -> Result<(), Vec<ParameterError>> {
        if self.errors.is_empty() {
            Ok(())
        } else {
            Err(self.errors)
        }
    }
}

/// "must be 1 (A), 2 (B) or 3 (C)" for the items of `declared`.
fn one_of(declared: &EnumType) -> String {
    let items: Vec<String> = declared
        .items
        .iter()
        .map(|(name, value, _)| format!("{value} ({name})"))
        .collect();
    match items.split_last() {
        Some((last, [])) => format!("must be {last}"),
        Some((last, rest)) => format!("must be {} or {last}", rest.join(", ")),
        None => "has no legal value".to_string(),
    }
}
