"""Momentum-theory propeller against its closed form (the Navion report, eqs. 32-33)."""

import numpy as np
import pytest

from flightdyn.engine.models import induced_velocity
from flightdyn.propulsion import MomentumPropeller, momentum_induced_velocity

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


@pytest.mark.parametrize("rho", [1.225, 0.4])
def test_no_shaft_power_gives_no_thrust(rho):
    """Zero shaft power (throttle 0, or a negative throttle, clipped) does no work on the air:
    the momentum equations T = 2 rho A v_i (V + v_i), T (V + v_i) = 0 give v_i = 0 and T = 0
    exactly, at any axial speed V >= 0 (McCormick, sec. 6.2)."""
    V = np.concatenate([np.linspace(0.0, 200.0, 2001), 10.0 ** np.linspace(-8.0, 3.0, 1101)])
    for throttle in (0.0, -0.5):
        th = np.full(V.shape, throttle)
        assert np.array_equal(PROP.thrust(V, rho, th), np.zeros(V.shape))
        assert np.array_equal(PROP.induced_velocity(V, rho, th), np.zeros(V.shape))
        assert np.array_equal(PROP.power(V, rho, th), np.zeros(V.shape))
    assert np.array_equal(momentum_induced_velocity(V, 0.0), np.zeros(V.shape))
    assert all(induced_velocity(a, 0.0) == 0.0 for a in V[::50])
    assert float(PROP.thrust(30.0, rho, 0.0)) == 0.0


def test_powered_root_satisfies_the_momentum_equation():
    """With any power (K > 0) the induced velocity is the positive root of momentum theory's
    v (V + v)^2 = K (McCormick, *Aerodynamics, Aeronautics and Flight Mechanics*, sec. 6.2),
    over speeds, densities and throttles down to 1e-12; the numpy model gives the kernel's
    root, and the thrust is 2 rho A v_i (V + v_i) with T (V + v_i) the propeller's power."""
    rng = np.random.default_rng(20240607)
    n = 400
    V = np.concatenate([np.zeros(20), rng.uniform(0.0, 150.0, n - 40), 10.0 ** rng.uniform(-6, 3, 20)])
    rho = rng.uniform(0.3, 1.3, n)
    throttle = np.concatenate([10.0 ** rng.uniform(-12, 0, n // 2), rng.uniform(1e-3, 1.0, n - n // 2)])
    rng.shuffle(throttle)
    P = PROP.efficiency * PROP.rated_power * throttle * rho / 1.225
    K = P / (2.0 * rho * PROP.disc_area)
    assert np.all(K > 0.0)
    v = np.array([induced_velocity(a, k) for a, k in zip(V, K)])
    assert np.all(v > 0.0)
    assert np.allclose(v * (V + v) ** 2, K, rtol=1e-10, atol=0.0)
    # the root is the positive one: the cubic rises for v > 0, so no smaller positive root
    assert np.all((0.5 * v) * (V + 0.5 * v) ** 2 < K)
    assert np.array_equal(PROP.induced_velocity(V, rho, throttle), v)
    T = PROP.thrust(V, rho, throttle)
    assert np.array_equal(T, 2.0 * rho * PROP.disc_area * v * (V + v))
    assert np.allclose(T * (V + v), P, rtol=1e-10, atol=0.0)
