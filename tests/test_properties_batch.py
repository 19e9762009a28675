"""Batched flight over random aircraft (tests/strategies.py): every member of
:func:`flightdyn.batch.simulate_batch` flies as :func:`flightdyn.simulate` flies it alone,
to 1e-12 (tests/test_batch.py checks the bundled aircraft the same way).

Members start from random states (any attitude, rates, high and negative angles of
attack) in their own steady wind, with their own controls, some on another random aircraft
(a batch of several structures), one from a trim when the aircraft trims; a shared input
moves the elevator.  Random starts often end early (the ground, a divergence): each
member's stop reason and time are the single run's too.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, reject, settings
from hypothesis import strategies as st

import strategies as fst
from flightdyn.analysis.trim import trim
from flightdyn.batch import CHANNELS, simulate_batch
from flightdyn.dynamics import Environment
from flightdyn.errors import InputError, TrimError
from flightdyn.inputs import Doublet
from flightdyn.simulation import simulate
from test_batch import TOL, assert_same, assert_summary

#: the shared elevator input may run into a member's stop (clipped alike in the batch and
#: alone), and random starts include tumbling bodies: the single runs' large-alpha warning of a
#: derivative model is expected there (the batch compares their flights, not their warnings)
pytestmark = [
    pytest.mark.filterwarnings("ignore:input 'elevator' reaches:UserWarning"),
    pytest.mark.filterwarnings(r"ignore:.*\|alpha\| reached:UserWarning"),
    pytest.mark.filterwarnings(r"ignore:.*members passed 90 deg of \|alpha\|:UserWarning"),
]
SETTINGS = settings(
    max_examples=20, deadline=None, derandomize=True, database=None, suppress_health_check=[HealthCheck.too_slow]
)


def _member(data, ac, own_aircraft=None):
    plane = own_aircraft or ac
    wind = data.draw(fst.winds(plane))
    x0 = data.draw(fst.flight_states(plane, wind_ned=wind, max_altitude=3000.0))
    m = {
        "x0": x0,
        "controls": data.draw(fst.control_values(plane)),
        "env": Environment(wind_ned=tuple(float(w) for w in wind)),
    }
    if own_aircraft is not None:
        m["aircraft"] = own_aircraft
    return m


def _single(ac, m, **shared):
    return simulate(
        m.get("aircraft", ac),
        x0=m.get("x0"),
        trim=m.get("trim"),
        controls=m.get("controls"),
        env=m.get("env", Environment()),
        **shared,
    )


@SETTINGS
@given(data=st.data())
def test_members_fly_the_single_runs(data):
    ac = data.draw(fst.aircraft())
    other = data.draw(fst.aircraft())
    members = [_member(data, ac) for _ in range(data.draw(st.integers(1, 3)))]
    members += [_member(data, ac, other) for _ in range(data.draw(st.integers(0, 2)))]
    V = fst.sensible_speed(ac) * data.draw(st.floats(1.1, 1.5))
    try:
        trim(ac, V, 500.0, diagnose=False)
        members.append({"trim": {"speed": V, "altitude": 500.0}})
    except TrimError:
        pass  # no trimmed member for this one
    shared = dict(
        duration=1.0,
        dt=0.002,
        output_rate=100.0,
        inputs={"elevator": Doublet(start=0.3, duration=0.4, amplitude=data.draw(st.floats(-0.05, 0.05)))},
    )
    singles = []
    for m in members:
        try:
            singles.append(_single(ac, m, **shared))
        except InputError as exc:  # a start too stiff for the step: refused alike
            assert exc.field == "dt", exc
            try:
                simulate_batch(ac, [m], **shared)
            except InputError as exc_b:
                assert exc_b.field == "dt" and str(exc_b.expected) == str(exc.expected)
            else:
                raise AssertionError("the batch flew a member that simulate refuses") from None
            reject()
    res = simulate_batch(ac, members, **shared)
    summary = simulate_batch(ac, members, summary_only=True, **shared)
    for i, single in enumerate(singles):
        what = f"member {i} ({members[i].get('aircraft', ac).name})"
        assert res.stop_reason[i] == single.stop_reason == summary.stop_reason[i], what
        assert abs(res.stop_time[i] - single.stop_time) <= TOL, what
        assert_same(res.history(i), single.history, what)
        assert_summary(res, i, single.history)
        np.testing.assert_array_equal(summary.final_state[i], res.final_state[i])
        for name in CHANNELS:
            for stat in ("min", "max", "final"):
                assert summary.channel(name, stat)[i] == res.channel(name, stat)[i], (what, name, stat)
