"""Monte Carlo studies (flightdyn.montecarlo): dispersion files checked with clear errors,
draws with the stated distributions and correlations, statistics against closed forms (the
default start speed 1.3 V_stall ~ sqrt(m): its mean and spread under a mass dispersion by
the delta method), reproducible across processes, the command line."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from flightdyn.errors import InputError
from flightdyn.montecarlo import load_dispersions, prepare_study, quantile_interval, run_montecarlo, statistics, wilson


@pytest.fixture(scope="module")
def navion_raw():
    from flightdyn.examples import resolve
    from flightdyn.io.files import read_yaml

    return read_yaml(resolve("navion"), "aircraft")


def write(tmp_path, text, name="disp.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


# ----------------------------------------------------------------------------- closed forms
def test_mass_dispersion_gives_the_delta_method_spread_of_the_start_speed(tmp_path):
    """With no speed given, a run starts at 1.3 V_stall = 1.3 sqrt(2 m g / (rho S CLmax)), so
    V = V0 sqrt(m / m0) run by run, and for m ~ N(m0, (0.05 m0)^2) the delta method gives the
    mean V0 (1 - s^2/8) and the standard deviation V0 s/2 (1 + s^2/16) (s = 0.05, second
    order); the study's intervals must hold them, and P(V > V0) = P(m > m0) = 1/2 must lie in
    the Wilson interval."""
    from flightdyn.io.files import load_aircraft
    from flightdyn.simulation import default_start

    ac = load_aircraft("navion")
    v0 = default_start(ac)["speed"]
    m0 = ac.mass.state(0.0).mass
    d = tmp_path / "disp.yaml"
    d.write_text(f"mass.mass: {{normal: {{std: 5 %}}}}\nevents:\n  fast: 'start_speed > {v0!r} m/s'\n")
    st = prepare_study("navion", d, runs=300, seed=11, duration=0.05)
    res = run_montecarlo(st, out=tmp_path / "out", scheduler="serial")
    ds = res.dataset
    m, v = ds["mass.mass"].values, ds["start_speed"].values
    np.testing.assert_allclose(v, v0 * np.sqrt(m / m0), rtol=1e-9)
    s = 0.05
    # 99.9 % intervals: a fixed seed, so the chance that this test fails with a correct
    # sampler is 0.1 % per interval (the reported 95 % ones are the same formulas)
    stats = statistics(ds, outcomes=("start_speed",), events=st.dispersions.events, confidence=0.999)
    e = stats["outcomes"]["start_speed"]
    lo, hi = e["mean_interval"]
    assert lo < v0 * (1 - s * s / 8) < hi
    lo, hi = e["std_interval"]
    assert lo < v0 * s / 2 * (1 + s * s / 16) < hi
    lo, hi = stats["events"]["fast"]["interval"]
    assert lo < 0.5 < hi
    # the median is V0 exactly (V is monotonic in m, the median of m is m0)
    lo, hi = e["p50"]["interval"]
    assert lo < v0 < hi
    assert stats["stop_reasons"]["duration"]["count"] == 300 and stats["failed"] == 0
    k = int(np.sum(v > v0))
    assert res.statistics()["events"]["fast"]["interval"] == list(wilson(k, 300, 0.95))


def test_draws_follow_the_distributions_and_the_correlation(navion_raw):
    """Normal and uniform marginals (mean, spread) and the requested correlation, each inside
    its 99.9 % sampling interval (the Fisher z interval for the correlation)."""
    from scipy.stats import norm

    disp = load_dispersions(
        {
            "mass.mass": {"normal": {"std": "100 kg", "mean": "1400 kg"}},
            "mass.Iyy": {"normal": {"std": "10 %"}},
            "aerodynamics.Cma": {"uniform": {"low": "-0.8", "high": "-0.6"}},
            "correlation": [["mass.mass", "mass.Iyy", 0.8], ["mass.mass", "aerodynamics.Cma", -0.5]],
        },
        aircraft_raw=navion_raw,
    )
    n = 20000
    X = disp.sample(n, seed=5)
    z = norm.ppf(0.9995)
    assert abs(X[:, 0].mean() - 1400.0) < z * 100 / math.sqrt(n)
    assert abs(X[:, 0].std() / 100.0 - 1) < z / math.sqrt(2 * n)
    lo, hi = X[:, 2].min(), X[:, 2].max()
    assert -0.8 <= lo and hi <= -0.6 and abs(X[:, 2].mean() + 0.7) < z * 0.2 / math.sqrt(12 * n)
    r = np.corrcoef(X[:, 0], X[:, 1])[0, 1]
    assert abs(np.arctanh(r) - np.arctanh(0.8)) < z / math.sqrt(n - 3)
    # the uniform one through the copula: Pearson correlation of m with Phi(z) is rho * sqrt(3/pi)
    r = np.corrcoef(X[:, 0], X[:, 2])[0, 1]
    assert abs(np.arctanh(r) - np.arctanh(-0.5 * math.sqrt(3 / math.pi))) < z / math.sqrt(n - 3)
    # more runs extend fewer: the first rows are the same
    np.testing.assert_array_equal(disp.sample(50, seed=5), X[:50])


def test_interval_formulas_against_closed_forms():
    """Wilson's interval for 0 of 10 is [0, z^2/(n + z^2)]; for 50 of 100 it is symmetric about
    1/2; the order-statistic interval of the median of n = 9 is between the 2nd and 8th values
    (binomial ranks, coverage 96 %)."""
    z = 1.959963984540054
    lo, hi = wilson(0, 10)
    assert lo == 0.0 and hi == pytest.approx(z * z / (10 + z * z), rel=1e-12)
    lo, hi = wilson(50, 100)
    assert lo + hi == pytest.approx(1.0, abs=1e-12)
    for n in (7, 40, 1000):  # the limits at 0 and n of n are 0 and 1 exactly, and mirror each other
        (lo0, hi0), (lon, hin) = wilson(0, n), wilson(n, n)
        assert lo0 == 0.0 and hin == 1.0 and lon == pytest.approx(1.0 - hi0, abs=1e-15)
    assert quantile_interval(np.arange(1.0, 10.0), 0.5) == (2.0, 8.0)


def test_aerodynamic_and_scenario_dispersions_reach_the_runs(tmp_path):
    """A dispersed derivative is in the run's packed model, a dispersed wind in its
    environment, a dispersed trim speed in its start (a mass-only dispersion rebuilds only
    the mass, as the whole file would: same packed model)."""
    from flightdyn.dynamics import Environment
    from flightdyn.engine import layout as L
    from flightdyn.engine.pack import pack_aircraft
    from flightdyn.io.files import aircraft_from_mapping

    d = write(
        tmp_path,
        "aerodynamics.Cma: {uniform: {low: -10 %, high: +10 %}}\n"
        "wind.east: {normal: {std: 3 m/s}}\ninitial.trim.speed: {normal: {std: 1 m/s}}\n",
    )
    st = prepare_study("navion", d, scenario="navion-scenario", runs=4, seed=2)
    import copy

    nominal = copy.deepcopy((st.aircraft_raw, st.scenario_raw))
    members = [st.member(i) for i in range(4)]  # all built first: a member's values stay its own
    assert (st.aircraft_raw, st.scenario_raw) == nominal  # the nominal files' mappings untouched
    for i, m in enumerate(members):
        cma, east, speed = st.values[i]
        AF = pack_aircraft(m["aircraft"], Environment(), times=np.zeros(1)).M[0]
        assert AF[L.CMA] == pytest.approx(cma, rel=1e-15)
        assert m["env"].wind_ned[1] == pytest.approx(east, rel=1e-15)
        assert m["trim"]["speed"] == pytest.approx(speed, rel=1e-15)
    assert -0.683 * 1.1 <= st.values[:, 0].min() and st.values[:, 0].max() <= -0.683 * 0.9
    d2 = write(tmp_path, "mass.mass: {normal: {std: 5 %}}\nmass.Ixx: {normal: {std: 5 %}}\n", "m.yaml")
    st = prepare_study("navion", d2, runs=3, seed=1)
    from flightdyn.montecarlo import _set, _written

    for i in range(3):
        fast = st.member(i)["aircraft"]
        raw = copy.deepcopy(st.aircraft_raw)
        for p, v in zip(st.dispersions.parameters, st.values[i]):
            _set(raw, p.path, _written(p, v))
        full = aircraft_from_mapping(raw, st.aircraft_file, st.aircraft_path)
        a, b = (pack_aircraft(x, Environment(), times=np.zeros(1)).M for x in (fast, full))
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x, y)


def test_same_seed_same_study_in_another_process(tmp_path):
    """The draws and the results of a seeded study are the same in a fresh process."""
    d = write(tmp_path, "mass.mass: {normal: {std: 4 %}}\ninitial.trim.speed: {uniform: {low: -5 %, high: +5 %}}\n")
    code = (
        "import sys, json, numpy as np\n"
        "from flightdyn.montecarlo import prepare_study, run_montecarlo\n"
        f"st = prepare_study('navion', {str(d)!r}, scenario='navion-scenario', runs=6, seed=42, duration=1.0)\n"
        f"ds = run_montecarlo(st, out={str(tmp_path / 'b')!r}, scheduler='serial').dataset\n"
        "print(json.dumps({'x': st.values.tolist(), 'alt': ds['altitude_min'].values.tolist(), "
        "'nz': ds['nz_max'].values.tolist()}))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, check=True)
    other = json.loads(out.stdout.strip().splitlines()[-1])
    st = prepare_study("navion", d, scenario="navion-scenario", runs=6, seed=42, duration=1.0)
    ds = run_montecarlo(st, out=tmp_path / "a", scheduler="serial").dataset
    assert np.array_equal(np.array(other["x"]), st.values)
    assert np.array_equal(np.array(other["alt"]), ds["altitude_min"].values)
    assert np.array_equal(np.array(other["nz"]), ds["nz_max"].values)
    st2 = prepare_study("navion", d, scenario="navion-scenario", runs=6, seed=43, duration=1.0)
    assert not np.array_equal(st2.values, st.values)


def test_runs_that_cannot_start_are_counted_not_hidden(tmp_path):
    """A trim speed drawn below the stall speed: that run fails (stop code -1, NaN results,
    counted under 'failed', its reason kept) and the statistics are over the others."""
    from flightdyn.analysis.trim import stall_speed
    from flightdyn.io.files import load_aircraft

    d = write(tmp_path, "initial.trim.speed: {uniform: {low: 15 m/s, high: 45 m/s}}\n")
    st = prepare_study("navion", d, scenario="navion-scenario", runs=12, seed=3, duration=0.2)
    res = run_montecarlo(st, out=tmp_path / "o", scheduler="serial", chunk=3)
    ds = res.dataset
    vs = stall_speed(load_aircraft("navion"), 304.8)[0]
    v = st.values[:, 0]
    slow, fast = v < vs, v > vs + 1.0
    assert slow.any() and fast.any()
    code = ds["stop_code"].values
    assert np.all(code[slow] == -1) and np.all(np.isnan(ds["V_min"].values[slow]))
    assert np.all(code[fast] == 0)
    stats = res.statistics()
    failed = int(np.sum(code == -1))
    assert stats["failed"] == failed and "below the stall speed" in stats["failed_runs"]["first"]
    said = ds.attrs["errors"]
    assert all(f"run {i}:" in said for i in np.flatnonzero(code == -1))  # every chunk's failures kept
    assert stats["outcomes"]["V_min"]["n"] == 12 - failed


def test_a_run_with_an_impossible_inertia_fails_with_the_whole_reason(tmp_path):
    """Model A's yaw inertia dispersed past Ixx + Iyy: exactly the runs that break the
    triangle inequality of the principal moments fail (an inertia no body has), and the
    statistics quote the first one's whole message, its expectation included (the messages
    have semicolons of their own)."""
    d = write(tmp_path, "mass.Izz: {uniform: {low: 0 %, high: +12 %}}\n")
    st = prepare_study("model-a", d, runs=10, seed=5, duration=0.2)
    res = run_montecarlo(st, out=tmp_path / "o", scheduler="serial", chunk=4)
    izz = st.values[:, st.names.index("mass.Izz")]
    broken = izz > 582.0 + 564.0  # model A: Ixx, Iyy [kg m^2]
    assert broken.any() and (~broken).any()
    code = res.dataset["stop_code"].values
    assert np.array_equal(code == -1, broken)
    first = res.statistics()["failed_runs"]["first"]
    assert first.startswith(f"run {int(np.flatnonzero(broken)[0])}:")
    assert "expected a physically possible inertia tensor" in first and "triangle inequality" in first


# ----------------------------------------------------------------------------- missions
@pytest.fixture(scope="module")
def dive():
    from flightdyn.morphing.mission import design, load_mission

    m = load_mission("dive")
    return m, design(m)


def test_mission_runs_are_the_mission_flights_in_their_gusts(dive):
    """Each run of a dive-mission study is the mission's flight (flightdyn.morphing.mission.fly's
    arguments) in the run's own environment: its outcome, miss distance and closest approach
    equal a single simulate() of that flight judged by the mission's geometry (to 1e-12); an
    undisturbed run is fly() itself."""
    from flightdyn.montecarlo import mission_study, run_mission_chunk
    from flightdyn.morphing.mission import MissionResult, fly, judge
    from flightdyn.simulation import simulate

    m, des = dive
    disp = {
        "environment": {"gust": {"amplitude": "0 m/s", "start": "1.5 s", "duration": "0.6 s", "direction": [0, 0, -1]}},
        "wind.gust.amplitude": {"uniform": {"low": "0 m/s", "high": "3 m/s"}},
        "wind.east": {"normal": {"std": "0.5 m/s"}},
    }
    st = mission_study("dive", disp, runs=4, seed=2, design=des)
    ds = run_mission_chunk(st, np.arange(4))
    kw = st.flight()
    for i in range(4):
        r = simulate(des.aircraft, env=st.env(i), inertia_rates=True, **kw)
        h = r.history
        P = np.column_stack([h["north"], h["east"], h["altitude"]])
        o = judge(np.asarray(h.t), P, m)
        assert ds["outcome"].values[i] == {"hit-window": 0, "hit-building": 1, "miss": 2}[o.outcome]
        assert ds["closest_approach"].values[i] == pytest.approx(o.closest_approach, abs=1e-12)
        if o.miss_distance is not None:
            assert ds["miss_distance"].values[i] == pytest.approx(o.miss_distance, abs=1e-12)
    st0 = mission_study("dive", {"wind.east": {"normal": {"std": "0 m/s"}}}, runs=1, seed=0, design=des)
    d0 = run_mission_chunk(st0, [0])
    f: MissionResult = fly(m, "fast", des=des)
    assert d0["outcome"].values[0] == 0 and f.outcome.outcome == "hit-window"
    assert d0["miss_distance"].values[0] == pytest.approx(f.outcome.miss_distance, abs=1e-12)


def test_mission_study_probabilities_and_cli(dive, tmp_path):
    """The outcome probabilities add up over the runs, each with its Wilson interval; the
    command line reports them; a mission study refuses to disperse the airplane."""
    from typer.testing import CliRunner

    from flightdyn.cli import app, main
    from flightdyn.montecarlo import mission_study, run_mission_montecarlo

    m, des = dive
    d = write(
        tmp_path,
        "environment:\n  gust: {amplitude: 0 m/s, start: 1.5 s, duration: 0.6 s}\n"
        "wind.gust.amplitude: {uniform: {low: 0 m/s, high: 4 m/s}}\n"
        "events:\n  close: 'miss_distance < 0.3 m'\n",
    )
    res = run_mission_montecarlo(
        mission_study("dive", d, runs=12, seed=1, design=des), out=tmp_path / "a", scheduler="serial"
    )
    st = res.statistics()
    counts = [e["count"] for e in st["mission_outcomes"].values()]
    assert sum(counts) == 12
    # the file says what each stop code means, the two codes of a reason told apart
    name = res.dataset["stop_code"].attrs["long_name"]
    assert "2 load_factor (nz above nz_max), 3 load_factor (nz below nz_min)" in name
    assert "4 diverged (speed above speed_max)" in name
    for e in st["mission_outcomes"].values():
        assert list(e["interval"]) == list(wilson(e["count"], 12))
    r = CliRunner().invoke(
        app,
        [
            "montecarlo",
            "morphing-mav",
            "--mission",
            "dive",
            "--dispersions",
            str(d),
            "--runs",
            "12",
            "--seed",
            "1",
            "--scheduler",
            "serial",
            "--out",
            str(tmp_path / "c"),
            "--json",
        ],
    )
    assert r.exit_code == 0, r.output
    out = json.loads(r.stdout)
    assert out["statistics"]["mission_outcomes"] == st["mission_outcomes"]
    assert out["file"].endswith(".nc")
    bad = write(tmp_path, "mass.mass: {normal: {std: 5 %}}\n", "bad.yaml")
    assert (
        main(
            [
                "montecarlo",
                "morphing-mav",
                "--mission",
                "dive",
                "--dispersions",
                str(bad),
                "--runs",
                "2",
                "--out",
                str(tmp_path / "b"),
            ]
        )
        == 2
    )


# ----------------------------------------------------------------------------- bad input
BAD = [
    (
        "mass.mas: {normal: {std: 5 %}}\n",
        "field 'mass.mas' is not a value of the aircraft file; did you mean 'mass.mass'?",
    ),
    (
        "masss.mass: {normal: {std: 5 %}}\n",
        "field 'masss.mass' is not a path into the aircraft file or the scenario; did you mean 'mass.mass'?",
    ),
    (
        "mass.mass: {normal: {std: -5 kg}}\n",
        "field 'mass.mass.normal.std': got '-5 kg'; expected a standard deviation >= 0",
    ),
    ("mass.mass: {uniform: {low: 1500 kg, high: 1400 kg}}\n", "field 'mass.mass.uniform'"),
    ("mass.mass: {normal: {sigma: 5 %}}\n", "'mass.mass.normal.sigma' is not a parameter of a normal distribution"),
    ("mass.mass: {normal: {std: 5}}\n", "a mass such as '2750 lb' with its unit (a bare number is ambiguous)"),
    ("mass.mass: {gaussian: {std: 5 %}}\n", "expected one distribution"),
    ("mass: {normal: {std: 5 %}}\n", "field 'mass' is a section, not a value"),
    ("duration: {normal: {std: 1 s}}\n", "duration is shared by every run"),
    ("mass.Ixy: {normal: {std: 5 %}}\n", "the nominal value is 0, a percentage of it is 0"),
    (
        "mass.mass: {normal: {std: 5 %}}\nmass.Ixx: {normal: {std: 5 %}}\nmass.Iyy: {normal: {std: 5 %}}\n"
        "correlation:\n  - [mass.mass, mass.Ixx, 0.9]\n  - [mass.mass, mass.Iyy, 0.9]\n  - [mass.Ixx, mass.Iyy, -0.9]\n",
        "a consistent (positive semi-definite) correlation matrix",
    ),
    (
        "mass.mass: {normal: {std: 5 %}}\ncorrelation:\n  - [mass.mass, mass.Ixx, 0.5]\n",
        "'mass.Ixx' is not a dispersed parameter",
    ),
    (
        "mass.mass: {normal: {std: 5 %}}\nevents:\n  low: 'altitude_mn < 3 m'\n",
        "'altitude_mn' is not a result of a run; did you mean 'altitude_min'?",
    ),
    ("wind.gust.amplitude: {normal: {std: 1 m/s}}\n", "has no 'wind.gust' section to disperse"),
    ("mass.mass: {normal: {std: 5 %}}\nevents:\n  low: 'altitude_min << 3 m'\n", "a condition NAME OP VALUE"),
    ("mass.mass: {normal: {std: 5 %}}\nevents:\n  low: 'altitude_min < < 3 m'\n", "a condition NAME OP VALUE"),
    (
        "mass.mass: {normal: {std: 5 %}}\nevents:\n  low: 'altitude_min < 3'\n",
        "a length such as '5.7 ft' after <, with its unit (a bare number is ambiguous)",
    ),
    (
        "mass.mass: {normal: {std: 5 %}}\nevents:\n  steep: 'alpha_max > 0.2'\n",
        "an angle such as '5 deg' after >, with its unit",
    ),
]


@pytest.mark.parametrize("text,message", BAD)
def test_bad_dispersion_files_are_named(tmp_path, text, message):
    d = write(tmp_path, text)
    with pytest.raises(InputError) as exc:
        prepare_study("navion", d, runs=2)
    assert str(d) in str(exc.value) and message in str(exc.value), str(exc.value)


def test_cli_json_and_exit_codes(tmp_path):
    from typer.testing import CliRunner

    from flightdyn.cli import app, main

    d = write(tmp_path, "mass.mass: {normal: {std: 3 %}}\nevents:\n  high: 'nz_max > 1.05'\n")
    r = CliRunner().invoke(
        app,
        [
            "montecarlo",
            "navion",
            "--dispersions",
            str(d),
            "--runs",
            "8",
            "--seed",
            "4",
            "--scenario",
            "navion-scenario",
            "--duration",
            "2",
            "--scheduler",
            "serial",
            "--out",
            str(tmp_path / "o"),
            "--json",
            "--plot",
        ],
    )
    assert r.exit_code == 0, r.output
    out = json.loads(r.stdout)
    assert out["runs"] == 8 and out["seed"] == 4 and out["file"].endswith("montecarlo.nc")
    assert set(out["statistics"]) >= {"stop_reasons", "events", "outcomes", "parameters"}
    st = out["statistics"]  # each probability names the runs it is over
    assert all(e["of"] == st["runs"] for e in st["stop_reasons"].values())
    assert all(e["of"] == st["flown"] for e in st["events"].values())
    assert (
        "alpha_max_deg" in out["statistics"]["outcomes"]
        and out["statistics"]["outcomes"]["alpha_max_deg"]["unit"] == "deg"
    )
    assert (tmp_path / "o" / "montecarlo_histograms.png").is_file() and (
        tmp_path / "o" / "montecarlo_scatter.png"
    ).is_file()
    # the same command again: the finished study is read, nothing computed
    r2 = CliRunner().invoke(
        app,
        [
            "montecarlo",
            "navion",
            "--dispersions",
            str(d),
            "--runs",
            "8",
            "--seed",
            "4",
            "--scenario",
            "navion-scenario",
            "--duration",
            "2",
            "--scheduler",
            "serial",
            "--out",
            str(tmp_path / "o"),
            "--json",
        ],
    )
    assert r2.exit_code == 0 and json.loads(r2.stdout)["computed"] == 0
    assert json.loads(r2.stdout)["statistics"] == out["statistics"]
    bad = write(tmp_path, "mass.mass: {normal: {std: -1 %}}\n", "bad.yaml")
    assert main(["montecarlo", "navion", "--dispersions", str(bad), "--runs", "4", "--out", str(tmp_path / "b")]) == 2
    assert main(["montecarlo", "navion", "--dispersions", str(d), "--runs", "0", "--out", str(tmp_path / "b")]) == 2
    # options that would do nothing here are refused, not ignored
    base = ["montecarlo", "navion", "--dispersions", str(d), "--runs", "4", "--out", str(tmp_path / "w")]
    assert main(base + ["--variant", "slow"]) == 2  # a mission's schedule, without --mission
    assert main(base + ["--workers", "2", "--scheduler", "serial"]) == 2
    # a study none of whose runs can fly (every trim speed below the stall speed): exit 2
    slow = write(tmp_path, "initial.trim.speed: {uniform: {low: 5 m/s, high: 6 m/s}}\n", "slow.yaml")
    args = ["montecarlo", "navion", "--dispersions", str(slow), "--scenario", "navion-scenario", "--runs", "3"]
    assert main(args + ["--duration", "1", "--scheduler", "serial", "--out", str(tmp_path / "f")]) == 2
    # a seed the result file cannot keep (a 32-bit integer there): refused before any run
    for seed in ("-1", "2147483648"):
        args = ["montecarlo", "navion", "--dispersions", str(d), "--runs", "4", "--seed", seed]
        assert main(args + ["--out", str(tmp_path / "s")]) == 2
    assert not (tmp_path / "s" / "montecarlo.nc").exists()
    assert (
        main(
            [
                "montecarlo",
                "navion",
                "--dispersions",
                str(d),
                "--runs",
                "4",
                "--scheduler",
                "10.0.0.1",
                "--out",
                str(tmp_path / "b"),
            ]
        )
        == 2
    )


def test_a_scenario_written_for_another_aircraft_is_said(tmp_path):
    """A study that flies an aircraft through a scenario written for another one (model A's
    spin entry with the Navion) warns, naming both; the scenario's own aircraft does not."""
    import warnings

    d = write(tmp_path, "mass.mass: {normal: {std: 3 %}}\n")
    with pytest.warns(UserWarning, match="written for the aircraft 'model-a'; the study flies navion"):
        prepare_study("navion", d, scenario="model-a-spin", runs=2)
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)
        prepare_study("navion", d, scenario="navion-scenario", runs=2)


