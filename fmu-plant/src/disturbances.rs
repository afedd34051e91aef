//! The disturbance torques: seeded Gaussian samples, each a pure function of (seed, index), held over `noise.period`.

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::Plant;

/// A disturbance time within this fraction of a sample period of a boundary is on it.
const EVENT_SLACK: f64 = 1e-7;

/// Disturbance sample `k` for all four joints, N(0, 1) each: a pure function of the seed and
/// the sample index (ChaCha8 with the index as stream), so any step size, any restart and any
/// platform see the same sequence. One caveat, to the last bit: rand_distr's ziggurat takes `exp`
/// and `log` from the host's C library in its slow paths; `exp` only decides between two
/// candidates against a uniform draw (a rounding difference cannot change the outcome but with
/// a probability of order 1e-16), `log` gives the value of a tail draw (about 6 of the 20,000
/// draws of a 5 s run), which a C library that rounds `log` differently changes in the last bit.
pub fn standard_noise(seed: i32, k: u64) -> [f64; 4] {
    let mut rng = ChaCha8Rng::seed_from_u64(seed as i64 as u64);
    rng.set_stream(k);
    std::array::from_fn(|_| StandardNormal.sample(&mut rng))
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
            self.noise = if self.p.noise_sigma == 0.0 {
                [0.0; 4]
            } else {
                standard_noise(self.p.noise_seed, k).map(|z| self.p.noise_sigma * z)
            };
        }
    }
}
