//! A toy scenario run step by step, every output read back bit for bit.
//!
//! Inputs change at every step, tunable parameters at fixed steps.

use fmi2::testing::{Inst, Recorded};
use fmi2::Status;

use super::{vr, Toy};

/// Communication step of the scenarios, s.
pub const H: f64 = 0.01;

/// The input force at step `k`: smooth with a kick every 17 steps.
pub fn force(k: usize) -> f64 {
    let kick = match k % 17 {
        0 => 1.0,
        _ => 0.0,
    };
    3.0 * (0.05 * k as f64).sin() + kick
}

/// The bits of every output after a step.
pub type Outputs = [u64; 5];

pub fn outputs<M: Toy>(inst: &Inst<M>) -> Outputs {
    let (s, r) = inst.get_real(&vr::REAL_OUTPUTS);
    assert_eq!(s, Status::Ok, "{:?}", inst.records());
    let (s, b) = inst.get_boolean(&[vr::MOVING]);
    assert_eq!(s, Status::Ok);
    [
        r[0].to_bits(),
        r[1].to_bits(),
        r[2].to_bits(),
        r[3].to_bits(),
        b[0] as u64,
    ]
}

/// An initialized instance with a few non-default parameters.
pub fn scenario_instance<M: Toy>() -> Inst<M> {
    let inst = Inst::<M>::with_logging(false);
    assert_eq!(inst.setup(0.0, None), Status::Ok);
    assert_eq!(inst.enter(), Status::Ok);
    assert_eq!(
        inst.set_real(&[vr::M, vr::C, vr::X0], &[1.5, 0.3, -0.2]),
        Status::Ok
    );
    assert_eq!(inst.set_integer(&[vr::METHOD], &[3]), Status::Ok);
    assert_eq!(inst.exit(), Status::Ok, "{:?}", inst.records());
    inst
}

/// Steps `ks` of the scenario: set inputs (and tunable parameters at fixed steps), step from
/// k H to (k + 1) H, read the outputs.
pub fn run<M: Toy>(inst: &Inst<M>, ks: std::ops::Range<usize>) -> Vec<Outputs> {
    ks.map(|k| {
        assert_eq!(inst.set_real(&[vr::F], &[force(k)]), Status::Ok);
        if k == 30 {
            assert_eq!(inst.set_real(&[vr::GAIN], &[1.5]), Status::Ok);
        }
        if k == 60 {
            assert_eq!(inst.set_integer(&[vr::SUBSTEPS], &[3]), Status::Ok);
        }
        let s = inst.step(k as f64 * H, H);
        assert_eq!(s, Status::Ok, "step {k}: {:?}", inst.records());
        outputs(inst)
    })
    .collect()
}
