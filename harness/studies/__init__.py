"""One module per study (paper, sweep, bifurcation, robustness, run-up, drive cycle, faults,
dataset, analyze).  A study uses the engine, the analysis, the methods and the core, never
another study."""
