"""Vortex-lattice geometry and panelling: this path gives the names of
:mod:`flightdyn.aero.vlm.geometry` and :mod:`flightdyn.aero.vlm.panelling`."""

from .vlm.geometry import DEG, CamberLine, Control, Geometry, Section, Surface, camber_from_coordinates, naca4
from .vlm.panelling import Lattice, chordwise_spacing, panel, spanwise_spacing

__all__ = [
    "DEG",
    "CamberLine",
    "Control",
    "Geometry",
    "Lattice",
    "Section",
    "Surface",
    "camber_from_coordinates",
    "chordwise_spacing",
    "naca4",
    "panel",
    "spanwise_spacing",
]
