//! The bad Model Exchange arguments that both versions refuse alike, as one table of cases for a
//! model with continuous states: each version's Model Exchange test makes the calls through its
//! own functions ([`MeFunctions`]) and checks each refusal (the logged reason, the instance
//! unchanged) with its own host.
//!
//! The expected words come from the model's table (its states, their number, its parameters),
//! not from the layer's messages.

use model_description::Causality;

use crate::abi::Handle;
use crate::api::model_exchange::Values;
use crate::{Kind, Model, Status};

/// A C function that writes an array of `n` values.
type Read = unsafe fn(Handle, *mut f64, usize) -> Status;

/// A version's Model Exchange functions for one model, as the cases call them on an instance
/// in Continuous-Time Mode (where every call here is allowed in both versions).
pub struct MeFunctions {
    /// `fmi*SetContinuousStates`.
    pub set_continuous_states: unsafe fn(Handle, *const f64, usize) -> Status,
    /// `fmi*GetContinuousStates`.
    pub get_continuous_states: Read,
    /// `fmi2GetDerivatives`, `fmi3GetContinuousStateDerivatives`.
    pub get_derivatives: Read,
    /// `fmi*GetEventIndicators`.
    pub get_event_indicators: Read,
    /// `fmi*GetNominalsOfContinuousStates`.
    pub get_nominals_of_continuous_states: Read,
    /// `fmi*SetTime`.
    pub set_time: unsafe fn(Handle, f64) -> Status,
    /// `fmi*GetDirectionalDerivative` of the variable at table position `unknown` with respect
    /// to the one at `known` (the version numbers their value references), seed 1, one
    /// sensitivity.
    pub directional_derivative: unsafe fn(Handle, usize, usize) -> Status,
}

/// A bad call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bad {
    /// SetContinuousStates with the states read, the `k`-th (from 0) set to NaN.
    NanState(usize),
    /// SetContinuousStates with the states read (zeros appended if needed) and the count `n`.
    StateCount(usize),
    /// SetContinuousStates with NULL and the right count.
    NullStates,
    /// A read of the values into an array of `n`.
    Read(Values, usize),
    /// SetTime to a time.
    Time(f64),
    /// A directional derivative with respect to a variable that is no known (table positions).
    Directional {
        /// A state derivative.
        unknown: usize,
        /// A parameter.
        known: usize,
    },
}

impl Bad {
    /// Makes the call through `f` on `c`.
    ///
    /// # Safety
    /// `c` is a live instance of `M`, and `f`'s functions are those for `M`.
    pub unsafe fn call<M: Model>(self, f: &MeFunctions, c: Handle) -> Status {
        let nx = derivatives::<M>().len();
        let states = || {
            let mut x = vec![f64::NAN; nx];
            // SAFETY: the caller's instance, an array of nx.
            let s = unsafe { (f.get_continuous_states)(c, x.as_mut_ptr(), nx) };
            assert_eq!(s, Status::Ok, "the continuous states are read");
            x
        };
        let read = |r: Read, n: usize| {
            let mut out = vec![0.0; n];
            // SAFETY: the caller's instance, an array of n.
            unsafe { r(c, out.as_mut_ptr(), n) }
        };
        // SAFETY (the calls): the caller's instance; arrays at least as long as the counts.
        match self {
            Bad::NanState(k) => {
                let mut x = states();
                x[k] = f64::NAN;
                unsafe { (f.set_continuous_states)(c, x.as_ptr(), nx) }
            }
            Bad::StateCount(n) => {
                let mut x = states();
                x.resize(nx.max(n), 0.0);
                unsafe { (f.set_continuous_states)(c, x.as_ptr(), n) }
            }
            Bad::NullStates => unsafe { (f.set_continuous_states)(c, std::ptr::null(), nx) },
            Bad::Read(Values::ContinuousStates, n) => read(f.get_continuous_states, n),
            Bad::Read(Values::Derivatives, n) => read(f.get_derivatives, n),
            Bad::Read(Values::EventIndicators, n) => read(f.get_event_indicators, n),
            Bad::Read(Values::Nominals, n) => read(f.get_nominals_of_continuous_states, n),
            Bad::Time(t) => unsafe { (f.set_time)(c, t) },
            Bad::Directional { unknown, known } => unsafe { (f.directional_derivative)(c, unknown, known) },
        }
    }
}

/// A bad call and the words its logged reason holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// The call.
    pub bad: Bad,
    /// The words.
    pub words: Vec<String>,
}

/// The cases for `M`, which has continuous states and a Real parameter; `states` is the
/// version's C name of SetContinuousStates' array.
pub fn cases<M: Model>(states: &str) -> Vec<Case> {
    let vars = M::variables();
    let ders: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].derivative_of.is_some())
        .collect();
    let names: Vec<&str> = ders
        .iter()
        .filter_map(|&d| vars[d].derivative_of)
        .map(|s| vars[s].name.as_str())
        .collect();
    let (nx, nz) = (names.len(), M::EVENT_INDICATORS);
    assert!(nx >= 2, "the cases want a model with continuous states");
    let parameter = (0..vars.len())
        .find(|&i| vars[i].causality == Causality::Parameter && matches!(vars[i].kind, Kind::Real { .. }))
        .expect("the cases want a Real parameter");
    let case = |bad, words: &[&str]| Case {
        bad,
        words: words.iter().map(|w| w.to_string()).collect(),
    };
    let count =
        |bad, what, n: usize, expected: usize| case(bad, &[what, &n.to_string(), &expected.to_string()]);
    let k = nx / 2;
    vec![
        case(Bad::NanState(k), &[names[k], "NaN"]),
        count(Bad::StateCount(nx - 1), "continuous states", nx - 1, nx),
        count(Bad::StateCount(nx + 1), "continuous states", nx + 1, nx),
        case(Bad::NullStates, &[states, "NULL"]),
        count(
            Bad::Read(Values::ContinuousStates, nx + 1),
            "continuous states",
            nx + 1,
            nx,
        ),
        count(
            Bad::Read(Values::Derivatives, nx + 1),
            "state derivatives",
            nx + 1,
            nx,
        ),
        count(
            Bad::Read(Values::EventIndicators, nz + 1),
            "event indicators",
            nz + 1,
            nz,
        ),
        count(
            Bad::Read(Values::Nominals, nx - 2),
            "nominals of continuous states",
            nx - 2,
            nx,
        ),
        case(Bad::Time(f64::INFINITY), &["time", "inf"]),
        case(Bad::Time(f64::NAN), &["time", "NaN"]),
        case(
            Bad::Directional {
                unknown: ders[0],
                known: parameter,
            },
            &[vars[parameter].name.as_str(), "known"],
        ),
    ]
}

/// The table positions of `M`'s state derivatives, in the order of the state vector.
fn derivatives<M: Model>() -> Vec<usize> {
    let vars = M::variables();
    (0..vars.len())
        .filter(|&i| vars[i].derivative_of.is_some())
        .collect()
}
