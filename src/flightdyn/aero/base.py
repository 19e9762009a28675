"""The one protocol every aerodynamic model answers.

Given the flow state (airspeed, alpha, beta, body rates, alpha-dot, Mach, density), the
control deflections and, for morphing aircraft, the configuration, a model returns the six
**body-axis** coefficients about its moment reference point:

- CX, CY, CZ: forces along body x (forward), y (right), z (down), over qbar S;
- Cl, Cm, Cn: moments about body x, y, z, over qbar S b, qbar S c, qbar S b.

Every field is a numpy array (or float) with any leading batch shape; all of them broadcast
together.  The simulator, trim and linearisation never know which model they run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True)
class Reference:
    """The reference geometry of the coefficients.

    Parameters
    ----------
    area : float
        Reference area S [m^2].
    span : float
        Reference span b [m] (of Cl and Cn).
    chord : float
        Reference chord c [m] (of Cm).
    point : tuple of 3 float, optional
        Moment reference point [m], body axes relative to the same origin as the CG (x forward,
        y right, z down).

    Examples
    --------
    >>> from flightdyn.aero.base import Reference
    >>> ref = Reference(area=17.09, span=10.18, chord=1.74)
    >>> ref.point
    (0.0, 0.0, 0.0)
    """

    area: float
    span: float
    chord: float
    point: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class FlowState:
    """The air-relative flow seen by the aircraft (SI; body axes).

    Every field is a float or an array; arrays of any shape broadcast together (a batch of
    flow states).

    Parameters
    ----------
    V : array_like
        True airspeed [m/s].
    alpha, beta : array_like
        Angle of attack and sideslip [rad].
    p, q, r : array_like, optional
        Body roll, pitch and yaw rates relative to the air [rad/s].
    alpha_dot, beta_dot : array_like, optional
        Rates of alpha and beta [rad/s].
    mach : array_like, optional
        Mach number.
    rho : array_like, optional
        Air density [kg/m^3]; the ISA sea-level value by default.
    config : mapping of str to array_like, optional
        Configuration (morphing) variables by name, e.g. sweep angles [rad]; empty for a
        rigid aircraft.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.aero.base import FlowState
    >>> flow = FlowState(V=50.0, alpha=np.radians([0.0, 2.0, 4.0]), beta=0.0)
    >>> flow.rho
    1.225
    """

    V: ArrayLike
    alpha: ArrayLike
    beta: ArrayLike
    p: ArrayLike = 0.0
    q: ArrayLike = 0.0
    r: ArrayLike = 0.0
    alpha_dot: ArrayLike = 0.0
    beta_dot: ArrayLike = 0.0
    mach: ArrayLike = 0.0
    rho: ArrayLike = 1.225
    #: morphing/configuration variables by name (e.g. sweep angles), empty for rigid aircraft
    config: Mapping[str, ArrayLike] = field(default_factory=dict)


@dataclass(frozen=True)
class AeroCoefficients:
    """Body-axis force and moment coefficients about the model's reference point.

    Parameters
    ----------
    CX, CY, CZ : ndarray
        Force coefficients along body x (forward), y (right), z (down), over qbar S.
    Cl, Cm, Cn : ndarray
        Moment coefficients about body x, y, z, over qbar S b, qbar S c and qbar S b.
    """

    CX: np.ndarray
    CY: np.ndarray
    CZ: np.ndarray
    Cl: np.ndarray
    Cm: np.ndarray
    Cn: np.ndarray

    def as_array(self) -> np.ndarray:
        """The six coefficients stacked on a last axis.

        Returns
        -------
        ndarray
            Shape (..., 6), in the order CX, CY, CZ, Cl, Cm, Cn (the fields broadcast together).

        Examples
        --------
        >>> from flightdyn.aero.base import AeroCoefficients
        >>> AeroCoefficients(0.0, 0.0, -0.4, 0.0, 0.01, 0.0).as_array()
        array([ 0.  ,  0.  , -0.4 ,  0.  ,  0.01,  0.  ])
        """
        return np.stack(np.broadcast_arrays(self.CX, self.CY, self.CZ, self.Cl, self.Cm, self.Cn), axis=-1)


@runtime_checkable
class AeroModel(Protocol):
    """What the engine asks of an aerodynamic model.

    ``reference`` and :meth:`coefficients` are required.  The other members are optional: a
    model that leaves one out has the default of :class:`AeroModelBase` (read them with
    :func:`aero_member`), and the package's own models derive from that class.  Compiled
    models also answer ``pack(ctx)``, their parameters as the engine's flat arrays
    (docs/architecture.md, "Protocols").

    Attributes
    ----------
    reference : Reference
        Area, span, chord and moment point the coefficients are made dimensionless with.
    uses_alpha_dot : bool
        Whether the coefficients depend on ``flow.alpha_dot`` (affine in it: the engine
        evaluates the model again at alpha-dot = 1 and solves the alpha-dot terms exactly).
        Default True.
    a_stall_pos : float
        Angle of attack [rad] where the lift stalls (the centre of the model's stall blend),
        ``inf`` for a model without stall; real-time flight's stall warning.  Default inf.
    """

    reference: Reference
    uses_alpha_dot: bool
    a_stall_pos: float

    def coefficients(self, flow: FlowState, controls: Mapping[str, ArrayLike]) -> AeroCoefficients:
        """The body-axis coefficients of a flow state.

        Parameters
        ----------
        flow : FlowState
            The air-relative flow (any batch shape).
        controls : mapping of str to array_like
            Control deflections by name [rad] (the throttle as a fraction).

        Returns
        -------
        AeroCoefficients
            CX ... Cn about ``reference.point``, broadcast to the flow's shape.
        """
        ...

    def config_ranges(self) -> Mapping[str, tuple[float, float]] | None:
        """The range [min, max] of each configuration variable the model covers (a schedule
        that leaves it is refused), or None where any value is valid (the default)."""
        ...


class AeroModelBase:
    """The defaults of the optional members of :class:`AeroModel`.

    Derive a model from it to inherit them; set ``uses_alpha_dot`` or ``a_stall_pos`` on the
    class or in ``__init__`` where the model's value differs.
    """

    uses_alpha_dot: bool = True
    a_stall_pos: float = math.inf

    def config_ranges(self) -> Mapping[str, tuple[float, float]] | None:
        """None: the model holds for any configuration."""
        return None


_DEFAULTS = AeroModelBase()
_OPTIONAL = ("uses_alpha_dot", "a_stall_pos", "config_ranges")


def aero_member(model: Any, name: str) -> Any:
    """An optional member of an aero model, or its default where the model has none.

    Parameters
    ----------
    model : AeroModel
        The aero model (a class answering only ``reference`` and ``coefficients`` is one).
    name : str
        ``'uses_alpha_dot'``, ``'a_stall_pos'`` or ``'config_ranges'``.

    Returns
    -------
    object
        ``model.<name>`` when the model has it, else the default of :class:`AeroModelBase`
        (a method comes back bound, ready to call).

    Examples
    --------
    >>> class Flat:
    ...     reference = Reference(area=1.0, span=1.0, chord=1.0)
    ...     def coefficients(self, flow, controls): ...
    >>> aero_member(Flat(), "uses_alpha_dot"), aero_member(Flat(), "config_ranges")()
    (True, None)
    """
    if name not in _OPTIONAL:
        raise ValueError(f"{name!r} is not an optional member of the aero-model protocol ({', '.join(_OPTIONAL)})")
    return getattr(model, name) if hasattr(model, name) else getattr(_DEFAULTS, name)
