//! Getting and setting an instance's values: the methods behind fmi2Get* / fmi2Set* and
//! fmi3Get* / fmi3Set*.
//!
//! Value references are looked up in the variable table as the caller's [`Dialect`] numbers
//! them, each value is checked against its variable's type, causality, variability and the
//! state, and a refused call changes nothing.

use model_description::{Causality, Variability};

use crate::call::State;
use crate::dialect::{Base, Dialect, TABLE};
use crate::instance::Instance;
use crate::outcome::{Failure, Outcome};
use crate::validate::{join, validate};
use crate::{Kind, Model, Variable};

fn base_of<M>(d: &Dialect, kind: &Kind<M>) -> Base {
    match kind {
        Kind::Real { .. } => Base::Real,
        Kind::Integer { .. } => Base::Integer,
        Kind::Enumeration { .. } if d.enumerations_apart => Base::Enumeration,
        Kind::Enumeration { .. } => Base::Integer,
        Kind::Boolean { .. } => Base::Boolean,
    }
}

/// What a value reference of a get or set call stands for.
enum Slot<'a, M> {
    /// The independent variable (FMI 3.0's `time`).
    Time,
    /// A variable of the table.
    Variable(&'a Variable<M>),
}

impl<M: Model> Instance<M> {
    /// What `vr` stands for in `vars` (the model's table, fetched once per call by the caller),
    /// if it has the base type `wanted`. On the path of every value of every get and set:
    /// inlined, with the messages out of line.
    #[inline]
    fn slot(d: &Dialect, vars: &'static [Variable<M>], vr: u32, wanted: Base) -> Outcome<Slot<'static, M>> {
        if d.time == Some(vr) && wanted == Base::Real {
            return Ok(Slot::Time);
        }
        match d.index(vr).and_then(|i| vars.get(i)) {
            Some(v) if base_of(d, &v.kind) == wanted && d.time != Some(vr) => Ok(Slot::Variable(v)),
            found => Err(Self::no_such_variable(d, vars, vr, found, wanted)),
        }
    }

    #[cold]
    #[inline(never)]
    fn no_such_variable(
        d: &Dialect,
        vars: &[Variable<M>],
        vr: u32,
        found: Option<&Variable<M>>,
        wanted: Base,
    ) -> Failure {
        let wanted = d.name(wanted);
        Failure::refused(match found {
            _ if d.time == Some(vr) => {
                let real = d.name(Base::Real);
                format!(
                    "value reference {vr} is the {real} variable time, not {} {wanted} variable",
                    article(wanted)
                )
            }
            None => format!(
                "unknown value reference {vr} (this FMU has value references {} to {})",
                d.time.unwrap_or(d.first).min(d.first),
                d.vr(vars.len()).saturating_sub(1)
            ),
            Some(v) => {
                let found = match v.kind {
                    Kind::Enumeration { .. } => "Enumeration",
                    _ => d.name(base_of(d, &v.kind)),
                };
                format!(
                    "value reference {vr} is {} {found}, not {} {wanted} variable",
                    article(found),
                    article(wanted)
                )
            }
        })
    }

    /// Refuses writing `v` in the current state.
    fn check_writable(&self, d: &Dialect, vr: u32, v: &Variable<M>) -> Outcome {
        let where_ = || format!("{} (value reference {vr})", v.name);
        match v.causality {
            // Model Exchange: between events only continuous-time inputs change.
            Causality::Input
                if self.core.state == State::ContinuousTimeMode
                    && v.variability != Variability::Continuous =>
            {
                Err(Failure::refused(format!(
                    "discrete input {} can only be set in Event Mode",
                    where_()
                )))
            }
            Causality::Input => Ok(()),
            Causality::Parameter => match (v.variability, self.core.state) {
                (Variability::Fixed, State::Instantiated | State::InitializationMode) => Ok(()),
                (Variability::Tunable, State::ContinuousTimeMode) => Err(Failure::refused(format!(
                    "tunable parameter {} can only be set in Event Mode",
                    where_()
                ))),
                (Variability::Tunable, _) => Ok(()),
                _ => Err(Failure::refused(format!(
                    "fixed parameter {} can only be set before {}",
                    where_(),
                    d.exit_initialization
                ))),
            },
            Causality::Output => Err(Failure::refused(format!("cannot set output {}", where_()))),
            _ => Err(Failure::refused(format!("cannot set {}", where_()))),
        }
    }

    /// The variable a set call writes through `vr`: the independent variable is never written
    /// (FMI 3.0.2, 2.4.7.4).
    #[inline]
    fn settable(
        d: &Dialect,
        vars: &'static [Variable<M>],
        vr: u32,
        wanted: Base,
    ) -> Outcome<&'static Variable<M>> {
        match Self::slot(d, vars, vr, wanted)? {
            Slot::Variable(v) => Ok(v),
            Slot::Time => Err(Failure::refused(format!(
                "cannot set the independent variable time (value reference {vr})"
            ))),
        }
    }

