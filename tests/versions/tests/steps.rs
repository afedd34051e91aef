//! The same steps give the same values in both versions: steps of varying size
//! (canHandleVariableCommunicationStepSize) and a tunable gain set between steps, the FMI 3.0
//! controller and plant against the FMI 2.0 ones, every Real after every step bit for bit.

// Test code: a failed unwrap or expect is a failed test (clippy.toml allows them only inside
// #[test] functions, not in the helpers of an integration test).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fmu_controller::Controller;
use fmu_core::testing::Recorded;
use fmu_core::Status;
use fmu_plant::Plant;
use versions_agree::{values2, values3};

const STEPS: [f64; 6] = [1e-3, 5e-4, 2.5e-3, 1e-4, 1e-3, 3e-3];

/// SMC's Gamma[1] (SMC being the default law) set before step 3 when `gain` is given: the
/// controller's u[1] after each step, and both versions agree after every step.
fn controller_outputs(gain: Option<f64>) -> Vec<u64> {
    let vr = fmu_core::testing::vr::<Controller>;
    let (gamma, theta, u) = (vr("Gamma[1]"), vr("theta[1]"), vr("u[1]"));
    let v3 = |i: u32| fmi3::dialect::of_index(i as usize);
    let c3 = fmi3::testing::Inst::<Controller>::new();
    let c2 = fmi2::testing::Inst::<Controller>::new();
    c3.init(0.0, None);
    c2.init(0.0, None);
    let mut t = 0.0;
    let mut outputs = Vec::new();
    for (k, &h) in STEPS.iter().enumerate() {
        // A tracking error, so that the gain matters.
        assert_eq!(c3.set_f64(&[v3(theta)], &[0.01]), Status::Ok);
        assert_eq!(c2.set_real(&[theta], &[0.01]), Status::Ok);
        if let (Some(g), 3) = (gain, k) {
            assert_eq!(c3.set_f64(&[v3(gamma)], &[g]), Status::Ok);
            assert_eq!(c2.set_real(&[gamma], &[g]), Status::Ok);
        }
        assert_eq!(c3.step(t, h), Status::Ok, "{:?}", c3.records());
        assert_eq!(c2.step(t, h), Status::Ok, "{:?}", c2.records());
        t += h;
        assert_eq!(c3.time().to_bits(), t.to_bits());
        assert!(
            values3(&c3) == values2(&c2),
            "FMI 3.0 and 2.0 differ after step {k}"
        );
        outputs.push(c3.get_f64(&[v3(u)]).1[0].to_bits());
    }
    outputs
}

#[test]
fn variable_steps_and_a_tunable_gain_give_the_same_controller() {
    let plain = controller_outputs(None);
    let tuned = controller_outputs(Some(1500.0));
    assert_eq!(plain[..3], tuned[..3], "the gain acted before it was set");
    assert!(
        plain[3..].iter().zip(&tuned[3..]).all(|(a, b)| a != b),
        "the gain had no effect"
    );
}

#[test]
fn variable_steps_give_the_same_plant() {
    let p3 = fmi3::testing::Inst::<Plant>::new();
    let p2 = fmi2::testing::Inst::<Plant>::new();
    p3.init(0.0, None);
    p2.init(0.0, None);
    let mut t = 0.0;
    for (k, h) in STEPS.into_iter().enumerate() {
        assert_eq!((p3.step(t, h), p2.step(t, h)), (Status::Ok, Status::Ok));
        t += h;
        assert!(
            values3(&p3) == values2(&p2),
            "FMI 3.0 and 2.0 differ after step {k}"
        );
    }
}
