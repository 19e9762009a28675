"""Continuous turbulence (MIL-F-8785C / MIL-HDBK-1797): the scale lengths and intensities
against the handbook's formulas and fig. 7, the generated records against the closed-form
spectra and autocorrelations (within the statistical error of the record length), seeds,
and the compiled simulator against the Python path flying the same record."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from flightdyn.dynamics import Environment
from flightdyn.errors import InputError
from flightdyn.turbulence import (
    FT,
    KNOT,
    Turbulence,
    filter_spectrum,
    filter_variance,
    sample_filter,
    scales_and_intensities,
    spectrum,
)


# ------------------------------------------------------------------ scale lengths and intensities
def test_low_altitude_scales_and_intensities_are_mil_f_8785c_figs_10_and_11():
    h_ft, w20 = 500.0, 30.0 * KNOT
    sig, L = scales_and_intensities("dryden", h_ft * FT, wind_20ft=w20)
    s = 0.177 + 0.000823 * h_ft
    assert L[2] == pytest.approx(h_ft * FT, rel=1e-12)  # L_w = h
    assert L[0] == L[1] == pytest.approx(h_ft / s**1.2 * FT, rel=1e-12)  # L_u = L_v = h/(0.177+0.000823h)^1.2
    assert sig[2] == pytest.approx(0.1 * w20, rel=1e-12)  # sigma_w = 0.1 W20
    assert sig[0] == sig[1] == pytest.approx(0.1 * w20 / s**0.4, rel=1e-12)


def test_high_altitude_intensity_is_fig_7_and_the_scale_1750_or_2500_ft():
    # fig. 7 at 7500 ft: 6.7 ft/s (1e-2, light), 10.1 ft/s (1e-3, moderate), 23.6 ft/s (1e-5, severe)
    for intensity, fts in (("light", 6.7), ("moderate", 10.1), ("severe", 23.6)):
        p = Turbulence("dryden", intensity=intensity).parameters(speed=60.0, altitude=7500 * FT)
        assert p.sigma == pytest.approx((fts * FT,) * 3, rel=1e-12)
        assert p.scale == pytest.approx((1750 * FT,) * 3, rel=1e-12)
    p = Turbulence("von-karman", probability=1e-4).parameters(speed=60.0, altitude=35000 * FT)
    assert p.sigma == pytest.approx((8.1 * FT,) * 3) and p.scale == pytest.approx((2500 * FT,) * 3)


def test_between_1000_and_2000_ft_sigma_and_L_are_interpolated_linearly():
    t = Turbulence("dryden", intensity="moderate")
    lo = t.parameters(60.0, 1000 * FT)
    hi = t.parameters(60.0, 2000 * FT)
    mid = t.parameters(60.0, 1500 * FT)
    np.testing.assert_allclose(mid.sigma, 0.5 * (np.array(lo.sigma) + hi.sigma), rtol=1e-12)
    np.testing.assert_allclose(mid.scale, 0.5 * (np.array(lo.scale) + hi.scale), rtol=1e-12)
    assert lo.scale == pytest.approx((1000 * FT,) * 3)  # the low-altitude law meets 1000 ft
    assert lo.sigma == pytest.approx((0.1 * 30 * KNOT,) * 3)


def test_missing_or_wrong_parameters_are_refused_by_name():
    with pytest.raises(InputError, match="wind_20ft"):
        Turbulence("dryden", probability=1e-3).parameters(60.0, 100.0)  # low altitude needs W20
    with pytest.raises(InputError, match="probability"):
        Turbulence("dryden", wind_20ft=10.0).parameters(60.0, 3000.0)  # high altitude needs P
    with pytest.raises(InputError, match="1e-05"):
        Turbulence("dryden", probability=5e-3)
    with pytest.raises(InputError, match="not both"):
        Turbulence("dryden", intensity="light", probability=1e-2)
    with pytest.raises(InputError, match="did you mean 'moderate'"):
        Turbulence("dryden", intensity="moderat")
    with pytest.raises(InputError, match="von-karman"):
        Turbulence("karmann", intensity="light")


# ------------------------------------------------------------------ the filters and the records
@pytest.mark.parametrize("comp", ["u", "v", "w"])
def test_dryden_filters_are_the_spectra_exactly(comp):
    w = np.logspace(-3, 2, 50)
    np.testing.assert_allclose(
        filter_spectrum("dryden", comp, w, 2.0, 300.0, 50.0), spectrum("dryden", comp, w, 2.0, 300.0, 50.0), rtol=1e-12
    )
    assert filter_variance("dryden", comp, 2.0, 300.0, 50.0) == pytest.approx(4.0, rel=1e-9)


@pytest.mark.parametrize("comp, var", [("u", 0.969), ("v", 0.962), ("w", 0.962)])
def test_von_karman_approximations_follow_the_spectrum_within_5_percent(comp, var):
    L, V = 762.0, 100.0
    x = np.logspace(-2, 1, 200)  # L omega / V up to 10
    ratio = filter_spectrum("von-karman", comp, x * V / L, 1.0, L, V) / spectrum(
        "von-karman", comp, x * V / L, 1.0, L, V
    )
    assert np.max(np.abs(ratio - 1.0)) < 0.05
    # the exact spectrum integrates to sigma^2; the approximation misses the tail above L omega/V = 10
    from scipy.integrate import quad

    exact = quad(lambda w: spectrum("von-karman", comp, w, 1.0, L, V), 0, np.inf, limit=400)[0]
    assert exact == pytest.approx(1.0, rel=1e-4)
    assert filter_variance("von-karman", comp, 1.0, L, V) == pytest.approx(var, abs=5e-4)


def _record(model, comp, n, dt, T, seed=3, sigma=1.5):
    L, V = 50.0 * T, 50.0
    return sample_filter(model, comp, sigma, L, V, dt, n, np.random.default_rng(seed)), sigma, L, V


@pytest.mark.parametrize("comp", ["u", "w"])
def test_dryden_record_has_the_closed_form_variance_and_autocorrelation(comp):
    """R_u(tau) = sigma^2 exp(-tau/T), R_w(tau) = sigma^2 (1 - tau/(2T)) exp(-tau/T), T = L/V
    (the Fourier transforms of the Dryden spectra), from a record of 20000 T."""
    T, dt, n = 1.0, 0.05, 400_000
    x, sigma, L, V = _record("dryden", comp, n, dt, T)
    tol = 4.0 * math.sqrt(2.0 * T / (n * dt))  # 4 standard errors of an estimate over n dt
    assert np.var(x) / sigma**2 == pytest.approx(1.0, abs=tol)
    for tau in (0.5, 1.0, 2.0, 3.0):
        k = int(round(tau / dt))
        r = np.mean(x[:-k] * x[k:]) / sigma**2
        closed = math.exp(-tau / T) * (1.0 if comp == "u" else 1.0 - tau / (2.0 * T))
        assert r == pytest.approx(closed, abs=tol), tau


@pytest.mark.parametrize("model, comp", [("dryden", "u"), ("dryden", "v"), ("von-karman", "u"), ("von-karman", "w")])
def test_record_spectrum_is_the_closed_form(model, comp):
    """Welch estimate of the sampled record against the filter's spectrum with its aliases
    (sum_k Phi(|omega + k omega_s|)); bands of 16 bins, 5 standard errors."""
    from scipy.signal import welch

    T, dt, n, nseg = 1.0, 0.05, 400_000, 4096
    x, sigma, L, V = _record(model, comp, n, dt, T)
    f, P = welch(x, fs=1.0 / dt, nperseg=nseg)
    omega = 2.0 * math.pi * f
    ws = 2.0 * math.pi / dt
    expected = sum(filter_spectrum(model, comp, np.abs(omega + k * ws), sigma, L, V) for k in range(-6, 7))
    segments = 2 * n // nseg - 1  # Hann, 50 % overlap
    for centre in (0.05, 0.3, 1.0, 3.0, 10.0):  # omega T
        i = int(np.argmin(np.abs(omega * T - centre)))
        band = slice(max(i - 8, 1), i + 8)
        est = np.mean(P[band] / (2.0 * math.pi)) / np.mean(expected[band])
        se = 1.0 / math.sqrt(
            0.95 * segments * (band.stop - band.start) / 2.0
        )  # overlapping segments, adjacent bins correlated
        assert est == pytest.approx(1.0, abs=5.0 * se), centre


def test_von_karman_record_variance_is_the_filter_variance():
    T, dt, n = 1.0, 0.05, 400_000
    x, sigma, L, V = _record("von-karman", "v", n, dt, T, seed=11)
    tol = 4.0 * math.sqrt(2.0 * 2.0 * T / (n * dt))
    assert np.var(x) / filter_variance("von-karman", "v", sigma, L, V) == pytest.approx(1.0, abs=tol)


def test_same_seed_same_record_longer_record_same_beginning():
    t = Turbulence("dryden", intensity="moderate", seed=7)
    a = t.realise(55.0, 800.0, duration=30.0, dt=0.01)
    b = t.realise(55.0, 800.0, duration=30.0, dt=0.01)
    c = t.realise(55.0, 800.0, duration=60.0, dt=0.01)
    d = dataclasses.replace(t, seed=8).realise(55.0, 800.0, duration=30.0, dt=0.01)
    np.testing.assert_array_equal(a.components, b.components)
    np.testing.assert_array_equal(a.components, c.components[: a.components.shape[0]])
    assert np.max(np.abs(a.components - d.components)) > 0.1
    # the three components are independent streams: uncorrelated over a record of 5000 T_u
    long = Turbulence("dryden", intensity="moderate", seed=7).realise(50.0, 50.0, duration=20000.0, dt=0.05)
    T_u = long.parameters.time_constants()[0]
    tol = 4.0 * math.sqrt(2.0 * T_u / 20000.0)
    for i, j in ((0, 1), (0, 2), (1, 2)):
        assert abs(np.corrcoef(long.components[:, i], long.components[:, j])[0, 1]) < tol


def test_record_is_interpolated_linearly_by_the_kernel_and_rotated_to_the_heading():
    rec = Turbulence("dryden", intensity="light", seed=2).realise(50.0, 500.0, 5.0, 0.1, heading=math.radians(90))
    ned = rec.ned
    np.testing.assert_allclose(ned[:, 1], rec.components[:, 0], atol=1e-15)  # u_g points east
    np.testing.assert_allclose(ned[:, 0], -rec.components[:, 1], atol=1e-15)  # v_g (right of east) south
    t = np.array([0.25, 1.05, 3.33])
    w, dw = rec.sample(t)
    for k in range(3):
        np.testing.assert_allclose(w[:, k], np.interp(t, rec.t, ned[:, k]), rtol=0, atol=1e-12)
    i = (t / 0.1).astype(int)
    np.testing.assert_allclose(dw, (ned[i + 1] - ned[i]) / 0.1, rtol=1e-9)


# ------------------------------------------------------------------ flying through it
@pytest.fixture(scope="module")
def navion():
    import flightdyn as fd

    return fd.load_aircraft("navion")


def _fly(ac, env, duration=20.0, **kw):
    import flightdyn as fd

    return fd.simulate(ac, duration=duration, trim={"speed": 55.0, "altitude": 600.0}, env=env, **kw)


def test_same_seed_same_flight_on_the_compiled_engine(navion):
    env = Environment(turbulence=Turbulence("von-karman", intensity="severe", seed=4))
    a, b = _fly(navion, env), _fly(navion, env)
    assert a.compiled and b.compiled
    assert np.array_equal(a.history["V"], b.history["V"]) and np.array_equal(a.history["q"], b.history["q"])
    c = _fly(navion, Environment(turbulence=Turbulence("von-karman", intensity="severe", seed=5)))
    assert np.max(np.abs(c.history["V"] - a.history["V"])) > 0.1
    # the turbulence is felt: the airspeed moves by about the longitudinal intensity
    p = a.turbulence.parameters
    assert a.turbulence.parameters.altitude == pytest.approx(600.0)
    assert p.speed == pytest.approx(55.0, rel=1e-9)
    assert 0.2 * p.sigma[0] < np.std(a.history["V"]) < 3.0 * p.sigma[0]


def test_air_data_in_the_history_see_the_record(navion):
    """V of the history is |v_inertial - C (wind + turbulence(t))|, the record sampled at t."""
    from flightdyn.frames import quat_to_dcm

    r = _fly(
        navion,
        Environment(wind_ned=(2.0, -1.0, 0.0), turbulence=Turbulence("dryden", intensity="moderate")),
        duration=5.0,
    )
    h = r.history
    x = np.column_stack([h["north"], h["east"], -h["altitude"], h["u"], h["v"], h["w"], h["p"], h["q"], h["r"]])
    from flightdyn.frames import euler_to_quat

    q = euler_to_quat(h["phi"], h["theta"], h["psi"])
    wind = np.array([2.0, -1.0, 0.0]) + r.turbulence(h.t)
    v_air = x[:, 3:6] - np.einsum("nij,nj->ni", quat_to_dcm(q), wind)
    np.testing.assert_allclose(np.linalg.norm(v_air, axis=1), h["V"], rtol=1e-9)


def test_compiled_run_equals_the_python_path_run_on_the_same_turbulence(navion):
    from test_engine_parity import _python_twin

    rec = Turbulence("dryden", intensity="severe", seed=9).realise(55.0, 600.0, 3.0, 0.01)
    env = Environment(turbulence=rec)
    a = _fly(navion, env, duration=3.0)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        b = _fly(_python_twin(navion), env, duration=3.0)
    assert a.compiled and not b.compiled
    for ch in ("V", "alpha", "beta", "q", "theta", "altitude", "nz"):
        np.testing.assert_allclose(
            a.history[ch], b.history[ch], rtol=0, atol=1e-9 * (np.max(np.abs(b.history[ch])) + 1.0), err_msg=ch
        )


def test_a_record_shorter_than_the_run_is_refused(navion):
    rec = Turbulence("dryden", intensity="light").realise(55.0, 600.0, 2.0, 0.01)
    with pytest.raises(InputError, match="covers the run"):
        _fly(navion, Environment(turbulence=rec), duration=5.0)


# ------------------------------------------------------------------ scenario files
def test_scenario_wind_turbulence(tmp_path):
    from flightdyn.io.files import load_scenario

    f = tmp_path / "s.yaml"
    f.write_text(
        "aircraft: navion\nduration: 2 s\nwind:\n  east: 3 m/s\n"
        "  turbulence: {model: von-karman, intensity: moderate, seed: 3}\n"
    )
    sc, file = load_scenario(f)
    t = sc.wind.turbulence.build(file)
    assert t == Turbulence("von-karman", intensity="moderate", seed=3)
    f.write_text("wind:\n  turbulence: {model: dryden, wind_20ft: 15 kt, probability: 1e-2}\n")
    sc, file = load_scenario(f)
    t = sc.wind.turbulence.build(file)
    assert t.wind_20ft == pytest.approx(15 * KNOT) and t.probability == 1e-2
    f.write_text("wind:\n  turbulence: {model: dryden, probability: 3e-3}\n")
    with pytest.raises(InputError, match=r"wind\.turbulence\.probability.*MIL-F-8785C fig\. 7"):
        load_scenario(f)
    f.write_text("wind:\n  turbulence: {model: dryden, intensity: light, wind_20ft: 15 kt}\n")
    sc, file = load_scenario(f)
    with pytest.raises(InputError, match=r"wind\.turbulence.*not both"):
        sc.wind.turbulence.build(file)


def test_a_scenario_with_turbulence_runs_on_the_compiled_engine(tmp_path):
    import flightdyn as fd

    f = tmp_path / "s.yaml"
    f.write_text(
        "aircraft: navion\ninitial: {trim: {speed: 55 m/s, altitude: 600 m}}\nduration: 2 s\n"
        "wind:\n  turbulence: {model: von-karman, intensity: moderate, seed: 3}\n"
    )
    r = fd.run_scenario(f)
    assert r.compiled and r.turbulence is not None
    assert r.turbulence.spec == Turbulence("von-karman", intensity="moderate", seed=3)
    assert r.turbulence.parameters.altitude == pytest.approx(600.0) and r.turbulence.end >= 2.0
