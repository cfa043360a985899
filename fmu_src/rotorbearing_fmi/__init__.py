"""The FMI adaptation layer of the pythonfmu FMUs: the guarded slave base and the exit guard.

Not imported as a package of its own: ``build_fmu.py`` bundles these modules into each FMU's copy
of the model core, and the loader (``rotorbearing_fmu_loader``) assembles the same package from the
source tree, so ``core.fmi_slave`` means the same in both.  The variable tables it registers are the
core's (``rotorbearing/interface/``).
"""
