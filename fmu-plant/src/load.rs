//! The load: its mass over time, and the grasp that picks it up and puts it down.

use fmu_core::Log;
use nalgebra::Vector2;
use planar_arm::Real;

use crate::{same_time_tolerance, Plant};

impl Plant {
    /// Load mass at time `t`.
    pub fn load_mass(&self, t: f64) -> f64 {
        if t >= self.p.load_t_mass - same_time_tolerance(self.p.load_t_mass) {
            self.p.load_m1
        } else {
            self.p.load_m0
        }
    }

    /// Load centre while grasped: the mean of the two estimates of Eqs. (7)-(8).
    /// Generic over the scalar for its derivatives (the same operations for `f64`).
    pub(crate) fn held_load_position<T: Real>(&self, tips: &[Vector2<T>; 2]) -> [T; 2] {
        let half = 0.5 * self.p.d1;
        [
            ((tips[0][0] - half) + (tips[1][0] + half)) * 0.5,
            (tips[0][1] + tips[1][1]) * 0.5,
        ]
    }

    /// Applies the grasp input at time `t` (sampled at communication points).
    pub(crate) fn apply_grasp(&mut self, t: f64, log: &Log) {
        if self.input.grasp == self.grasped {
            return;
        }
        let tips = self.tips(&self.x);
        if self.input.grasp {
            self.grasped = true;
            self.x[8] = 0.0;
            self.x[9] = 0.0;
            let gap = tips[0][0] - tips[1][0];
            log.event_with(|| {
                format!(
                    "t = {t}: grasp closed, load at ({:.4}, {:.4}) m, tip gap {gap:.4} m for a load of width {} m",
                    self.held_load_position(&tips)[0],
                    self.held_load_position(&tips)[1],
                    self.p.d1
                )
            });
            if (gap - self.p.d1).abs() > 0.01 || (tips[0][1] - tips[1][1]).abs() > 0.01 {
                log.warning_with(|| {
                    format!(
                        "t = {t}: grasp closed with the tips {gap:.4} m apart and {:.4} m offset in y; \
                         the load (width {} m) is assumed held anyway",
                        tips[0][1] - tips[1][1],
                        self.p.d1
                    )
                });
            }
        } else {
            self.load_rest = self.held_load_position(&tips);
            self.grasped = false;
            self.x[8] = 0.0;
            self.x[9] = 0.0;
            log.event_with(|| {
                format!(
                    "t = {t}: grasp opened, load left at ({:.4}, {:.4}) m",
                    self.load_rest[0], self.load_rest[1]
                )
            });
        }
    }
}
