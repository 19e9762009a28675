"""Vortex-lattice method that reproduces AVL (Drela & Youngren, AVL 3.36) on AVL geometry.

Usage::

    from flightdyn.aero.vlm import DEG, VortexLattice, load_geometry
    vl = VortexLattice(load_geometry("vlm-uav.avl"))      # lattice and one LU factorisation
    res = vl.solve(alpha=4 * DEG)                          # forces, derivatives, span loading

Modules: :mod:`.geometry` (surfaces, sections, controls, camber lines), :mod:`.panelling`
(the lattice of horseshoe vortices), :mod:`.solver` (:class:`VortexLattice` and its results),
:mod:`.kernel` (the compiled influence kernel), :mod:`.avl` (AVL files and the YAML form),
:mod:`.model` (the aircraft file's ``aerodynamics: {model: vlm}``).  The method, the AVL
conventions and their sources are in ``docs/vlm.md``.  Names are imported on first use, so
``import flightdyn.aero.vlm`` loads neither SciPy nor numba.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

#: use the compiled influence kernel when numba is importable (set False for pure numpy)
USE_COMPILED = True

#: public name -> the module of this package that defines it
_EXPORTS = {
    "DEG": "geometry",
    "CamberLine": "geometry",
    "Control": "geometry",
    "Geometry": "geometry",
    "Section": "geometry",
    "Surface": "geometry",
    "camber_from_coordinates": "geometry",
    "naca4": "geometry",
    "Lattice": "panelling",
    "chordwise_spacing": "panelling",
    "panel": "panelling",
    "spanwise_spacing": "panelling",
    "SpanLoading": "solver",
    "VLMResult": "solver",
    "VortexLattice": "solver",
    "horseshoe_velocity": "solver",
    "geometry_from_mapping": "avl",
    "load_geometry": "avl",
    "read_avl": "avl",
    "VLMDerivativeModel": "model",
    "derivatives_from_vlm": "model",
}

__all__ = [
    "DEG",
    "USE_COMPILED",
    "CamberLine",
    "Control",
    "Geometry",
    "Lattice",
    "Section",
    "SpanLoading",
    "Surface",
    "VLMDerivativeModel",
    "VLMResult",
    "VortexLattice",
    "camber_from_coordinates",
    "chordwise_spacing",
    "derivatives_from_vlm",
    "geometry_from_mapping",
    "horseshoe_velocity",
    "load_geometry",
    "naca4",
    "panel",
    "read_avl",
    "spanwise_spacing",
]

if TYPE_CHECKING:
    from .avl import geometry_from_mapping, load_geometry, read_avl
    from .geometry import DEG, CamberLine, Control, Geometry, Section, Surface, camber_from_coordinates, naca4
    from .model import VLMDerivativeModel, derivatives_from_vlm
    from .panelling import Lattice, chordwise_spacing, panel, spanwise_spacing
    from .solver import SpanLoading, VLMResult, VortexLattice, horseshoe_velocity


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
