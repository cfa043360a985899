"""Analyses of the rotor models: their linearised modes (Campbell diagram) and Lyapunov exponents."""
