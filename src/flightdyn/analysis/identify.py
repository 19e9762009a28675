"""Identifying modes from time responses (the Navion report, eqs. 34-38) and by least squares.

The report's graphical readings: the half-cycle logarithmic decrement of a free response
(:func:`log_decrement`), the overshoot of a step response (:func:`step_overshoot`), the time
constant of a real mode (:func:`first_order`); and least-squares fits that use every sample
(:func:`fit_damped_sinusoid`, :func:`fit_modes`, by variable projection).
:func:`identify_modes` applies them to simulated doublets and pulses of the nonlinear model
and reports them beside the eigenvalues (docs/analysis.md, "Identification from time
responses").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from ..errors import InputError


@dataclass(frozen=True)
class Identified:
    """A mode identified from a time response.

    Parameters
    ----------
    method : str
        How, in words.
    sigma : float
        The real part of the eigenvalue [1/s].
    wd : float
        The damped frequency [rad/s] (0 for a real mode).
    channel : str, optional
        The channel analysed.
    window : tuple of float, optional
        The time window [s].
    rms_residual : float, optional
        Of a least-squares fit.
    details : dict, optional
        The method's readings (peak times and values, Mp, Tp, amplitude, ...).
    """

    method: str
    sigma: float  # real part of the eigenvalue [1/s]
    wd: float  # damped frequency [rad/s] (0 for a real mode)
    channel: str = ""
    window: tuple[float, float] = (0.0, 0.0)
    rms_residual: float = float("nan")
    details: dict = field(default_factory=dict)

    @property
    def eigenvalue(self) -> complex:
        """sigma + i wd [1/s]."""
        return complex(self.sigma, self.wd)

    @property
    def wn(self) -> float:
        """Natural frequency |sigma + i wd| [rad/s]."""
        return float(abs(self.eigenvalue))

    @property
    def zeta(self) -> float:
        """Damping ratio -sigma / wn."""
        return float(-self.sigma / self.wn) if self.wn > 0 else 0.0

    @property
    def period(self) -> float | None:
        """Damped period 2 pi / wd [s]; None for a real mode."""
        return 2 * np.pi / self.wd if self.wd > 0 else None

    @property
    def time_constant(self) -> float:
        """-1 / sigma [s]."""
        return -1.0 / self.sigma if self.sigma != 0 else float("inf")

    def to_dict(self) -> dict:
        """The identification as JSON writes it (``method``, ``channel``, ``eigenvalue``, ``wn``,
        ``zeta``, ``period``, ``time_constant``, ``window``, ``rms_residual``, ``details``)."""
        return {
            "method": self.method,
            "channel": self.channel,
            "eigenvalue": [self.sigma, self.wd],
            "wn": self.wn,
            "zeta": self.zeta,
            "period": self.period,
            "time_constant": self.time_constant,
            "window": list(self.window),
            "rms_residual": self.rms_residual,
            "details": {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in self.details.items()},
        }


def _window(t, y, t0, t1):
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    if t.shape != y.shape or t.ndim != 1:
        raise InputError(field="response", value=(t.shape, y.shape), expected="two 1-D arrays of the same length")
    m = (t >= (t[0] if t0 is None else t0)) & (t <= (t[-1] if t1 is None else t1))
    if np.count_nonzero(m) < 8:
        raise InputError(field="window", value=(t0, t1), expected="a window with at least 8 samples")
    return t[m], y[m]


def extrema(t, y, y_ref: float = 0.0, min_fraction: float = 1e-3):
    """The local extrema of an oscillation about a reference, refined by a parabola.

    Each extremum of y - y_ref is refined by a parabola through the three samples around it;
    extrema smaller than ``min_fraction`` of the largest are dropped, and of successive ones
    of the same sign the larger is kept (the extrema alternate).

    Parameters
    ----------
    t, y : array_like
        The response.
    y_ref : float, optional
        The value it oscillates about.
    min_fraction : float, optional

    Returns
    -------
    times, values : ndarray
        The extrema's times and values of y - y_ref.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.analysis.identify import extrema
    >>> t = np.arange(0.0, 10.0, 0.01)
    >>> tp, yp = extrema(t, np.cos(np.pi * t))
    >>> [round(float(v), 3) for v in tp[:3]]
    [1.0, 2.0, 3.0]
    """
    t, y = np.asarray(t, float), np.asarray(y, float) - y_ref
    d = np.diff(y)
    idx = np.where((d[:-1] > 0) & (d[1:] <= 0) | (d[:-1] < 0) & (d[1:] >= 0))[0] + 1
    tp, yp = [], []
    for i in idx:
        y0, y1, y2 = y[i - 1], y[i], y[i + 1]
        den = y0 - 2 * y1 + y2
        off = 0.5 * (y0 - y2) / den if den != 0 else 0.0
        off = float(np.clip(off, -1, 1))
        h = t[i + 1] - t[i] if off > 0 else t[i] - t[i - 1]
        tp.append(t[i] + off * h)
        yp.append(y1 - 0.25 * (y0 - y2) * off)
    tp, yp = np.array(tp), np.array(yp)
    if len(yp):
        keep = np.abs(yp) >= min_fraction * np.max(np.abs(yp))
        tp, yp = tp[keep], yp[keep]
        # keep alternating signs only (the extrema of an oscillation about y_ref)
        if len(yp) > 1:
            sel = [0]
            for k in range(1, len(yp)):
                if np.sign(yp[k]) != np.sign(yp[sel[-1]]):
                    sel.append(k)
                elif abs(yp[k]) > abs(yp[sel[-1]]):
                    sel[-1] = k
            tp, yp = tp[sel], yp[sel]
    return tp, yp


def log_decrement(
    t,
    y,
    *,
    t0: float | None = None,
    t1: float | None = None,
    y_ss: float | None = None,
    n_extrema: int = 4,
    channel: str = "",
) -> Identified:
    """The Navion report, eqs. 34-36, on a free response: the half-cycle logarithmic decrement.

    zeta = ln Mp / sqrt(ln^2 Mp + pi^2) (eq. 34), wn = pi / (Tp sqrt(1 - zeta^2)) (eq. 35),
    wd = pi / Tp (eq. 36).  In the report's worked tables (its Tables 10-11: Mp = 9.2/7.2,
    Tp = 15 s for the phugoid) Mp is the ratio of two successive extrema of the deviation
    from the steady state, half a damped period apart, and Tp the time between them; for
    y = y_ss + A e^(-zeta wn t) cos(wd t + phi) that ratio is exactly
    exp(pi zeta / sqrt(1 - zeta^2)), so eq. 34 is the logarithmic decrement over half a cycle
    (Ogata, *Modern Control Engineering*, 5th ed., sec. 5-3; Thomson & Dahleh, *Theory of
    Vibration with Applications*, 5th ed., ch. 2).  Mp = |y_k / y_k+1| and
    Tp = t_k+1 - t_k are averaged (geometric mean of Mp, mean of Tp) over the first
    ``n_extrema`` extrema of the window (:func:`extrema`).

    Parameters
    ----------
    t, y : array_like
        The response.
    t0, t1 : float, optional
        The window [s]; the whole response by default.
    y_ss : float, optional
        The steady state; the mean of the last fifth of the window by default.
    n_extrema : int, optional
        Extrema used.
    channel : str, optional
        The channel's name, for the record.

    Returns
    -------
    Identified

    Raises
    ------
    flightdyn.errors.InputError
        For fewer than two extrema, or a window of fewer than 8 samples.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0.0, 20.0, 0.01)
    >>> y = 1.0 + np.exp(-0.3 * t) * np.cos(2.0 * t)          # sigma = -0.3, wd = 2
    >>> from flightdyn.analysis.identify import log_decrement
    >>> m = log_decrement(t, y, y_ss=1.0)
    >>> round(m.sigma, 3), round(m.wd, 3)
    (-0.3, 2.0)
    """
    t, y = _window(t, y, t0, t1)
    if y_ss is None:
        y_ss = float(np.mean(y[-max(len(y) // 5, 2) :]))
    tp, yp = extrema(t, y, y_ss)
    tp, yp = tp[:n_extrema], yp[:n_extrema]
    if len(tp) < 2:
        raise InputError(
            field="response",
            value=f"{len(tp)} extremum",
            expected="an oscillation with at least two successive extrema in the window",
        )
    Mp = np.abs(yp[:-1] / yp[1:])
    Tp = np.diff(tp)
    lnM = float(np.mean(np.log(Mp)))
    Tpm = float(np.mean(Tp))
    zeta = lnM / np.sqrt(lnM**2 + np.pi**2)  # eq. 34
    wn = np.pi / (Tpm * np.sqrt(1 - zeta**2))  # eq. 35
    wd = np.pi / Tpm  # eq. 36
    return Identified(
        "log decrement (the Navion report, eqs. 34-36)",
        sigma=float(-zeta * wn),
        wd=float(wd),
        channel=channel,
        window=(float(t[0]), float(t[-1])),
        details={"peak_times": tp, "peak_values": yp, "Mp": Mp, "Tp": Tp, "y_ss": y_ss},
    )


def step_overshoot(
    t,
    y,
    *,
    t_step: float,
    y0: float | None = None,
    y_ss: float | None = None,
    t1: float | None = None,
    channel: str = "",
) -> Identified:
    """The second-order step-response relations (Ogata sec. 5-3; the Navion report, eq. 37).

    For a step response the report's symbols mean the overshoot
    Mp = (y_peak - y_ss)/(y_ss - y0) and the peak time Tp; then
    zeta = -ln Mp / sqrt(pi^2 + ln^2 Mp), wd = pi/Tp, wn = wd / sqrt(1 - zeta^2).

    Parameters
    ----------
    t, y : array_like
        The response.
    t_step : float
        When the step is applied [s] (the window starts there).
    y0 : float, optional
        The value before the step; the first sample by default.
    y_ss : float, optional
        The steady state; the mean of the last fifth of the window by default.
    t1 : float, optional
        The end of the window [s].
    channel : str, optional
        The channel's name.

    Returns
    -------
    Identified

    Raises
    ------
    flightdyn.errors.InputError
        For no steady change or no overshoot.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.analysis.identify import step_overshoot
    >>> t = np.arange(0.0, 30.0, 0.001)
    >>> zeta, wn = 0.3, 2.0
    >>> wd = wn * np.sqrt(1 - zeta ** 2)
    >>> y = 1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / np.sqrt(1 - zeta ** 2) * np.sin(wd * t))
    >>> m = step_overshoot(t, y, t_step=0.0, y_ss=1.0)
    >>> round(m.zeta, 3), round(m.wn, 3)
    (0.3, 2.0)
    """
    t, y = _window(t, y, t_step, t1)
    y0 = float(y[0]) if y0 is None else y0
    y_ss = float(np.mean(y[-max(len(y) // 5, 2) :])) if y_ss is None else y_ss
    dy = y_ss - y0
    if dy == 0:
        raise InputError(field="response", value="no steady change", expected="a step response with a final change")
    k = int(np.argmax((y - y0) / dy))
    Mp = float((y[k] - y_ss) / dy)
    if Mp <= 0:
        raise InputError(field="response", value=f"overshoot {Mp:.3g}", expected="an underdamped step response")
    zeta = -np.log(Mp) / np.sqrt(np.pi**2 + np.log(Mp) ** 2)
    Tp = float(t[k] - t_step)
    wd = np.pi / Tp
    wn = wd / np.sqrt(1 - zeta**2)
    return Identified(
        "step overshoot (the Navion report, eq. 37)",
        sigma=float(-zeta * wn),
        wd=float(wd),
        channel=channel,
        window=(float(t[0]), float(t[-1])),
        details={"Mp": Mp, "Tp": Tp, "y_ss": y_ss},
    )


def _vp_fit(t, y, basis, p0, bounds):
    """Variable projection: minimise over nonlinear p the residual of the best linear
    combination of basis(t, p) columns."""

    def res(p):
        Phi = basis(t, p)
        c, *_ = np.linalg.lstsq(Phi, y, rcond=None)
        return Phi @ c - y

    sol = least_squares(res, p0, bounds=bounds, x_scale="jac", xtol=1e-12, ftol=1e-12, gtol=1e-12)
    Phi = basis(t, sol.x)
    c, *_ = np.linalg.lstsq(Phi, y, rcond=None)
    return sol.x, c, float(np.sqrt(np.mean((Phi @ c - y) ** 2)))


def fit_damped_sinusoid(
    t,
    y,
    *,
    t0: float | None = None,
    t1: float | None = None,
    guess: complex | None = None,
    trend: bool = True,
    channel: str = "",
) -> Identified:
    """Least-squares fit of y = c [+ d (t - t0)] + A e^(sigma (t-t0)) cos(wd (t-t0) + phi) over a window.

    By variable projection: the model is linear in c, d, A cos phi, A sin phi for fixed
    sigma, wd (Golub & Pereyra, SIAM J. Numer. Anal. 10, 1973); it uses every sample and so
    is far less sensitive to the other modes and to the sampling than reading two peaks.
    The linear trend absorbs a much slower mode (phugoid under the short period, spiral under
    the Dutch roll).

    Parameters
    ----------
    t, y : array_like
        The response.
    t0, t1 : float, optional
        The window [s].
    guess : complex, optional
        Initial sigma + i wd; the log decrement, else the dominant FFT frequency, by default.
    trend : bool, optional
        Fit the linear trend d.
    channel : str, optional
        The channel's name.

    Returns
    -------
    Identified
        With the amplitude, offset and trend in ``details``.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0.0, 20.0, 0.01)
    >>> y = 1.0 + np.exp(-0.3 * t) * np.cos(2.0 * t)          # sigma = -0.3, wd = 2
    >>> from flightdyn.analysis.identify import fit_damped_sinusoid
    >>> m = fit_damped_sinusoid(t, y)
    >>> round(m.sigma, 6), round(m.wd, 6), round(m.details["offset"], 6)
    (-0.3, 2.0, 1.0)
    """
    t, y = _window(t, y, t0, t1)
    tt = t - t[0]
    if guess is None:
        try:
            guess = log_decrement(t, y).eigenvalue
        except InputError:
            f = np.fft.rfftfreq(len(tt), tt[1] - tt[0])
            F = np.abs(np.fft.rfft(y - np.mean(y)))
            guess = complex(-0.1, 2 * np.pi * f[1 + int(np.argmax(F[1:]))])
    guess = complex(guess)

    def basis(tq, p):
        s, w = p
        e = np.exp(s * tq)
        cols = [np.ones_like(tq)] + ([tq] if trend else []) + [e * np.cos(w * tq), e * np.sin(w * tq)]
        return np.stack(cols, axis=1)

    wd0 = max(abs(guess.imag), 1e-3)
    p, c, rms = _vp_fit(tt, y, basis, [min(guess.real, 1.0), wd0], ([-50.0, 0.2 * wd0], [5.0, 5.0 * wd0]))
    amp = float(np.hypot(c[-2], c[-1]))
    return Identified(
        "least-squares damped sinusoid",
        sigma=float(p[0]),
        wd=float(p[1]),
        channel=channel,
        window=(float(t[0]), float(t[-1])),
        rms_residual=rms,
        details={"amplitude": amp, "offset": float(c[0]), "trend": float(c[1]) if trend else 0.0},
    )


def fit_modes(
    t, y, guesses, *, t0: float | None = None, t1: float | None = None, trend: bool = False, channel: str = ""
) -> list[Identified]:
    """Least-squares fit of y = c [+ d t] + a sum of modes, one per initial guess.

    A real guess adds B e^(lambda t), a complex one A e^(sigma t) cos(wd t + phi).  Used where
    two modes overlap in one channel (roll subsidence under the Dutch roll in p after an
    aileron pulse).

    Parameters
    ----------
    t, y : array_like
        The response.
    guesses : sequence of complex
        Initial eigenvalues, one per mode.
    t0, t1 : float, optional
        The window [s].
    trend : bool, optional
        Fit a linear trend.
    channel : str, optional
        The channel's name.

    Returns
    -------
    list of Identified
        One per mode, in the order of the guesses.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.analysis.identify import fit_modes
    >>> t = np.arange(0.0, 10.0, 0.01)
    >>> y = np.exp(-4.0 * t) + 0.5 * np.exp(-0.5 * t) * np.cos(2.4 * t)
    >>> roll, dutch = fit_modes(t, y, [-3.0, -0.4 + 2.0j])
    >>> round(roll.sigma, 4), round(dutch.sigma, 4), round(dutch.wd, 4)
    (-4.0, -0.5, 2.4)
    """
    t, y = _window(t, y, t0, t1)
    tt = t - t[0]
    guesses = [complex(g) for g in guesses]
    layout = [(g.imag > 0) for g in guesses]
    p0, lo, hi = [], [], []
    for g, osc in zip(guesses, layout):
        p0.append(g.real)
        lo.append(-100.0)
        hi.append(5.0)
        if osc:
            p0.append(g.imag)
            lo.append(0.2 * g.imag)
            hi.append(5.0 * g.imag)

    def basis(tq, p):
        cols = [np.ones_like(tq)] + ([tq] if trend else [])
        k = 0
        for osc in layout:
            e = np.exp(p[k] * tq)
            if osc:
                cols += [e * np.cos(p[k + 1] * tq), e * np.sin(p[k + 1] * tq)]
                k += 2
            else:
                cols.append(e)
                k += 1
        return np.stack(cols, axis=1)

    p, c, rms = _vp_fit(tt, y, basis, p0, (lo, hi))
    out, k = [], 0
    for osc in layout:
        out.append(
            Identified(
                "least-squares sum of modes",
                sigma=float(p[k]),
                wd=float(p[k + 1]) if osc else 0.0,
                channel=channel,
                window=(float(t[0]), float(t[-1])),
                rms_residual=rms,
            )
        )
        k += 2 if osc else 1
    return out


def first_order(
    t,
    y,
    *,
    t0: float | None = None,
    t1: float | None = None,
    guess: float = -1.0,
    trend: bool = False,
    channel: str = "",
) -> Identified:
    """A real mode: least-squares fit of y = c + B e^(lambda (t - t0)) [+ d (t - t0)].

    Parameters
    ----------
    t, y : array_like
        The response.
    t0, t1 : float, optional
        The window [s].
    guess : float, optional
        Initial lambda [1/s].
    trend : bool, optional
        Fit a linear trend.
    channel : str, optional
        The channel's name.

    Returns
    -------
    Identified
        ``details["t63"]``: the report-style time to 63.2 % of the change (the Navion report,
        eq. 38's tau).

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.analysis.identify import first_order
    >>> t = np.arange(0.0, 3.0, 0.01)
    >>> m = first_order(t, 2.0 - 2.0 * np.exp(-8.43 * t))          # a roll subsidence, tau = 0.119 s
    >>> round(m.sigma, 4), round(m.details["t63"], 2)
    (-8.43, 0.12)
    """
    t, y = _window(t, y, t0, t1)
    tt = t - t[0]

    def basis(tq, p):
        cols = [np.ones_like(tq), np.exp(p[0] * tq)] + ([tq] if trend else [])
        return np.stack(cols, axis=1)

    p, c, rms = _vp_fit(tt, y, basis, [guess], ([-100.0], [5.0]))
    y_end = c[0] if p[0] < 0 else y[-1]
    frac = (y - y[0]) / (y_end - y[0]) if y_end != y[0] else np.zeros_like(y)
    k = int(np.argmax(frac >= 1 - np.exp(-1.0)))
    t63 = float(tt[k]) if frac[k] >= 1 - np.exp(-1.0) else float("nan")
    return Identified(
        "least-squares exponential",
        sigma=float(p[0]),
        wd=0.0,
        channel=channel,
        window=(float(t[0]), float(t[-1])),
        rms_residual=rms,
        details={"t63": t63},
    )


# -- experiments on the nonlinear model --------------------------------------------------------
@dataclass(frozen=True)
class Experiment:
    """One simulated test of :func:`identify_modes`.

    Parameters
    ----------
    mode : str
        The mode it excites (a name of :class:`~flightdyn.analysis.modes.Mode`).
    control : str
        The control moved.
    kind : {'doublet', 'pulse'}
        The input.
    channel : str
        The channel analysed.
    start, duration : float
        Of the input [s].
    window : tuple of float
        The analysis window, seconds after the input ends.
    amplitude : float
        Of the input [rad].
    """

    mode: str
    control: str
    kind: str
    channel: str
    start: float
    duration: float
    window: tuple[float, float]
    amplitude: float


EXPERIMENTS = (
    Experiment("short period", "elevator", "doublet", "alpha", 1.0, 0.6, (0.0, 4.0), np.radians(1.0)),
    Experiment("short period", "elevator", "pulse", "q", 1.0, 0.3, (0.0, 4.0), np.radians(1.0)),
    Experiment("Dutch roll", "rudder", "doublet", "beta", 1.0, 1.4, (0.3, 12.0), np.radians(2.0)),
    Experiment("Dutch roll", "rudder", "pulse", "r", 1.0, 0.5, (0.5, 12.0), np.radians(2.0)),
    Experiment("roll", "aileron", "pulse", "p", 1.0, 1.0, (0.0, 0.8), np.radians(2.0)),
    Experiment("phugoid", "elevator", "pulse", "V", 1.0, 1.0, (5.0, 150.0), np.radians(1.0)),
)
#: the short experiments (no phugoid: it needs 150 s of flight)
SHORT_EXPERIMENTS = EXPERIMENTS[:5]


def identify_modes(
    aircraft, trim_result, analysis=None, *, experiments=EXPERIMENTS, dt: float = 0.01, env=None
) -> list[dict]:
    """Identify the modes from simulated responses of the nonlinear model.

    Each experiment is flown from ``trim_result`` and its mode identified -- oscillatory: log
    decrement (the Navion report) and least-squares damped sinusoid; roll: exponential fit,
    and a joint fit with the Dutch roll that also shows in p.  Eigenvalues of ``analysis``
    serve only as *initial guesses* of the joint fit; every fit converges on the simulated
    data.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
    trim_result : flightdyn.analysis.trim.TrimResult
        The start of every experiment.
    analysis : flightdyn.analysis.modes.ModalAnalysis, optional
        The eigenvalues to compare with.
    experiments : sequence of Experiment, optional
        :data:`EXPERIMENTS` by default (:data:`SHORT_EXPERIMENTS`: without the 150 s phugoid).
    dt : float, optional
        Integration step [s].
    env : flightdyn.dynamics.Environment, optional
        The trim's by default.

    Returns
    -------
    list of dict
        One record per (experiment, method): ``mode``, ``input``, ``channel``,
        ``stop_reason``, the identification (:meth:`Identified.to_dict`), and with
        ``analysis`` the ``reference`` eigenvalue and the ``diff_percent``.

    Examples
    --------
    >>> from flightdyn.io.files import load_aircraft
    >>> from flightdyn.analysis.trim import trim
    >>> from flightdyn.analysis.identify import SHORT_EXPERIMENTS, identify_modes
    >>> ac = load_aircraft("navion-textbook")
    >>> recs = identify_modes(ac, trim(ac, 53.6448, 0.0), experiments=SHORT_EXPERIMENTS[:1])
    >>> [(r["method"].split(" (")[0], round(r["zeta"], 2)) for r in recs]      # the eigenvalue: 0.699
    [('log decrement', 0.69), ('least-squares damped sinusoid', 0.7)]
    """
    from ..dynamics import Environment
    from ..inputs import Doublet, Pulse
    from ..simulation import StopCriteria, simulate

    env = env or getattr(trim_result, "environment", None) or Environment()
    out = []
    for ex in experiments:
        if ex.control not in aircraft.controls:
            continue
        if ex.kind not in ("doublet", "pulse"):
            raise InputError(field="experiment.kind", value=ex.kind, expected="'doublet' or 'pulse'")
        sig = (Doublet if ex.kind == "doublet" else Pulse)(ex.start, ex.duration, ex.amplitude)
        t_end = ex.start + ex.duration + ex.window[1]
        res = simulate(
            aircraft,
            duration=t_end,
            dt=dt,
            x0=trim_result.state,
            controls=dict(trim_result.controls),
            inputs={ex.control: sig},
            env=env,
            # a sea-level trim may sink a little below 0 m: the ISA holds to -1000 m
            stop=StopCriteria(altitude_min=min(0.0, trim_result.altitude - 500.0)),
        )
        t, y = res.history.t, res.history[ex.channel]
        a, b = ex.start + ex.duration + ex.window[0], t_end
        ref = analysis.get(ex.mode) if analysis is not None else None
        results: list = []
        if ex.mode in ("roll", "spiral"):
            g = ref.eigenvalue.real if ref is not None else -1.0
            results.append(first_order(t, y, t0=a, t1=b, guess=g, channel=ex.channel))
            if ex.mode == "roll":
                dr = analysis.get("Dutch roll") if analysis is not None else None
                g_dr = dr.eigenvalue if dr is not None else complex(-0.5, 2.0)
                results.append(
                    fit_modes(t, y, [g if ref is not None else -5.0, g_dr], t0=a, t1=b, channel=ex.channel)[0]
                )
        else:
            try:
                results.append(log_decrement(t, y, t0=a, t1=b, channel=ex.channel))
            except InputError as exc:
                results.append(exc)
            first = results[0] if isinstance(results[0], Identified) else None
            results.append(
                fit_damped_sinusoid(
                    t, y, t0=a, t1=b, channel=ex.channel, guess=first.eigenvalue if first is not None else None
                )
            )
        for r in results:
            rec = {
                "mode": ex.mode,
                "input": f"{ex.control} {ex.kind}",
                "channel": ex.channel,
                "stop_reason": res.stop_reason,
            }
            if isinstance(r, Exception):
                rec.update(method="log decrement (the Navion report, eqs. 34-36)", error=str(r))
                out.append(rec)
                continue
            rec.update(r.to_dict())
            if ref is not None:
                rec["reference"] = {
                    "eigenvalue": [ref.eigenvalue.real, ref.eigenvalue.imag],
                    "wn": ref.wn,
                    "zeta": ref.zeta,
                }
                if r.wd > 0:
                    rec["diff_percent"] = {
                        "wn": 100 * (r.wn / ref.wn - 1),
                        "zeta": 100 * (r.zeta / ref.zeta - 1),
                        "eigenvalue": 100 * abs(r.eigenvalue - ref.eigenvalue) / abs(ref.eigenvalue),
                    }
                else:
                    rec["diff_percent"] = {"eigenvalue": 100 * (r.sigma / ref.eigenvalue.real - 1)}
            out.append(rec)
    return out
