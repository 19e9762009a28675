"""Mass models: mass, centre of gravity, inertia tensor and its rate at each instant.

The engine asks a mass model for :class:`MassState` at time t.  Constant aircraft return
the same state with a zero inertia rate; morphing aircraft (moving masses, Grant's thesis)
return I(t) and dI/dt, which enter the moment equation M = I w_dot + I_dot w + w x (I w)
(Grant's thesis, eq. 2-46).

The inertia tensor is the positive one of rigid-body mechanics,
I = [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]],
with the products of inertia Ixy = sum m x y etc. (Etkin & Reid, *Dynamics of Flight*,
3rd ed., eq. 4.5,6).  A physically possible tensor is symmetric positive definite and its
principal moments obey the triangle inequalities I1 + I2 >= I3.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Protocol, runtime_checkable

import numpy as np


@dataclass(frozen=True)
class MassState:
    """The mass properties at one instant (SI, body axes).

    Parameters
    ----------
    mass : float
        Mass [kg].
    cg : ndarray
        (3,) centre of gravity [m], body axes, the same origin as the reference point.
    inertia : ndarray
        (3, 3) inertia tensor about the cg [kg m^2] (sign convention: module docstring).
    inertia_rate : ndarray
        (3, 3) its time derivative [kg m^2/s].
    inertia_inv : ndarray
        (3, 3) the inverse of ``inertia``.
    """

    mass: float
    cg: np.ndarray  # (3,) m, body axes, same origin as the reference point
    inertia: np.ndarray  # (3, 3) kg m^2 about the CG, body axes
    inertia_rate: np.ndarray  # (3, 3) kg m^2/s
    inertia_inv: np.ndarray  # (3, 3)


@runtime_checkable
class MassModel(Protocol):
    """What the engine asks of a mass model.

    ``state(t, config, config_rate)``: the mass state at time t in the configuration
    ``config`` (a mapping name -> value, SI) moving at ``config_rate``; rigid aircraft ignore
    the configuration.  Compiled models also answer ``pack(ctx) -> (MF, MI)``.

    ``time_varying`` and :meth:`inertia_sensitivity` are optional: a model that leaves one
    out has the default of :class:`MassModelBase` (read them with :func:`mass_member`), and
    the package's own models derive from that class.

    Attributes
    ----------
    time_varying : bool
        Whether the mass state changes with time or configuration (a linearisation then
        holds at a frozen instant).  Default False.
    """

    def state(self, t: float, config=None, config_rate=None) -> MassState:
        """The :class:`MassState` at time ``t`` [s] in the configuration ``config`` moving at ``config_rate``."""
        ...

    @property
    def time_varying(self) -> bool:
        """Whether the state depends on the time or the configuration."""
        ...

    def inertia_sensitivity(self, name: str, t: float) -> np.ndarray | None:
        """dI/d(name) [kg m^2 per unit of the configuration variable ``name``] at time t, for
        the inertia-rate column of a morphing rate in a linearisation; None where the model
        does not give it (the default: the linearisation then differences the engine's
        configuration rate)."""
        ...


class MassModelBase:
    """The defaults of the optional members of :class:`MassModel`."""

    time_varying: bool = False

    def inertia_sensitivity(self, name: str, t: float) -> np.ndarray | None:
        """None: the model does not give dI/d(configuration)."""
        return None


_DEFAULTS = MassModelBase()
_OPTIONAL = ("time_varying", "inertia_sensitivity")


def mass_member(model: Any, name: str) -> Any:
    """An optional member of a mass model, or its default where the model has none.

    Parameters
    ----------
    model : MassModel
        The mass model (a class answering only ``state`` is one).
    name : str
        ``'time_varying'`` or ``'inertia_sensitivity'``.

    Returns
    -------
    object
        ``model.<name>`` when the model has it, else the default of :class:`MassModelBase`
        (a method comes back bound, ready to call).

    Examples
    --------
    >>> m = ConstantMass(1000.0, (0, 0, 0), np.diag([1e3, 2e3, 3e3]))
    >>> mass_member(m, "time_varying"), mass_member(m, "inertia_sensitivity")("mu1", 0.0)
    (False, None)
    """
    if name not in _OPTIONAL:
        raise ValueError(f"{name!r} is not an optional member of the mass-model protocol ({', '.join(_OPTIONAL)})")
    return getattr(model, name) if hasattr(model, name) else getattr(_DEFAULTS, name)


def state_of(model, t: float, config=None, config_rate=None) -> MassState:
    """The state of a mass model, for models with and without a configuration.

    Parameters
    ----------
    model : MassModel
        The mass model.
    t : float
        Time [s].
    config, config_rate : mapping of str to float, optional
        The configuration [rad] and its rate [rad/s].

    Returns
    -------
    MassState
        ``model.state(t, config, config_rate)``; a model whose ``state`` takes the time only
        is asked without the configuration.
    """
    try:
        return model.state(t, config, config_rate)
    except TypeError:
        return model.state(t)


def inertia_tensor(Ixx, Iyy, Izz, Ixy=0.0, Ixz=0.0, Iyz=0.0) -> np.ndarray:
    """The 3x3 inertia tensor from the moments and products of inertia.

    Parameters
    ----------
    Ixx, Iyy, Izz : float
        Moments of inertia [kg m^2].
    Ixy, Ixz, Iyz : float, optional
        Products of inertia [kg m^2], Ixy = sum m x y etc. (sign convention: module docstring).

    Returns
    -------
    ndarray
        (3, 3) ``[[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]]``.

    Examples
    --------
    >>> from flightdyn.mass import inertia_tensor
    >>> inertia_tensor(1000.0, 4000.0, 4500.0, Ixy=10.0, Ixz=100.0, Iyz=5.0)
    array([[1000.,  -10., -100.],
           [ -10., 4000.,   -5.],
           [-100.,   -5., 4500.]])
    """
    return np.array([[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]], dtype=float)


def check_inertia(I: np.ndarray) -> str | None:
    """Whether a tensor is a physically possible inertia tensor.

    Parameters
    ----------
    I : array_like
        (3, 3) tensor [kg m^2].

    Returns
    -------
    str or None
        None if it is finite, symmetric, positive definite and its principal moments obey
        the triangle inequalities; else what it should be, in words.

    Examples
    --------
    >>> from flightdyn.mass import check_inertia, inertia_tensor
    >>> check_inertia(inertia_tensor(1000.0, 4000.0, 4500.0)) is None
    True
    >>> check_inertia(inertia_tensor(1000.0, 1000.0, 4500.0))
    'principal moments obeying the triangle inequality I1 + I2 >= I3 (got 1000 + 1000 < 4500 kg m^2)'
    """
    I = np.asarray(I, dtype=float)
    if I.shape != (3, 3) or not np.all(np.isfinite(I)):
        return "a finite 3x3 tensor"
    if not np.allclose(I, I.T):
        return "a symmetric tensor"
    ev = np.linalg.eigvalsh(I)
    if ev[0] <= 0:
        return f"a positive definite tensor (its principal moments are {np.round(ev, 6).tolist()} kg m^2)"
    tol = 1e-9 * ev[-1]
    if ev[0] + ev[1] < ev[2] - tol:
        return (
            f"principal moments obeying the triangle inequality I1 + I2 >= I3 "
            f"(got {ev[0]:.6g} + {ev[1]:.6g} < {ev[2]:.6g} kg m^2)"
        )
    return None


class ConstantMass(MassModelBase):
    """A rigid aircraft: fixed mass, cg and inertia tensor.

    Parameters
    ----------
    mass : float
        Mass [kg].
    cg : array_like
        (3,) centre of gravity [m], body axes.
    inertia : array_like
        (3, 3) inertia tensor about the cg [kg m^2] (:func:`inertia_tensor`).

    Examples
    --------
    >>> from flightdyn.mass import ConstantMass, inertia_tensor
    >>> m = ConstantMass(1200.0, [0.0, 0.0, 0.0], inertia_tensor(1400.0, 4000.0, 4800.0))
    >>> float(m.state(0.0).mass), m.time_varying
    (1200.0, False)
    """

    time_varying = False

    def __init__(self, mass: float, cg, inertia):
        I = np.asarray(inertia, dtype=float)
        self._state = MassState(
            float(mass), np.asarray(cg, dtype=float).reshape(3), I, np.zeros((3, 3)), np.linalg.inv(I)
        )

    def state(self, t: float, config=None, config_rate=None) -> MassState:
        """The mass state at an instant.

        Parameters
        ----------
        t : float
            Time [s].
        config : mapping of str to float, optional
            The configuration (morphing) variables by name [rad].
        config_rate : mapping of str to float, optional
            Their rates [rad/s].

        Returns
        -------
        MassState
            Mass, cg, inertia, inertia rate and the inverse inertia.
        """
        return self._state

    def pack(self, ctx):
        """The engine's flat arrays of this model (``engine/pack.py``, slots of ``engine/layout.py``).

        Parameters
        ----------
        ctx : flightdyn.engine.pack.PackContext
            The packing context (tables, configuration indices, the run's instants).

        Returns
        -------
        MF : ndarray
            The float parameters.
        MI : ndarray
            The integer parameters (the model's type code first).
        """
        from .engine import layout as L

        s = self._state
        MI = np.zeros(L.NMI, dtype=np.int64)
        MI[L.MI_TYPE] = L.MASS_CONSTANT
        return np.r_[s.mass, s.cg, s.inertia.ravel(), s.inertia_inv.ravel()], MI


class PrescribedInertia(MassModelBase):
    """Inertia given as functions of time, I(t) and dI/dt(t) (tests, scripted morphing).

    On the compiled engine the functions are sampled at the instants the integrator asks
    about (every RK4 stage time of the run, so the values are exact there) and interpolated
    linearly in between.

    Parameters
    ----------
    mass : float
        Mass [kg].
    cg : array_like
        (3,) centre of gravity [m], body axes.
    inertia : callable
        ``inertia(t) -> (3, 3)`` tensor about the cg [kg m^2].
    inertia_rate : callable, optional
        ``inertia_rate(t) -> (3, 3)`` [kg m^2/s]; a central difference of ``inertia`` (step
        1e-5 s) by default.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.mass import PrescribedInertia
    >>> m = PrescribedInertia(10.0, [0, 0, 0], lambda t: np.diag([1.0 + t, 2.0, 3.0]))
    >>> float(m.state(2.0).inertia[0, 0]), round(float(m.state(2.0).inertia_rate[0, 0]), 6)
    (3.0, 1.0)
    """

    time_varying = True

    def __init__(
        self,
        mass: float,
        cg,
        inertia: Callable[[float], np.ndarray],
        inertia_rate: Callable[[float], np.ndarray] | None = None,
    ):
        self.mass = float(mass)
        self.cg = np.asarray(cg, dtype=float).reshape(3)
        self._I = inertia
        h = 1e-5
        self._Idot = inertia_rate or (lambda t: (np.asarray(inertia(t + h)) - np.asarray(inertia(t - h))) / (2 * h))

    _table: tuple | None = None

    @classmethod
    def from_table(cls, mass: float, cg, times, inertia, inertia_rate=None) -> "PrescribedInertia":
        """I(t) from a table: linear between the knots, held outside.

        Packs for the compiled engine without calling Python per sample, so long runs start
        at once.

        Parameters
        ----------
        mass : float
            Mass [kg].
        cg : array_like
            (3,) centre of gravity [m].
        times : array_like
            (n,) strictly increasing knots [s], at least two.
        inertia : array_like
            (n, 3, 3) tensors at the knots [kg m^2].
        inertia_rate : array_like, optional
            (n, 3, 3) [kg m^2/s]; the table's own slope by default (central differences at
            the knots, :func:`numpy.gradient`).

        Returns
        -------
        PrescribedInertia

        Raises
        ------
        ValueError
            For fewer than two knots, knots not increasing, or values not finite.

        Examples
        --------
        >>> import numpy as np
        >>> from flightdyn.mass import PrescribedInertia
        >>> I = np.array([np.diag([1.0, 2.0, 3.0]), np.diag([2.0, 2.0, 3.0])])
        >>> m = PrescribedInertia.from_table(10.0, [0, 0, 0], [0.0, 1.0], I)
        >>> float(m.state(0.5).inertia[0, 0]), float(m.state(5.0).inertia[0, 0])
        (1.5, 2.0)
        """
        t = np.asarray(times, dtype=float).ravel()
        I = np.asarray(inertia, dtype=float).reshape(t.size, 3, 3)
        if t.size < 2 or np.any(np.diff(t) <= 0) or not (np.all(np.isfinite(t)) and np.all(np.isfinite(I))):
            raise ValueError("need at least two strictly increasing finite times and finite inertias")
        Id = (
            np.gradient(I, t, axis=0)
            if inertia_rate is None
            else np.asarray(inertia_rate, dtype=float).reshape(t.size, 3, 3)
        )
        from .engine.api import table_lookup

        vals = np.concatenate([I.reshape(t.size, 9), Id.reshape(t.size, 9)], axis=1)

        def at(tt, k):
            return table_lookup([t], vals, np.array([[float(tt)]]))[0, 9 * k : 9 * k + 9].reshape(3, 3)

        obj = cls(mass, cg, lambda tt: at(tt, 0), lambda tt: at(tt, 1))
        obj._table = (t, vals)
        return obj

    def state(self, t: float, config=None, config_rate=None) -> MassState:
        """The mass state at an instant.

        Parameters
        ----------
        t : float
            Time [s].
        config : mapping of str to float, optional
            The configuration (morphing) variables by name [rad].
        config_rate : mapping of str to float, optional
            Their rates [rad/s].

        Returns
        -------
        MassState
            Mass, cg, inertia, inertia rate and the inverse inertia.
        """
        I = np.asarray(self._I(t), dtype=float)
        return MassState(self.mass, self.cg, I, np.asarray(self._Idot(t), dtype=float), np.linalg.inv(I))

    def pack(self, ctx):
        """The engine's flat arrays of this model (``engine/pack.py``, slots of ``engine/layout.py``).

        Parameters
        ----------
        ctx : flightdyn.engine.pack.PackContext
            The packing context (tables, configuration indices, the run's instants).

        Returns
        -------
        MF : ndarray
            The float parameters.
        MI : ndarray
            The integer parameters (the model's type code first).
        """
        from .engine import layout as L
        from .engine.pack import NotCompilable

        if self._table is not None:
            MI = np.zeros(L.NMI, dtype=np.int64)
            MI[L.MI_TYPE] = L.MASS_TIME_TABLE
            MI[L.MI_TABLE] = ctx.tables.add([self._table[0]], self._table[1])
            return np.r_[self.mass, self.cg], MI
        if ctx.times is None:
            raise NotCompilable("a prescribed I(t) needs the instants of the run to be sampled at")
        t = np.unique(np.asarray(ctx.times, dtype=float))
        vals = np.array(
            [np.r_[np.asarray(self._I(ti), float).ravel(), np.asarray(self._Idot(ti), float).ravel()] for ti in t]
        )
        MI = np.zeros(L.NMI, dtype=np.int64)
        MI[L.MI_TYPE] = L.MASS_TIME_TABLE
        MI[L.MI_TABLE] = ctx.tables.add([t], vals)
        return np.r_[self.mass, self.cg], MI


@dataclass(frozen=True)
class JointRotation:
    """One rotation of a moving mass (a joint of a morphing wing).

    Parameters
    ----------
    pivot : tuple of 3 float
        A point of the joint's axis [m], body axes of the unmorphed airframe.
    axis : tuple of 3 float
        The direction of the axis (normalised where it is used).
    variable : str
        The configuration variable that turns the joint.
    gain : float, optional
        The rotation is ``gain`` times the variable [rad].
    """

    pivot: tuple[float, float, float]
    axis: tuple[float, float, float]
    variable: str
    gain: float = 1.0


@dataclass(frozen=True)
class PointMass:
    """A mass carried by a chain of joints.

    Parameters
    ----------
    mass : float
        Mass [kg].
    position : tuple of 3 float
        Its position [m], body axes of the unmorphed airframe.
    inertia : tuple, optional
        3x3 inertia about its own centre [kg m^2], in the segment's axes; zero by default.
    chain : tuple of JointRotation, optional
        The rotations that carry it, innermost first (an outboard wing section lists its
        elbow, then its shoulder).
    """

    mass: float
    position: tuple[float, float, float]
    inertia: tuple = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    chain: tuple[JointRotation, ...] = ()


class ConfigurationMass(MassModelBase):
    """Mass properties as a function of the configuration and its rate: a fixed part plus
    point masses moved by joint rotations (the moving wing sections of a morphing aircraft,
    Grant's thesis, eqs. 2-35 to 2-41).

    I(mu) is the sum of the fixed part's inertia, each mass's own inertia rotated with its
    segment (Q I Q^T) and the parallel-axis terms m (|d|^2 E - d d^T) about the cg;
    I_dot = dI/dmu mu_dot comes from the analytic rates of the positions and orientations.
    With ``cg_moves=False`` (the thesis's assumption) the cg stays where it is in the
    configuration ``reference_config`` and the inertia is taken about that point; with
    ``cg_moves=True`` the cg follows the masses (the equations of motion still treat the
    cg as the body's reference point and leave out the terms of its motion relative to the
    airframe, which are of the order of m_wing/m times the sweep acceleration).

    The equations are the compiled kernel :func:`flightdyn.engine.models.point_mass_state`.

    Parameters
    ----------
    fixed_mass : float
        Mass of the fixed part [kg].
    fixed_cg : array_like
        (3,) its centre of gravity [m].
    fixed_inertia : array_like
        (3, 3) its inertia about its own cg [kg m^2].
    masses : tuple of PointMass
        The moving masses.
    config_names : tuple of str
        The configuration variables, in the aircraft's order.
    cg_moves : bool, optional
        Whether the cg follows the masses (else it stays where it is in ``reference_config``).
    reference_config : dict, optional
        The configuration whose cg is kept when ``cg_moves`` is False; zeros by default.

    Raises
    ------
    ValueError
        If a joint turns with a variable that is not in ``config_names``.

    Examples
    --------
    >>> from flightdyn.mass import ConfigurationMass, JointRotation, PointMass
    >>> arm = PointMass(1.0, (0.0, 1.0, 0.0), chain=(JointRotation((0, 0, 0), (0, 0, 1), "mu"),))
    >>> m = ConfigurationMass(9.0, (0, 0, 0), [[1, 0, 0], [0, 1, 0], [0, 0, 1]], (arm,), ("mu",))
    >>> m.total_mass
    10.0
    >>> s = m.state(0.0, {"mu": 0.0})
    >>> [round(float(v), 3) for v in s.cg]             # the arm's 1 kg at y = 1 m
    [0.0, 0.1, 0.0]
    >>> round(float(s.inertia[2, 2]), 3)               # 1 + 9 * 0.1^2 + 1 * 0.9^2
    1.9
    """

    time_varying = True

    def __init__(
        self,
        fixed_mass: float,
        fixed_cg,
        fixed_inertia,
        masses: tuple[PointMass, ...],
        config_names: tuple[str, ...],
        cg_moves: bool = False,
        reference_config: dict | None = None,
    ):
        self.fixed_mass = float(fixed_mass)
        self.fixed_cg = np.asarray(fixed_cg, dtype=float).reshape(3)
        self.fixed_inertia = np.asarray(fixed_inertia, dtype=float).reshape(3, 3)
        self.masses = tuple(masses)
        self.config_names = tuple(config_names)
        self.cg_moves = bool(cg_moves)
        self.reference_config = dict(reference_config or {})
        for pm in self.masses:
            for j in pm.chain:
                if j.variable not in self.config_names:
                    raise ValueError(f"joint variable {j.variable!r} is not one of {self.config_names}")
        self._cg_ref = self._moving_cg(self.reference_config)

    @property
    def total_mass(self) -> float:
        """The fixed mass plus every moving mass [kg]."""
        return self.fixed_mass + sum(p.mass for p in self.masses)

    def _moving_cg(self, config) -> np.ndarray:
        saved, self.cg_moves = self.cg_moves, True
        self._cg_ref = np.zeros(3)
        try:
            return self.state(0.0, config).cg
        finally:
            self.cg_moves = saved

    def pack(self, ctx):
        """The engine's flat arrays of this model (``engine/pack.py``, slots of ``engine/layout.py``).

        Parameters
        ----------
        ctx : flightdyn.engine.pack.PackContext
            The packing context (tables, configuration indices, the run's instants).

        Returns
        -------
        MF : ndarray
            The float parameters.
        MI : ndarray
            The integer parameters (the model's type code first).
        """
        from .engine import layout as L

        MF = [self.fixed_mass, *self.fixed_cg, *self.fixed_inertia.ravel(), *self._cg_ref]
        for pm in self.masses:
            MF += [pm.mass, *pm.position, *np.asarray(pm.inertia, float).ravel(), len(pm.chain)]
            for j in pm.chain:
                ax = np.asarray(j.axis, float)
                ax = ax / np.linalg.norm(ax)
                MF += [*j.pivot, *ax, ctx.config_index(j.variable), j.gain]
        MI = np.zeros(L.NMI, dtype=np.int64)
        MI[L.MI_TYPE] = L.MASS_POINT_MASSES
        MI[L.MI_TABLE] = len(self.masses)
        MI[L.MI_CG_MOVES] = int(self.cg_moves)
        return np.asarray(MF, dtype=float), MI

    def state(self, t: float, config=None, config_rate=None) -> MassState:
        """The mass state at an instant.

        Parameters
        ----------
        t : float
            Time [s].
        config : mapping of str to float, optional
            The configuration (morphing) variables by name [rad].
        config_rate : mapping of str to float, optional
            Their rates [rad/s].

        Returns
        -------
        MassState
            Mass, cg, inertia, inertia rate and the inverse inertia.
        """
        from .engine.api import mass_state

        m, cg, I, Id, Ii = mass_state(self, t, config, config_rate, self.config_names)
        return MassState(float(m), cg, I, Id, Ii)
