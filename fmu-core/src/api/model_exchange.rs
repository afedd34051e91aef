//! The Model Exchange work both versions share, run under the [`Call`] of the version's C
//! function: event and continuous-time modes, the event update, time, continuous states,
//! derivatives, event indicators, nominals, and the directional and adjoint derivatives.
//!
//! Each checks its pointers and counts, then calls the instance's operation; the guard applies
//! the version's state table, and the instance refuses a Co-Simulation instance. Out-arguments
//! are checked before anything changes and written only when the call succeeds. The version
//! passes what is its own: the C names of the array arguments (for messages), its Boolean type
//! (any type with `From<bool>`, 1 for true and 0 for false as both versions define them) and
//! its numbering of value references.

use super::guard::{guard, ok};
use super::pointers::{out, slice, slice_mut};
use crate::abi::{Handle, Status};
use crate::call::Call;
use crate::dialect::Dialect;
use crate::instance::Interface;
use crate::logging::Category;
use crate::model_exchange::EventInfo;
use crate::outcome::{Failure, Outcome};
use crate::Model;

/// `fmi2EnterEventMode`, `fmi3EnterEventMode`. A version whose table lets a Co-Simulation
/// instance call it (FMI 3.0's Event Mode of Co-Simulation) passes in `co_simulation` the reason
/// such an instance is refused.
pub unsafe fn enter_event_mode<M: Model>(f: impl Call, c: Handle, co_simulation: Option<&str>) -> Status {
    unsafe {
        guard::<M, _>(c, f, |inst| {
            if let Some(reason) = co_simulation.filter(|_| inst.interface() == Interface::CoSimulation) {
                return Err(Failure::refused(reason));
            }
            ok(inst.enter_event_mode())
        })
    }
}

/// `fmi2NewDiscreteStates`, `fmi3UpdateDiscreteStates`: the event update. `check` checks the
/// version's out-arguments (before the update) and `write` writes the update's flags to them
/// (after it, only when it succeeded); the update is logged under "events" with the function's
/// name.
pub unsafe fn update_discrete_states<M: Model, W>(
    f: impl Call,
    c: Handle,
    check: impl FnOnce() -> Outcome<W>,
    write: impl FnOnce(W, &EventInfo),
) -> Status {
    unsafe {
        guard::<M, _>(c, f, |inst| {
            let outs = check()?;
            let e = inst.update_discrete_states()?;
            if inst.log().is_enabled(Category::Events) {
                inst.log().message(
                    Status::Ok,
                    Category::Events,
                    &format!(
                        "{} at t = {}: next time event {:?}, states changed {}",
                        f.name(),
                        inst.core().time(),
                        e.next_event_time,
                        e.values_of_continuous_states_changed
                    ),
                );
            }
            write(outs, &e);
            Ok(Status::Ok)
        })
    }
}

/// `fmi2EnterContinuousTimeMode`, `fmi3EnterContinuousTimeMode`.
pub unsafe fn enter_continuous_time_mode<M: Model>(f: impl Call, c: Handle) -> Status {
    unsafe { guard::<M, _>(c, f, |inst| ok(inst.enter_continuous_time_mode())) }
}

/// `fmi2CompletedIntegratorStep`, `fmi3CompletedIntegratorStep`: the model has no step events.
pub unsafe fn completed_integrator_step<M: Model, B: From<bool>>(
    f: impl Call,
    c: Handle,
    enter_event_mode: *mut B,
    terminate_simulation: *mut B,
) -> Status {
    unsafe {
        guard::<M, _>(c, f, |inst| {
            let enter = out(enter_event_mode, "enterEventMode")?;
            let terminate = out(terminate_simulation, "terminateSimulation")?;
            let (e, t) = inst.completed_integrator_step()?;
            *enter = B::from(e);
            *terminate = B::from(t);
            Ok(Status::Ok)
        })
    }
}

/// `fmi2SetTime`, `fmi3SetTime`.
pub unsafe fn set_time<M: Model>(f: impl Call, c: Handle, time: f64) -> Status {
    unsafe { guard::<M, _>(c, f, |inst| ok(inst.set_time(time))) }
}

