"""State-feedback design (LQR) on the linearised model, with optional integral action.

:func:`lqr` designs the gain of u = u0 - K_x (x - x0) - K_i xi on named states and inputs
of a :class:`~flightdyn.analysis.linearize.StateSpace`, each integrator adding the state
xi_dot = setpoint - measure, with weights by Bryson's rule (:func:`bryson`) unless given;
the :class:`LQRDesign` it returns flies as a controller block
(:meth:`LQRDesign.controller_spec`).  The problem, the weights and the checks are in
docs/analysis.md, "Designing a controller (LQR)".
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from ..errors import InputError
from .linearize import UNITS, StateSpace

#: Default largest acceptable deviation per unit (SI) for Bryson's rule: 1 m/s of speed,
#: 5 deg of angle, 5 deg/s of rate, 5 m of position, 0.1 of throttle.
DEFAULT_MAX: dict[str, float] = {"m/s": 1.0, "rad": math.radians(5.0), "rad/s": math.radians(5.0), "m": 5.0, "1": 0.1}
#: Default limit of an integrator state: the measure's limit held for this long (s).
DEFAULT_INTEGRAL_TIME = 5.0
#: Prefix of the name of an integrator state: the integral of ``altitude`` is ``integral_altitude``.
INTEGRAL_PREFIX = "integral_"

_STAB_TOL = 1e-9  # relative rank tolerance of the controllability staircase
_MARGINAL = 1e-9  # Re(lambda) >= -_MARGINAL * max(1, ||A||) counts as not stable


def unit(name: str) -> str:
    """The SI unit of a state or input name (as in :meth:`StateSpace.to_dict`).

    Parameters
    ----------
    name : str

    Returns
    -------
    str
        The state's unit; throttle ``'1'``, ``*_rate`` inputs ``'rad/s'``, surfaces ``'rad'``.

    Examples
    --------
    >>> from flightdyn.analysis.control_design import unit
    >>> unit("altitude"), unit("throttle"), unit("elevator")
    ('m', '1', 'rad')
    """
    if name in UNITS:
        return UNITS[name]
    return "1" if name == "throttle" else "rad/s" if name.endswith("_rate") else "rad"


def bryson(max_acceptable: Mapping[str, float]) -> dict[str, float]:
    """Diagonal weights by Bryson's rule: ``weight = 1 / max_acceptable**2``.

    Parameters
    ----------
    max_acceptable : mapping of str to float
        Largest acceptable value of each state, integrator (``integral_<measure>``) or input,
        SI units (m/s, rad, rad/s, m; throttle as a fraction).

    Returns
    -------
    dict of str to float
        The weights, for ``Q`` or ``R`` of :func:`lqr`.

    Raises
    ------
    flightdyn.errors.InputError
        A limit that is not a finite positive number.

    References
    ----------
    A. E. Bryson and Y.-C. Ho, *Applied Optimal Control*, Hemisphere, 1975, sec. 5.4.

    Examples
    --------
    >>> from flightdyn.analysis.control_design import bryson
    >>> bryson({"altitude": 2.0, "elevator": 0.05})
    {'altitude': 0.25, 'elevator': 400.0}
    """
    out = {}
    for k, v in dict(max_acceptable).items():
        try:
            x = float(v)
        except (TypeError, ValueError):
            x = float("nan")
        if not (math.isfinite(x) and x > 0):
            raise InputError(
                field=f"max_acceptable.{k}", value=v, expected="a finite positive largest acceptable value (SI)"
            )
        out[str(k)] = (1.0 / x) ** 2
    return out


def _default_weight(name: str, integrators: Sequence[str]) -> float:
    if name.startswith(INTEGRAL_PREFIX) and name[len(INTEGRAL_PREFIX) :] in integrators:
        mx = DEFAULT_MAX.get(unit(name[len(INTEGRAL_PREFIX) :]), 1.0) * DEFAULT_INTEGRAL_TIME
    else:
        mx = DEFAULT_MAX.get(unit(name), 1.0)
    return (1.0 / mx) ** 2


@dataclass(frozen=True, eq=False)
class LQRDesign:
    """A state-feedback gain from :func:`lqr` and what it was designed on.

    Attributes
    ----------
    K : ndarray, shape (n_inputs, n_states + n_integrators)
        Gain on ``[x - x0; xi]``: ``u = u0 - K [x - x0; xi]``.
    states, inputs : tuple of str
        The design's states (columns of ``K_x``) and inputs (rows of ``K``).
    integrators : tuple of str
        The measure of each integrator state (columns of ``K_i``), ``xi_dot = setpoint - measure``.
    setpoints : tuple of float
        Setpoint of each integrator (SI); the trim value unless given.
    closed_loop_eigenvalues : ndarray of complex
        Eigenvalues of ``A_a - B_a K``, sorted by real part (slowest last).
    P : ndarray
        Stabilising solution of the algebraic Riccati equation of the augmented system.
    Q, R : ndarray
        The weights used.
    A, B : ndarray
        The augmented design matrices ``A_a``, ``B_a``.
    x0, u0 : ndarray
        Trim values of ``states`` and ``inputs`` (SI).
    """

    K: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    integrators: tuple[str, ...]
    setpoints: tuple[float, ...]
    closed_loop_eigenvalues: np.ndarray
    P: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    A: np.ndarray
    B: np.ndarray
    x0: np.ndarray
    u0: np.ndarray

    @property
    def augmented_states(self) -> tuple[str, ...]:
        """``states`` then ``integral_<measure>`` for each integrator (the columns of ``K``)."""
        return self.states + tuple(INTEGRAL_PREFIX + m for m in self.integrators)

    @property
    def K_x(self) -> np.ndarray:
        """The state-feedback part of ``K`` (n_inputs x n_states)."""
        return self.K[:, : len(self.states)]

    @property
    def K_i(self) -> np.ndarray:
        """The integrator part of ``K`` (n_inputs x n_integrators)."""
        return self.K[:, len(self.states) :]

    def control(self, x, xi=()) -> np.ndarray:
        """The control law ``u = u0 - K_x (x - x0) - K_i xi``.

        Parameters
        ----------
        x : array_like
            Full values of ``states`` (SI).
        xi : array_like, optional
            The integrator states.

        Returns
        -------
        ndarray
            The inputs (SI), unsaturated: the actuator limits are the simulator's.
        """
        z = np.concatenate([np.asarray(x, float) - self.x0, np.asarray(xi, float).reshape(-1)])
        return self.u0 - self.K @ z

    def controller_spec(self) -> dict[str, Any]:
        """The ``controllers:`` entry of a scenario file for this design.

        Returns
        -------
        dict
            ``{"type": "state_feedback", "states": [...], "controls": [...], "K": [[...]],
            "integrators": [{"measure": ..., "setpoint": ...}]}`` with ``K`` in SI units
            (rows: controls; columns: states then integrators) and setpoints in SI.  The law
            it stands for is ``u = u0 - K_x (x - x0) - K_i xi``, ``xi_dot = setpoint - measure``
            about the trim the design was made at.
        """
        return {
            "type": "state_feedback",
            "states": list(self.states),
            "controls": list(self.inputs),
            "K": self.K.tolist(),
            "integrators": [{"measure": m, "setpoint": float(s)} for m, s in zip(self.integrators, self.setpoints)],
        }

    def to_dict(self) -> dict[str, Any]:
        """The design as JSON writes it (lists and floats; eigenvalues as ``[re, im]``).

        Returns
        -------
        dict
            ``states``, ``inputs``, ``integrators``, ``augmented_states``, ``K``, ``P``,
            ``Q``, ``R``, ``closed_loop_eigenvalues``, ``x0``, ``u0``, ``units``, ``law``,
            ``controller``.
        """
        return {
            "states": list(self.states),
            "inputs": list(self.inputs),
            "integrators": [{"measure": m, "setpoint": float(s)} for m, s in zip(self.integrators, self.setpoints)],
            "augmented_states": list(self.augmented_states),
            "K": self.K.tolist(),
            "P": self.P.tolist(),
            "Q": self.Q.tolist(),
            "R": self.R.tolist(),
            "closed_loop_eigenvalues": [[float(e.real), float(e.imag)] for e in self.closed_loop_eigenvalues],
            "x0": dict(zip(self.states, self.x0.tolist())),
            "u0": dict(zip(self.inputs, self.u0.tolist())),
            "units": {n: unit(n) for n in (*self.states, *self.inputs)},
            "law": "u = u0 - K [x - x0; xi], xi_dot = setpoint - measure",
            "controller": self.controller_spec(),
        }


# -- argument checks -----------------------------------------------------------------------
def _names(given, available: Sequence[str], field: str) -> tuple[str, ...]:
    names = tuple(available if given is None else ([given] if isinstance(given, str) else given))
    if not names:
        raise InputError(field=field, value=list(names), expected=f"at least one of {', '.join(available)}")
    for nm in names:
        if nm not in available:
            raise InputError(field=field, value=nm, expected=f"one of {', '.join(available)}")
    dup = sorted({nm for nm in names if names.count(nm) > 1})
    if dup:
        raise InputError(field=field, value=dup, expected="each name once")
    return names


def _integrators(spec, states: tuple[str, ...], x0: np.ndarray, all_states: Sequence[str]):
    if spec is None:
        return (), ()
    if isinstance(spec, (str, Mapping)):
        spec = [spec]
    measures, setpoints = [], []
    for k, item in enumerate(spec):
        where = f"integrators[{k}]"
        if isinstance(item, str):
            item = {"measure": item}
        if not isinstance(item, Mapping) or "measure" not in item:
            raise InputError(field=where, value=item, expected="a mapping with 'measure' (and optionally 'setpoint')")
        extra = sorted(set(item) - {"measure", "setpoint"})
        if extra:
            raise InputError(
                field=f"{where}.{extra[0]}", value=item[extra[0]], expected="only 'measure' and 'setpoint'"
            )
        m = item["measure"]
        if m not in states:
            hint = " (it is a state of the model: add it to states=)" if m in all_states else ""
            raise InputError(
                field=f"{where}.measure", value=m, expected=f"a state of the design: one of {', '.join(states)}{hint}"
            )
        if m in measures:
            raise InputError(field=f"{where}.measure", value=m, expected="each measure integrated once")
        sp = item.get("setpoint")
        sp = float(x0[states.index(m)]) if sp is None else sp
        try:
            spf = float(sp)
        except (TypeError, ValueError):
            spf = float("nan")
        if not math.isfinite(spf):
            raise InputError(field=f"{where}.setpoint", value=sp, expected=f"a finite number in {unit(m)} (SI)")
        measures.append(m)
        setpoints.append(spf)
    return tuple(measures), tuple(setpoints)


def _weights(W, names: tuple[str, ...], field: str, definite: bool, defaults) -> np.ndarray:
    n = len(names)
    kind = "positive definite" if definite else "positive semidefinite"
    if W is None:
        W = {}
    if isinstance(W, Mapping):
        M = np.zeros((n, n))
        for k, v in W.items():
            if k not in names:
                raise InputError(field=f"{field}.{k}", value=v, expected=f"a weight of one of {', '.join(names)}")
        for i, nm in enumerate(names):
            v = W.get(nm, defaults(nm))
            try:
                x = float(v)
            except (TypeError, ValueError):
                x = float("nan")
            ok = math.isfinite(x) and (x > 0 if definite else x >= 0)
            if not ok:
                raise InputError(
                    field=f"{field}.{nm}",
                    value=v,
                    expected=f"a finite {'positive' if definite else 'non-negative'} weight "
                    f"(Bryson's rule: 1 / max_acceptable^2)",
                )
            M[i, i] = x
        return M
    try:
        M = np.array(W, dtype=float)
    except (TypeError, ValueError):
        raise InputError(field=field, value=W, expected=f"a mapping name -> weight or a {n}x{n} matrix") from None
    if M.shape != (n, n):
        raise InputError(field=field, value=f"shape {M.shape}", expected=f"a {n}x{n} matrix over {', '.join(names)}")
    if not np.all(np.isfinite(M)):
        raise InputError(field=field, value=M.tolist(), expected="finite weights")
    scale = max(np.abs(M).max(), 1e-300)
    if np.abs(M - M.T).max() > 1e-10 * scale:
        raise InputError(field=field, value=M.tolist(), expected=f"a symmetric {kind} matrix")
    M = 0.5 * (M + M.T)
    lo = float(np.linalg.eigvalsh(M).min())
    if (lo <= 1e-12 * scale) if definite else (lo < -1e-10 * scale):
        raise InputError(
            field=field, value=M.tolist(), expected=f"a symmetric {kind} matrix (smallest eigenvalue {lo:.3g})"
        )
    return M


def _describe(vec: np.ndarray, names: Sequence[str]) -> str:
    mag = np.abs(vec)
    mag = mag / max(mag.max(), 1e-300)
    order = np.argsort(-mag)
    return ", ".join(names[i] for i in order if mag[i] > 0.1) or names[order[0]]


def _uncontrollable_unstable(A: np.ndarray, B: np.ndarray, names: Sequence[str]) -> list[tuple[complex, str]]:
    """Eigenvalues with Re >= 0 of the uncontrollable part of (A, B), each with the states
    its eigenvector lives in (controllability staircase on an orthonormal basis)."""
    n = A.shape[0]
    tol = _STAB_TOL * max(1.0, np.linalg.norm(A, 2), np.linalg.norm(B, 2))
    U, s, _ = np.linalg.svd(B, full_matrices=True)
    r = int(np.sum(s > tol))
    V = U[:, :r]
    while 0 < V.shape[1] < n:
        W = A @ V
        W -= V @ (V.T @ W)
        W -= V @ (V.T @ W)  # re-orthogonalise
        Uw, sw, _ = np.linalg.svd(W, full_matrices=False)
        k = int(np.sum(sw > tol))
        if k == 0:
            break
        V = np.linalg.qr(np.hstack([V, Uw[:, :k]]))[0]
    if V.shape[1] >= n:
        return []
    Vu = np.linalg.svd(V, full_matrices=True)[0][:, V.shape[1] :] if V.shape[1] else np.eye(n)
    Au = Vu.T @ A @ Vu
    lam, vec = np.linalg.eig(Au)
    marg = _MARGINAL * max(1.0, np.linalg.norm(A, 2))
    out = []
    for i in np.argsort(-lam.real):
        if lam[i].real >= -marg:
            out.append((complex(lam[i]), _describe(Vu @ vec[:, i], names)))
    return out


def _fmt(lam: complex) -> str:
    return f"{lam.real:.4g}{lam.imag:+.4g}j" if abs(lam.imag) > 0 else f"{lam.real:.4g}"


# -- the design ----------------------------------------------------------------------------
def lqr(
    ss: StateSpace,
    Q=None,
    R=None,
    *,
    states: Sequence[str] | None = None,
    inputs: Sequence[str] | None = None,
    integrators=None,
) -> LQRDesign:
    """Linear-quadratic state-feedback gain on a subsystem of ``ss``, optionally with integral action.

    Parameters
    ----------
    ss : StateSpace
        Linearised model (:func:`flightdyn.analysis.linearize.linearize`), SI units.
    Q : mapping of str to float, array_like or None
        State weights.  A mapping gives diagonal weights by name (states, and
        ``integral_<measure>`` for each integrator); unnamed ones, or all when ``None``,
        follow Bryson's rule with the default limits :data:`DEFAULT_MAX` (an integrator:
        its measure's limit times :data:`DEFAULT_INTEGRAL_TIME`).  A matrix must be
        symmetric positive semidefinite over :attr:`LQRDesign.augmented_states`.  Use
        :func:`bryson` to turn largest acceptable values into weights.
    R : mapping of str to float, array_like or None
        Input weights, likewise (positive definite).
    states : sequence of str, optional
        States of the design (default: all of ``ss``); the others are left out of the
        model, i.e. taken as not excited by this loop.
    inputs : sequence of str, optional
        Inputs the controller drives (default: all of ``ss``).
    integrators : sequence of mapping, optional
        ``[{"measure": "altitude", "setpoint": 1000.0}, ...]``: each adds the state
        ``xi_dot = setpoint - measure`` (``measure`` a state of the design; ``setpoint`` in
        SI, default its trim value).  A string is short for ``{"measure": name}``.

    Returns
    -------
    LQRDesign
        ``K`` with ``u = u0 - K_x (x - x0) - K_i xi``, the Riccati solution, the closed-loop
        eigenvalues, and :meth:`LQRDesign.controller_spec` for a scenario file.

    Raises
    ------
    flightdyn.errors.InputError
        Unknown or repeated state or input names; an integrator whose measure is not a
        state of the design; non-finite weights, a ``Q`` that is not positive semidefinite
        or an ``R`` that is not positive definite; a design model that is not stabilisable
        (names the uncontrollable mode and the states it lives in); a marginal or unstable
        mode that ``Q`` does not see (closed loop not asymptotically stable).

    Notes
    -----
    The design solves ``A_a' P + P A_a - P B_a R^-1 B_a' P + Q = 0`` with python-control's
    ``control.lqr`` on the augmented system ``A_a = [[A, 0], [-C_m, 0]]``,
    ``B_a = [[B], [0]]``; ``K = R^-1 B_a' P``, minimising ``J = int (z' Q z + du' R du) dt``
    over ``z = [x; xi]``.  python-control solves the Riccati equation with SLICOT when it is
    installed, else with ``scipy.linalg.solve_continuous_are``.  Before it, the augmented pair
    (A_a, B_a) is checked for stabilisability by its controllability staircase (Van Dooren,
    1981): the uncontrollable part must have no eigenvalue with Re >= 0; after it, every
    closed-loop eigenvalue must have Re < 0 (otherwise a marginal mode is not seen by ``Q``).
    The integrators make the steady-state error of each measure zero for constant setpoints
    and disturbances as long as the closed loop is stable.

    References
    ----------
    B. L. Stevens, F. L. Lewis and E. N. Johnson, *Aircraft Control and Simulation*, 3rd
    ed., Wiley, 2016, ch. 5 (LQR, tracking with integral action).
    A. E. Bryson and Y.-C. Ho, *Applied Optimal Control*, Hemisphere, 1975, sec. 5.4
    (weights from the largest acceptable values).
    B. D. O. Anderson and J. B. Moore, *Optimal Control: Linear Quadratic Methods*, 1990, ch. 3.

    Examples
    --------
    >>> from flightdyn.io.files import load_aircraft
    >>> from flightdyn.analysis.trim import trim
    >>> from flightdyn.analysis.linearize import linearize
    >>> from flightdyn.analysis.control_design import lqr
    >>> ac = load_aircraft("navion-textbook")
    >>> ss = linearize(ac, trim(ac, 53.64, 1000.0), position=True)
    >>> d = lqr(ss, None, None, states=["u", "w", "q", "theta", "altitude"],
    ...         inputs=["elevator", "throttle"], integrators=[{"measure": "altitude"}])
    >>> d.K.shape, d.augmented_states[-1]
    ((2, 6), 'integral_altitude')
    >>> bool(d.closed_loop_eigenvalues.real.max() < 0)
    True
    >>> sorted(d.controller_spec())
    ['K', 'controls', 'integrators', 'states', 'type']
    """
    if not isinstance(ss, StateSpace):
        raise InputError(field="ss", value=type(ss).__name__, expected="a flightdyn StateSpace (linearize(...))")
    states = _names(states, ss.states, "states")
    inputs = _names(inputs, ss.inputs, "inputs")
    sub = ss.subsystem(states, inputs)
    if not (np.all(np.isfinite(sub.A)) and np.all(np.isfinite(sub.B))):
        raise InputError(field="ss", value="non-finite A or B", expected="a finite linear model")
    measures, setpoints = _integrators(integrators, states, sub.x0, ss.states)
    n, m, ni = len(states), len(inputs), len(measures)
    Cm = np.zeros((ni, n))
    for k, meas in enumerate(measures):
        Cm[k, states.index(meas)] = 1.0
    A = np.block([[sub.A, np.zeros((n, ni))], [-Cm, np.zeros((ni, ni))]])
    B = np.vstack([sub.B, np.zeros((ni, m))])
    aug = states + tuple(INTEGRAL_PREFIX + meas for meas in measures)
    Qm = _weights(Q, aug, "Q", False, lambda nm: _default_weight(nm, measures))
    Rm = _weights(R, inputs, "R", True, lambda nm: _default_weight(nm, ()))

    bad = _uncontrollable_unstable(A, B, aug)
    if bad:
        lam, where = bad[0]
        more = f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""
        raise InputError(
            field="states",
            value=list(states),
            expected=f"a stabilisable design: the mode at {_fmt(lam)} 1/s in {where} cannot be "
            f"moved by {', '.join(inputs)}{more}; drop those states or add an input that "
            f"drives them",
        )

    import control

    try:
        K, P, _ = control.lqr(A, B, Qm, Rm)
    except (np.linalg.LinAlgError, ValueError, ArithmeticError, control.ControlArgument) as exc:
        raise InputError(
            field="Q",
            value=np.diag(Qm).tolist(),
            expected=f"weights giving a stabilising Riccati solution ({exc}); a marginal or "
            f"unstable mode needs a weight on its states",
        ) from None
    K, P = np.asarray(K, float), np.asarray(P, float)
    eig = np.linalg.eigvals(A - B @ K)
    eig = eig[np.lexsort((eig.imag, eig.real))]
    marg = _MARGINAL * max(1.0, np.linalg.norm(A, 2))
    if eig.real.max() >= -marg:
        i = int(np.argmax(eig.real))
        w, v = np.linalg.eig(A - B @ K)
        j = int(np.argmin(np.abs(w - eig[i])))
        raise InputError(
            field="Q",
            value=dict(zip(aug, np.diag(Qm).tolist())),
            expected=f"a weight on the mode at {_fmt(eig[i])} 1/s in {_describe(v[:, j], aug)} "
            f"(not seen by Q, so the closed loop leaves it marginal)",
        )
    arrays = dict(
        K=K,
        P=P,
        Q=Qm,
        R=Rm,
        A=A,
        B=B,
        x0=np.array(sub.x0, float),
        u0=np.array(sub.u0, float),
        closed_loop_eigenvalues=eig.copy(),
    )
    for a in arrays.values():
        a.setflags(write=False)
    return LQRDesign(states=states, inputs=inputs, integrators=measures, setpoints=setpoints, **arrays)
