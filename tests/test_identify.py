"""Mode identification from time responses (the Navion report, eqs. 34-38; least squares)."""

from __future__ import annotations

import numpy as np
import pytest

from flightdyn.analysis.identify import (
    SHORT_EXPERIMENTS,
    extrema,
    first_order,
    fit_damped_sinusoid,
    fit_modes,
    identify_modes,
    log_decrement,
    step_overshoot,
)
from flightdyn.analysis.modes import analyze
from flightdyn.errors import InputError
from flightdyn.io.files import load_aircraft

V0 = 176 * 0.3048


def _damped(t, zeta, wn, amp=0.5, phase=0.4, offset=1.0):
    wd = wn * np.sqrt(1 - zeta**2)
    return offset + amp * np.exp(-zeta * wn * t) * np.cos(wd * t + phase)


def test_log_decrement_on_an_exact_free_response():
    """Successive extrema of a damped cosine are half a damped period apart and their ratio is
    exp(pi zeta / sqrt(1 - zeta^2)), so the Navion report, eqs. 34-36 return zeta and wn exactly up to
    the peak interpolation (parabola through three samples, error O(dt^2))."""
    t = np.arange(0.0, 20.0, 0.01)
    y = _damped(t, 0.2, 2.4)
    r = log_decrement(t, y, y_ss=1.0)
    assert r.zeta == pytest.approx(0.2, rel=1e-3)
    assert r.wn == pytest.approx(2.4, rel=1e-3)
    assert np.all(np.diff(np.sign(r.details["peak_values"])) != 0)


def test_seed_003_worked_numbers():
    """The Navion report, Table 10 (phugoid): Mp = 9.2/7.2 and Tp = 15 s give zeta = 0.0778 by eq. 34
    (the seed prints 0.0758) and wn = pi/(15 sqrt(1 - zeta^2)) = 0.2101 by eq. 35 (seed 0.21)."""
    zeta, wn, Tp = 0.0778, 0.2101, 15.0
    t = np.arange(0.0, 60.0, 0.01)
    # a response whose successive extrema have exactly that ratio and spacing
    wd = np.pi / Tp
    sig = -np.log(9.2 / 7.2) / Tp
    y = np.exp(sig * t) * np.cos(wd * t)
    r = log_decrement(t, y, y_ss=0.0)
    assert r.details["Mp"][0] == pytest.approx(9.2 / 7.2, rel=1e-4)
    assert r.zeta == pytest.approx(zeta, abs=2e-4)
    assert r.wn == pytest.approx(wn, abs=2e-4)


def test_step_overshoot_of_a_second_order_system():
    from scipy.signal import step

    zeta, wn = 0.35, 3.0
    t = np.linspace(0, 15, 15001)
    _, y = step(([wn**2], [1, 2 * zeta * wn, wn**2]), T=t)
    r = step_overshoot(t, y, t_step=0.0, y_ss=1.0)
    assert r.details["Mp"] == pytest.approx(np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2)), rel=1e-4)
    assert r.zeta == pytest.approx(zeta, rel=1e-3)
    assert r.wn == pytest.approx(wn, rel=1e-3)


def test_least_squares_fit_with_a_slow_trend():
    t = np.arange(0.0, 8.0, 0.01)
    y = _damped(t, 0.7, 3.6, amp=0.02) + 0.001 * t  # slow drift (phugoid-like)
    r = fit_damped_sinusoid(t, y)
    assert r.zeta == pytest.approx(0.7, rel=1e-6)
    assert r.wn == pytest.approx(3.6, rel=1e-6)
    assert r.rms_residual < 1e-10


def test_first_order_and_joint_fits():
    t = np.arange(0.0, 1.0, 0.005)
    y = 0.3 - 0.3 * np.exp(-8.43 * t)
    r = first_order(t, y, guess=-3.0)
    assert r.sigma == pytest.approx(-8.43, rel=1e-6)
    assert r.details["t63"] == pytest.approx(1 / 8.43, abs=0.005)
    y2 = y + 0.01 * np.exp(-0.49 * t) * np.cos(2.35 * t)
    roll, dr = fit_modes(t, y2, [-5.0, complex(-0.3, 2.0)])
    assert roll.sigma == pytest.approx(-8.43, rel=1e-5)
    assert dr.wd == pytest.approx(2.35, rel=1e-3)


def test_extrema_and_errors():
    t = np.linspace(0, 10, 1001)
    tp, yp = extrema(t, np.sin(t))
    np.testing.assert_allclose(tp, [np.pi / 2, 3 * np.pi / 2, 5 * np.pi / 2], atol=1e-4)
    with pytest.raises(InputError):
        log_decrement(t, np.exp(-t))  # no oscillation
    with pytest.raises(InputError):
        log_decrement(t[:5], t[:5])


@pytest.fixture(scope="module")
def navion_identification():
    ac = load_aircraft("navion-textbook")
    tr, _, ma = analyze(ac, V0, 0.0)
    return identify_modes(ac, tr, ma, experiments=SHORT_EXPERIMENTS), ma


def _records(recs, mode, method_prefix, channel=None):
    return [
        r
        for r in recs
        if r["mode"] == mode and r["method"].startswith(method_prefix) and (channel is None or r["channel"] == channel)
    ]


@pytest.mark.parametrize("mode", ["short period", "Dutch roll"])
def test_least_squares_identification_within_five_percent(navion_identification, mode):
    """Simulated doublet and pulse responses of the nonlinear model, fitted by least
    squares, agree with the eigenvalues of the linearisation within 5 % (issue 3)."""
    recs, ma = navion_identification
    found = _records(recs, mode, "least-squares damped")
    assert len(found) == 2  # doublet and pulse
    for r in found:
        assert r["stop_reason"] == "duration"
        assert r["wn"] == pytest.approx(ma[mode].wn, rel=0.05), r["input"]
        assert r["zeta"] == pytest.approx(ma[mode].zeta, rel=0.05), r["input"]


def test_log_decrement_identification(navion_identification):
    """The Navion report's method on the doublet responses: within 5 % for the short period (alpha)
    and the Dutch roll (beta); and on the rudder-pulse yaw rate for the Dutch roll."""
    recs, ma = navion_identification
    for mode, ch in (("short period", "alpha"), ("Dutch roll", "beta"), ("Dutch roll", "r")):
        (r,) = _records(recs, mode, "log decrement", ch)
        assert r["wn"] == pytest.approx(ma[mode].wn, rel=0.05), (mode, ch)
        assert r["zeta"] == pytest.approx(ma[mode].zeta, rel=0.05), (mode, ch)


def test_roll_mode_identification(navion_identification):
    recs, ma = navion_identification
    (r,) = _records(recs, "roll", "least-squares sum")
    assert r["eigenvalue"][0] == pytest.approx(ma["roll"].eigenvalue.real, rel=0.05)
