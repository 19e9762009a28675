"""Numerical linearisation of the nonlinear 6-DOF model about a trim.

:func:`linearize` gives a :class:`StateSpace` (A, B, C, D with named states, inputs and
outputs, SI) in the reduced states of small-disturbance theory (u, w, q, theta | v, p, r,
phi, psi, or with flow angles), by central differences of the exact nonlinear model in
those coordinates, one batched call of the engine; a time-varying mass model is linearised
at a frozen instant (Grant's thesis, eqs. 2-62 to 2-66).  The method, the step sizes and
the coupling measures are in docs/analysis.md, "Linearisation".
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from ..aircraft import Aircraft
from ..dynamics import Environment, evaluate
from ..errors import InputError
from ..frames import euler_to_quat, quat_to_euler

VELOCITY_CHOICES = {
    "body": ("u", "w", "v"),
    "angles": ("u", "alpha", "beta"),
    "wind": ("V", "alpha", "beta"),
}
LONGITUDINAL = ("u", "V", "w", "alpha", "q", "theta", "north", "altitude")
LATERAL = ("v", "beta", "p", "r", "phi", "psi", "east")
LONGITUDINAL_INPUTS = ("elevator", "stabilizer", "elevon_sym", "throttle", "flap")
EXTRA_OUTPUTS = ("V", "alpha", "beta", "nx", "ny", "nz", "gamma")
UNITS = {
    "u": "m/s",
    "v": "m/s",
    "w": "m/s",
    "V": "m/s",
    "alpha": "rad",
    "beta": "rad",
    "q": "rad/s",
    "p": "rad/s",
    "r": "rad/s",
    "theta": "rad",
    "phi": "rad",
    "psi": "rad",
    "north": "m",
    "east": "m",
    "altitude": "m",
    "nx": "1",
    "ny": "1",
    "nz": "1",
    "gamma": "rad",
}
DEFAULT_STEP = 1e-5


def state_names(velocity: str = "body", position: bool = False, heading: bool = True) -> tuple[str, ...]:
    """The reduced state names: the longitudinal block first, then the lateral-directional one.

    Parameters
    ----------
    velocity : {'body', 'angles', 'wind'}, optional
        u, w | v (body-axis inertial velocity); u, alpha | beta (forward speed and flow
        angles, Grant's thesis, Tables 3-4 and 3-6); V, alpha | beta (airspeed and flow
        angles).
    position : bool, optional
        Add altitude, north | east.
    heading : bool, optional
        Keep psi.

    Returns
    -------
    tuple of str

    Raises
    ------
    flightdyn.errors.InputError
        For another ``velocity``.

    Examples
    --------
    >>> from flightdyn.analysis.linearize import state_names
    >>> state_names()
    ('u', 'w', 'q', 'theta', 'v', 'p', 'r', 'phi', 'psi')
    >>> state_names("wind", position=True, heading=False)
    ('V', 'alpha', 'q', 'theta', 'altitude', 'north', 'beta', 'p', 'r', 'phi', 'east')
    """
    if velocity not in VELOCITY_CHOICES:
        raise InputError(field="velocity", value=velocity, expected=" or ".join(repr(v) for v in VELOCITY_CHOICES))
    a, b, c = VELOCITY_CHOICES[velocity]
    names = [a, b, "q", "theta"] + (["altitude", "north"] if position else [])
    names += [c, "p", "r", "phi"] + (["psi"] if heading else []) + (["east"] if position else [])
    return tuple(names)


@dataclass(frozen=True)
class StateSpace:
    """A linear model x_dot = A x + B u, y = C x + D u in perturbations about ``x0``, ``u0`` (SI units).

    Parameters
    ----------
    A, B, C, D : ndarray
        (n, n), (n, m), (p, n), (p, m).
    states, inputs, outputs : tuple of str
        The names of the rows and columns (:meth:`to_dict` gives their units).
    x0 : ndarray
        (n,) the operating point of the states (SI).
    u0 : ndarray
        (m,) the operating point of the inputs.
    t : float, optional
        The instant of a time-varying mass model [s].
    time_varying : bool, optional
        Whether the mass model is time-varying (linearised at the frozen instant ``t``).
    step : float, optional
        The relative finite-difference step.
    condition : str, optional
        The trim condition (``'level'``, ``'turn'``, ...).
    speed : float, optional
        The trim airspeed [m/s].
    meta : dict, optional
        The trim residual and the aircraft's name.

    Examples
    --------
    >>> from flightdyn.io.files import load_aircraft
    >>> from flightdyn.analysis.linearize import linearize
    >>> from flightdyn.analysis.trim import trim
    >>> ac = load_aircraft("navion-textbook")
    >>> ss = linearize(ac, trim(ac, 53.6448, 0.0))
    >>> ss.longitudinal().states, ss.lateral().inputs
    (('u', 'w', 'q', 'theta'), ('aileron', 'rudder'))
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    x0: np.ndarray
    u0: np.ndarray
    t: float = 0.0
    time_varying: bool = False
    step: float = DEFAULT_STEP
    condition: str = ""
    speed: float = float("nan")
    meta: dict = field(default_factory=dict, compare=False)

    # -- structure --------------------------------------------------------------------
    def index(self, name: str) -> int:
        """The row of a state; an unknown name is an :class:`~flightdyn.errors.InputError`."""
        try:
            return self.states.index(name)
        except ValueError:
            raise InputError(field="state", value=name, expected=f"one of {', '.join(self.states)}") from None

    @property
    def longitudinal_states(self) -> tuple[str, ...]:
        """The longitudinal states of the model (u, V, w, alpha, q, theta, north, altitude)."""
        return tuple(s for s in self.states if s in LONGITUDINAL)

    @property
    def lateral_states(self) -> tuple[str, ...]:
        """The lateral-directional states (v, beta, p, r, phi, psi, east)."""
        return tuple(s for s in self.states if s in LATERAL)

    @property
    def longitudinal_inputs(self) -> tuple[str, ...]:
        """The longitudinal inputs (elevator, stabilizer, elevon_sym, throttle, flap)."""
        return tuple(i for i in self.inputs if i in LONGITUDINAL_INPUTS)

    @property
    def lateral_inputs(self) -> tuple[str, ...]:
        """The other inputs (aileron, rudder, ...)."""
        return tuple(i for i in self.inputs if i not in LONGITUDINAL_INPUTS)

    def coupling(self) -> dict[str, float]:
        """The size of the longitudinal <-> lateral coupling blocks.

        Returns
        -------
        dict of str to float
            ``A_lon_lat``: the Frobenius norm of the rows of the longitudinal states in the
            columns of the lateral ones, relative to ||A||_F; ``A_lat_lon`` the other way;
            ``B_lon_lat``, ``B_lat_lon`` likewise relative to ||B||_F.  ``norm``: the largest
            of the four; a symmetric aircraft in straight flight gives zero to numerical
            precision.
        """
        L = [self.states.index(s) for s in self.longitudinal_states]
        X = [self.states.index(s) for s in self.lateral_states]
        Li = [self.inputs.index(s) for s in self.longitudinal_inputs]
        Xi = [self.inputs.index(s) for s in self.lateral_inputs]
        nA = max(np.linalg.norm(self.A), 1e-300)
        nB = max(np.linalg.norm(self.B), 1e-300)

        def blk(M, r, c, n):
            return float(np.linalg.norm(M[np.ix_(r, c)]) / n) if r and c else 0.0

        out = {
            "A_lon_lat": blk(self.A, L, X, nA),
            "A_lat_lon": blk(self.A, X, L, nA),
            "B_lon_lat": blk(self.B, L, Xi, nB),
            "B_lat_lon": blk(self.B, X, Li, nB),
        }
        out["norm"] = max(out.values())
        return out

    @property
    def decoupled(self) -> bool:
        """True when the coupling norm is below 1e-7 (round-off of the finite differences)."""
        return self.coupling()["norm"] < 1e-7

    def subsystem(self, states: Sequence[str], inputs: Sequence[str] | None = None) -> "StateSpace":
        """The model restricted to some states and inputs.

        Parameters
        ----------
        states : sequence of str
            The states kept, in this order.
        inputs : sequence of str, optional
            The inputs kept; all by default.

        Returns
        -------
        StateSpace
            Its outputs are those states (C the identity, D zero).

        Raises
        ------
        flightdyn.errors.InputError
            For an unknown state or input.
        """
        si = [self.index(s) for s in states]
        inputs = tuple(self.inputs if inputs is None else inputs)
        for i in inputs:
            if i not in self.inputs:
                raise InputError(field="input", value=i, expected=f"one of {', '.join(self.inputs)}")
        ui = [self.inputs.index(i) for i in inputs]
        n = len(si)
        return StateSpace(
            A=self.A[np.ix_(si, si)],
            B=self.B[np.ix_(si, ui)],
            C=np.eye(n),
            D=np.zeros((n, len(ui))),
            states=tuple(states),
            inputs=inputs,
            outputs=tuple(states),
            x0=self.x0[si],
            u0=self.u0[ui],
            t=self.t,
            time_varying=self.time_varying,
            step=self.step,
            condition=self.condition,
            speed=self.speed,
            meta=dict(self.meta),
        )

    def longitudinal(self) -> "StateSpace":
        """The longitudinal subsystem (:attr:`longitudinal_states`, :attr:`longitudinal_inputs`)."""
        return self.subsystem(self.longitudinal_states, self.longitudinal_inputs)

    def lateral(self) -> "StateSpace":
        """The lateral-directional subsystem (:attr:`lateral_states`, :attr:`lateral_inputs`)."""
        return self.subsystem(self.lateral_states, self.lateral_inputs)

    def select(self, name: str) -> "StateSpace":
        """A subsystem by name.

        Parameters
        ----------
        name : {'full', 'longitudinal', 'lateral'}
            ``'full'`` is this model.

        Returns
        -------
        StateSpace

        Raises
        ------
        flightdyn.errors.InputError
            For another name.
        """
        if name == "full":
            return self
        if name in ("longitudinal", "lateral"):
            return getattr(self, name)()
        from ..errors import InputError

        raise InputError(field="subsystem", value=name, expected="full, longitudinal or lateral")

    def to_dict(self) -> dict:
        """The model as JSON writes it (SI, ``flightdyn linearize --json``).

        Returns
        -------
        dict
            ``states``, ``inputs``, ``outputs``, ``units``, ``A``, ``B``, ``C``, ``D``,
            ``x0``, ``u0``, ``coupling``, ``decoupled``, ``t``, ``time_varying``, ``step``,
            ``condition``, ``method``.
        """
        return {
            "states": list(self.states),
            "inputs": list(self.inputs),
            "outputs": list(self.outputs),
            "units": {
                n: UNITS.get(n, "1" if n == "throttle" else "rad/s" if n.endswith("_rate") else "rad")
                for n in (*self.states, *self.inputs, *self.outputs)
            },
            "A": self.A.tolist(),
            "B": self.B.tolist(),
            "C": self.C.tolist(),
            "D": self.D.tolist(),
            "x0": dict(zip(self.states, self.x0.tolist())),
            "u0": dict(zip(self.inputs, self.u0.tolist())),
            "coupling": self.coupling(),
            "decoupled": self.decoupled,
            "t": self.t,
            "time_varying": self.time_varying,
            "step": self.step,
            "condition": self.condition,
            "method": "central differences, h_j = step * max(1, |z_j|)",
        }

    # -- bridge to python-control --------------------------------------------------------
    def to_control(self):
        """This model as a python-control state space, with its signal names.

        Returns
        -------
        control.StateSpace
            Continuous-time system with the same ``A``, ``B``, ``C``, ``D`` (perturbations
            about ``x0``, ``u0``, SI units) and ``states``, ``inputs``, ``outputs`` as its
            state, input and output labels.  The trim point is not part of a
            ``control.StateSpace``; keep ``x0`` and ``u0`` from this object.

        Notes
        -----
        python-control is imported here, not when flightdyn is imported (it is slow to
        import).  Designs then use it directly, e.g. ``control.lqr(ss.to_control(), Q, R)``;
        :func:`flightdyn.analysis.control_design.lqr` wraps that with names, weights by
        Bryson's rule and integral action.

        Examples
        --------
        >>> import numpy as np
        >>> from flightdyn.analysis.linearize import StateSpace
        >>> ss = StateSpace(A=np.array([[0.0, 1.0], [0.0, 0.0]]), B=np.array([[0.0], [1.0]]),
        ...                 C=np.eye(2), D=np.zeros((2, 1)), states=("h", "hdot"), inputs=("a",),
        ...                 outputs=("h", "hdot"), x0=np.zeros(2), u0=np.zeros(1))
        >>> sys = ss.to_control()
        >>> sys.state_labels, sys.input_labels
        (['h', 'hdot'], ['a'])
        """
        import control

        return control.ss(
            self.A,
            self.B,
            self.C,
            self.D,
            states=list(self.states),
            inputs=list(self.inputs),
            outputs=list(self.outputs),
        )

    @classmethod
    def from_control(cls, sys, x0=None, u0=None, **fields) -> "StateSpace":
        """A :class:`StateSpace` from a continuous-time python-control state space.

        Parameters
        ----------
        sys : control.StateSpace
            Continuous-time system (``dt = 0``); its state, input and output labels become
            ``states``, ``inputs``, ``outputs``.
        x0, u0 : array_like, optional
            Operating point (SI) the perturbation model is about, one value per state and
            per input; default zeros.
        **fields
            Other :class:`StateSpace` fields to set (``t``, ``time_varying``, ``step``,
            ``condition``, ``speed``, ``meta``).

        Returns
        -------
        StateSpace

        Raises
        ------
        flightdyn.errors.InputError
            ``sys`` is not a continuous-time ``control.StateSpace``, or ``x0``/``u0`` have
            the wrong length or are not finite.

        Examples
        --------
        >>> import control
        >>> from flightdyn.analysis.linearize import StateSpace
        >>> sys = control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]], states=["q"], inputs=["elevator"], outputs=["q"])
        >>> StateSpace.from_control(sys, x0=[0.0], u0=[0.02]).u0.tolist()
        [0.02]
        """
        import control

        if not isinstance(sys, control.StateSpace):
            raise InputError(
                field="sys",
                value=type(sys).__name__,
                expected="a control.StateSpace (convert a transfer function with control.ss)",
            )
        if control.isdtime(sys, strict=True):
            raise InputError(field="sys.dt", value=sys.dt, expected="a continuous-time system (dt = 0)")
        A = np.array(sys.A, dtype=float, ndmin=2)
        n, m = A.shape[0], sys.ninputs
        B = np.array(sys.B, dtype=float).reshape(n, m)
        C = np.array(sys.C, dtype=float).reshape(sys.noutputs, n)
        D = np.array(sys.D, dtype=float).reshape(sys.noutputs, m)

        def point(v, size, name):
            v = np.zeros(size) if v is None else np.array(v, dtype=float).reshape(-1)
            if v.shape != (size,) or not np.all(np.isfinite(v)):
                raise InputError(
                    field=name,
                    value=v.tolist(),
                    expected=f"{size} finite values (SI), one per {'state' if name == 'x0' else 'input'}",
                )
            return v

        return cls(
            A=A,
            B=B,
            C=C,
            D=D,
            states=tuple(sys.state_labels),
            inputs=tuple(sys.input_labels),
            outputs=tuple(sys.output_labels),
            x0=point(x0, n, "x0"),
            u0=point(u0, m, "u0"),
            **fields,
        )


