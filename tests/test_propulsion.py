"""Momentum-theory propeller against its closed form (the Navion report, eqs. 32-33)."""

import numpy as np
import pytest

from flightdyn.propulsion import MomentumPropeller

PROP = MomentumPropeller(diameter=2.1336, rated_power=212.5e3, efficiency=0.8)


def test_static_thrust_closed_form():
    rho = 1.225
    A = PROP.disc_area
    P = 0.8 * 212.5e3
    T0 = (2 * rho * A) ** (1 / 3) * P ** (2 / 3)  # from T = 2 rho A vi^2, P = T vi
    assert float(PROP.thrust(0.0, rho, 1.0)) == pytest.approx(T0, rel=1e-10)


@pytest.mark.parametrize("V", [5.0, 30.0, 60.0, 90.0])
@pytest.mark.parametrize("rho", [1.225, 0.7364])
def test_thrust_satisfies_both_momentum_equations(V, rho):
    T = float(PROP.thrust(V, rho, 0.7))
    vi = float(PROP.induced_velocity(V, rho, 0.7))
    P = 0.8 * 212.5e3 * 0.7 * rho / 1.225
    assert T == pytest.approx(2 * rho * PROP.disc_area * vi * (V + vi), rel=1e-12)
    assert T * (V + vi) == pytest.approx(P, rel=1e-9)
    # the root is the one real positive root of the cubic vi (V + vi)^2 = P / (2 rho A)
    roots = np.roots([1.0, 2 * V, V * V, -P / (2 * rho * PROP.disc_area)])
    real = roots[np.abs(roots.imag) < 1e-9].real
    assert vi == pytest.approx(real[real > 0].max(), rel=1e-9)


def test_high_speed_limit_is_power_over_speed():
    V = 400.0
    T = float(PROP.thrust(V, 1.225, 1.0))
    assert T == pytest.approx(0.8 * 212.5e3 / V, rel=0.01)
