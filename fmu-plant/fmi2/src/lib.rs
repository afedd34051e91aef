//! `DualArmPlant.so`: the FMI 2.0 Co-Simulation functions of the plant model. Kept apart from the
//! model crate so that packaging and tests can link the model without a second set of `fmi2*`
//! symbols.

fmi2::export_fmu!(fmu_plant::Plant);