# -- the map between reduced and engine states ---------------------------------------------
def _to_engine(Z: np.ndarray, names: Sequence[str], fixed: dict, env: Environment, t: float) -> np.ndarray:
    """Reduced states (N, n) -> 13-state vectors (N, 13).  ``fixed`` supplies the trim value
    of anything not in ``names``."""
    g = {n: Z[:, i] for i, n in enumerate(names)}
    get = lambda n: g[n] if n in g else np.full(len(Z), fixed[n])  # noqa: E731
    phi, theta, psi = get("phi"), get("theta"), get("psi")
    quat = euler_to_quat(phi, theta, psi)
    north, east, alt = get("north"), get("east"), get("altitude")
    pos = np.stack([north, east, -alt], axis=-1)
    if "w" in g or "v" in g:  # velocity='body': inertial u, v, w
        vel = np.stack([get("u"), get("v"), get("w")], axis=-1)
    else:
        # flow angles are air-relative: build the air velocity, then add the wind
        alpha, beta = get("alpha"), get("beta")
        wind = _wind_body(quat, pos, env, t)
        cb = np.cos(beta)
        if "V" in g:
            V = get("V")
        else:  # velocity='angles': inertial forward u
            V = (get("u") - wind[:, 0]) / (np.cos(alpha) * cb)
        va = np.stack([V * np.cos(alpha) * cb, V * np.sin(beta), V * np.sin(alpha) * cb], axis=-1)
        vel = va + wind
    rates = np.stack([get("p"), get("q"), get("r")], axis=-1)
    return np.concatenate([pos, vel, rates, quat], axis=-1)


