//! The values the fuzzer picks arguments from, and why each pool holds what it holds.

/// Reals that break things: signed zeros, the extremes, subnormals, the non-finite.
pub const REALS: [f64; 18] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    1e-3,
    -1e-3,
    2.1,
    1e3,
    1e308,
    -1e308,
    f64::MAX,
    f64::MIN_POSITIVE,
    5e-324,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    -1e-300,
];

/// Parameters get values on the scale of their start values (wrong sign, zero and non-finite
/// included) but not arbitrary magnitudes: a model's step cost may scale with a parameter
/// (`solver.h_max = 1e-300` asks for 1e297 integration steps per millisecond), which would be a
/// timeout, not a bug.
pub const PARAMETER_FACTORS: [f64; 10] = [1.0, 0.5, 2.0, 1.1, 0.9, 0.0, -1.0, f64::NAN, f64::INFINITY, -0.0];

/// Communication step sizes. Finite ones stay small for the same reason: without a stop time,
/// a step of 1e300 s is a legitimate and endless integration.
pub const STEPS: [f64; 14] = [
    1e-3,
    1e-3,
    1e-3,
    1e-4,
    5e-4,
    2e-3,
    1e-2,
    1e-12,
    5e-324,
    0.0,
    -1e-3,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

/// fmi2SetupExperiment's startTime.
pub const START_TIMES: [f64; 9] = [0.0, 0.0, 1.0, -1.0, 1e3, 1e9, 2.1, f64::NAN, f64::INFINITY];

/// fmi2SetupExperiment's stopTime.
pub const STOP_TIMES: [f64; 7] = [1.0, 10.0, 0.5, 0.0, f64::NAN, f64::INFINITY, -1.0];

pub const INTEGERS: [i32; 10] = [0, 1, 2, 3, 4, -1, 42, i32::MAX, i32::MIN, 1000];

/// fmi2Boolean values, including two that are neither fmi2True nor fmi2False.
pub const BOOLEANS: [i32; 4] = [0, 1, 2, -1];

/// fmi2Instantiate's fmuType: mostly fmi2CoSimulation, sometimes ModelExchange or no type.
pub const FMU_TYPES: [i32; 7] = [1, 1, 1, 1, 0, 2, -1];

pub const NAMES: [&str; 6] = ["fmu", "other", "%s%s%s%n%n", "ünïcödé name", "", "x"];

pub const CATEGORIES: [&str; 8] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logCalls",
    "%n%s",
    "",
];

pub const RESOURCES: [&str; 5] = [
    "file:///nonexistent/resources/",
    "file:/r%20x/",
    "http://host/x",
    "",
    "file:///%zz",
];
