"""ISA against the standard tables (U.S. Standard Atmosphere 1976 / ICAO Doc 7488,
geopotential altitude)."""

import pytest

from flightdyn.atmosphere import isa

# altitude [m], T [K], p [Pa], rho [kg/m^3], a [m/s]  -- USSA 1976 table values
TABLE = [
    (0.0, 288.15, 101325.0, 1.2250, 340.29),
    (1000.0, 281.65, 89874.6, 1.11164, 336.43),
    (5000.0, 255.65, 54019.9, 0.73612, 320.53),
    (11000.0, 216.65, 22632.1, 0.36392, 295.07),
    (15000.0, 216.65, 12044.6, 0.19367, 295.07),
    (20000.0, 216.65, 5474.89, 0.08803, 295.07),
]


@pytest.mark.parametrize("h,T,p,rho,a", TABLE)
def test_isa_table(h, T, p, rho, a):
    s = isa(h)
    assert float(s.temperature) == pytest.approx(T, rel=1e-5)
    assert float(s.pressure) == pytest.approx(p, rel=2e-4)
    assert float(s.density) == pytest.approx(rho, rel=5e-4)
    assert float(s.speed_of_sound) == pytest.approx(a, rel=1e-4)


def test_isa_is_vectorised_and_continuous_at_layer_boundaries():
    import numpy as np

    h = np.array([10999.999, 11000.0, 19999.999, 20000.0])
    s = isa(h)
    assert abs(s.pressure[0] - s.pressure[1]) < 1e-2
    assert abs(s.pressure[2] - s.pressure[3]) < 1e-2