def _wind_body(quat, pos, env: Environment, t: float) -> np.ndarray:
    from ..frames import quat_to_dcm

    C = quat_to_dcm(quat)
    wn = (
        np.array([env.wind(t, p) for p in pos])
        if env.gust is not None
        else np.broadcast_to(np.asarray(env.wind_ned, float), pos.shape)
    )
    return np.einsum("...ij,...j->...i", C, wn)


def _from_engine(x: np.ndarray, names: Sequence[str], env: Environment, t: float) -> np.ndarray:
    """13-state vectors (N, 13) -> reduced states (N, n)."""
    phi, theta, psi = quat_to_euler(x[:, 9:13])
    va = x[:, 3:6] - _wind_body(x[:, 9:13], x[:, 0:3], env, t)
    V = np.linalg.norm(va, axis=1)
    vals = {
        "north": x[:, 0],
        "east": x[:, 1],
        "altitude": -x[:, 2],
        "u": x[:, 3],
        "v": x[:, 4],
        "w": x[:, 5],
        "p": x[:, 6],
        "q": x[:, 7],
        "r": x[:, 8],
        "phi": phi,
        "theta": theta,
        "psi": psi,
        "V": V,
        "alpha": np.arctan2(va[:, 2], va[:, 0]),
        "beta": np.arcsin(np.clip(va[:, 1] / V, -1, 1)),
    }
    return np.stack([vals[n] for n in names], axis=-1)


