"""Aerodynamic models.  Every model answers the same call (see :mod:`.base`)."""

from .base import AeroCoefficients, AeroModel, FlowState, Reference  # noqa: F401
