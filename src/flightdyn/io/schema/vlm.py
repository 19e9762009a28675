"""Schema of ``aerodynamics: {model: vlm, ...}``: a derivative model from one vortex-lattice
solve.

Keys: ``geometry`` (an AVL or YAML geometry file, relative to the aircraft file),
``length_unit``, ``origin`` (the body origin in the file's axes), the linearisation point
``alpha``, ``beta`` (bare: degrees), ``mach``, profile drag ``CD0`` or a ``polar``, ``k``,
``CLmax`` and the ``controls`` map (model control: lattice control, ``-`` to flip).  What
needs the geometry (its Mach number, its controls' names) is checked by the builder,
:func:`flightdyn.aero.vlm.model.build`; docs/vlm.md has the keys.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BeforeValidator, Field, field_validator

from ...units import to_si
from .base import Strict
from .errors import Expect, Problem
from .units import Coefficient, ExistingFile, quantity


def _polar(v):
    try:
        CL = np.asarray(v["CL"], dtype=float)
        CD = np.asarray(v["CD"], dtype=float)
    except (TypeError, KeyError, ValueError, IndexError):
        raise Problem("{CL: [...], CD: [...]} with at least 3 points") from None
    if CL.shape != CD.shape or CL.size < 3 or not (np.all(np.isfinite(CL)) and np.all(np.isfinite(CD))):
        raise Problem("equal-length finite CL and CD lists with at least 3 points")
    return CL, CD


#: the geometry file's length unit: a bare number in metres (as SI)
FileLength = quantity("length", bare="si")
#: a length of the geometry file's axes: a bare number in metres
AvlLength = quantity("length", bare="m")
#: a linearisation angle: a bare number in degrees
PointAngle = quantity("angle", bare="deg")


class VlmSpec(Strict):
    """``aerodynamics: {model: vlm, ...}``."""

    model: Literal["vlm"]
    geometry: ExistingFile = Field(description="the AVL (.avl) or YAML geometry file of the lifting surfaces")
    length_unit: FileLength = to_si("1 m", "length")
    origin: Annotated[tuple[AvlLength, AvlLength, AvlLength], Expect("three lengths [x, y, z] in AVL axes")] = (
        0.0,
        0.0,
        0.0,
    )
    alpha: PointAngle = 0.0
    beta: PointAngle = 0.0
    mach: Coefficient | None = None  # None: the geometry's own
    CD0: Coefficient = 0.0
    #: the profile polar's (CL, CD) points, fitted by CD = CD0 + k_p CL^2
    polar: Annotated[Any, BeforeValidator(_polar)] = None
    controls: (
        Annotated[dict[str, Any], Expect("a mapping model-control-name: AVL-control-name (prefix - to flip)")] | None
    ) = None
    k: Coefficient | None = None
    CLmax: Coefficient | None = None

    @field_validator("mach")
    @classmethod
    def _subsonic(cls, v):
        if v is not None and not 0.0 <= v < 1.0:
            raise Problem("0 <= Mach < 1")
        return v
