"""Mass models: mass, centre of gravity, inertia tensor and its rate at each instant.

The engine asks a mass model for :class:`MassState` at time t.  Constant aircraft return
the same state with a zero inertia rate; morphing aircraft (moving masses, Grant's thesis)
return I(t) and dI/dt, which enter the moment equation M = I w_dot + I_dot w + w x (I w)
(Grant's thesis, eq. 2-46).

The inertia tensor is the positive one of rigid-body mechanics,
    I = [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]]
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
    mass: float
    cg: np.ndarray            # (3,) m, body axes, same origin as the reference point
    inertia: np.ndarray       # (3, 3) kg m^2 about the CG, body axes
    inertia_rate: np.ndarray  # (3, 3) kg m^2/s
    inertia_inv: np.ndarray   # (3, 3)


@runtime_checkable
class MassModel(Protocol):
    """``state(t, config, config_rate)``: the mass state at time t in the configuration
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

    def state(self, t: float, config=None, config_rate=None) -> MassState: ...

    @property
    def time_varying(self) -> bool: ...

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
    """``model.state(t, config, config_rate)``; a user model written against the older
    protocol ``state(t)`` is asked without the configuration."""
    try:
        return model.state(t, config, config_rate)
    except TypeError:
        return model.state(t)


def inertia_tensor(Ixx, Iyy, Izz, Ixy=0.0, Ixz=0.0, Iyz=0.0) -> np.ndarray:
    """Assemble the 3x3 tensor from moments and products of inertia (sign convention above)."""
    return np.array([[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]], dtype=float)


def check_inertia(I: np.ndarray) -> str | None:
    """None if ``I`` is a physically possible inertia tensor, else the reason it is not."""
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
        return (f"principal moments obeying the triangle inequality I1 + I2 >= I3 "
                f"(got {ev[0]:.6g} + {ev[1]:.6g} < {ev[2]:.6g} kg m^2)")
    return None


class ConstantMass(MassModelBase):
    """A rigid aircraft: fixed mass, CG and inertia tensor."""

    time_varying = False

    def __init__(self, mass: float, cg, inertia):
        I = np.asarray(inertia, dtype=float)
        self._state = MassState(float(mass), np.asarray(cg, dtype=float).reshape(3), I,
                                np.zeros((3, 3)), np.linalg.inv(I))

    def state(self, t: float, config=None, config_rate=None) -> MassState:
        return self._state

    def pack(self, ctx):
        from .engine import layout as L
        s = self._state
        MI = np.zeros(L.NMI, dtype=np.int64)
        MI[L.MI_TYPE] = L.MASS_CONSTANT
        return np.r_[s.mass, s.cg, s.inertia.ravel(), s.inertia_inv.ravel()], MI


class PrescribedInertia(MassModelBase):
    """Inertia given as functions of time, I(t) and dI/dt(t) (tests, scripted morphing).

    ``inertia_rate`` defaults to a central difference of ``inertia`` (step 1e-5 s).  On the
    compiled engine the functions are sampled at the instants the integrator asks about
    (every RK4 stage time of the run, so the values are exact there) and interpolated
    linearly in between.
    """

    time_varying = True

    def __init__(self, mass: float, cg, inertia: Callable[[float], np.ndarray],
                 inertia_rate: Callable[[float], np.ndarray] | None = None):
        self.mass = float(mass)
        self.cg = np.asarray(cg, dtype=float).reshape(3)
        self._I = inertia
        h = 1e-5
        self._Idot = inertia_rate or (lambda t: (np.asarray(inertia(t + h)) - np.asarray(inertia(t - h))) / (2 * h))

    _table: tuple | None = None

    @classmethod
    def from_table(cls, mass: float, cg, times, inertia, inertia_rate=None) -> "PrescribedInertia":
        """I(t) tabulated at ``times`` [s] (inertia: (n, 3, 3) kg m^2), linear in between and
        held outside; ``inertia_rate`` (n, 3, 3) defaults to the table's own slope (central
        differences at the knots, :func:`numpy.gradient`).  Packs for the compiled engine
        without calling Python per sample, so long runs start at once."""
        t = np.asarray(times, dtype=float).ravel()
        I = np.asarray(inertia, dtype=float).reshape(t.size, 3, 3)
        if t.size < 2 or np.any(np.diff(t) <= 0) or not (np.all(np.isfinite(t)) and np.all(np.isfinite(I))):
            raise ValueError("need at least two strictly increasing finite times and finite inertias")
        Id = np.gradient(I, t, axis=0) if inertia_rate is None else \
            np.asarray(inertia_rate, dtype=float).reshape(t.size, 3, 3)
        from .engine.api import table_lookup
        vals = np.concatenate([I.reshape(t.size, 9), Id.reshape(t.size, 9)], axis=1)

        def at(tt, k):
            return table_lookup([t], vals, np.array([[float(tt)]]))[0, 9 * k:9 * k + 9].reshape(3, 3)

        obj = cls(mass, cg, lambda tt: at(tt, 0), lambda tt: at(tt, 1))
        obj._table = (t, vals)
        return obj

    def state(self, t: float, config=None, config_rate=None) -> MassState:
        I = np.asarray(self._I(t), dtype=float)
        return MassState(self.mass, self.cg, I, np.asarray(self._Idot(t), dtype=float), np.linalg.inv(I))

    def pack(self, ctx):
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
        vals = np.array([np.r_[np.asarray(self._I(ti), float).ravel(), np.asarray(self._Idot(ti), float).ravel()]
                         for ti in t])
        MI = np.zeros(L.NMI, dtype=np.int64)
        MI[L.MI_TYPE] = L.MASS_TIME_TABLE
        MI[L.MI_TABLE] = ctx.tables.add([t], vals)
        return np.r_[self.mass, self.cg], MI


@dataclass(frozen=True)
class JointRotation:
    """One rotation of a moving mass: about the unit ``axis`` through ``pivot`` (body axes of
    the unmorphed airframe, m) by ``gain`` times the configuration variable ``variable`` [rad]."""

    pivot: tuple[float, float, float]
    axis: tuple[float, float, float]
    variable: str
    gain: float = 1.0


@dataclass(frozen=True)
class PointMass:
    """A mass [kg] at ``position`` (unmorphed airframe, m) with its own inertia about its own
    centre (3x3, kg m^2, in the segment's axes), carried by ``chain`` (rotations applied
    innermost first: an outboard wing section lists its elbow, then its shoulder)."""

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
    """

    time_varying = True

    def __init__(self, fixed_mass: float, fixed_cg, fixed_inertia, masses: tuple[PointMass, ...],
                 config_names: tuple[str, ...], cg_moves: bool = False, reference_config: dict | None = None):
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
        return self.fixed_mass + sum(p.mass for p in self.masses)

    def _moving_cg(self, config) -> np.ndarray:
        saved, self.cg_moves = self.cg_moves, True
        self._cg_ref = np.zeros(3)
        try:
            return self.state(0.0, config).cg
        finally:
            self.cg_moves = saved

    def pack(self, ctx):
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
        from .engine.api import mass_state
        m, cg, I, Id, Ii = mass_state(self, t, config, config_rate, self.config_names)
        return MassState(float(m), cg, I, Id, Ii)
