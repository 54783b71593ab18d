"""Physics core of Orbitwright: pure functions and small value types on numpy arrays.

Modules are named after the physics they hold:

- :mod:`~orbitwright.physics.constants` - Earth constants.
- :mod:`~orbitwright.physics.orbit` - circular orbit rate and period.
- :mod:`~orbitwright.physics.rotations` - direction cosine matrices and 3-2-1 Euler angles.
- :mod:`~orbitwright.physics.mass_properties` - bodies, composite mass, CG, inertia, principal axes.
- :mod:`~orbitwright.physics.stability` - moment-of-inertia ratios and gravity-gradient stability.
- :mod:`~orbitwright.physics.construction` - prescribed motion of parts during a build sequence.
- :mod:`~orbitwright.physics.criteria` - the static criteria of the paper's Table 2.
- :mod:`~orbitwright.physics.torques` - external torque models (gravity gradient, ...).
- :mod:`~orbitwright.physics.dynamics` - nonlinear attitude simulation, rigid and kinematic.
- :mod:`~orbitwright.physics.multibody` - dynamic multibody (compliant joints, chain, octopus).

SI units and radians everywhere inside this package.
"""
