"""The paper's own numbers: its Tables 1-2, which the paper job prints beside ours and a study may target."""

# The paper's Tables 1-2 (ISE(e) x 1e-5, ISE(u) x 1e4), rows by run name.
PAPER_ISE_E = {
    "PID": (1.75, 0.90, 2.37, 1.65),
    "SMC": (0.08, 0.17, 0.29, 1.57),
    "PID+20%": (1.20, 0.62, 1.64, 1.14),
    "SMC+20%": (0.07, 0.13, 0.24, 1.00),
    "PID-20%": (2.75, 1.42, 3.75, 2.60),
    "SMC-20%": (0.10, 0.24, 0.39, 2.41),
}
PAPER_ISE_U = {
    "PID": (5.95, 1.64, 8.61, 3.82),
    "SMC": (5.85, 1.61, 8.48, 3.78),
    "PID+20%": (5.93, 1.64, 8.59, 3.81),
    "SMC+20%": (5.86, 1.61, 8.52, 3.76),
    "PID-20%": (5.98, 1.65, 8.65, 3.84),
    "SMC-20%": (5.84, 1.62, 8.47, 3.79),
}

# The tables a study's [report] target may name: per metric, the rows and their unit.
TARGETS = {"ise_e": (PAPER_ISE_E, 1e-5), "ise_u": (PAPER_ISE_U, 1e4)}