    /// Writes each value (converted by `convert`) with the setter that `check` accepts, after
    /// checking every one: a refused value leaves every variable as it was. The checks run again
    /// while writing instead of being collected, so that a call allocates nothing; they are
    /// pure table lookups and cannot fail the second time.
    fn set_values<T: Copy, U: Copy>(
        &mut self,
        d: &Dialect,
        vrs: &[u32],
        values: &[T],
        convert: impl Fn(T) -> U,
        wanted: Base,
        check: impl Fn(&Variable<M>, U) -> Outcome<fn(&mut M, usize, U)>,
    ) -> Outcome {
        let vars = M::variables();
        let mut tunable = false;
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = Self::settable(d, vars, vr, wanted)?;
            self.check_writable(d, vr, v)?;
            tunable |= v.causality == Causality::Parameter && v.variability == Variability::Tunable;
            check(v, convert(value))?;
        }
        let before = (tunable && matches!(self.core.state, State::StepComplete | State::EventMode))
            .then(|| self.core.model.clone());
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = Self::settable(d, vars, vr, wanted)?;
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
        if matches!(
            self.core.state,
            State::Instantiated | State::InitializationMode | State::EventMode | State::ContinuousTimeMode
        ) {
            self.core.outputs_stale = true;
        }
        Ok(())
    }

    /// fmi2SetReal / fmi3SetFloat64.
    pub fn set_real_in(&mut self, d: &Dialect, vrs: &[u32], values: &[f64]) -> Outcome {
        self.set_values(
            d,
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

    /// fmi2SetInteger (Integer and Enumeration variables) / fmi3SetInt32 and fmi3SetInt64
    /// (`wanted`: [`Base::Integer`] or [`Base::Enumeration`]), the values converted to the
    /// table's `i32`; one that does not fit is refused by `convert` returning `None`.
    pub fn set_integer_in<T: Copy + std::fmt::Display>(
        &mut self,
        d: &Dialect,
        wanted: Base,
        vrs: &[u32],
        values: &[T],
        convert: impl Fn(T) -> Option<i32>,
    ) -> Outcome {
        let vars = M::variables();
        for (&vr, &x) in vrs.iter().zip(values) {
            if convert(x).is_none() {
                let v = Self::settable(d, vars, vr, wanted)?;
                return Err(Failure::refused(format!(
                    "{} = {x} is out of the range of a 32-bit integer",
                    v.name
                )));
            }
        }
        self.set_values(
            d,
            vrs,
            values,
            |x| convert(x).unwrap_or_default(),
            wanted,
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

    /// fmi2SetBoolean / fmi3SetBoolean with C values: any non-zero value is true, as in C.
    pub fn set_boolean_in<T: Copy + Into<i64>>(&mut self, d: &Dialect, vrs: &[u32], values: &[T]) -> Outcome {
        self.set_values(
            d,
            vrs,
            values,
            |b| b.into() != 0,
            Base::Boolean,
            Self::boolean_setter,
        )
    }

    fn boolean_setter(v: &Variable<M>, _: bool) -> Outcome<fn(&mut M, usize, bool)> {
        match v.kind {
            Kind::Boolean { set: Some(set), .. } => Ok(set),
            _ => Err(Failure::refused(format!("cannot set {}", v.name))),
        }
    }

    fn get_values<T>(
        &mut self,
        d: &Dialect,
        vrs: &[u32],
        out: &mut [T],
        wanted: Base,
        get: impl Fn(Slot<'_, M>, &crate::Core<M>) -> T,
    ) -> Outcome {
        // Check every reference before computing anything, so a refused call changes nothing.
        let vars = M::variables();
        for &vr in vrs {
            Self::slot(d, vars, vr, wanted)?;
        }
        self.refresh_initial_outputs();
        self.refresh_model_exchange_outputs();
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            *slot = get(Self::slot(d, vars, vr, wanted)?, &self.core);
        }
        Ok(())
    }

    /// fmi2GetReal / fmi3GetFloat64 (with `time`).
    pub fn get_real_in(&mut self, d: &Dialect, vrs: &[u32], out: &mut [f64]) -> Outcome {
        self.get_values(d, vrs, out, Base::Real, |s, core| match s {
            Slot::Time => core.time,
            Slot::Variable(v) => match v.kind {
                Kind::Real { get, .. } => get(&core.model, v.index),
                _ => f64::NAN,
            },
        })
    }

    /// fmi2GetInteger / fmi3GetInt32 and fmi3GetInt64 (`wanted` as for [`Self::set_integer_in`]).
    pub fn get_integer_in<T: From<i32>>(
        &mut self,
        d: &Dialect,
        wanted: Base,
        vrs: &[u32],
        out: &mut [T],
    ) -> Outcome {
        self.get_values(d, vrs, out, wanted, |s, core| match s {
            Slot::Variable(v) => match v.kind {
                Kind::Integer { get, .. } | Kind::Enumeration { get, .. } => {
                    T::from(get(&core.model, v.index))
                }
                _ => T::from(0),
            },
            Slot::Time => T::from(0),
        })
    }

    /// fmi2GetBoolean / fmi3GetBoolean into C values (true = 1, false = 0).
    pub fn get_boolean_in<T: From<bool>>(&mut self, d: &Dialect, vrs: &[u32], out: &mut [T]) -> Outcome {
        self.get_values(d, vrs, out, Base::Boolean, |s, core| match s {
            Slot::Variable(v) => match v.kind {
                Kind::Boolean { get, .. } => T::from(get(&core.model, v.index)),
                _ => T::from(false),
            },
            Slot::Time => T::from(false),
        })
    }

    /// Sets Real variables by table position ([`TABLE`]): for Rust callers, the models' tests.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Outcome {
        self.set_real_in(&TABLE, vrs, values)
    }

    /// Sets Integer and Enumeration variables by table position.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Outcome {
        self.set_integer_in(&TABLE, Base::Integer, vrs, values, Some)
    }

    /// Sets Boolean variables by table position.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Outcome {
        self.set_boolean_in(&TABLE, vrs, values)
    }

    /// Reads Real variables by table position.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Outcome {
        self.get_real_in(&TABLE, vrs, out)
    }

    /// Reads Integer and Enumeration variables by table position.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Outcome {
        self.get_integer_in(&TABLE, Base::Integer, vrs, out)
    }

    /// Reads Boolean variables by table position.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Outcome {
        self.get_boolean_in(&TABLE, vrs, out)
    }
}

fn article(word: &str) -> &'static str {
    if word.starts_with(['A', 'E', 'I', 'O', 'U']) {
        "an"
    } else {
        "a"
    }
}
