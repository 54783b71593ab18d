"""Service-wide configuration (:mod:`orbitwright.core.config`)."""