/// `fmi2SetContinuousStates`, `fmi3SetContinuousStates`: the array `x` of `nx` states, named
/// `what` in messages.
pub unsafe fn set_continuous_states<M: Model>(
    f: impl Call,
    c: Handle,
    x: *const f64,
    nx: usize,
    what: &str,
) -> Status {
    unsafe { guard::<M, _>(c, f, |inst| ok(inst.set_continuous_states(slice(x, nx, what)?))) }
}

/// The arrays of values a Model Exchange instance gives, each by a C function of its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Values {
    /// `fmi2GetContinuousStates`, `fmi3GetContinuousStates`.
    ContinuousStates,
    /// `fmi2GetDerivatives`, `fmi3GetContinuousStateDerivatives`.
    Derivatives,
    /// `fmi2GetEventIndicators`, `fmi3GetEventIndicators`.
    EventIndicators,
    /// `fmi2GetNominalsOfContinuousStates`, `fmi3GetNominalsOfContinuousStates`.
    Nominals,
}

/// The functions of [`Values`]: writes the `values` to the array `p` of `n` elements, named
/// `what` in messages.
pub unsafe fn get_values<M: Model>(
    f: impl Call,
    c: Handle,
    values: Values,
    (p, n): (*mut f64, usize),
    what: &str,
) -> Status {
    unsafe {
        guard::<M, _>(c, f, |inst| {
            let out = slice_mut(p, n, what)?;
            ok(match values {
                Values::ContinuousStates => inst.continuous_states(out),
                Values::Derivatives => inst.derivatives(out),
                Values::EventIndicators => inst.event_indicators(out),
                Values::Nominals => inst.nominals(out),
            })
        })
    }
}

/// The arguments of a partial-derivative function: unknowns and knowns by value reference, the
/// seed and the sensitivity, each with its length (FMI 3.0.2, 2.2.11, passes all four lengths;
/// FMI 2.0's `fmi2GetDirectionalDerivative` has a seed per known and a sensitivity per unknown).
pub struct Jacobian {
    /// `unknowns`, `nUnknowns`.
    pub unknowns: (*const u32, usize),
    /// `knowns`, `nKnowns`.
    pub knowns: (*const u32, usize),
    /// `seed`, `nSeed`.
    pub seed: (*const f64, usize),
    /// `sensitivity`, `nSensitivity`.
    pub sensitivity: (*mut f64, usize),
}

/// The product of the Jacobian that a partial-derivative function gives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Product {
    /// `fmi2GetDirectionalDerivative`, `fmi3GetDirectionalDerivative`: `sensitivity = J seed`,
    /// a seed per known and a sensitivity per unknown.
    Directional,
    /// `fmi3GetAdjointDerivative`: `sensitivity = J^T seed`, a seed per unknown and a
    /// sensitivity per known.
    Adjoint,
}

/// The partial-derivative functions of both interfaces: the `product` for the value
/// references of `d`, the arrays of `j` named by `names` (unknowns, knowns, seed, sensitivity)
/// in messages, checked in that order; refused, with the reason, by a model without them.
pub unsafe fn get_partial_derivative<M: Model>(
    f: impl Call,
    c: Handle,
    d: &Dialect,
    product: Product,
    j: Jacobian,
    names: [&str; 4],
) -> Status {
    let [unknowns_name, knowns_name, seed_name, sensitivity_name] = names;
    unsafe {
        guard::<M, _>(c, f, |inst| {
            let unknowns = slice(j.unknowns.0, j.unknowns.1, unknowns_name)?;
            let knowns = slice(j.knowns.0, j.knowns.1, knowns_name)?;
            let seed = slice(j.seed.0, j.seed.1, seed_name)?;
            let out = slice_mut(j.sensitivity.0, j.sensitivity.1, sensitivity_name)?;
            ok(match product {
                Product::Directional => inst.directional_derivative_in(d, unknowns, knowns, seed, out),
                Product::Adjoint => inst.adjoint_derivative_in(d, unknowns, knowns, seed, out),
            })
        })
    }
}
