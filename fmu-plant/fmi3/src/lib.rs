//! The FMI 3.0 `DualArmPlant` library: the FMI 3.0 functions of the plant model, from the same
//! model code and variable table as the FMI 2.0 library.

fmi3::export_fmu!(fmu_plant::Plant);