def test_the_statistics_degree_names_of_angles_are_taken_as_input(tmp_path):
    """The statistics report an angle as ``*_deg`` (the outputs' unit rule); a dispersion
    file may name it so in its outcomes and events: the result is the same run variable."""
    d = write(
        tmp_path,
        "mass.mass: {normal: {std: 3 %}}\noutcomes: [theta_max_deg]\nevents:\n  nose_up: 'theta_max_deg > 5 deg'\n",
    )
    st = prepare_study("navion", d, runs=2)
    assert list(st.dispersions.outcomes) == ["theta_max"]
    assert st.dispersions.events["nose_up"] == ("theta_max", ">", pytest.approx(np.radians(5.0)))


def test_a_new_event_on_a_finished_study_reads_it_back(tmp_path):
    """Events and outcomes are read from the results, not flown: a finished study given a
    new event (or outcome) is read back from its file, and the event counts the runs whose
    result satisfies it."""
    base = "mass.mass: {normal: {std: 3 %}}\ninitial.trim.speed: {uniform: {low: -8 %, high: +8 %}}\n"
    first = run_montecarlo(
        prepare_study("navion", write(tmp_path, base), scenario="navion-scenario", runs=12, seed=2, duration=2.0),
        out=tmp_path / "o",
        scheduler="serial",
    )
    d = write(tmp_path, base + "outcomes: [V_max]\nevents:\n  fast: 'V_max > 54 m/s'\n", "more.yaml")
    study = prepare_study("navion", d, scenario="navion-scenario", runs=12, seed=2, duration=2.0)
    again = run_montecarlo(study, out=tmp_path / "o", scheduler="serial")
    assert again.info["computed"] == 0 and again.info["reused"] == 12
    e = again.statistics()["events"]["fast"]
    assert e["count"] == int((first.dataset["V_max"].values > 54.0).sum()) and 0 < e["count"] < 12
    assert "V_max" in again.statistics()["outcomes"]
