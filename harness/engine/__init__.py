"""The co-simulation engine: FMU instances, the SSP reader, the built-in system, the master and its
compiled step loop, the libcosim engine, result files.  It uses nothing else of the harness but
its errors and progress bar."""
