"""Co-simulation of the DualArmPlant and DualArmController FMUs through fmpy."""
