//! The disturbance torques: seeded Gaussian samples, each a pure function of (seed, index), held over `noise.period`.

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Open01};

use crate::Plant;

/// A disturbance time within this fraction of a sample period of a boundary is on it.
const EVENT_SLACK: f64 = 1e-7;

/// Disturbance sample `k` for all four joints, N(0, 1) each: a pure function of the seed and
/// the sample index (ChaCha8 with the index as stream), so any step size, any restart and any
/// platform see the same sequence, to the last bit. The Box-Muller transform turns each pair of
/// uniforms on (0, 1) into a pair of independent normals, with `log` and `sincos` from the libm
/// crate, compiled in, and `sqrt` (exact in IEEE 754): no bit of a draw comes from the host's C
/// library, whose `exp` and `log` differ in the last bit between glibc, Windows and macOS (a
/// ziggurat sampler takes them in its slow paths). The largest draw is sqrt(-2 ln 2^-53) = 8.6.
pub fn standard_noise(seed: i32, k: u64) -> [f64; 4] {
    let mut rng = ChaCha8Rng::seed_from_u64(seed as i64 as u64);
    rng.set_stream(k);
    let mut z = [0.0; 4];
    for pair in z.chunks_exact_mut(2) {
        let u1: f64 = Open01.sample(&mut rng);
        let u2: f64 = Open01.sample(&mut rng);
        let r = (-2.0 * libm::log(u1)).sqrt();
        let (s, c) = libm::sincos(std::f64::consts::TAU * u2);
        pair[0] = r * c;
        pair[1] = r * s;
    }
    z
}

impl Plant {
    /// Index of the disturbance sample in effect at `t`.
    pub(crate) fn noise_index_at(&self, t: f64) -> u64 {
        let k = (t - self.noise_origin) / self.p.noise_period + EVENT_SLACK;
        // The conversion truncates, which is the floor for k > 0 (and saturates), without the
        // library call that floor is on the baseline x86-64 target.
        if k > 0.0 {
            k as u64
        } else {
            0
        }
    }

    pub(crate) fn refresh_noise(&mut self, t: f64) {
        let k = self.noise_index_at(t);
        if self.noise_index != Some(k) {
            self.noise_index = Some(k);
            self.noise = self.noise_sample(k);
        }
    }

    /// The disturbance torques in effect at `t`, without caching them (for evaluations at any
    /// instant, such as the derivatives' Jacobian).
    pub(crate) fn noise_at(&self, t: f64) -> [f64; 4] {
        let k = self.noise_index_at(t);
        if self.noise_index == Some(k) {
            self.noise
        } else {
            self.noise_sample(k)
        }
    }

    /// Disturbance sample `k`, sigma included.
    fn noise_sample(&self, k: u64) -> [f64; 4] {
        if self.p.noise_sigma == 0.0 {
            [0.0; 4]
        } else {
            standard_noise(self.p.noise_seed, k).map(|z| self.p.noise_sigma * z)
        }
    }
}
