"""The commands of `dualarm` (`cli`), one module each by its name: `paper`, `run`, `sweep`; and `benchmark`, the engine's cost."""