def _rates(x: np.ndarray, ev, names: Sequence[str], env: Environment, t: float) -> tuple[np.ndarray, dict]:
    """Exact reduced-state derivatives from the engine's x_dot (N, n); also flow quantities."""
    xd = ev.xdot
    phi, theta, _ = quat_to_euler(x[:, 9:13])
    p, q, r = x[:, 6], x[:, 7], x[:, 8]
    sf, cf, ct, tt = np.sin(phi), np.cos(phi), np.cos(theta), np.tan(theta)
    # Euler kinematics (Grant's thesis, eq. 2-53); singular at theta = +/-90 deg
    phid = p + (q * sf + r * cf) * tt
    thetad = q * cf - r * sf
    psid = (q * sf + r * cf) / ct
    # air-relative acceleration in body axes for a steady NED wind (as in dynamics.py)
    wind_b = _wind_body(x[:, 9:13], x[:, 0:3], env, t)
    va = x[:, 3:6] - wind_b
    vad = xd[:, 3:6] + np.cross(x[:, 6:9], wind_b)
    ua, vv, wa = va[:, 0], va[:, 1], va[:, 2]
    V = np.linalg.norm(va, axis=1)
    Vd = np.einsum("ij,ij->i", va, vad) / V
    alphad = (ua * vad[:, 2] - wa * vad[:, 0]) / (ua * ua + wa * wa)
    betad = (vad[:, 1] * V - vv * Vd) / (V * np.sqrt(ua * ua + wa * wa))
    d = {
        "north": xd[:, 0],
        "east": xd[:, 1],
        "altitude": -xd[:, 2],
        "u": xd[:, 3],
        "v": xd[:, 4],
        "w": xd[:, 5],
        "p": xd[:, 6],
        "q": xd[:, 7],
        "r": xd[:, 8],
        "phi": phid,
        "theta": thetad,
        "psi": psid,
        "V": Vd,
        "alpha": alphad,
        "beta": betad,
    }
    vi = x[:, 3:6]
    Vi = np.linalg.norm(vi, axis=1)
    gamma = np.arcsin(np.clip(-xd[:, 2] / np.where(Vi > 0, Vi, 1.0), -1, 1))
    out = {
        "V": V,
        "alpha": np.arctan2(wa, ua),
        "beta": np.arcsin(np.clip(vv / V, -1, 1)),
        "nx": ev.nx,
        "ny": ev.ny,
        "nz": ev.nz,
        "gamma": gamma,
    }
    return np.stack([d[n] for n in names], axis=-1), out


