//! The plant's integrator: fixed-step RK4 in segments between time events, landing exactly on each communication point.

use fmu_core::{Log, StepFailure};
use nalgebra::Vector2;
use planar_arm::Pose;

use crate::dynamics::{poses_at, Segment};
use crate::{same_time_tolerance, Plant, STATES};

/// The most internal RK4 steps one doStep takes (a fraction of a second of work): a communication
/// step that would need more (a tiny `solver.h_max` or `noise.period` next to the step) is
/// refused rather than left to run for hours inside the host's call.
pub const MAX_INTERNAL_STEPS: f64 = 1e6;

impl Plant {
    /// Advances from `t` to exactly `t + h`: RK4 steps of at most `solver.h_max` in segments
    /// broken at every time event (each disturbance sample, the load-mass step), so the result
    /// does not depend on where the communication points are.
    pub(crate) fn advance(&mut self, t: f64, h: f64, log: &Log) -> Result<(), StepFailure> {
        // At least one RK4 step per h_max and per disturbance sample, plus a mass step.
        let needed = (h / self.p.h_max).ceil() + (h / self.p.noise_period).ceil() + 2.0;
        if needed.is_nan() || needed > MAX_INTERNAL_STEPS {
            return Err(self.too_many_steps(t, h, needed));
        }
        let t_end = t + h;
        self.apply_grasp(t, log);
        let mut now = t;
        // The estimate above bounds the work for any state the plant reaches itself; a restored
        // state can hold times where rounding makes the segments make no progress, so the steps
        // are also counted.
        let mut taken = 0.0;
        while t_end - now > same_time_tolerance(t_end) {
            let end = self.segment_end(now, t_end);
            self.refresh_noise(now);
            let load_m = self.load_mass(now);
            if !self.mass_stepped && now >= self.p.load_t_mass - same_time_tolerance(self.p.load_t_mass) {
                self.mass_stepped = true;
                log.event_with(|| {
                    format!(
                        "t = {now}: load mass steps from {} kg to {} kg",
                        self.p.load_m0, load_m
                    )
                });
            }
            let seg = Segment::new(
                load_m,
                &self.input.u,
                &self.noise,
                &self.input.w_ext,
                self.p.load_t_f,
            );
            let n = ((end - now) / self.p.h_max * (1.0 - 1e-12)).ceil().max(1.0);
            taken += n;
            if taken > MAX_INTERNAL_STEPS {
                self.update_outputs(now);
                return Err(self.too_many_steps(now, h, taken));
            }
            let dt = (end - now) / n;
            for i in 0..n as u64 {
                let poses = self.state_poses();
                let x = self.rk4(&self.x, &poses, dt, &seg);
                if !x.iter().all(|v| v.is_finite()) {
                    return Err(self.diverged(now + i as f64 * dt, dt));
                }
                self.x = x;
            }
            now = end;
        }
        self.update_outputs(t_end);
        Ok(())
    }

    /// One RK4 step from `x`, whose poses are `poses`.
    pub(crate) fn rk4(&self, x: &[f64; STATES], poses: &[Pose; 2], dt: f64, seg: &Segment) -> [f64; STATES] {
        let add = |a: &[f64; STATES], k: &[f64; STATES], s: f64| std::array::from_fn(|i| a[i] + s * k[i]);
        // Each stage's poses are the step's own moved by the stage's angle change, taken as the
        // difference of the rounded angles as `Pose::moved` asks.
        let stage = |xs: [f64; STATES]| {
            let moved = std::array::from_fn(|a| {
                let (i, j) = (2 * a, 2 * a + 1);
                poses[a].moved(&Vector2::new(xs[i] - x[i], xs[j] - x[j]))
            });
            self.derivatives_at(&xs, &moved, seg)
        };
        let k1 = self.derivatives_at(x, poses, seg);
        let k2 = stage(add(x, &k1, 0.5 * dt));
        let k3 = stage(add(x, &k2, 0.5 * dt));
        let k4 = stage(add(x, &k3, dt));
        std::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    }

    /// The poses of the current angles: the state a step ends in is where its outputs and the
    /// next step's first RK4 stage are evaluated, so its trigonometry is computed once for both.
    pub(crate) fn state_poses(&mut self) -> [Pose; 2] {
        let x = &self.x;
        self.poses.get_or([x[0], x[1], x[2], x[3]], || poses_at(x))
    }

    /// The refusal of a step whose next RK4 step from `reached` would leave the finite numbers.
    #[cold]
    fn diverged(&mut self, reached: f64, dt: f64) -> StepFailure {
        self.update_outputs(reached);
        StepFailure::Discard {
            reached,
            message: format!(
                "t = {reached}: the state would become non-finite in the next {dt} s \
                 (torques u = {:?} N m); the plant keeps its state at t = {reached}",
                self.input.u
            ),
        }
    }

    /// The refusal of a communication step that would take more than [`MAX_INTERNAL_STEPS`],
    /// the plant having reached `reached`.
    #[cold]
    fn too_many_steps(&self, reached: f64, h: f64, needed: f64) -> StepFailure {
        StepFailure::Discard {
            reached,
            message: format!(
                "t = {reached}: a communication step of {h} s would take at least {needed:e} internal \
                 steps (solver.h_max = {} s, noise.period = {} s), more than the {MAX_INTERNAL_STEPS:e} \
                 one doStep takes: raise solver.h_max or noise.period, or take shorter communication \
                 steps; the plant keeps its state at t = {reached}",
                self.p.h_max, self.p.noise_period
            ),
        }
    }

    /// The end of the integration segment that starts at `t`: the next time event or `t_end`.
    pub(crate) fn segment_end(&self, t: f64, t_end: f64) -> f64 {
        let mut end = t_end;
        // Saturating: a restored state with an absurd time must not overflow the sample index.
        let next = self.noise_index_at(t).saturating_add(1);
        let boundary = self.noise_origin + next as f64 * self.p.noise_period;
        end = end.min(boundary);
        if t < self.p.load_t_mass - same_time_tolerance(self.p.load_t_mass) {
            end = end.min(self.p.load_t_mass);
        }
        // An event within rounding of the step's end is at its end.
        if t_end - end <= same_time_tolerance(t_end) {
            t_end
        } else {
            end
        }
    }
}
