"""The Navion report's performance check: at full throttle in level flight the Navion settles at the
speed where propeller thrust equals drag.  The simulator must settle where an independent
thrust = drag balance puts it (docs/validation/navion_performance.md explains why that
speed is below the published 174 mph)."""

import numpy as np
import pytest
from scipy.optimize import brentq

from flightdyn.dynamics import Environment
from flightdyn.inputs import Constant
from flightdyn.simulation import simulate


def _level_excess_thrust(ac, V, rho):
    """T - D at full throttle in level flight, lift = weight, from the model's own coefficients
    (alpha from the lift equation; no trim solver involved)."""
    d = ac.aero.d
    m = ac.mass.state(0).mass
    S = ac.reference.area
    q = 0.5 * rho * V * V
    CL = m * 9.80665 / (q * S)
    alpha = (CL - d.CL0) / d.CLa  # elevator lift (CLde) neglected: < 1 % of CL here
    CD = d.CD0 + d.CDa * alpha + d.k * CL**2
    T = float(ac.propulsion[0].thrust(V * np.cos(alpha), rho, 1.0))
    return T - q * S * CD


def test_full_throttle_level_flight_is_where_thrust_equals_drag(navion):
    from flightdyn.analysis.trim import trim

    h = 300.0
    rho = float(Environment().density(h))
    v_balance = brentq(lambda V: _level_excess_thrust(navion, V, rho), 40.0, 120.0)
    # the 6-DOF trim just below that speed needs (almost) full throttle ...
    v0 = 0.997 * v_balance
    tr = trim(navion, v0, h)
    assert tr.controls["throttle"] == pytest.approx(1.0, abs=0.015)
    # ... and the simulator, held at full throttle there, stays in level flight at that speed
    res = simulate(
        navion,
        duration=120.0,
        dt=0.01,
        trim={"speed": v0, "altitude": h},
        inputs={"throttle": Constant(1.0, absolute=True)},
    )
    assert np.max(np.abs(res.history["V"] - v_balance)) < 0.3
    # the small excess thrust of full over trim throttle goes into energy height at the
    # rate (T_full - T_trim) V / W (energy equation; drag is the trimmed drag to first order)
    W = navion.mass.state(0).mass * 9.80665
    rho = float(Environment().density(h))
    dT = float(
        navion.propulsion[0].thrust(v0, rho, 1.0) - navion.propulsion[0].thrust(v0, rho, tr.controls["throttle"])
    )
    He = res.history["altitude"] + res.history["V"] ** 2 / (2 * 9.80665)
    assert He[-1] - He[0] == pytest.approx(dT * v0 / W * 120.0, rel=0.15)
    # well short of the published 174 mph (77.8 m/s): docs/validation/navion_performance.md
    assert v_balance < 0.9 * 77.8
