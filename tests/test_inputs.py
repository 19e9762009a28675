"""Input signals: their defining shapes, sums, file forms, and clipping at control limits."""

import numpy as np
import pytest

from flightdyn.errors import InputError
from flightdyn.inputs import Doublet, Multistep3211, Pulse, Ramp, Step, Table, signal_from_spec

T = np.linspace(-1.0, 12.0, 130001)
DT = T[1] - T[0]


def test_doublet_has_zero_mean_and_the_right_extremes():
    s = Doublet(1.0, 2.0, 0.1).sample(T)
    assert s.max() == 0.1 and s.min() == -0.1
    assert np.sum(s) * DT == pytest.approx(0.0, abs=1e-4)


def test_3211_area_and_switching_times():
    s = Multistep3211(0.0, 7.0, 1.0).sample(T)
    assert np.sum(s) * DT == pytest.approx(3 - 2 + 1 - 1, abs=1e-3)
    sign_changes = np.flatnonzero(np.diff(np.sign(s)) != 0)
    np.testing.assert_allclose(T[sign_changes[1:4]], [3.0, 5.0, 6.0], atol=2 * DT)


def test_pulse_ramp_step_and_sum():
    assert np.sum(Pulse(2.0, 0.5, 4.0).sample(T)) * DT == pytest.approx(2.0, abs=1e-3)
    r = Ramp(1.0, 2.0, 3.0)
    assert (r(0.5), r(2.0), r(10.0)) == (0.0, 1.5, 3.0)
    total = (Step(1.0, 1.0) + Pulse(2.0, 1.0, 1.0)).sample(np.array([0.0, 1.5, 2.5, 3.5]))
    np.testing.assert_allclose(total, [0.0, 1.0, 2.0, 1.0])


def test_table_interpolates_and_holds():
    t = Table((0.0, 10.0), (0.2, 1.0))
    assert t(-5) == 0.2 and t(5.0) == pytest.approx(0.6) and t(20) == 1.0


def test_file_form_with_units_and_errors():
    s = signal_from_spec(
        {"type": "doublet", "start": "1 s", "duration": "1000 ms", "amplitude": "2 deg"},
        control="elevator",
        file="f.yaml",
    )
    assert s(1.2) == pytest.approx(np.radians(2))
    with pytest.raises(InputError, match="inputs.elevator.type"):
        signal_from_spec({"type": "sine"}, control="elevator", file="f.yaml")
    with pytest.raises(InputError, match="inputs.elevator.amplitude"):
        signal_from_spec({"type": "step", "start": "1 s", "amplitude": "2 kg"}, control="elevator", file="f.yaml")


def test_inputs_are_clipped_at_the_control_limits(navion):
    from flightdyn.simulation import simulate

    with pytest.warns(UserWarning, match="'elevator' reaches .* beyond its limit"):  # said before the run
        res = simulate(
            navion,
            duration=1.0,
            dt=0.01,
            trim={"speed": 60.0, "altitude": 1000.0},
            inputs={"elevator": Step(0.2, np.radians(80.0))},
        )
    assert res.history["elevator"].max() == pytest.approx(navion.controls["elevator"].max)


def test_the_limit_check_names_each_runs_own_peak_of_the_same_input():
    """One doublet checked against two initial elevator settings (two members of a batch
    share the input): each warning names that run's peak, initial value plus amplitude, and
    its own excess over the limit; a setting that keeps it inside gets none."""
    from flightdyn.aircraft import ControlSpec
    from flightdyn.inputs import check_signals

    sig = {"elevator": Doublet(1.0, 1.0, np.radians(5.0))}
    ctl = {"elevator": ControlSpec("elevator", np.radians(-20.0), np.radians(20.0))}
    for base_deg in (17.0, 18.0, 10.0, 18.0):
        w = check_signals(sig, {"elevator": np.radians(base_deg)}, ctl, 10.0)
        if base_deg + 5.0 <= 20.0:
            assert w == []
        else:
            assert len(w) == 1
            assert f"reaches {base_deg + 5.0:.3g} deg at t = 1 s, {base_deg - 15.0:.3g} deg beyond" in w[0]
