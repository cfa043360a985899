"""Post-processing: spectra, Poincaré sections, motion class, envelope analysis and fault
diagnosis, and the figures.  It uses neither the engine nor a study."""
