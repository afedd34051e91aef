//! The link parameters `m`, `I`, `L`, `k` of both arms as rows of an FMU's variable table.

use fmu_core::units::{KG, KG_M2, M};
use fmu_core::{Field, Table};

use crate::DualArmLinks;

/// A model whose parameters include the links of both arms.
pub trait WithLinks {
    /// The links.
    fn links(&self) -> &DualArmLinks;
    /// The links, to set them.
    fn links_mut(&mut self) -> &mut DualArmLinks;
}

/// Appends the parameters `m[1..4]`, `I[1..4]`, `L[1..4]` and `k[1..4]` with the paper's values
/// (Appendix) as start values; `whose` ends each description (e.g. " in the nominal model").
/// Masses and centre-of-mass distances must be >= 0, inertias and lengths > 0.
pub fn link_parameters<M: WithLinks>(t: &mut Table<M>, whose: &str) {
    let text = |what: &str| format!("{what} of link {{j}} (links 1, 2: arm 1; 3, 4: arm 2){whose}");
    t.real_parameters(
        "m",
        &text("Mass"),
        Some(&KG),
        [1.0; 4],
        Field::new(|m, i| m.links().mass[i], |m, i, v| m.links_mut().mass[i] = v),
    )
    .non_negative();
    t.real_parameters(
        "I",
        &text("Moment of inertia about the centre of mass"),
        Some(&KG_M2),
        [0.0833; 4],
        Field::new(
            |m, i| m.links().inertia[i],
            |m, i, v| m.links_mut().inertia[i] = v,
        ),
    )
    .positive();
    t.real_parameters(
        "L",
        &text("Length"),
        Some(&M),
        [1.0; 4],
        Field::new(|m, i| m.links().length[i], |m, i, v| m.links_mut().length[i] = v),
    )
    .positive();
    t.real_parameters(
        "k",
        &text("Distance from the preceding joint to the centre of mass"),
        Some(&M),
        [0.5; 4],
        Field::new(|m, i| m.links().com[i], |m, i, v| m.links_mut().com[i] = v),
    )
    .non_negative();
}
