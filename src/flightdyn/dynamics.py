"""Six-degree-of-freedom rigid-body equations of motion (flat, non-rotating earth).

State vector (13, with any leading batch shape), SI:

    x = [north, east, down,  u, v, w,  p, q, r,  q0, q1, q2, q3]

NED position of the CG [m]; inertial velocity in body axes [m/s]; body rates [rad/s];
unit quaternion NED -> body (scalar first).  Equations (Stevens & Lewis, 3rd ed., sec. 1.7;
the Navion report, eqs. 8-19; Grant's thesis, eq. 2-46 for the inertia-rate term):

    m (v_dot + w x v)           = F_aero + F_thrust + m C g_ned
    I w_dot + I_dot w + w x (I w) = M_aero + M_thrust         (moments about the CG)
    pos_dot = C^T v,   q_dot = 1/2 Omega(w) q

with C the earth->body DCM.  Aerodynamics see the air-relative velocity v - C wind_ned.
The alpha-dot that the aero model may use is solved exactly for models affine in
alpha-dot (two evaluations, then the fixed point of alpha_dot = f(alpha_dot)); it is the
rate of the air-relative angle of attack, gusts included, weighted by cos(beta)^2 so that it
stays bounded in a flat sideslip.

The equations are written once, as the compiled kernels of :mod:`flightdyn.engine.core`.
:func:`evaluate` runs them over any batch of states: all in compiled code for an aircraft
whose models pack into the engine's arrays (every bundled model), or with the aerodynamic
(and mass) model's own Python methods in the middle for a model written in Python.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

from . import atmosphere
from .aero.base import FlowState, aero_member
from .aircraft import Aircraft
from .frames import quat_normalize

STATE_NAMES = ("north", "east", "down", "u", "v", "w", "p", "q", "r", "q0", "q1", "q2", "q3")
IDX = {name: i for i, name in enumerate(STATE_NAMES)}
N_STATES = len(STATE_NAMES)


@dataclass(frozen=True)
class Environment:
    """Gravity, atmosphere and wind.  ``wind_ned`` is the velocity of the air mass [m/s]
    (a wind *from* the north is negative north component); ``gust(t, position_ned)`` adds a
    time- and place-dependent part.  ``turbulence``: continuous turbulence of MIL-F-8785C
    (:class:`flightdyn.turbulence.Turbulence`, realised by ``simulate`` at the start of each
    run, or a :class:`~flightdyn.turbulence.TurbulenceRecord`); a description that is not yet
    realised is not felt (trim and linearisation see the mean wind)."""

    gravity: float = atmosphere.G0
    wind_ned: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gust: Callable[[float, np.ndarray], np.ndarray] | None = None
    density: Callable = atmosphere.density
    speed_of_sound: Callable = atmosphere.speed_of_sound
    turbulence: object | None = None

    def wind(self, t: float, pos: np.ndarray) -> np.ndarray:
        w = np.asarray(self.wind_ned, dtype=float)
        if self.gust is not None:
            w = w + np.asarray(self.gust(t, pos), dtype=float)
        if self.turbulence is not None and getattr(self.turbulence, "realised", False):
            w = w + self.turbulence(t)  # type: ignore[operator]  # a realised turbulence.Turbulence
        return w


@dataclass(frozen=True)
class Evaluation:
    """Everything the right-hand side computed at one instant (body axes, SI)."""

    xdot: np.ndarray
    force: np.ndarray  # (..., 3) aero + thrust, N (no gravity)
    moment: np.ndarray  # (..., 3) about the CG, N m
    aero_force: np.ndarray
    aero_moment: np.ndarray
    thrust: np.ndarray  # (...,) N, total
    V: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    alpha_dot: np.ndarray
    qbar: np.ndarray
    mach: np.ndarray
    rho: np.ndarray
    nz: np.ndarray  # load factor along -z body
    ny: np.ndarray
    nx: np.ndarray
    coefficients: np.ndarray  # (..., 6) CX CY CZ Cl Cm Cn about the aero reference point


@dataclass(frozen=True)
class OneMinusCosineGust:
    """Discrete gust of the "1 - cosine" shape (MIL-F-8785C, sec. 3.7.2; also 14 CFR 23.341's
    gust shape): velocity amplitude ``amplitude`` [m/s] along the NED unit vector
    ``direction`` (of the air's motion; (0, 0, -1) is an up-gust), starting at ``start`` [s]
    and lasting ``duration`` [s]:  w(t) = A/2 (1 - cos(2 pi (t - t0)/T)) inside the gust.
    A time-domain gust felt at the CG: the airplane is assumed small against the gust length.
    """

    amplitude: float
    start: float
    duration: float
    direction: tuple[float, float, float] = (0.0, 0.0, -1.0)

    def __call__(self, t: float, pos) -> np.ndarray:
        tau = (t - self.start) / self.duration
        mag = 0.5 * self.amplitude * (1.0 - np.cos(2.0 * np.pi * tau)) if 0.0 <= tau <= 1.0 else 0.0
        return mag * np.asarray(self.direction, dtype=float)

    def rate(self, t: float) -> np.ndarray:
        """d/dt of the gust velocity (the gust depends on time only)."""
        tau = (t - self.start) / self.duration
        r = self.amplitude * np.pi / self.duration * np.sin(2.0 * np.pi * tau) if 0.0 <= tau <= 1.0 else 0.0
        return r * np.asarray(self.direction, dtype=float)


_PACKS: dict = {}  # (id(aircraft), id(env), t) -> (aircraft, env, Packed | None)


def packed_for(aircraft: Aircraft, env: "Environment", t: float = 0.0):
    """The aircraft packed for the compiled engine (cached), or None if a model is Python."""
    from .engine.pack import NotCompilable, pack_aircraft
    from .mass import PrescribedInertia

    cache = _PACKS
    timed = isinstance(aircraft.mass, PrescribedInertia)
    key = (id(aircraft), id(env), float(t) if timed else None)
    hit = cache.get(key)
    if hit is not None and hit[0] is aircraft and hit[1] is env:
        return hit[2]
    try:
        packed = pack_aircraft(aircraft, env, times=np.array([float(t)]))
    except NotCompilable:
        packed = None
    if len(cache) > 64:
        cache.clear()
    cache[key] = (aircraft, env, packed)
    return packed


def input_arrays(aircraft, shape, controls, config, config_rate):
    """The engine's input arrays (N, ...) of named controls and configuration values, each a
    number or an array broadcastable to ``shape``: U in the order of ``aircraft.controls``
    (zero where not given), CF and CR in the order of ``aircraft.configuration`` (default
    value, not moving, where not given)."""
    N = int(np.prod(shape)) if shape else 1

    def column(value):
        v = np.asarray(value, dtype=float)
        # a number or one value per point as they are (the trim's residual: some ten calls a
        # trim, where broadcasting each column cost more than the kernel)
        return v if v.ndim == 0 or v.shape == (N,) == shape else np.broadcast_to(v, shape).reshape(N)

    cn = tuple(aircraft.controls)
    U = np.zeros((N, len(cn)))
    for j, n in enumerate(cn):
        if n in controls:
            U[:, j] = column(controls[n])
    specs = getattr(aircraft, "configuration", {}) or {}
    gn = tuple(specs)
    CF = np.zeros((N, len(gn)))
    CR = np.zeros((N, len(gn)))
    for j, n in enumerate(gn):
        CF[:, j] = column((config or {}).get(n, specs[n].default))
        CR[:, j] = column((config_rate or {}).get(n, 0.0))
    return U, CF, CR


def evaluate(
    t: float,
    x,
    controls: Mapping[str, object],
    aircraft: Aircraft,
    env: Environment = Environment(),
    *,
    config: Mapping[str, object] | None = None,
    config_rate: Mapping[str, object] | None = None,
) -> Evaluation:
    """Forces, moments and the state derivative at (t, x) with control values ``controls``.

    Batched: ``x`` of shape (..., 13) with control (and configuration) arrays broadcastable
    to (...) gives every output with that leading shape.  ``config``/``config_rate``: the
    configuration variables of a morphing aircraft (name -> value, rate), default: each
    variable's default value, not moving.  Controls are used as given (not clipped).
    """
    from .engine import layout as L

    ac = aircraft
    x = np.asarray(x, dtype=float)
    shape = x.shape[:-1]
    X = np.ascontiguousarray(x.reshape(-1, 13))
    controls = dict(controls or {})
    U, CF, CR = input_arrays(ac, shape, controls, config, config_rate)
    XD, OUT = evaluate_points(t, X, U, CF, CR, ac, env, controls, config, config_rate)

    def f(k, n=None):
        v = OUT[:, k] if n is None else OUT[:, k : k + n]
        return v.reshape(shape + (() if n is None else (n,)))

    return Evaluation(
        xdot=XD.reshape(shape + (13,)),
        force=f(L.OUT_F, 3),
        moment=f(L.OUT_M, 3),
        aero_force=f(L.OUT_FA, 3),
        aero_moment=f(L.OUT_MA, 3),
        thrust=f(L.OUT_THRUST),
        V=f(L.OUT_V),
        alpha=f(L.OUT_ALPHA),
        beta=f(L.OUT_BETA),
        alpha_dot=f(L.OUT_ALPHA_DOT),
        qbar=f(L.OUT_QBAR),
        mach=f(L.OUT_MACH),
        rho=f(L.OUT_RHO),
        nz=f(L.OUT_NZ),
        ny=f(L.OUT_NY),
        nx=f(L.OUT_NX),
        coefficients=f(L.OUT_CO, 6),
    )


def evaluate_points(t, X, U, CF, CR, aircraft, env, controls=None, config=None, config_rate=None):
    """The state derivatives and the engine's outputs at N points, from the input arrays.

    What :func:`evaluate` computes, from the arrays of :func:`input_arrays`, for callers that
    hold them (the trim's residual, evaluated some ten times a trim, where the named result
    costs more than the kernel).

    Parameters
    ----------
    t : float
        Time [s].
    X : ndarray
        States, (N, 13), C-contiguous.
    U : ndarray
        Control values, (N, number of controls), in the order of ``aircraft.controls``.
    CF, CR : ndarray
        Configuration variables and their rates, (N, number of variables), in the order of
        ``aircraft.configuration``.
    aircraft : Aircraft
    env : Environment
    controls, config, config_rate : mapping, optional
        The same values by name: what a model written in Python receives, and the names of
        ``config`` checked against the aircraft's variables.

    Returns
    -------
    XD : ndarray
        (N, 13) state derivatives.
    OUT : ndarray
        (N, layout.NOUT) outputs (``flightdyn.engine.layout.OUT_*``).
    """
    from .engine import layout as L

    N = X.shape[0]
    packed = packed_for(aircraft, env, t)
    if packed is not None and config:
        unknown = [k for k in config if k not in packed.config_names]
        if unknown:
            from .errors import InputError

            raise InputError(
                field="config",
                value=unknown[0],
                expected=f"a configuration variable of {aircraft.name} "
                f"({', '.join(packed.config_names) or 'it declares none'})",
            )
    XD = np.empty((N, 13))
    OUT = np.empty((N, L.NOUT))
    if packed is not None:
        from .engine.core import evaluate_batch

        evaluate_batch(np.full(N, float(t)), X, U, CF, CR, packed.M, False, XD, OUT, np.empty_like(U))
    else:
        _evaluate_python(t, X, U, CF, CR, dict(controls or {}), config, config_rate, aircraft, env, XD, OUT)
    return XD, OUT


def _evaluate_python(t, X, U, CF, CR, controls, config, config_rate, ac, env, XD, OUT):
    """The engine's kernels with a Python aerodynamic (or mass, or atmosphere) model in the middle."""
    from .engine import layout as L
    from .engine.core import air_batch, assemble_batch
    from .engine.pack import NotCompilable, PackContext

    N = X.shape[0]
    pos = X[:, 0:3]
    WN = np.ascontiguousarray(np.broadcast_to(np.asarray(env.wind(t, pos), dtype=float), (N, 3)))
    A = np.empty((N, 18))
    air_batch(X, WN, A)
    if env.gust is not None:
        rate = getattr(env.gust, "rate", None)
        if rate is not None:
            DW = np.broadcast_to(np.asarray(rate(t), dtype=float), (N, 3))
        else:  # d/dt wind(t, pos(t)) along the path (central difference)
            C = A[:, 9:18].reshape(N, 3, 3)
            vned = np.einsum("nji,nj->ni", C, X[:, 3:6])
            h = 1e-4
            DW = (
                np.broadcast_to(np.asarray(env.gust(t + h, pos + h * vned), float), (N, 3))
                - np.broadcast_to(np.asarray(env.gust(t - h, pos - h * vned), float), (N, 3))
            ) / (2 * h)
    else:
        DW = np.zeros((N, 3))
    if env.turbulence is not None and getattr(env.turbulence, "realised", False):
        DW = DW + env.turbulence.rate(t)
    DW = np.ascontiguousarray(DW, dtype=float)
    h = -X[:, 2]
    rho = np.ascontiguousarray(np.broadcast_to(np.asarray(env.density(h), dtype=float), (N,)))
    asound = np.ascontiguousarray(np.broadcast_to(np.asarray(env.speed_of_sound(h), dtype=float), (N,)))
    specs = getattr(ac, "configuration", {}) or {}
    cfg = {n: CF[:, j] for j, n in enumerate(specs)} if specs else dict(config or {})
    flow = FlowState(
        V=A[:, 3],
        alpha=A[:, 4],
        beta=A[:, 5],
        p=X[:, 6],
        q=X[:, 7],
        r=X[:, 8],
        alpha_dot=0.0,
        beta_dot=0.0,
        mach=A[:, 3] / asound,
        rho=rho,
        config=cfg,
    )
    ctl = {
        k: np.broadcast_to(np.asarray(v, dtype=float), (N,)) if not isinstance(v, Mapping) else v
        for k, v in controls.items()
    }
    co = np.zeros((N, L.NAERO_OUT))
    co[:, :6] = np.broadcast_to(ac.aero.coefficients(flow, ctl).as_array(), (N, 6))
    uses_ad = bool(aero_member(ac.aero, "uses_alpha_dot"))
    dco = np.zeros((N, L.NAERO_OUT))
    if uses_ad:
        from dataclasses import replace

        dco[:, :6] = (
            np.broadcast_to(ac.aero.coefficients(replace(flow, alpha_dot=1.0), ctl).as_array(), (N, 6)) - co[:, :6]
        )
    ctx = PackContext(control_names=tuple(ac.controls), config_names=tuple(specs), times=np.array([float(t)]))
    MS = np.empty((N, L.NMS))
    try:
        from .engine.models import mass_batch

        MF, MI = ac.mass.pack(ctx)
        TG, TI, TV = ctx.tables.arrays()
        mass_batch(
            np.ascontiguousarray(MF, float),
            np.ascontiguousarray(MI, np.int64),
            TG,
            TI,
            TV,
            np.full(N, float(t)),
            CF,
            CR,
            MS,
        )
    except (AttributeError, NotCompilable):
        from .mass import state_of

        ms = state_of(ac.mass, t, config, config_rate)
        MS[:] = np.r_[ms.mass, ms.cg, np.ravel(ms.inertia), np.ravel(ms.inertia_rate), np.ravel(ms.inertia_inv)]
    E = np.array([e.pack_row(ctx) for e in ac.propulsion], dtype=float).reshape(len(ac.propulsion), L.NE)
    r = ac.reference
    REF = np.array([r.area, r.span, r.chord, *r.point], dtype=float)
    assemble_batch(
        X, A, co, dco, uses_ad, REF, MS, E, np.ascontiguousarray(U), rho, asound, DW, float(env.gravity), XD, OUT
    )


def state_derivative(t: float, x, controls, aircraft: Aircraft, env: Environment = Environment(), **kw) -> np.ndarray:
    """dx/dt of the 13-state model (see module docstring)."""
    return evaluate(t, x, controls, aircraft, env, **kw).xdot


def initial_state(
    *, north=0.0, east=0.0, altitude=0.0, u=0.0, v=0.0, w=0.0, p=0.0, q=0.0, r=0.0, phi=0.0, theta=0.0, psi=0.0
) -> np.ndarray:
    """Assemble a state vector from readable quantities (Euler angles in rad)."""
    from .frames import euler_to_quat

    return np.concatenate([[north, east, -altitude, u, v, w, p, q, r], euler_to_quat(phi, theta, psi)])


def normalize_state(x: np.ndarray) -> np.ndarray:
    """Renormalise the quaternion part of a state (after each integration step)."""
    x = np.array(x, dtype=float, copy=True)
    x[..., 9:13] = quat_normalize(x[..., 9:13])
    return x
