//! Physical units as they appear in `UnitDefinitions`: a name, the SI base-unit exponents, and
//! display units. Every unit a variable uses is declared in the modelDescription from these.

/// A unit: name, SI exponents, display units.
#[derive(Debug, PartialEq)]
pub struct Unit {
    /// Unit name, as written in the variable's `unit` attribute.
    pub name: &'static str,
    /// Exponent of kg.
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of rad.
    pub rad: i32,
    /// Display units as (name, factor): display value = factor * value.
    pub display: &'static [(&'static str, f64)],
}

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

const fn unit(name: &'static str, kg: i32, m: i32, s: i32, rad: i32) -> Unit {
    Unit {
        name,
        kg,
        m,
        s,
        rad,
        display: &[],
    }
}

/// Angle.
pub const RAD: Unit = Unit {
    display: &[("deg", DEG_PER_RAD)],
    ..unit("rad", 0, 0, 0, 1)
};
/// Angular velocity.
pub const RAD_PER_S: Unit = Unit {
    display: &[("deg/s", DEG_PER_RAD)],
    ..unit("rad/s", 0, 0, -1, 1)
};
/// Angular acceleration.
pub const RAD_PER_S2: Unit = Unit {
    display: &[("deg/s2", DEG_PER_RAD)],
    ..unit("rad/s2", 0, 0, -2, 1)
};
/// Torque.
pub const N_M: Unit = unit("N.m", 1, 2, -2, 0);
/// Rotational viscous friction coefficient (torque per angular velocity).
pub const N_M_S: Unit = unit("N.m.s", 1, 2, -1, 0);
/// Force.
pub const N: Unit = unit("N", 1, 1, -2, 0);
/// Mass.
pub const KG: Unit = unit("kg", 1, 0, 0, 0);
/// Moment of inertia.
pub const KG_M2: Unit = unit("kg.m2", 1, 2, 0, 0);
/// Length.
pub const M: Unit = unit("m", 0, 1, 0, 0);
/// Time.
pub const S: Unit = unit("s", 0, 0, 1, 0);
/// Linear acceleration.
pub const M_PER_S2: Unit = unit("m/s2", 0, 1, -2, 0);
/// Jerk (rate of change of an acceleration).
pub const M_PER_S3: Unit = unit("m/s3", 0, 1, -3, 0);
/// Rate (inverse time).
pub const PER_S: Unit = unit("1/s", 0, 0, -1, 0);
/// Proportional gain of a joint controller: torque per radian.
pub const N_M_PER_RAD: Unit = unit("N.m/rad", 1, 2, -2, -1);
/// Integral of a squared angle over time.
pub const RAD2_S: Unit = unit("rad2.s", 0, 0, 1, 2);
/// Integral of a squared torque over time.
pub const N2_M2_S: Unit = unit("N2.m2.s", 2, 4, -3, 0);
