"""Orbitwright: gravity-gradient stability of a large space structure while it is built.

Subpackages
-----------
physics
    Pure numpy/scipy physics (orbit, mass properties, stability, construction kinematics,
    criteria). No I/O, no web framework.
plan
    The construction plan document (pydantic models), its validation and the presets.
api
    The FastAPI service (``orbitwright.api:app``).
"""

__version__ = "0.1.0"
