"""The FMI adaptation layer of the pythonfmu FMUs: variable tables, the
guarded slave base, the exit guard.

Not imported as a package of its own: ``build_fmu.py`` bundles these
modules into each FMU's copy of the model core, and the loader
(``rotorbearing_fmu_loader``) assembles the same package from the source
tree, so ``core.fmi_slave`` and ``core.fmi_variables`` mean the same in
both.  Only ``fmi_variables`` (no imports of its own) may be imported from
here directly, by the build and the harness.
"""
