//! Getting and setting an instance's values: the methods behind fmi2Get* and fmi2Set*.
//!
//! Value references are looked up in the variable table, each value is checked against its
//! variable's type, causality, variability and the state, and a refused call changes nothing.

use model_description::{Causality, Variability};

use crate::ffi::Boolean;
use crate::instance::Instance;
use crate::outcome::{Failure, Outcome};
use crate::state::State;
use crate::validate::{join, validate};
use crate::{Kind, Model, Variable};

/// The base type a get or set function handles (Enumerations go through Integer).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Base {
    Real,
    Integer,
    Boolean,
}

impl Base {
    fn of<M>(kind: &Kind<M>) -> Base {
        match kind {
            Kind::Real { .. } => Base::Real,
            Kind::Integer { .. } | Kind::Enumeration { .. } => Base::Integer,
            Kind::Boolean { .. } => Base::Boolean,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Base::Real => "Real",
            Base::Integer => "Integer",
            Base::Boolean => "Boolean",
        }
    }
}

impl<M: Model> Instance<M> {
    /// The variable with value reference `vr` in `vars` (the model's table, fetched once per
    /// call by the caller), if it has the base type `wanted`. On the path of every value of every
    /// get and set: inlined, with the messages out of line.
    #[inline]
    fn variable(vars: &'static [Variable<M>], vr: u32, wanted: Base) -> Outcome<&'static Variable<M>> {
        match vars.get(vr as usize) {
            Some(v) if Base::of(&v.kind) == wanted => Ok(v),
            found => Err(Self::no_such_variable(vars, vr, found, wanted)),
        }
    }

    #[cold]
    #[inline(never)]
    fn no_such_variable(vars: &[Variable<M>], vr: u32, found: Option<&Variable<M>>, wanted: Base) -> Failure {
        Failure::refused(match found {
            None => format!(
                "unknown value reference {vr} (this FMU has value references 0 to {})",
                vars.len().saturating_sub(1)
            ),
            Some(v) => {
                let wanted = wanted.name();
                format!(
                    "value reference {vr} is {} {}, not {} {wanted} variable",
                    article(v.type_name()),
                    v.type_name(),
                    article(wanted)
                )
            }
        })
    }

    /// Refuses writing `v` in the current state.
    fn check_writable(&self, vr: u32, v: &Variable<M>) -> Outcome {
        let where_ = || format!("{} (value reference {vr})", v.name);
        match v.causality {
            Causality::Input => Ok(()),
            Causality::Parameter => match (v.variability, self.core.state) {
                (Variability::Fixed, State::Instantiated | State::InitializationMode) => Ok(()),
                (Variability::Tunable, _) => Ok(()),
                _ => Err(Failure::refused(format!(
                    "fixed parameter {} can only be set before fmi2ExitInitializationMode",
                    where_()
                ))),
            },
            Causality::Output => Err(Failure::refused(format!("cannot set output {}", where_()))),
            _ => Err(Failure::refused(format!("cannot set {}", where_()))),
        }
    }

    /// Writes each value (converted by `convert`) with the setter that `check` accepts, after
    /// checking every one: a refused value leaves every variable as it was. The checks run again
    /// while writing instead of being collected, so that a call allocates nothing; they are
    /// pure table lookups and cannot fail the second time.
    fn set_values<T: Copy, U: Copy>(
        &mut self,
        vrs: &[u32],
        values: &[T],
        convert: impl Fn(T) -> U,
        wanted: Base,
        check: impl Fn(&Variable<M>, U) -> Outcome<fn(&mut M, usize, U)>,
    ) -> Outcome {
        let vars = M::variables();
        let mut tunable = false;
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = Self::variable(vars, vr, wanted)?;
            self.check_writable(vr, v)?;
            tunable |= v.causality == Causality::Parameter && v.variability == Variability::Tunable;
            check(v, convert(value))?;
        }
        let before = (tunable && self.core.state == State::StepComplete).then(|| self.core.model.clone());
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = Self::variable(vars, vr, wanted)?;
            let value = convert(value);
            check(v, value)?(&mut self.core.model, v.index, value);
        }
        if let Some(before) = before {
            if let Err(errors) = validate(&self.core.model) {
                self.core.model = before;
                return Err(Failure::refused(format!(
                    "refused, nothing changed: {}",
                    join(&errors)
                )));
            }
        }
        if matches!(self.core.state, State::Instantiated | State::InitializationMode) {
            self.core.outputs_stale = true;
        }
        Ok(())
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Outcome {
        self.set_values(
            vrs,
            values,
            |x| x,
            Base::Real,
            |v, x| match v.kind {
                Kind::Real { set: Some(set), .. } if x.is_finite() => Ok(set),
                Kind::Real { set: Some(_), .. } => Err(Failure::refused(format!(
                    "{} = {x} is not a finite number",
                    v.name
                ))),
                _ => Err(Failure::refused(format!("cannot set {}", v.name))),
            },
        )
    }