def linearize(
    aircraft: Aircraft,
    trim,
    *,
    velocity: str = "body",
    position: bool = False,
    heading: bool = True,
    inputs: Sequence[str] | None = None,
    outputs: Sequence[str] | None = None,
    t: float = 0.0,
    env: Environment | None = None,
    step: float = DEFAULT_STEP,
    morphing: Sequence[str] = (),
) -> StateSpace:
    """Linearise an aircraft about a trim (docs/analysis.md, "Linearisation").

    A = df/dz, B = df/du, C = dy/dz, D = dy/du by central differences with steps
    h_j = step max(1, |z_j|) (SI), all 2 (n + m) perturbed states in one batched call of the
    engine; the alpha-dot dependence is solved exactly, so A and B are the explicit-form
    matrices of the textbooks (with the Z_wdot and M_wdot terms).

    The configuration variables named in ``morphing`` become *states* driven by their rates:
    each adds a state ``name`` (integrator, ``name_dot = name_rate``) and an input
    ``name_rate``.  The A columns of such a state are the aerodynamic effect of the
    configuration (finite differences); the B column of its rate is 1 in its own row and,
    when the mass model offers ``inertia_sensitivity(name, t) -> dI/d(name)``, the
    inertia-rate term -I^-1 (dI/d(name)) omega0 in the p, q, r rows (Grant's thesis, eqs. 2-62 to
    2-64 with I_dot = dI/d(name) * rate); without it that term is taken as zero, which is
    exact about a trim with no angular velocity.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
    trim : flightdyn.analysis.trim.TrimResult or mapping
        The operating point: a trim result, or a mapping with ``state`` (13-vector),
        ``controls`` and optionally ``config``, ``condition``, ``environment``.
    velocity : {'body', 'angles', 'wind'}, optional
        The velocity states (:func:`state_names`).
    position : bool, optional
        Add altitude, north, east.
    heading : bool, optional
        Keep psi.
    inputs : sequence of str, optional
        The controls to use; all the aircraft's by default.  Configuration (morphing)
        variables of the trim's ``config`` may be named too, giving the B columns of the
        configuration.
    outputs : sequence of str, optional
        Output names from the states and V, alpha, beta, nx, ny, nz, gamma; the states by
        default.
    t : float, optional
        The instant of a time-varying mass model [s].
    env : flightdyn.dynamics.Environment, optional
        The environment; the trim's by default.
    step : float, optional
        The relative finite-difference step, between 0 and 0.1 (default 1e-5, near the
        optimum (3 eps)^(1/3) of a central difference).
    morphing : sequence of str, optional
        Configuration variables made states.

    Returns
    -------
    StateSpace

    Raises
    ------
    flightdyn.errors.InputError
        For a trim state that is not a finite 13-vector, a bad step, an unknown input,
        output or velocity choice.

    Examples
    --------
    >>> from flightdyn.io.files import load_aircraft
    >>> from flightdyn.analysis.linearize import linearize
    >>> from flightdyn.analysis.trim import trim
    >>> ac = load_aircraft("navion-textbook")
    >>> ss = linearize(ac, trim(ac, 53.6448, 0.0))
    >>> ss.states
    ('u', 'w', 'q', 'theta', 'v', 'p', 'r', 'phi', 'psi')
    >>> ss.decoupled
    True
    >>> linearize(ac, trim(ac, 53.6448, 0.0), velocity="wind", outputs=["nz"]).outputs
    ('nz',)
    """
    if isinstance(trim, Mapping):
        x_trim = np.asarray(trim["state"], float)
        ctrl0 = dict(trim["controls"])
        config0 = dict(trim.get("config") or {})
        condition, speed = str(trim.get("condition", "")), float("nan")
        env = env or trim.get("environment") or Environment()
    else:
        x_trim = np.asarray(trim.state, float)
        ctrl0 = dict(trim.controls)
        config0 = dict(getattr(trim, "config", None) or {})
        condition, speed = trim.condition, trim.speed
        env = env or getattr(trim, "environment", None) or Environment()
    if x_trim.shape != (13,) or not np.all(np.isfinite(x_trim)):
        raise InputError(field="trim.state", value=x_trim.shape, expected="a finite 13-state vector")
    if not (np.isfinite(step) and 0 < step < 0.1):
        raise InputError(field="step", value=step, expected="a relative step between 0 and 0.1 (default 1e-5)")
    names = state_names(velocity, position, heading)
    n_phys = len(names)
    ctrl0.pop("__config__", None)
    morphing = tuple(morphing)
    for k in morphing:
        if k not in config0:
            raise InputError(
                field="morphing",
                value=k,
                expected=f"a configuration variable of the trim ({', '.join(config0) or 'none: trim with config='})",
            )
    names = names + morphing
    inputs = tuple(aircraft.controls if inputs is None else inputs)
    for i in inputs:
        if i not in aircraft.controls and i not in config0:
            raise InputError(
                field="inputs",
                value=i,
                expected=f"a control of {aircraft.name} "
                f"({', '.join(aircraft.controls)}) or a "
                f"configuration variable of the trim "
                f"({', '.join(config0) or 'none'})",
            )
    if set(inputs) & set(morphing):
        raise InputError(
            field="inputs",
            value=sorted(set(inputs) & set(morphing)),
            expected="configuration variables either as inputs or as morphing states, not both",
        )
    outputs = tuple(names if outputs is None else outputs)
    for o in outputs:
        if o not in names and o not in EXTRA_OUTPUTS:
            raise InputError(
                field="outputs", value=o, expected=f"a state ({', '.join(names)}) or one of {', '.join(EXTRA_OUTPUTS)}"
            )
    all_names = ("north", "east", "altitude", "u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "V", "alpha", "beta")
    fixed = dict(zip(all_names, _from_engine(x_trim[None, :], all_names, env, t)[0]))
    fixed.update({k: float(config0[k]) for k in morphing})
    z0 = np.array([fixed[n] for n in names])
    u0 = np.array([ctrl0[i] if i in ctrl0 else config0.get(i, 0.0) for i in inputs], dtype=float)
    n, m = len(names), len(inputs)
    hz = step * np.maximum(1.0, np.abs(z0))
    hu = step * np.maximum(1.0, np.abs(u0))
    # batch: row 0 the trim, then +/- each state, then +/- each input
    N = 1 + 2 * n + 2 * m
    Z = np.repeat(z0[None, :], N, axis=0)
    Z[1 : 1 + n] += np.diag(hz)
    Z[1 + n : 1 + 2 * n] -= np.diag(hz)
    U = np.repeat(u0[None, :], N, axis=0)
    o = 1 + 2 * n
    # an input at a limit (throttle 0, a surface at its stop) gets a one-sided difference
    # inside the limit: a central one would straddle the clip and halve the derivative
    lo_u = np.array([aircraft.controls[i].min if i in aircraft.controls else -np.inf for i in inputs])
    hi_u = np.array([aircraft.controls[i].max if i in aircraft.controls else np.inf for i in inputs])
    up = np.where(u0 + hu > hi_u, 0.0, hu)
    dn = np.where(u0 - hu < lo_u, 0.0, hu)
    if m:
        U[o : o + m] += np.diag(up)
        U[o + m : o + 2 * m] -= np.diag(dn)
    X = _to_engine(Z[:, :n_phys], names[:n_phys], fixed, env, t)
    controls = {c: np.full(N, float(v)) for c, v in ctrl0.items()}
    config = {k: np.full(N, float(v)) for k, v in config0.items()}
    for j, i in enumerate(inputs):
        if i in config0 and i not in aircraft.controls:
            config[i] = U[:, j]
        else:
            controls[i] = U[:, j]
    for k, name in enumerate(morphing):
        config[name] = Z[:, n_phys + k]
    ev = evaluate(t, X, controls, aircraft, env, config=config or None)
    F, flow = _rates(X, ev, names[:n_phys], env, t)
    if morphing:  # d(config)/dt = its rate input (analytic)
        F = np.concatenate([F, np.zeros((N, len(morphing)))], axis=1)
    Y = np.stack([Z[:, names.index(o)] if o in names else flow[o] for o in outputs], axis=-1)
    A = ((F[1 : 1 + n] - F[1 + n : 1 + 2 * n]) / (2 * hz)[:, None]).T
    B = ((F[o : o + m] - F[o + m : o + 2 * m]) / (up + dn)[:, None]).T if m else np.zeros((n, 0))
    C = ((Y[1 : 1 + n] - Y[1 + n : 1 + 2 * n]) / (2 * hz)[:, None]).T
    D = ((Y[o : o + m] - Y[o + m : o + 2 * m]) / (up + dn)[:, None]).T if m else np.zeros((len(outputs), 0))
    mass = aircraft.mass
    if morphing:
        Bm = np.zeros((n, len(morphing)))
        Dm = np.zeros((len(outputs), len(morphing)))
        from ..mass import mass_member, state_of

        sensitivity = mass_member(mass, "inertia_sensitivity")
        ms = state_of(mass, t, config0)
        w0 = x_trim[6:9]
        rows = [names.index(r) for r in ("p", "q", "r")]
        for k, name in enumerate(morphing):
            Bm[n_phys + k, k] = 1.0
            dI = sensitivity(name, t)
            if dI is not None:
                Bm[rows, k] = -ms.inertia_inv @ (np.asarray(dI, float) @ w0)
            elif name in (getattr(aircraft, "configuration", None) or {}):
                # the engine's mass model sees the configuration rate (I_dot = dI/dmu mu_dot):
                # the same term by a central difference in the rate
                hr = 1e-3
                xd = [
                    evaluate(t, x_trim, ctrl0, aircraft, env, config=config0, config_rate={name: sgn * hr}).xdot
                    for sgn in (1.0, -1.0)
                ]
                Bm[rows, k] = (xd[0][6:9] - xd[1][6:9]) / (2 * hr)
        B = np.concatenate([B, Bm], axis=1)
        D = np.concatenate([D, Dm], axis=1)
        inputs = inputs + tuple(f"{k}_rate" for k in morphing)
        u0 = np.concatenate([u0, np.zeros(len(morphing))])
    from ..mass import mass_member

    tv = bool(mass_member(mass, "time_varying"))
    return StateSpace(
        A=A,
        B=B,
        C=C,
        D=D,
        states=names,
        inputs=inputs,
        outputs=outputs,
        x0=z0,
        u0=u0,
        t=float(t),
        time_varying=tv,
        step=step,
        condition=condition,
        speed=speed,
        meta={"trim_residual": F[0].tolist(), "aircraft": aircraft.name},
    )


def inertia_rate_terms(aircraft: Aircraft, omega0=(0.0, 0.0, 0.0), t: float = 0.0) -> np.ndarray:
    """The analytic d(omega_dot)/d(omega) of the inertial terms, -I^-1 (I_dot + [w0 x] I - [(I w0) x]).

    Grant's thesis, eqs. 2-62/2-63 solved for p_dot, q_dot, r_dot as in eq. 2-64; with w0 = 0
    it is -I^-1 I_dot.  Aerodynamic damping is not included.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
    omega0 : array_like, optional
        (3,) body rates of the operating point [rad/s].
    t : float, optional
        The instant of the mass model [s].

    Returns
    -------
    ndarray
        (3, 3) [1/s].

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.analysis.linearize import inertia_rate_terms
    >>> J = inertia_rate_terms(fd.load_aircraft("navion"), omega0=(0.0, 0.0, 0.1))
    >>> round(float(J[1, 0]), 4)                  # pitch from roll in a yaw rate: (Izz - Ixx) r / Iyy
    0.0704
    """
    ms = aircraft.mass.state(t)
    w0 = np.asarray(omega0, float)

    def skew(a):
        return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])

    return -ms.inertia_inv @ (ms.inertia_rate + skew(w0) @ ms.inertia - skew(ms.inertia @ w0))
