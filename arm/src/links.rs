//! The physical data of the arms' links: one arm's [`Links`], both arms' [`DualArmLinks`].

use serde::{Deserialize, Serialize};

/// Physical data of one arm: link masses, inertias about the centres of mass, lengths and the
/// distance from each joint to its link's centre of mass, plus the base position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Links {
    /// Base (shoulder joint) position in the plane, m.
    pub base: [f64; 2],
    /// Link masses m_a, m_b, kg.
    pub mass: [f64; 2],
    /// Link moments of inertia about their centres of mass, kg m^2.
    pub inertia: [f64; 2],
    /// Link lengths L_a, L_b, m.
    pub length: [f64; 2],
    /// Joint-to-centre-of-mass distances k_a, k_b, m.
    pub com: [f64; 2],
}

/// The links of both arms of the dual-arm robot, per link 1..4 (links 1, 2: arm 1; links 3, 4:
/// arm 2): the FMU parameters `m`, `I`, `L`, `k` of the plant (true values) and of the controller
/// (nominal values), declared once for both by [`crate::variables::link_parameters`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DualArmLinks {
    /// Link masses, kg.
    pub mass: [f64; 4],
    /// Link moments of inertia about their centres of mass, kg m^2.
    pub inertia: [f64; 4],
    /// Link lengths, m.
    pub length: [f64; 4],
    /// Joint-to-centre-of-mass distances, m.
    pub com: [f64; 4],
}

impl DualArmLinks {
    /// All zero: the value before the FMU's start values are set.
    pub const ZERO: DualArmLinks = DualArmLinks {
        mass: [0.0; 4],
        inertia: [0.0; 4],
        length: [0.0; 4],
        com: [0.0; 4],
    };

    /// The links of arm `arm` (0 or 1): arm 1 (links 1, 2) with its base at (+d2/2, 0), arm 2
    /// (links 3, 4) at (-d2/2, 0), `d2` being the distance between the bases.
    pub fn arm(&self, arm: usize, d2: f64) -> Links {
        let (a, b) = (2 * arm, 2 * arm + 1);
        let base_x = if arm == 0 { 0.5 * d2 } else { -0.5 * d2 };
        Links {
            base: [base_x, 0.0],
            mass: [self.mass[a], self.mass[b]],
            inertia: [self.inertia[a], self.inertia[b]],
            length: [self.length[a], self.length[b]],
            com: [self.com[a], self.com[b]],
        }
    }
}
