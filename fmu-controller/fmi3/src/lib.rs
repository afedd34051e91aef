//! The FMI 3.0 `DualArmController` library: the FMI 3.0 functions of the controller model, from
//! the same model code and variable table as the FMI 2.0 library.

fmi3::export_fmu!(fmu_controller::Controller);