    /// fmi2SetInteger (Integer and Enumeration variables).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Outcome {
        self.set_values(
            vrs,
            values,
            |x| x,
            Base::Integer,
            |v, x| match v.kind {
                Kind::Integer { set: Some(set), .. } => Ok(set),
                Kind::Enumeration {
                    declared,
                    set: Some(set),
                    ..
                } => match declared.item(x) {
                    Some(_) => Ok(set),
                    None => Err(Failure::refused(format!(
                        "{} = {x} is not an item of {} (legal: {})",
                        v.name,
                        declared.name,
                        declared
                            .items
                            .iter()
                            .map(|i| format!("{} = {}", i.1, i.0))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ))),
                },
                _ => Err(Failure::refused(format!("cannot set {}", v.name))),
            },
        )
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Outcome {
        self.set_values(vrs, values, |b| b, Base::Boolean, Self::boolean_setter)
    }

    /// fmi2SetBoolean with the C values: any non-zero value is true, as in C.
    pub(crate) fn set_boolean_c(&mut self, vrs: &[u32], values: &[Boolean]) -> Outcome {
        self.set_values(vrs, values, |b| b != 0, Base::Boolean, Self::boolean_setter)
    }

    fn boolean_setter(v: &Variable<M>, _: bool) -> Outcome<fn(&mut M, usize, bool)> {
        match v.kind {
            Kind::Boolean { set: Some(set), .. } => Ok(set),
            _ => Err(Failure::refused(format!("cannot set {}", v.name))),
        }
    }

    fn get_values<T>(
        &mut self,
        vrs: &[u32],
        out: &mut [T],
        wanted: Base,
        get: impl Fn(&Variable<M>, &M) -> T,
    ) -> Outcome {
        // Check every reference before computing anything, so a refused call changes nothing.
        let vars = M::variables();
        for &vr in vrs {
            Self::variable(vars, vr, wanted)?;
        }
        self.refresh_initial_outputs();
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let v = Self::variable(vars, vr, wanted)?;
            *slot = get(v, &self.core.model);
        }
        Ok(())
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Outcome {
        self.get_values(vrs, out, Base::Real, |v, m| match v.kind {
            Kind::Real { get, .. } => get(m, v.index),
            _ => f64::NAN,
        })
    }

    /// fmi2GetInteger (Integer and Enumeration variables).
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Outcome {
        self.get_values(vrs, out, Base::Integer, |v, m| match v.kind {
            Kind::Integer { get, .. } | Kind::Enumeration { get, .. } => get(m, v.index),
            _ => 0,
        })
    }

    /// fmi2GetBoolean.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Outcome {
        self.get_values(vrs, out, Base::Boolean, |v, m| match v.kind {
            Kind::Boolean { get, .. } => get(m, v.index),
            _ => false,
        })
    }

    /// fmi2GetBoolean into the C values (fmi2True = 1, fmi2False = 0).
    pub(crate) fn get_boolean_c(&mut self, vrs: &[u32], out: &mut [Boolean]) -> Outcome {
        self.get_values(vrs, out, Base::Boolean, |v, m| match v.kind {
            Kind::Boolean { get, .. } => Boolean::from(get(m, v.index)),
            _ => 0,
        })
    }
}

fn article(word: &str) -> &'static str {
    if word.starts_with(['A', 'E', 'I', 'O', 'U']) {
        "an"
    } else {
        "a"
    }
}
