"""A user's rotary-balance table (``aerodynamics.table``) in place of the strip theory."""

from __future__ import annotations

import csv

import numpy as np
import pytest
import yaml

from flightdyn.aero.base import FlowState
from flightdyn.aero.spin import load_spin_airplane, spin_tables
from flightdyn.errors import InputError
from flightdyn.examples import resolve
from flightdyn.io.files import load_aircraft


def _write_table(path, alpha_deg, omega):
    t = spin_tables(load_spin_airplane("model-a"), 4, alpha_deg=alpha_deg, omega=omega, configs=("BWHV",))
    co = t.configurations["BWHV"]
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        fh.write("# rotary-balance data (here: flightdyn's own strip theory, for the test)\n")
        w.writerow(["alpha_deg", "omega", "CX", "CY", "CZ", "Cl", "Cm", "Cn"])
        for i, a in enumerate(alpha_deg):
            for j, o in enumerate(omega):
                w.writerow(
                    [
                        a,
                        o,
                        -co["CA"][i, j],
                        co["CY"][i, j],
                        -co["CN"][i, j],
                        co["Cl"][i, j],
                        co["Cm"][i, j],
                        co["Cn"][i, j],
                    ]
                )


def _aircraft_with_table(tmp_path, rows=None):
    raw = yaml.safe_load(resolve("model-a").read_text())
    aero = raw["aerodynamics"]
    for k in ("spin_geometry", "tail", "alpha_grid", "omega_grid", "rudder_shielding"):
        aero.pop(k, None)
    aero["table"] = "rotary.csv"
    f = tmp_path / "plane.yaml"
    f.write_text(yaml.safe_dump(raw))
    return f


def test_user_table_gives_the_same_model_on_its_grid(tmp_path):
    a_deg = [0.0, 20.0, 40.0, 60.0, 90.0]
    om = [-0.8, -0.4, 0.0, 0.4, 0.8]
    _write_table(tmp_path / "rotary.csv", a_deg, om)
    ac = load_aircraft(_aircraft_with_table(tmp_path))
    ref = load_aircraft("model-a")
    for a in (40.0, 60.0):
        for w in (0.0, 0.4, -0.8):
            Om = 2 * w * 30.0 / 7.46
            ar = np.radians(a)
            flow = FlowState(V=30.0, alpha=ar, beta=0.0, p=Om * np.cos(ar), r=Om * np.sin(ar))
            z = {"elevator": 0.0, "aileron": 0.0, "rudder": 0.0}
            assert np.allclose(
                ac.aero.coefficients(flow, z).as_array(), ref.aero.coefficients(flow, z).as_array(), atol=1e-9
            )


def test_incomplete_user_table_is_a_clear_error(tmp_path):
    p = tmp_path / "rotary.csv"
    p.write_text("alpha_deg,omega,CX,CY,CZ,Cl,Cm,Cn\n0,0,0,0,0,0,0,0\n10,0,0,0,0,0,0,0\n10,0.5,0,0,0,0,0,0\n")
    with pytest.raises(InputError) as e:
        load_aircraft(_aircraft_with_table(tmp_path))
    assert "rotary.csv" in str(e.value) and "full grid" in str(e.value)
