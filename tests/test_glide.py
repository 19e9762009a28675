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
