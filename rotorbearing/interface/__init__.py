"""The FMU interface of each model: its variables (one declarative module per model, the bearing's
described once in ``bearing``), their value references (``references``, held by the lock
``value_references.json``) and the registry of models (``registry``).  The pythonfmu slaves, the
native build, the documentation, the harness and the tests all read these tables."""

from . import bearing, motor_load, references, registry, rotor_bearing, two_bearing_rotor, unbalance, variables
