"""Propulsion: constant thrust and a momentum-theory propeller (the Navion report, eqs. 32-33).

A propulsion model answers ``thrust(u_axial, rho, throttle) -> T [N]`` and carries the
thrust ``position`` (body axes, same origin as the CG) and unit ``direction`` of its thrust
line; the engine turns that into a body force and a moment about the CG.

Several engines: each runs at the aircraft's ``throttle`` (all engines together) times its
own ``throttle_control`` (``throttle_1``, ``throttle_2``, ... for the engines of a
``propulsion:`` list, from 0, off or failed, to 1, following the throttle, their default):
an engine-out case is ``throttle_2 = 0``, a differential setting ``throttle_2 = 0.8``.  The
trim solves for ``throttle`` and holds the engines' own throttles where they are given (a
failed engine stays failed while the others trim the thrust).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .atmosphere import RHO0


def thrust_direction(angle: float, toe: float = 0.0) -> np.ndarray:
    """The unit thrust-line vector of an up-tilt and a toe angle.

    Parameters
    ----------
    angle : float
        Up-tilt [rad]; positive: the thrust line points nose-up (a -z component).
    toe : float, optional
        Toe [rad]; positive: the thrust line points to the right.

    Returns
    -------
    ndarray
        (3,) unit vector, body axes.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.propulsion import thrust_direction
    >>> np.round(thrust_direction(np.radians(30.0)), 3)
    array([ 0.866,  0.   , -0.5  ])
    """
    ca = np.cos(angle)
    return np.array([ca * np.cos(toe), ca * np.sin(toe), -np.sin(angle)])


@dataclass(frozen=True)
class ConstantThrust:
    """Thrust ``max_thrust * throttle``, independent of speed and altitude.

    Parameters
    ----------
    max_thrust : float
        Thrust at full throttle [N].
    position : ndarray, optional
        (3,) point of the thrust line [m], body axes, the same origin as the cg.
    direction : ndarray, optional
        (3,) unit vector of the thrust line, body axes (:func:`thrust_direction`); +x by default.
    throttle_control : str or None, optional
        This engine's own throttle control (a multi-engine airplane), multiplying ``throttle``.

    Examples
    --------
    >>> from flightdyn.propulsion import ConstantThrust
    >>> float(ConstantThrust(2000.0).thrust(50.0, 1.225, 0.5))
    1000.0
    """

    max_thrust: float
    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    direction: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0]))
    #: this engine's own throttle control (a multi-engine airplane), multiplying ``throttle``
    throttle_control: str | None = None

    def thrust(self, u_axial, rho, throttle):
        """The thrust along the thrust line.

        Parameters
        ----------
        u_axial : array_like
            Air velocity along the thrust line [m/s].
        rho : array_like
            Air density [kg/m^3].
        throttle : array_like
            Throttle fraction (the aircraft's throttle times this engine's own).

        Returns
        -------
        ndarray
            Thrust [N].
        """
        from .engine.api import engine_thrust

        return engine_thrust(self, u_axial, rho, throttle)

    def pack_row(self, ctx) -> list[float]:
        """This engine's row of the engine's propulsion table (``engine/layout.py``).

        Parameters
        ----------
        ctx : flightdyn.engine.pack.PackContext
            The packing context (control indices).

        Returns
        -------
        list of float
        """
        from .engine import layout as L

        return [
            L.ENG_CONSTANT,
            self.max_thrust,
            0.0,
            0.0,
            0.0,
            *self.position,
            *self.direction,
            ctx.control_index("throttle"),
            _own_throttle_index(self, ctx),
        ]

    def power(self, u_axial, rho, throttle):
        """The power of the engine at this condition [W] (thrust times the axial speed).

        Parameters
        ----------
        u_axial, rho, throttle : array_like
            As for :meth:`thrust`.

        Returns
        -------
        ndarray
            Power [W].
        """
        return self.thrust(u_axial, rho, throttle) * np.maximum(u_axial, 0.0)


def _own_throttle_index(engine, ctx) -> int:
    name = getattr(engine, "throttle_control", None)
    return ctx.control_index(name) if name else -1


def momentum_induced_velocity(V, K):
    """The positive root v of v (V + v)^2 = K (V >= 0, K >= 0), in closed form.

    With s = V + v the cubic is s^3 - V s^2 - K = 0; shifting s = y + V/3 gives the depressed
    cubic y^3 + p y + q = 0, p = -V^2/3, q = -(2 V^3/27 + K), whose discriminant is positive
    for K > 0, so Cardano's formula gives the single real root as y = A - p/(3A) with
    A = cbrt(-q/2 + sqrt(q^2/4 + p^3/27)) (the form that avoids cancellation).  One Newton
    step polishes the last digits.  The kernel is :func:`flightdyn.engine.models.induced_velocity`.

    Parameters
    ----------
    V : array_like
        Axial speed [m/s], V >= 0.
    K : array_like
        The constant of the cubic [m^3/s^3], K >= 0 (eta P / (2 rho A) for a propeller).

    Returns
    -------
    ndarray
        The induced velocity v [m/s], broadcast over V and K.

    Examples
    --------
    >>> from flightdyn.propulsion import momentum_induced_velocity
    >>> v = float(momentum_induced_velocity(0.0, 8.0))       # static: v^3 = K
    >>> round(v, 12)
    2.0
    """
    from .engine.models import induced_velocity

    Va, Ka = np.broadcast_arrays(np.asarray(V, dtype=float), np.asarray(K, dtype=float))
    return (
        np.vectorize(induced_velocity, otypes=[float])(Va, Ka)
        if Va.ndim
        else np.asarray(induced_velocity(float(Va), float(Ka)))
    )


@dataclass(frozen=True)
class MomentumPropeller:
    """Actuator-disc propeller (momentum theory), the Navion report, eqs. 32-33.

    T = 2 rho A v_i (V + v_i) and P_ideal = T (V + v_i),
    with the ideal (induced) power ``P_ideal = eta * P_shaft`` and the shaft power
    ``P_shaft = throttle * rated_power * sigma``, sigma = rho/rho0 (the simple density-ratio
    lapse the Navion report uses for a piston engine).  ``eta`` collects the profile and other losses
    that momentum theory leaves out (McCormick, *Aerodynamics, Aeronautics and Flight
    Mechanics*, 2nd ed., sec. 6.2).  Eliminating T gives the cubic
    2 rho A v_i (V + v_i)^2 = eta P_shaft,
    whose unique positive root is found in closed form (:func:`momentum_induced_velocity`); at V = 0 the static thrust is
    finite, T0 = (2 rho A)^(1/3) (eta P)^(2/3).  V is the air velocity along the thrust line,
    clipped at zero (no windmilling-brake state is modelled).

    Parameters
    ----------
    diameter : float
        Propeller diameter [m].
    rated_power : float
        Shaft power at full throttle at sea level [W].
    efficiency : float, optional
        eta, the ideal power over the shaft power.
    position : ndarray, optional
        (3,) point of the thrust line [m], as for :class:`ConstantThrust`.
    direction : ndarray, optional
        (3,) unit vector of the thrust line; +x by default.
    throttle_control : str or None, optional
        This engine's own throttle control (a multi-engine airplane), multiplying ``throttle``.

    Examples
    --------
    >>> from flightdyn.propulsion import MomentumPropeller
    >>> prop = MomentumPropeller(diameter=2.0, rated_power=150e3)
    >>> round(float(prop.thrust(0.0, 1.225, 1.0)))          # static: (2 rho A)^(1/3) (eta P)^(2/3)
    4804
    """

    diameter: float
    rated_power: float
    efficiency: float = 0.8
    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    direction: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0]))
    #: this engine's own throttle control (a multi-engine airplane), multiplying ``throttle``
    throttle_control: str | None = None

    @property
    def disc_area(self) -> float:
        """The disc area A = pi d^2 / 4 [m^2]."""
        return np.pi * self.diameter**2 / 4.0

    def induced_velocity(self, u_axial, rho, throttle):
        """The induced velocity v_i at the disc [m/s].

        Parameters
        ----------
        u_axial, rho, throttle : array_like
            As for :meth:`thrust`.

        Returns
        -------
        ndarray
            v_i [m/s].
        """
        V = np.maximum(np.asarray(u_axial, dtype=float), 0.0)
        rho = np.asarray(rho, dtype=float)
        P = self.efficiency * self.rated_power * np.clip(throttle, 0.0, None) * rho / RHO0
        return momentum_induced_velocity(V, P / (2.0 * rho * self.disc_area))

    def thrust(self, u_axial, rho, throttle):
        """The thrust along the thrust line.

        Parameters
        ----------
        u_axial : array_like
            Air velocity along the thrust line [m/s].
        rho : array_like
            Air density [kg/m^3].
        throttle : array_like
            Throttle fraction (the aircraft's throttle times this engine's own).

        Returns
        -------
        ndarray
            Thrust [N].
        """
        from .engine.api import engine_thrust

        return engine_thrust(self, u_axial, rho, throttle)

    def pack_row(self, ctx) -> list[float]:
        """This engine's row of the engine's propulsion table (``engine/layout.py``).

        Parameters
        ----------
        ctx : flightdyn.engine.pack.PackContext
            The packing context (control indices).

        Returns
        -------
        list of float
        """
        from .engine import layout as L

        return [
            L.ENG_MOMENTUM,
            0.0,
            self.disc_area,
            self.rated_power,
            self.efficiency,
            *self.position,
            *self.direction,
            ctx.control_index("throttle"),
            _own_throttle_index(self, ctx),
        ]

    def power(self, u_axial, rho, throttle):
        """The power of the engine at this condition [W] (the ideal power eta P_shaft).

        Parameters
        ----------
        u_axial, rho, throttle : array_like
            As for :meth:`thrust`.

        Returns
        -------
        ndarray
            Power [W].
        """
        return self.efficiency * self.rated_power * np.clip(throttle, 0.0, None) * np.asarray(rho) / RHO0
