"""An aircraft without an engine trims in a steady glide: the flight-path angle is set by the
speed, with tan(gamma) = -D/L (steady gliding flight, e.g. Anderson, Aircraft Performance and
Design, sec. 5.7)."""

import numpy as np
import pytest

from flightdyn.analysis.trim import trim
from flightdyn.io.files import load_aircraft


@pytest.fixture(scope="module")
def glider():
    return load_aircraft("model-a")


@pytest.mark.parametrize("V", [34.0, 40.0, 48.0])
def test_glide_angle_is_minus_drag_over_lift(glider, V):
    tr = trim(glider, V, 1500.0)
    assert tr.condition == "glide"
    assert np.tan(tr.gamma) == pytest.approx(-tr.drag / tr.lift, rel=1e-6)
    assert tr.climb_rate == pytest.approx(V * np.sin(tr.gamma), rel=1e-6)
    # weight balance along and across the path
    assert tr.lift == pytest.approx(tr.weight * np.cos(tr.gamma), rel=1e-4)


def test_glider_modes_run_from_the_glide_trim(glider):
    from flightdyn.analysis.modes import analyze

    tr, ss, modes = analyze(glider, 40.0, 1500.0)
    assert tr.condition == "glide"
    names = {m.name for m in modes.modes}
    assert {"short period", "phugoid", "roll", "Dutch roll"} <= names


@pytest.fixture(scope="module")
def engineless():
    """The Navion airframe with its throttle control but no engine: no thrust at any throttle."""
    from dataclasses import replace

    return replace(load_aircraft("navion"), propulsion=())


@pytest.mark.parametrize("gamma", [0.0, 0.05])
def test_level_or_climb_without_thrust_is_refused_naming_the_throttle(engineless, gamma):
    from flightdyn.analysis.trim import solved_controls
    from flightdyn.errors import TrimError

    assert "throttle" not in solved_controls(engineless)
    with pytest.raises(TrimError) as err:
        trim(engineless, 50.0, 1000.0, gamma=gamma)
    msg = str(err.value)
    assert err.value.constraint == "thrust"
    assert "no thrust" in msg and "'throttle' drives no engine" in msg
    assert "glide" in msg and "gamma" in msg


@pytest.mark.parametrize("V", [40.0, 50.0, 60.0])
def test_descent_without_thrust_trims_the_glide(engineless, V):
    """With no thrust the equilibrium along and across the path is L = W cos(gamma),
    D = -W sin(gamma), so tan(gamma) = -D/L whatever descent angle was asked."""
    from flightdyn.dynamics import evaluate

    tr = trim(engineless, V, 1000.0, gamma=-0.05)
    assert tr.condition == "glide" and tr.thrust == 0.0
    assert np.tan(tr.gamma) == pytest.approx(-tr.drag / tr.lift, rel=1e-6)
    assert tr.lift == pytest.approx(tr.weight * np.cos(tr.gamma), rel=1e-4)
    assert tr.drag == pytest.approx(-tr.weight * np.sin(tr.gamma), rel=1e-4)
    assert tr.climb_rate == pytest.approx(V * np.sin(tr.gamma), rel=1e-6)
    np.testing.assert_allclose(evaluate(0.0, tr.state, tr.controls, engineless).xdot[3:9], 0.0, atol=1e-6)
