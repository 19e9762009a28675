"""Modal analysis of a linear model: eigenvalues, modal parameters, mode shapes, names.

:func:`modes` gives a :class:`ModalAnalysis` of a :class:`~flightdyn.analysis.linearize.StateSpace`:
each :class:`Mode` with its natural frequency, damping ratio, period, time constant and
times to half or double amplitude (Etkin & Reid, *Dynamics of Flight*, 3rd ed., ch. 6;
Nelson, *Flight Stability and Automatic Control*, 2nd ed., ch. 4-5), its shape (the right
eigenvector of unit 2-norm, largest component at phase 0, as in Grant's thesis, Tables 3-4
and 3-6) and its name: short period, phugoid, roll, spiral, Dutch roll, also in coupled
models, named on the decoupled blocks and carried to the coupled model by continuation
(Grant's thesis, sec. 3.3.2.2).  The definitions and the naming rules are in
docs/analysis.md, "Modes".
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .linearize import LATERAL, LONGITUDINAL, StateSpace

SPEED_STATES = ("u", "V")
AOA_STATES = ("w", "alpha")
RATE_STATES = ("p", "q", "r")
POSITION_STATES = ("north", "east", "altitude")


@dataclass(frozen=True)
class Mode:
    """One mode of a linear model (an eigenvalue, or a complex pair, with its eigenvector).

    Parameters
    ----------
    name : str
        ``'short period'``, ``'phugoid'``, ``'roll'``, ``'spiral'``, ``'Dutch roll'``,
        ``'roll-spiral oscillation'``, ``'heading'``, ``'altitude'``, ``'height mode'``, ...
    eigenvalue : complex
        lambda = n + i w [1/s] (the one with w >= 0 of a pair).
    wn : float
        Natural frequency |lambda| [rad/s].
    zeta : float
        Damping ratio -n / |lambda| (a real root: +1 stable, -1 unstable).
    period : float or None
        Damped period 2 pi / w [s] (oscillatory modes only).
    time_constant : float
        -1 / n [s], negative for a divergence (Grant's thesis, Table 3-3).
    time_to_half, time_to_double : float or None
        ln 2 / (-n) of a stable mode, ln 2 / n of an unstable one [s].
    shape : dict of str to tuple of float
        State -> (magnitude, phase_deg) of the unit eigenvector, SI.
    longitudinal_fraction : float
        The share of the dimensionless eigenvector's energy in the longitudinal states.
    oscillatory : bool
        Whether it is a complex pair.
    stable : bool
        Whether n < 0.
    coupled : bool, optional
        Whether more than 10 % of its energy lies in the other plane.
    vector : ndarray, optional
        The eigenvector.
    """

    name: str
    eigenvalue: complex
    wn: float
    zeta: float
    period: float | None
    time_constant: float
    time_to_half: float | None
    time_to_double: float | None
    shape: dict[str, tuple[float, float]]  # state -> (magnitude, phase_deg)
    longitudinal_fraction: float
    oscillatory: bool
    stable: bool
    coupled: bool = False
    vector: np.ndarray = field(default=None, repr=False, compare=False)

    @property
    def kind(self) -> str:
        """``'oscillatory'``, ``'real'`` or ``'neutral'`` (a zero root)."""
        return "oscillatory" if self.oscillatory else ("neutral" if self.wn == 0.0 else "real")

    def to_dict(self) -> dict:
        """The mode as JSON writes it: ``name``, ``eigenvalue`` [re, im], ``wn``, ``zeta``,
        ``period``, ``time_constant``, ``time_to_half``, ``time_to_double``, ``shape``
        (state -> magnitude, phase_deg), ``kind``, ``stable``, ``longitudinal_fraction``,
        ``coupled``."""
        return {
            "name": self.name,
            "eigenvalue": [float(self.eigenvalue.real), float(self.eigenvalue.imag)],
            "wn": self.wn,
            "zeta": self.zeta,
            "period": self.period,
            "time_constant": self.time_constant,
            "time_to_half": self.time_to_half,
            "time_to_double": self.time_to_double,
            "shape": {k: {"magnitude": float(v[0]), "phase_deg": float(v[1])} for k, v in self.shape.items()},
            "kind": self.kind,
            "stable": self.stable,
            "longitudinal_fraction": self.longitudinal_fraction,
            "coupled": self.coupled,
        }


@dataclass(frozen=True)
class ModalAnalysis:
    """The modes of a linear model; ``analysis["short period"]`` is the mode of that name.

    Parameters
    ----------
    modes : tuple of Mode
        Fastest first.
    eigenvalues : ndarray
        Every eigenvalue of A.
    states : tuple of str
        The model's states.
    unstable_poles : int
        Eigenvalues with Re > 0.
    oscillatory_poles : int
        Eigenvalues with Im != 0 (each pair counts two, as in Grant's thesis, Figs. 3-15 to
        3-25).
    """

    modes: tuple[Mode, ...]
    eigenvalues: np.ndarray
    states: tuple[str, ...]
    unstable_poles: int
    oscillatory_poles: int

    def __getitem__(self, name: str) -> Mode:
        for m in self.modes:
            if m.name == name:
                return m
        raise KeyError(f"no mode named {name!r}; modes: {', '.join(m.name for m in self.modes)}")

    def get(self, name: str, default=None):
        """The mode of a name, or ``default`` where there is none."""
        try:
            return self[name]
        except KeyError:
            return default

    @property
    def stable(self) -> bool:
        """Whether no eigenvalue has a positive real part."""
        return self.unstable_poles == 0

    def to_dict(self) -> dict:
        """The analysis as JSON writes it: ``modes`` (:meth:`Mode.to_dict`), ``unstable_poles``,
        ``oscillatory_poles``, ``stable``, ``states``, ``eigenvalues`` [[re, im], ...]."""
        return {
            "modes": [m.to_dict() for m in self.modes],
            "unstable_poles": self.unstable_poles,
            "oscillatory_poles": self.oscillatory_poles,
            "stable": self.stable,
            "states": list(self.states),
            "eigenvalues": [[float(e.real), float(e.imag)] for e in self.eigenvalues],
        }


def modal_parameters(lam: complex) -> dict:
    """The modal parameters of one eigenvalue lambda = n + i w.

    Parameters
    ----------
    lam : complex
        The eigenvalue [1/s].

    Returns
    -------
    dict
        ``wn`` = |lambda|, ``zeta`` = -n / |lambda|, ``period`` = 2 pi / |w| (None for a real
        root), ``time_constant`` = -1 / n, ``time_to_half`` = ln 2 / (-n) (stable, else
        None), ``time_to_double`` = ln 2 / n (unstable, else None).

    Examples
    --------
    >>> from flightdyn.analysis.modes import modal_parameters
    >>> p = modal_parameters(-2.496 + 2.556j)            # the Navion's short period
    >>> round(p["wn"], 3), round(p["zeta"], 3), round(p["period"], 3)
    (3.573, 0.699, 2.458)
    """
    lam = complex(lam)
    n, w = lam.real, abs(lam.imag)
    wn = abs(lam)
    zeta = -n / wn if wn > 0 else 0.0
    return {
        "wn": wn,
        "zeta": zeta,
        "period": (2 * np.pi / w) if w > 0 else None,
        "time_constant": (-1.0 / n) if n != 0 else float("inf"),
        "time_to_half": (np.log(2) / -n) if n < 0 else None,
        "time_to_double": (np.log(2) / n) if n > 0 else None,
    }


def _scaled(vec: np.ndarray, states, lam: complex, speed: float) -> np.ndarray:
    s = np.abs(vec).astype(float)
    lm = max(abs(lam), 1e-12)
    for i, n in enumerate(states):
        if n in ("u", "v", "w", "V"):
            s[i] /= speed
        elif n in RATE_STATES:
            s[i] /= lm
        elif n in POSITION_STATES:
            s[i] /= speed / lm
    return s


def _shape(vec: np.ndarray, states) -> tuple[np.ndarray, dict]:
    v = vec / np.linalg.norm(vec)
    k = int(np.argmax(np.abs(v)))
    v = v * (abs(v[k]) / v[k])
    return v, {n: (float(abs(c)), float(np.degrees(np.angle(c))) if abs(c) > 1e-12 else 0.0) for n, c in zip(states, v)}


def _classify(A: np.ndarray, states, speed: float, tol: float, plane: str | None = None) -> tuple:
    """Eigenvalues, eigenvectors, and a name per eigenvalue (conjugates share it) by the rules
    of the module doc.  ``plane`` ('lon' or 'lat') forces the plane of every mode (used on the
    decoupled blocks)."""
    lam, vecs = np.linalg.eig(A)
    names = [None] * len(lam)
    cand = []
    for i, l in enumerate(lam):
        if l.imag < -tol:
            continue  # one of each conjugate pair
        osc = l.imag > tol
        s = _scaled(vecs[:, i], states, l, speed)
        e = s * s
        lon = sum(e[j] for j, n in enumerate(states) if n in LONGITUDINAL)
        flon = float(lon / (float(np.sum(e)) or 1.0))
        if plane is not None:
            flon = 1.0 if plane == "lon" else 0.0
        cand.append({"i": i, "lam": l, "osc": osc, "neutral": abs(l) < tol, "s": s, "flon": flon})

    def comp(c, ns):
        return max((c["s"][states.index(n)] for n in ns if n in states), default=0.0)

    for c in cand:
        c["name"] = None
        if c["neutral"]:
            v = np.abs(vecs[:, c["i"]])
            k = states[int(np.argmax(v))]
            other = [j for j, n in enumerate(states) if n not in LONGITUDINAL and n not in LATERAL]
            if other and np.max(v[other]) > 1e-6 * np.max(v):  # a configuration integrator
                k = states[other[int(np.argmax(v[other]))]]
            c["name"] = {"psi": "heading", "altitude": "altitude", "north": "position", "east": "position"}.get(
                k, f"neutral ({k})"
            )
    lon_osc = sorted([c for c in cand if c["osc"] and c["flon"] >= 0.5], key=lambda c: abs(c["lam"]))
    lat_osc = [c for c in cand if c["osc"] and c["flon"] < 0.5]
    lon_real = [c for c in cand if not c["osc"] and not c["neutral"] and c["flon"] >= 0.5]
    lat_real = sorted(
        [c for c in cand if not c["osc"] and not c["neutral"] and c["flon"] < 0.5], key=lambda c: abs(c["lam"])
    )
    if len(lon_osc) >= 2:
        lon_osc[0]["name"], lon_osc[-1]["name"] = "phugoid", "short period"
        for c in lon_osc[1:-1]:
            c["name"] = "longitudinal oscillation"
    elif lon_osc:
        c = lon_osc[0]
        c["name"] = "phugoid" if comp(c, SPEED_STATES) > comp(c, AOA_STATES) else "short period"
    if lat_osc:
        dr = max(lat_osc, key=lambda c: comp(c, ("v", "beta")) ** 2 + comp(c, ("r",)) ** 2)
        for c in lat_osc:
            c["name"] = "Dutch roll" if c is dr else "roll-spiral oscillation"
    for c in lon_real:
        phugoid_rate = min((abs(o["lam"]) for o in lon_osc), default=np.inf)
        if "altitude" in states and (
            comp(c, ("altitude",)) > max(comp(c, SPEED_STATES), comp(c, AOA_STATES))
            or abs(c["lam"]) < 0.1 * phugoid_rate
        ):
            # the slow real root that the density gradient adds when altitude is a state
            # (Stengel, Flight Dynamics, 2004, sec. 5.4: the "height mode")
            c["name"] = "height mode"
        else:
            c["name"] = "phugoid (real)" if comp(c, SPEED_STATES) > comp(c, AOA_STATES) else "short period (real)"
    if len(lat_real) == 1:
        lat_real[0]["name"] = "roll" if abs(lat_real[0]["lam"]) >= 0.2 else "spiral"
    elif lat_real:
        lat_real[0]["name"], lat_real[-1]["name"] = "spiral", "roll"
        for c in lat_real[1:-1]:
            c["name"] = "lateral (real)"
    flon = np.zeros(len(lam))
    for c in cand:
        names[c["i"]] = c["name"]
        flon[c["i"]] = c["flon"]
        if c["osc"]:  # its conjugate
            j = int(np.argmin(np.abs(lam - np.conj(c["lam"])) + (np.arange(len(lam)) == c["i"]) * 1e300))
            names[j], flon[j] = c["name"], c["flon"]
    return lam, vecs, names, flon


def _assign(prev: np.ndarray, new: np.ndarray) -> np.ndarray:
    """perm such that new[perm[k]] continues prev[k] (minimum total distance)."""
    from scipy.optimize import linear_sum_assignment

    cost = np.abs(prev[:, None] - new[None, :])
    r, c = linear_sum_assignment(cost)
    perm = np.empty(len(prev), dtype=int)
    perm[r] = c
    return perm


def _continuation_names(A, states, speed, tol, steps: int = 40):
    """Names of the eigenvalues of a coupled A, carried from the decoupled longitudinal and
    lateral blocks (where the classical rules are unambiguous) along A(s) = A0 + s (A - A0),
    s = 0..1, matching eigenvalues step by step (minimum-distance assignment)."""
    L = [i for i, n in enumerate(states) if n in LONGITUDINAL]
    X = [i for i, n in enumerate(states) if n in LATERAL]
    O = [i for i in range(len(states)) if i not in L and i not in X]  # e.g. morphing states
    lamL, _, nL, _ = _classify(A[np.ix_(L, L)], [states[i] for i in L], speed, tol, "lon")
    lamX, _, nX, _ = _classify(A[np.ix_(X, X)], [states[i] for i in X], speed, tol, "lat")
    lamO, _, nO, _ = _classify(A[np.ix_(O, O)], [states[i] for i in O], speed, tol) if O else ([], None, [], None)
    A0 = np.zeros_like(A)
    for blk in (L, X, O):
        if blk:
            A0[np.ix_(blk, blk)] = A[np.ix_(blk, blk)]
    track = np.concatenate([lamL, lamX, np.asarray(lamO, complex)])
    names = list(nL) + list(nX) + list(nO)
    # neutral roots (integrators such as psi and the positions) stay at zero for every s:
    # leave them out of the tracking so a slow root passing near zero cannot swap with them
    keep = [k for k, l in enumerate(track) if abs(l) >= tol]
    track = track[keep]
    names = [names[k] for k in keep]
    n_neutral_blocks = len(lamL) + len(lamX) + len(lamO) - len(keep)
    dA = A - A0
    if np.max(np.abs(dA), initial=0.0) <= 1e-12 * max(np.max(np.abs(A), initial=0.0), 1e-300):
        steps = 1  # decoupled: the blocks are the model
    for s in np.linspace(0.0, 1.0, steps + 1)[1:]:
        new = np.linalg.eigvals(A0 + s * dA)
        new = new[np.argsort(np.abs(new))[n_neutral_blocks:]] if n_neutral_blocks else new
        track = new[_assign(track, new)]
    return track, names


def _combine(name_a: str, name_b: str, oscillatory: bool) -> str:
    base = lambda n: n.replace(" (real)", "")  # noqa: E731
    a, b = base(name_a), base(name_b)
    if oscillatory:
        if a == b:
            return a
        if {a, b} == {"roll", "spiral"}:
            return "roll-spiral oscillation"
        return f"{a}-{b} oscillation"
    if a in ("short period", "phugoid", "Dutch roll", "longitudinal oscillation", "roll-spiral oscillation"):
        return f"{a} (real)"
    return name_a


def modes(ss: StateSpace, *, neutral_tol: float = 1e-7) -> ModalAnalysis:
    """The modes of a linear model, named (docs/analysis.md, "Modes").

    Parameters
    ----------
    ss : flightdyn.analysis.linearize.StateSpace
        The linear model.
    neutral_tol : float, optional
        Roots below this times the largest |lambda| are neutral (zero).

    Returns
    -------
    ModalAnalysis

    Examples
    --------
    >>> from flightdyn.io.files import load_aircraft
    >>> from flightdyn.analysis.trim import trim
    >>> from flightdyn.analysis.linearize import linearize
    >>> from flightdyn.analysis.modes import modes
    >>> ac = load_aircraft("navion-textbook")
    >>> m = modes(linearize(ac, trim(ac, 53.6448, 0.0)))
    >>> [md.name for md in m.modes]
    ['roll', 'short period', 'Dutch roll', 'phugoid', 'spiral', 'heading']
    >>> round(m["Dutch roll"].zeta, 3), m.stable
    (0.203, True)
    """
    A = np.asarray(ss.A, float)
    states = tuple(ss.states)
    lam0 = np.linalg.eigvals(A) if A.size else np.zeros(0, complex)
    scale = max(1.0, float(np.max(np.abs(lam0)))) if len(lam0) else 1.0
    speed = ss.speed if np.isfinite(ss.speed) and ss.speed > 0 else _speed_from(ss)
    tol = neutral_tol * scale
    lam, vecs, names, flon = _classify(A, states, speed, tol)
    has_both = any(n in LONGITUDINAL for n in states) and any(n in LATERAL for n in states)
    if has_both:
        # name by continuation from the decoupled planes (exact when already decoupled)
        track, tnames = _continuation_names(A, states, speed, tol)
        live = [i for i, l in enumerate(lam) if abs(l) >= tol]  # neutral roots keep their names
        if len(live) == len(track):
            perm = _assign(track, lam[live])  # lam[live[perm[k]]] continues track[k]
            for k, j in enumerate(perm):
                names[live[j]] = tnames[k]
        for i, l in enumerate(lam):
            if l.imag > tol:
                j = int(np.argmin(np.abs(lam - np.conj(l)) + (np.arange(len(lam)) == i) * 1e300))
                nm = _combine(names[i], names[j], True)
                names[i] = names[j] = nm
            elif abs(l.imag) <= tol and names[i] is not None and abs(l) >= tol:
                names[i] = _combine(names[i], names[i], False)
    out = []
    for i, l in enumerate(lam):
        if l.imag < -tol:
            continue
        osc = l.imag > tol
        neutral = abs(l) < tol
        lv = complex(l.real, l.imag if osc else 0.0)
        par = (
            modal_parameters(lv)
            if not neutral
            else dict(wn=0.0, zeta=0.0, period=None, time_constant=float("inf"), time_to_half=None, time_to_double=None)
        )
        v, shape = _shape(vecs[:, i], states)
        out.append(
            Mode(
                name=names[i] or "unnamed",
                eigenvalue=complex(0.0, 0.0) if neutral else lv,
                shape=shape,
                longitudinal_fraction=float(flon[i]),
                oscillatory=osc,
                stable=True if neutral else lv.real < tol,
                coupled=0.1 < flon[i] < 0.9,
                vector=v,
                **par,
            )
        )
    # fastest first, neutral last
    out.sort(key=lambda m: (m.wn == 0.0, -m.wn))
    unstable = int(np.sum(lam.real > tol))
    oscill = int(np.sum(np.abs(lam.imag) > tol))
    return ModalAnalysis(
        modes=tuple(out),
        eigenvalues=lam[np.argsort(-np.abs(lam))],
        states=states,
        unstable_poles=unstable,
        oscillatory_poles=oscill,
    )


def _speed_from(ss: StateSpace) -> float:
    for n in ("V", "u"):
        if n in ss.states:
            return max(abs(float(ss.x0[ss.states.index(n)])), 1e-3)
    return 1.0


def plot_poles(analysis: ModalAnalysis, path, title: str = "") -> None:
    """Draw the poles in the s-plane with mode names (:func:`flightdyn.plots.poles_figure`).

    Lines of constant damping ratio, the imaginary axis and a zoomed inset on the modes near
    the origin.

    Parameters
    ----------
    analysis : ModalAnalysis
    path : str or pathlib.Path
        The file (PNG or any matplotlib format).
    title : str, optional
    """
    from ..plots import plot_poles as _plot

    _plot(analysis, path, title)


def analyze(
    aircraft,
    speed: float,
    altitude: float,
    *,
    velocity: str = "body",
    position: bool = False,
    heading: bool = True,
    subsystem: str = "full",
    **trim_kwargs,
):
    """Trim, linearise and find the modes in one call.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
    speed : float
        Trim airspeed [m/s].
    altitude : float
        Trim altitude [m].
    velocity : {'body', 'angles', 'wind'}, optional
        As for :func:`~flightdyn.analysis.linearize.linearize`.
    position : bool, optional
        As for :func:`~flightdyn.analysis.linearize.linearize`.
    heading : bool, optional
        As for :func:`~flightdyn.analysis.linearize.linearize`.
    subsystem : {'full', 'longitudinal', 'lateral'}, optional
        The latter two only make sense when the model is decoupled; the full model is
        always correct.
    **trim_kwargs
        Go to :func:`~flightdyn.analysis.trim.trim` (gamma, bank, sideslip, turn_rate,
        load_factor, env).

    Returns
    -------
    trim : flightdyn.analysis.trim.TrimResult
    ss : flightdyn.analysis.linearize.StateSpace
    modes : ModalAnalysis

    Examples
    --------
    >>> from flightdyn.io.files import load_aircraft
    >>> from flightdyn.analysis.modes import analyze
    >>> tr, ss, m = analyze(load_aircraft("navion-textbook"), 53.6448, 0.0, subsystem="longitudinal")
    >>> [md.name for md in m.modes]
    ['short period', 'phugoid']
    """
    from .linearize import linearize
    from .trim import trim

    tr = trim(aircraft, speed, altitude, **trim_kwargs)
    ss = linearize(aircraft, tr, velocity=velocity, position=position, heading=heading)
    return tr, ss.select(subsystem), modes(ss.select(subsystem))
