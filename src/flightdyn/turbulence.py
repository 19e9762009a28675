"""Atmospheric turbulence: the Dryden and von Karman forms of MIL-F-8785C and MIL-HDBK-1797.

A :class:`Turbulence` describes it (model, intensity, seed); the simulator realises it at
the start of a run as a :class:`TurbulenceRecord`, filtered white noise with the spectra of
MIL-F-8785C (*Flying Qualities of Piloted Airplanes*, 1980, sec. 3.7.2) on the run's time
grid.  The spectra, the scale lengths and intensities, the forming filters and the
assumptions are in docs/turbulence.md.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field

import numpy as np

from .errors import InputError

FT = 0.3048  # m
KNOT = 1852.0 / 3600.0  # m/s

MODELS = ("dryden", "von-karman")
#: intensity name -> (wind speed at 20 ft [m/s], probability of exceedance), MIL-F-8785C sec. 3.7.2.1 and 3.7.2.3
INTENSITIES = {"light": (15.0 * KNOT, 1e-2), "moderate": (30.0 * KNOT, 1e-3), "severe": (45.0 * KNOT, 1e-5)}
#: the probabilities of exceedance of MIL-F-8785C fig. 7 (its seven curves)
PROBABILITIES = (2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6)
#: MIL-F-8785C fig. 7: altitudes [ft] and the turbulence intensity [ft/s] exceeded with each
#: probability of PROBABILITIES (one row each); as digitised in JSBSim's FGWinds
#: (J. S. Berndt and the JSBSim team)
POE_ALTITUDES_FT = (
    500.0,
    1750.0,
    3750.0,
    7500.0,
    15000.0,
    25000.0,
    35000.0,
    45000.0,
    55000.0,
    65000.0,
    75000.0,
    80000.0,
)
POE_TABLE = (
    (3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    (4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    (6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0),
    (8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0),
    (11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1),
    (15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1),
    (18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2),
)
LOW_ALTITUDE_FT, HIGH_ALTITUDE_FT, MIN_ALTITUDE_FT = 1000.0, 2000.0, 10.0
HIGH_SCALE_FT = {"dryden": 1750.0, "von-karman": 2500.0}
#: white-noise intensity that makes the one-sided spectrum of the filter output |H(j omega)|^2
NOISE_INTENSITY = math.pi
COMPONENTS = ("u", "v", "w")


def _model_name(model: str) -> str:
    m = str(model).strip().lower().replace("_", "-").replace(" ", "-")
    if m in ("vonkarman", "karman", "von-kármán"):
        m = "von-karman"
    if m not in MODELS:
        close = difflib.get_close_matches(m, MODELS, n=1)
        raise InputError(
            field="turbulence.model",
            value=model,
            expected="'dryden' or 'von-karman'" + (f" (did you mean '{close[0]}'?)" if close else ""),
        )
    return m


def high_altitude_intensity(altitude: float, probability: float) -> float:
    """The medium/high-altitude intensity of MIL-F-8785C fig. 7.

    Parameters
    ----------
    altitude : float
        Altitude above the ground [m].
    probability : float
        Probability of exceedance, one of :data:`PROBABILITIES`.

    Returns
    -------
    float
        sigma [m/s], linear in altitude between the tabulated points, held outside them.

    Raises
    ------
    flightdyn.errors.InputError
        For a probability that is not one of fig. 7's curves.

    Examples
    --------
    >>> from flightdyn.turbulence import high_altitude_intensity
    >>> round(high_altitude_intensity(3750 * 0.3048, 1e-3), 3)       # 10.6 ft/s
    3.231
    """
    k = _probability_index(probability)
    h_ft = float(altitude) / FT
    return float(np.interp(h_ft, POE_ALTITUDES_FT, POE_TABLE[k])) * FT


def _probability_index(probability: float) -> int:
    for k, p in enumerate(PROBABILITIES):
        if abs(float(probability) - p) <= 1e-9 * p:
            return k
    raise InputError(
        field="turbulence.probability",
        value=probability,
        expected="one of the probabilities of exceedance of MIL-F-8785C fig. 7: "
        + ", ".join(f"{p:g}" for p in PROBABILITIES)
        + " (light 1e-2, moderate 1e-3, severe 1e-5)",
    )


@dataclass(frozen=True)
class TurbulenceParameters:
    """The intensities and scale lengths of one flight condition.

    Parameters
    ----------
    model : str
        ``'dryden'`` or ``'von-karman'``.
    sigma : tuple of 3 float
        Intensities of u, v, w [m/s].
    scale : tuple of 3 float
        Scale lengths of u, v, w [m].
    speed : float
        The airspeed they were taken at [m/s].
    altitude : float
        The altitude they were taken at [m].
    """

    model: str
    sigma: tuple[float, float, float]
    scale: tuple[float, float, float]
    speed: float
    altitude: float

    def time_constants(self) -> tuple[float, float, float]:
        """The time constants T = L/V of the three components.

        Returns
        -------
        tuple of 3 float
            [s].
        """
        return tuple(L / self.speed for L in self.scale)


def scales_and_intensities(
    model: str, altitude: float, *, wind_20ft: float | None = None, probability: float | None = None
) -> tuple[tuple, tuple]:
    """The intensities and scale lengths of MIL-F-8785C at an altitude (docs/turbulence.md).

    Parameters
    ----------
    model : {'dryden', 'von-karman'}
        The model (its high-altitude scale length).
    altitude : float
        Altitude above the ground [m].
    wind_20ft : float, optional
        Wind speed at 20 ft [m/s]; needed below 2000 ft.
    probability : float, optional
        Probability of exceedance (one of :data:`PROBABILITIES`); needed above 1000 ft.

    Returns
    -------
    sigma : tuple of 3 float
        (sigma_u, sigma_v, sigma_w) [m/s].
    scale : tuple of 3 float
        (L_u, L_v, L_w) [m].

    Raises
    ------
    flightdyn.errors.InputError
        For an unknown model, or a value the altitude needs that is missing.

    Examples
    --------
    >>> from flightdyn.turbulence import scales_and_intensities
    >>> sigma, scale = scales_and_intensities("dryden", 100 * 0.3048, wind_20ft=15.43)
    >>> [round(s, 3) for s in sigma], [round(L, 1) for L in scale]
    ([2.648, 2.648, 1.543], [154.0, 154.0, 30.5])
    """
    model = _model_name(model)
    h = max(float(altitude) / FT, MIN_ALTITUDE_FT)

    def low(hf):
        if wind_20ft is None:
            raise InputError(
                field="turbulence.wind_20ft",
                value=None,
                expected=f"the wind speed at 20 ft (or an intensity: light, moderate, severe) for "
                f"turbulence below {HIGH_ALTITUDE_FT:g} ft ({HIGH_ALTITUDE_FT * FT:.0f} m; "
                f"here {altitude:.0f} m): the low-altitude model of MIL-F-8785C scales with it",
            )
        s = 0.177 + 0.000823 * hf
        Lw, Lu = hf, hf / s**1.2
        sw = 0.1 * wind_20ft
        su = sw / s**0.4
        return np.array([su, su, sw]), np.array([Lu, Lu, Lw]) * FT

    def high(hf):
        if probability is None:
            raise InputError(
                field="turbulence.probability",
                value=None,
                expected=f"a probability of exceedance (or an intensity: light, moderate, severe) for "
                f"turbulence above {LOW_ALTITUDE_FT:g} ft ({LOW_ALTITUDE_FT * FT:.0f} m; here "
                f"{altitude:.0f} m): the medium/high-altitude intensity of MIL-F-8785C fig. 7 "
                f"depends on it",
            )
        s = high_altitude_intensity(hf * FT, probability)
        return np.full(3, s), np.full(3, HIGH_SCALE_FT[model] * FT)

    if h <= LOW_ALTITUDE_FT:
        sig, L = low(h)
    elif h >= HIGH_ALTITUDE_FT:
        sig, L = high(h)
    else:
        f = (h - LOW_ALTITUDE_FT) / (HIGH_ALTITUDE_FT - LOW_ALTITUDE_FT)
        s0, L0 = low(LOW_ALTITUDE_FT)
        s1, L1 = high(HIGH_ALTITUDE_FT)
        sig, L = s0 + f * (s1 - s0), L0 + f * (L1 - L0)
    return tuple(float(v) for v in sig), tuple(float(v) for v in L)


# ------------------------------------------------------------------------------ spectra and filters
def spectrum(model: str, component: str, omega, sigma: float, scale: float, speed: float) -> np.ndarray:
    """The one-sided temporal spectrum Phi(omega) = Phi(Omega = omega/V)/V of MIL-F-8785C, closed form.

    sigma^2 = int_0^inf Phi d omega (docs/turbulence.md, "Spectra").

    Parameters
    ----------
    model : {'dryden', 'von-karman'}
        The model.
    component : {'u', 'v', 'w'}
        The component (w has the spectrum of v).
    sigma : float
        Its intensity [m/s].
    scale : float
        Its scale length [m].
    omega : array_like
        Circular frequency [rad/s].
    speed : float
        The airspeed [m/s].

    Returns
    -------
    ndarray
        Phi(omega) [(m/s)^2 s/rad].

    Examples
    --------
    >>> from flightdyn.turbulence import spectrum
    >>> round(float(spectrum("dryden", "u", 0.0, 2.0, 533.4, 60.0)), 4)      # 2 sigma^2 L / (pi V)
    22.6382
    """
    model = _model_name(model)
    x = np.asarray(omega, dtype=float) * scale / speed
    if model == "dryden":
        if component == "u":
            g = 2.0 / (1.0 + x * x)
        else:
            g = (1.0 + 3.0 * x * x) / (1.0 + x * x) ** 2
    else:
        y = 1.339 * x
        if component == "u":
            g = 2.0 / (1.0 + y * y) ** (5.0 / 6.0)
        else:
            g = (1.0 + 8.0 / 3.0 * y * y) / (1.0 + y * y) ** (11.0 / 6.0)
    return sigma * sigma * scale / (math.pi * speed) * g


def forming_filter(model: str, component: str, sigma: float, scale: float, speed: float):
    """The forming filter H(s) of a component (docs/turbulence.md, "Realisation").

    Its output, for white noise of intensity :data:`NOISE_INTENSITY`, has the one-sided
    spectrum |H(j omega)|^2: exactly the spectrum for Dryden, MIL-HDBK-1797's approximation
    for von Karman.

    Parameters
    ----------
    model : {'dryden', 'von-karman'}
        The model.
    component : {'u', 'v', 'w'}
        The component (w has the spectrum of v).
    sigma : float
        Its intensity [m/s].
    scale : float
        Its scale length [m].
    speed : float
        The airspeed [m/s].

    Returns
    -------
    num, den : ndarray
        Coefficients in s, highest power first.

    Raises
    ------
    ValueError
        For another component.

    Examples
    --------
    >>> from flightdyn.turbulence import forming_filter
    >>> num, den = forming_filter("dryden", "u", 1.0, 100.0, 50.0)      # T = L/V = 2 s
    >>> den.tolist()
    [2.0, 1.0]
    """
    model = _model_name(model)
    T = scale / speed
    if component not in COMPONENTS:
        raise ValueError(f"component must be one of {COMPONENTS}, got {component!r}")
    k = sigma * math.sqrt((2.0 if component == "u" else 1.0) * scale / (math.pi * speed))
    if model == "dryden":
        if component == "u":
            return np.array([k]), np.array([T, 1.0])
        return k * np.array([math.sqrt(3.0) * T, 1.0]), np.array([T * T, 2.0 * T, 1.0])
    if component == "u":
        return k * np.array([0.25 * T, 1.0]), np.array([0.1987 * T * T, 1.357 * T, 1.0])
    return (k * np.array([0.3398 * T * T, 2.7478 * T, 1.0]), np.array([0.1539 * T**3, 1.9754 * T * T, 2.9958 * T, 1.0]))


def filter_spectrum(model: str, component: str, omega, sigma: float, scale: float, speed: float) -> np.ndarray:
    """|H(j omega)|^2 of :func:`forming_filter`: the spectrum a realised record has.

    Parameters
    ----------
    model : {'dryden', 'von-karman'}
        The model.
    component : {'u', 'v', 'w'}
        The component (w has the spectrum of v).
    sigma : float
        Its intensity [m/s].
    scale : float
        Its scale length [m].
    omega : array_like
        Circular frequency [rad/s].
    speed : float
        The airspeed [m/s].

    Returns
    -------
    ndarray
        [(m/s)^2 s/rad].

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.turbulence import filter_spectrum, spectrum
    >>> w = np.array([0.01, 0.1, 1.0])
    >>> bool(np.allclose(filter_spectrum("dryden", "v", w, 2.0, 500.0, 60.0), spectrum("dryden", "v", w, 2.0, 500.0, 60.0)))
    True
    """
    num, den = forming_filter(model, component, sigma, scale, speed)
    s = 1j * np.asarray(omega, dtype=float)
    return np.abs(np.polyval(num, s) / np.polyval(den, s)) ** 2


def _state_space(num, den):
    from scipy.signal import tf2ss

    A, B, C, D = tf2ss(num, den)
    return A, B, C, D


def filter_variance(model: str, component: str, sigma: float, scale: float, speed: float) -> float:
    """The variance of the forming filter's output, C P C^T (P the stationary state covariance).

    Parameters
    ----------
    model : {'dryden', 'von-karman'}
        The model.
    component : {'u', 'v', 'w'}
        The component (w has the spectrum of v).
    sigma : float
        Its intensity [m/s].
    scale : float
        Its scale length [m].
    speed : float
        The airspeed [m/s].

    Returns
    -------
    float
        [(m/s)^2]: sigma^2 for Dryden; 0.969 sigma_u^2 and 0.962 sigma_v^2 for the von
        Karman approximations.

    Examples
    --------
    >>> from flightdyn.turbulence import filter_variance
    >>> round(filter_variance("dryden", "w", 1.0, 500.0, 60.0), 9), round(filter_variance("von-karman", "u", 1.0, 500.0, 60.0), 3)
    (1.0, 0.969)
    """
    from scipy.linalg import solve_continuous_lyapunov

    A, B, C, _ = _state_space(*forming_filter(model, component, sigma, scale, speed))
    P = solve_continuous_lyapunov(A, -NOISE_INTENSITY * (B @ B.T))
    return float((C @ P @ C.T)[0, 0])


def _psd_sqrt(S):
    lam, V = np.linalg.eigh(0.5 * (S + S.T))
    return V * np.sqrt(np.clip(lam, 0.0, None))


def sample_filter(
    model: str, component: str, sigma: float, scale: float, speed: float, dt: float, n: int, rng: np.random.Generator
) -> np.ndarray:
    """Samples of the stationary output of the forming filter.

    Exactly discretised, the first state from the stationary covariance
    (docs/turbulence.md, "Realisation").

    Parameters
    ----------
    model : {'dryden', 'von-karman'}
        The model.
    component : {'u', 'v', 'w'}
        The component (w has the spectrum of v).
    sigma : float
        Its intensity [m/s].
    scale : float
        Its scale length [m].
    speed : float
        The airspeed [m/s].
    dt : float
        Sample interval [s].
    n : int
        Number of samples.
    rng : numpy.random.Generator
        The random stream.

    Returns
    -------
    ndarray
        (n,) the component at t = k dt [m/s].

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.turbulence import sample_filter
    >>> x = sample_filter("dryden", "w", 2.0, 500.0, 60.0, 0.1, 200000, np.random.default_rng(0))
    >>> round(float(x.std()), 1)
    2.0
    """
    from scipy.linalg import expm, schur, solve_continuous_lyapunov
    from scipy.signal import lfilter

    if sigma == 0.0:
        return np.zeros(n)
    A, B, C, _ = _state_space(*forming_filter(model, component, sigma, scale, speed))
    m = A.shape[0]
    Qc = NOISE_INTENSITY * (B @ B.T)
    VL = np.zeros((2 * m, 2 * m))  # Van Loan (1978): [[-A, Qc], [0, A^T]] dt
    VL[:m, :m] = -A * dt
    VL[:m, m:] = Qc * dt
    VL[m:, m:] = A.T * dt
    E = expm(VL)
    Phi = E[m:, m:].T
    Qd = Phi @ E[:m, m:]
    P = solve_continuous_lyapunov(A, -Qc)
    x0 = _psd_sqrt(P) @ rng.standard_normal(m)
    w = rng.standard_normal((max(n - 1, 0), m)) @ _psd_sqrt(Qd).T  # w_k ~ N(0, Qd)
    # x_{k+1} = Phi x_k + w_k, solved in the Schur basis of Phi (Phi = Z T Z^H, T upper
    # triangular) by first-order recursions, last coordinate first
    T, Z = schur(Phi.astype(complex), output="complex")
    zw = w @ Z.conj()  # rows: Z^H w_k
    z = np.zeros((n, m), dtype=complex)
    z[0] = Z.conj().T @ x0
    for i in range(m - 1, -1, -1):
        u = zw[:, i].copy()
        for j in range(i + 1, m):
            u += T[i, j] * z[:-1, j]
        if n > 1:
            a = T[i, i]
            z[1:, i] = lfilter([1.0], [1.0, -a], u, zi=[a * z[0, i]])[0]
    return np.real(z @ (C @ Z).ravel())


# ------------------------------------------------------------------------------ the description
@dataclass(frozen=True)
class Turbulence:
    """Continuous turbulence of MIL-F-8785C / MIL-HDBK-1797 (docs/turbulence.md), as a description.

    Realised by :func:`flightdyn.simulation.simulate` at the start of each run (frozen at the
    trim's altitude and airspeed) or by :meth:`realise`.  Give either ``intensity`` or
    ``probability`` and/or ``wind_20ft``.

    Parameters
    ----------
    model : {'dryden', 'von-karman'}, optional
        The spectra.
    intensity : {'light', 'moderate', 'severe'}, optional
        The wind at 20 ft and the probability of exceedance together (15 kt and 1e-2, 30 kt
        and 1e-3, 45 kt and 1e-5).
    probability : float, optional
        Probability of exceedance, one of :data:`PROBABILITIES` (the medium/high-altitude
        intensity).
    wind_20ft : float, optional
        Wind speed at 20 ft [m/s] (the low-altitude model).
    seed : int, optional
        The same seed gives the same record.

    Raises
    ------
    flightdyn.errors.InputError
        For an unknown model or intensity, an intensity together with a probability or a
        wind, neither, or a negative seed.

    Examples
    --------
    >>> from flightdyn.turbulence import Turbulence
    >>> t = Turbulence("dryden", intensity="moderate", seed=1)
    >>> p = t.parameters(speed=60.0, altitude=3000.0)
    >>> [round(s, 2) for s in p.sigma], [round(L, 1) for L in p.scale]
    ([2.88, 2.88, 2.88], [533.4, 533.4, 533.4])
    """

    model: str = "dryden"
    intensity: str | None = None
    probability: float | None = None
    wind_20ft: float | None = None
    seed: int = 0

    def __post_init__(self):
        object.__setattr__(self, "model", _model_name(self.model))
        if self.intensity is not None:
            key = str(self.intensity).strip().lower()
            if key not in INTENSITIES:
                close = difflib.get_close_matches(key, list(INTENSITIES), n=1)
                raise InputError(
                    field="turbulence.intensity",
                    value=self.intensity,
                    expected="light, moderate or severe" + (f" (did you mean '{close[0]}'?)" if close else ""),
                )
            if self.probability is not None or self.wind_20ft is not None:
                raise InputError(
                    field="turbulence",
                    value={"intensity": self.intensity, "probability": self.probability, "wind_20ft": self.wind_20ft},
                    expected="either an intensity (light, moderate, severe) or a probability of "
                    "exceedance and/or the wind speed at 20 ft, not both",
                )
            object.__setattr__(self, "intensity", key)
        elif self.probability is None and self.wind_20ft is None:
            raise InputError(
                field="turbulence",
                value={},
                expected="an intensity (light, moderate, severe), or a probability of exceedance and/or wind_20ft",
            )
        if self.probability is not None:
            _probability_index(self.probability)
        if self.wind_20ft is not None and not (math.isfinite(self.wind_20ft) and self.wind_20ft >= 0.0):
            raise InputError(
                field="turbulence.wind_20ft", value=self.wind_20ft, expected="a non-negative wind speed such as '30 kt'"
            )
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) or self.seed < 0:
            raise InputError(field="turbulence.seed", value=self.seed, expected="a non-negative whole number")

    @property
    def realised(self) -> bool:
        """False: a description, not yet a record."""
        return False

    def _w20_and_probability(self):
        if self.intensity is not None:
            return INTENSITIES[self.intensity]
        return self.wind_20ft, self.probability

    def parameters(self, speed: float, altitude: float) -> TurbulenceParameters:
        """The intensities and scale lengths of a flight condition.

        Parameters
        ----------
        speed : float
            Airspeed [m/s], positive.
        altitude : float
            Altitude above the ground [m].

        Returns
        -------
        TurbulenceParameters
        """
        if not (math.isfinite(speed) and speed > 0):
            raise InputError(field="turbulence", value=speed, expected="a positive airspeed to fly through it")
        w20, prob = self._w20_and_probability()
        sig, L = scales_and_intensities(self.model, altitude, wind_20ft=w20, probability=prob)
        return TurbulenceParameters(self.model, sig, L, float(speed), float(altitude))

    def realise(
        self, speed: float, altitude: float, duration: float, dt: float, heading: float = 0.0
    ) -> TurbulenceRecord:
        """A record of this turbulence for a flight condition.

        Each component has its own random stream from ``seed``: a longer record starts with
        the samples of a shorter one (same speed, altitude and dt).

        Parameters
        ----------
        speed : float
            Airspeed [m/s].
        altitude : float
            Altitude above the ground [m].
        duration : float
            The record covers t = 0 to past ``duration`` [s].
        dt : float
            Its time step [s].
        heading : float, optional
            The direction of u_g [rad] (0: north).

        Returns
        -------
        TurbulenceRecord

        Examples
        --------
        >>> from flightdyn.turbulence import Turbulence
        >>> rec = Turbulence("dryden", intensity="light", seed=3).realise(50.0, 300.0, 10.0, 0.01)
        >>> rec.components.shape, rec.end >= 10.0
        ((1002, 3), True)
        """
        if not (dt > 0 and duration > 0):
            raise InputError(
                field="turbulence", value={"duration": duration, "dt": dt}, expected="a positive duration and step"
            )
        p = self.parameters(speed, altitude)
        n = int(math.ceil(duration / dt - 1e-9)) + 2
        streams = np.random.SeedSequence(int(self.seed)).spawn(3)
        comp = np.column_stack(
            [
                sample_filter(self.model, c, p.sigma[k], p.scale[k], p.speed, dt, n, np.random.default_rng(streams[k]))
                for k, c in enumerate(COMPONENTS)
            ]
        )
        return TurbulenceRecord(dt=float(dt), components=comp, heading=float(heading), parameters=p, spec=self)


@dataclass(frozen=True, eq=False)
class TurbulenceRecord:
    """A realised turbulence record; the simulator interpolates it linearly in time and adds
    it to the steady wind (NED).

    Parameters
    ----------
    dt : float
        Time step [s]; sample k is at t = k dt.
    components : ndarray
        (n, 3) u_g, v_g, w_g [m/s] along the turbulence axes (u_g along ``heading``, v_g to
        its right, w_g down).
    heading : float, optional
        The direction of u_g [rad].
    parameters : TurbulenceParameters, optional
        The intensities and scale lengths it was realised with.
    spec : Turbulence, optional
        The description it was realised from.
    """

    dt: float
    components: np.ndarray
    heading: float = 0.0
    parameters: TurbulenceParameters | None = None
    spec: Turbulence | None = None
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def realised(self) -> bool:
        """True: a record."""
        return True

    @property
    def t(self) -> np.ndarray:
        """(n,) the sample times [s]."""
        return np.arange(self.components.shape[0]) * self.dt

    @property
    def end(self) -> float:
        """The time of the last sample [s]."""
        return (self.components.shape[0] - 1) * self.dt

    @property
    def ned(self) -> np.ndarray:
        """(n, 3) velocity of the air [m/s], north, east, down."""
        c, s = math.cos(self.heading), math.sin(self.heading)
        u, v, w = self.components.T
        return np.column_stack([c * u - s * v, s * u + c * v, w])

    def pack(self, tables) -> int:
        """Add the NED record to the engine's tables.

        Parameters
        ----------
        tables : flightdyn.engine.pack.TableStore

        Returns
        -------
        int
            Its table id.
        """
        return tables.add([self.t], self.ned)

    def _arrays(self):
        if "arrays" not in self._cache:
            from .engine.pack import TableStore

            ts = TableStore()
            tid = self.pack(ts)
            self._cache["arrays"] = (tid, *ts.arrays())
        return self._cache["arrays"]

    def sample(self, t) -> tuple[np.ndarray, np.ndarray]:
        """The air velocity and its rate at some times, with the kernel the simulator runs.

        Parameters
        ----------
        t : array_like
            Times [s], any shape.

        Returns
        -------
        velocity, rate : ndarray
            (..., 3) each, NED [m/s] and [m/s^2]; linear in time, held outside the record.
        """
        from .engine.models import turbulence_batch

        tid, TG, TI, TV = self._arrays()
        ts = np.asarray(t, dtype=float)
        flat = np.ascontiguousarray(ts.reshape(-1))
        W = np.zeros((flat.size, 3))
        DW = np.zeros((flat.size, 3))
        turbulence_batch(tid, flat, TG, TI, TV, W, DW)
        return W.reshape(ts.shape + (3,)), DW.reshape(ts.shape + (3,))

    def __call__(self, t, pos=None) -> np.ndarray:
        return self.sample(t)[0]

    def rate(self, t) -> np.ndarray:
        """(..., 3) the rate of the air velocity at the times ``t`` [m/s^2], NED."""
        return self.sample(t)[1]


def realise_for_run(env, x0, duration: float, dt: float):
    """An environment with its turbulence description realised for a run.

    Parameters
    ----------
    env : flightdyn.dynamics.Environment
        The environment.
    x0 : array_like
        The initial state (13,): the record is realised at its airspeed and altitude
        (frozen turbulence), along its air-relative track.
    duration : float
        The run's length [s].
    dt : float
        Its time step [s].

    Returns
    -------
    flightdyn.dynamics.Environment
        ``env`` with a :class:`TurbulenceRecord`; one without turbulence, or with a record
        already, as it is.

    Raises
    ------
    flightdyn.errors.InputError
        If a given record is shorter than the run.
    """
    from dataclasses import replace

    from .frames import quat_to_dcm, quat_to_euler

    turb = getattr(env, "turbulence", None)
    if turb is None:
        return env
    if getattr(turb, "realised", False):
        if turb.end < duration - 1e-9:
            raise InputError(
                field="turbulence",
                value=f"a record of {turb.end:g} s",
                expected=f"a record that covers the run ({duration:g} s)",
            )
        return env
    x0 = np.asarray(x0, dtype=float)
    C = quat_to_dcm(x0[9:13])
    v_air_ned = C.T @ x0[3:6] - np.asarray(env.wind_ned, dtype=float)
    V = float(np.linalg.norm(v_air_ned))
    horiz = math.hypot(v_air_ned[0], v_air_ned[1])
    heading = (
        math.atan2(v_air_ned[1], v_air_ned[0]) if horiz > 1e-6 * max(V, 1e-9) else float(quat_to_euler(x0[9:13])[2])
    )
    rec = turb.realise(V, float(-x0[2]), duration, dt, heading)
    return replace(env, turbulence=rec)
