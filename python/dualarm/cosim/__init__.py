"""The co-simulation: the packaged FMUs (`fmus`), the per-version calls (`versions`), the wiring, the stepping loops and the master that runs one closed loop."""
