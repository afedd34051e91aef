//! A model's FMI 2.0 and FMI 3.0 layers side by side in one process, for the tests that need
//! both: neither layer depends on the other, so what they must agree on (the same values bit for
//! bit, descriptions that say the same) and what each must refuse of the other (its FMU states,
//! its GUID as an instantiationToken) is checked here. This file holds what those tests share.

use fmu_core::testing::Recorded;
use fmu_core::{Kind, Model, Status};

/// The table positions of every Real (Float64) variable of `M`.
pub fn reals<M: Model>() -> Vec<usize> {
    M::variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| matches!(v.kind, Kind::Real { .. }))
        .map(|(i, _)| i)
        .collect()
}

/// Every Real value of an FMI 2.0 instance, as bits, in table order.
pub fn values2<M: Model>(inst: &fmi2::testing::Inst<M>) -> Vec<u64> {
    let vrs: Vec<u32> = reals::<M>().into_iter().map(|i| i as u32).collect();
    let (s, v) = inst.get_real(&vrs);
    assert_eq!(s, Status::Ok, "{:?}", inst.records());
    v.into_iter().map(f64::to_bits).collect()
}

/// Every Float64 value of an FMI 3.0 instance, as bits, in table order.
pub fn values3<M: Model>(inst: &fmi3::testing::Inst<M>) -> Vec<u64> {
    let vrs: Vec<u32> = reals::<M>().into_iter().map(fmi3::dialect::of_index).collect();
    let (s, v) = inst.get_f64(&vrs);
    assert_eq!(s, Status::Ok, "{:?}", inst.records());
    v.into_iter().map(f64::to_bits).collect()
}

/// Runs the generic test function `$f::<M>` once per real model, as one `#[test]` each.
#[macro_export]
macro_rules! for_both_models {
    ($($f:ident),* $(,)?) => {
        mod plant {
            $(#[test]
            fn $f() {
                super::$f::<::fmu_plant::Plant>()
            })*
        }
        mod controller {
            $(#[test]
            fn $f() {
                super::$f::<::fmu_controller::Controller>()
            })*
        }
    };
}
