"""The morphing MAV as a :class:`flightdyn.aircraft.Aircraft`: the configuration-space
aerodynamics of :mod:`flightdyn.morphing.aero`, the mass model of
:mod:`flightdyn.morphing.mass`, a constant thrust of 4 N at full throttle (the thesis's 2 N
is throttle 0.5) and the thesis's control limits (D. T. Grant, *Modeling and Dynamic
Analysis of a Multi-Joint Morphing Aircraft*, M.S. thesis, University of Florida, 2009);
and the thesis's analyses at its constant thrust (:func:`thesis_trim`, :func:`thesis_modes`
in Nelson's states).

``flightdyn.io.files.load_aircraft("morphing-mav")`` returns :func:`build`'s default, and
every command that takes an aircraft takes the vehicle file (``flightdyn trim morphing-mav
--speed 22 --config 0,0,15,15``); a copy of the vehicle file chooses another table with an
``aircraft:`` section (:func:`from_mapping`).  docs/morphing.md, "The aircraft".
"""

from __future__ import annotations

import math
from typing import Mapping, Sequence

import numpy as np

from ..errors import InputError
from .vehicle import CONFIG_NAMES, Vehicle, parse_config, vehicle as _bundled

#: the thesis's constant thrust (sec. 3.4.4.1 and 3.4.5: "two Newtons")
THRUST = 2.0
#: thrust at full throttle (designed: twice the thesis's 2 N, so that its trims lie inside the range)
MAX_THRUST = 4.0
#: the thesis's deflection limits for rudder, elevator and aileron (p. 64)
SURFACE_LIMIT = math.radians(15.0)
#: bank angle of the turn family's banked-turn trims (designed: the thesis trims its turn
#: configurations in a steady banked turn without printing the angle; its turn radius of about
#: 31 m at 23 m/s (Figs. 3-38, 3-42) gives tan(phi) = V^2/(g R), about 60 deg).  On this
#: reconstruction 60 deg trims on 2 N at every d, but at d = 30 deg with elevator -12.7,
#: aileron 12.5 and rudder 8.6 deg, close to the +/-15 deg limits; at 55 deg they are -9.8,
#: 10.5 and 6.5 deg, and the radius at d = 30 deg (20.7 m/s) is 30.6 m, a 270 deg turn 7.0 s:
#: the thesis's radius and duration
TURN_BANK = math.radians(55.0)
DEFAULT_STEP = math.radians(15.0)
DEFAULT_FAMILY_STEP = math.radians(5.0)


def family_mass(gains: Sequence[float], v: Vehicle | None = None, cg_moves: bool = False):
    """The mass model with every joint driven by one variable d (mu_i = gains_i d).

    The point masses of :func:`flightdyn.morphing.mass_model`, each joint rotation's gain
    multiplied by its angle's family gain.

    Parameters
    ----------
    gains : sequence of 4 float
        The family's gains.
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    cg_moves : bool, optional
        Let the cg follow the wing masses.

    Returns
    -------
    flightdyn.mass.ConfigurationMass
        With the one configuration variable ``d``.
    """
    from ..mass import ConfigurationMass, JointRotation, PointMass
    from .mass import fixed_elements, wing_sections

    v = v or _bundled()
    g = dict(zip(CONFIG_NAMES, gains))
    moving = []
    for _, pm in wing_sections(v):
        chain = tuple(JointRotation(j.pivot, j.axis, "d", j.gain * g[j.variable]) for j in pm.chain)
        moving.append(PointMass(pm.mass, pm.position, pm.inertia, chain))
    masses = tuple(pm for _, pm in fixed_elements(v)) + tuple(moving)
    return ConfigurationMass(
        0.0, (0.0, 0.0, 0.0), np.zeros((3, 3)), masses, ("d",), cg_moves=cg_moves, reference_config={"d": 0.0}
    )


def build(
    family=None,
    *,
    step: float | None = None,
    nodes=None,
    v: Vehicle | None = None,
    max_thrust: float = MAX_THRUST,
    cg_moves: bool = False,
    cache: bool = True,
    name: str | None = None,
):
    """The morphing MAV as an :class:`~flightdyn.aircraft.Aircraft`.

    Thrust: ``throttle`` (0..1) times ``max_thrust`` along the body x axis through the cg.
    Controls: elevator, aileron (the lattice's substitute: the airframe has none, thesis
    p. 47), rudder, each within +/-15 deg, the thesis's deflection limits (p. 64); throttle.
    Configuration: mu1..mu4 within the joint range (+/-30 deg), or the family variable d.

    Parameters
    ----------
    family : str or sequence of 4 float, optional
        None: the four angles mu1..mu4; a name of :data:`flightdyn.morphing.aero.FAMILIES`
        (``'dive'``, ``'turn'``) or four gains: one variable d, mu_i = gain_i d.
    step : float, optional
        The table's grid step [rad] (default 15 deg for the four angles, 5 deg for a family).
    nodes : sequence of float, optional
        The grid itself [rad].
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    max_thrust : float, optional
        At full throttle [N].
    cg_moves : bool, optional
        Let the cg follow the wing masses.
    cache : bool, optional
        Keep the built table on disk (:func:`flightdyn.morphing.aero.cache_folder`).
    name : str, optional
        The aircraft's name.

    Returns
    -------
    flightdyn.aircraft.Aircraft

    Raises
    ------
    flightdyn.errors.InputError
        For a thrust that is not positive, an unknown family, a bad grid.

    Examples
    --------
    >>> from flightdyn.morphing import build_aircraft
    >>> ac = build_aircraft()                 # the table at 15 deg, cached on disk
    >>> tuple(ac.configuration), ac.control_names
    (('mu1', 'mu2', 'mu3', 'mu4'), ('elevator', 'aileron', 'rudder', 'throttle'))
    """
    from ..aircraft import Aircraft, ControlSpec
    from ..configuration import ConfigSpec
    from ..propulsion import ConstantThrust
    from .aero import family_gains, family_model, table_model
    from .mass import mass_model, reference_cg
    from .vehicle import config_specs

    v = v or _bundled()
    if not (isinstance(max_thrust, (int, float)) and math.isfinite(max_thrust) and max_thrust > 0):
        raise InputError(field="max_thrust", value=max_thrust, expected="a positive thrust in N")
    if family is None:
        aero = table_model(step if step is not None else DEFAULT_STEP, v, nodes=nodes, cache=cache)
        mass = mass_model(v, cg_moves)
        configuration = config_specs(v)
        label = ""
    else:
        gains = family_gains(family)
        aero = family_model(gains, step if step is not None else DEFAULT_FAMILY_STEP, v, nodes=nodes, cache=cache)
        mass = family_mass(gains, v, cg_moves)
        dmax = v.joint_range / max(abs(g) for g in gains)
        what = family if isinstance(family, str) else "family"
        desc = f"{what} family: mu1..mu4 = d x ({', '.join(f'{g:g}' for g in gains)})"
        configuration = {"d": ConfigSpec("d", -dmax, dmax, 0.0, "rad", desc)}
        label = f" ({what} family)"
    lim = SURFACE_LIMIT
    controls = {
        "elevator": ControlSpec("elevator", -lim, lim, "rad", "elevator, + trailing edge down"),
        "aileron": ControlSpec(
            "aileron",
            -lim,
            lim,
            "rad",
            "aileron on the outboard sections (a modelling substitute: the airframe has "
            "none), + right trailing edge down",
        ),
        "rudder": ControlSpec("rudder", -lim, lim, "rad", "rudder, + trailing edge left"),
        "throttle": ControlSpec("throttle", 0.0, 1.0, "1", f"fraction of the {max_thrust:g} N thrust"),
    }
    engine = ConstantThrust(
        float(max_thrust), position=np.asarray(reference_cg(v, axes="body"), float), direction=np.array([1.0, 0.0, 0.0])
    )
    return Aircraft(
        name=name or f"{v.name}{label}",
        reference=aero.reference,
        mass=mass,
        aero=aero,
        propulsion=(engine,),
        controls=controls,
        description=(
            v.description + " Aerodynamics: vortex lattice tabulated over the configuration "
            "space (flightdyn.morphing.aero)"
        ).strip(),
        source=v.source,
        configuration=configuration,
    )


_AIRCRAFT_KEYS = ("family", "table_step", "nodes", "max_thrust", "cg_moves")


def from_mapping(raw: Mapping, file: str, path) -> object:
    """The aircraft of a vehicle file: what :func:`flightdyn.io.files.load_aircraft` returns for it.

    The optional ``aircraft:`` section chooses the table and the thrust::

        aircraft:
          family: dive            # or turn, or four gains [g1, g2, g3, g4]: mu_i = g_i d
          table_step: 10 deg      # grid step (default 15 deg for the four angles, 5 deg for a family)
          nodes: [0, 15]          # or the grid itself [deg]
          max_thrust: 4 N         # the thrust at full throttle (default 4 N; the thesis flies on 2 N)
          cg_moves: true          # let the cg follow the wings

    Parameters
    ----------
    raw : mapping
        The file's mapping, with its ``morphing:`` section.
    file : str
        The file, for the error messages.
    path : pathlib.Path
        Its path.

    Returns
    -------
    flightdyn.aircraft.Aircraft

    Raises
    ------
    flightdyn.errors.InputError
        Naming the field of the ``aircraft:`` section.
    """
    from ..units import to_si
    from .vehicle import load_vehicle

    v = load_vehicle(path)
    sect = raw.get("aircraft") or {}
    if not isinstance(sect, Mapping):
        raise InputError(
            file=file,
            field="aircraft",
            value=sect,
            expected="a mapping with family, table_step, nodes, max_thrust, cg_moves",
        )
    for k in sect:
        if k not in _AIRCRAFT_KEYS:
            raise InputError(
                file=file, field=f"aircraft.{k}", value=sect[k], expected=f"one of {', '.join(_AIRCRAFT_KEYS)}"
            )
    family = sect.get("family")
    if family is not None and not isinstance(family, str):
        if not isinstance(family, (list, tuple)):
            raise InputError(
                file=file, field="aircraft.family", value=family, expected="dive, turn or four gains [g1, g2, g3, g4]"
            )
    if isinstance(family, str) and family in ("none", "all", "4d"):
        family = None
    step = None
    if "table_step" in sect:
        step = to_si(sect["table_step"], "angle", field="aircraft.table_step", file=file, default_unit="deg")
    nodes = None
    if "nodes" in sect:
        vals = sect["nodes"]
        if not isinstance(vals, (list, tuple)) or not vals:
            raise InputError(file=file, field="aircraft.nodes", value=vals, expected="a list of angles [deg]")
        nodes = [to_si(x, "angle", field="aircraft.nodes", file=file, default_unit="deg") for x in vals]
    max_thrust = MAX_THRUST
    if "max_thrust" in sect:
        max_thrust = to_si(sect["max_thrust"], "force", field="aircraft.max_thrust", file=file, default_unit="N")
    cg_moves = sect.get("cg_moves", False)
    if not isinstance(cg_moves, bool):
        raise InputError(file=file, field="aircraft.cg_moves", value=cg_moves, expected="true or false")
    try:
        return build(family, step=step, nodes=nodes, v=v, max_thrust=max_thrust, cg_moves=cg_moves)
    except InputError as exc:
        if exc.file in (None, "", "argument"):
            raise InputError(
                file=file,
                field=f"aircraft.{exc.field}" if exc.field else "aircraft",
                value=exc.value,
                expected=exc.expected,
            ) from None
        raise


def is_morphing(ac) -> bool:
    """Whether an aircraft is the morphing MAV of :func:`build`.

    Parameters
    ----------
    ac : flightdyn.aircraft.Aircraft

    Returns
    -------
    bool
        Whether its aerodynamics are a :class:`~flightdyn.morphing.aero.MorphingTableModel`,
        which knows the vehicle's angles.
    """
    from .aero import MorphingTableModel

    return isinstance(ac.aero, MorphingTableModel)


def vehicle_of(ac) -> Vehicle | None:
    """The vehicle an aircraft of :func:`build` was built for.

    Parameters
    ----------
    ac : flightdyn.aircraft.Aircraft

    Returns
    -------
    flightdyn.morphing.vehicle.Vehicle or None
        None for any other aircraft.
    """
    return ac.aero.vehicle if is_morphing(ac) else None


def config_for(ac, config, *, field: str = "config", file: str = "argument") -> dict[str, float]:
    """The aircraft's configuration variables for four sweep angles.

    Parameters
    ----------
    ac : flightdyn.aircraft.Aircraft
        A morphing MAV of :func:`build`.
    config : sequence of 4 float or mapping
        mu1..mu4 [rad].
    field : str, optional
        The field of the angles, for the error message.
    file : str, optional
        Their file, for the error message.

    Returns
    -------
    dict of str to float
        The angles themselves, or the family variable d when the angles lie on the family
        (mu = gains d).

    Raises
    ------
    flightdyn.errors.InputError
        For angles off the aircraft's family.

    Examples
    --------
    >>> import math
    >>> from flightdyn.morphing import build_aircraft, config_for
    >>> cfg = config_for(build_aircraft(), [0.0, 0.0, math.radians(15), math.radians(15)])
    >>> [round(math.degrees(v)) for v in cfg.values()]
    [0, 0, 15, 15]
    """
    v = vehicle_of(ac) or _bundled()
    mu = np.asarray(parse_config(config, unit="rad", joint_range=v.joint_range, file=file, field=field))
    gains = ac.aero.family_gains
    if gains is None:
        return dict(zip(CONFIG_NAMES, map(float, mu)))
    g = np.asarray(gains, float)
    d = float(g @ mu / (g @ g))
    if np.max(np.abs(mu - g * d)) > 1e-9:
        deg = ", ".join(f"{math.degrees(x):g}" for x in mu)
        raise InputError(
            file=file,
            field=field,
            value=f"{deg} deg",
            expected=f"a configuration of this aircraft's family, mu1..mu4 = d x "
            f"({', '.join(f'{x:g}' for x in g)}) (or the full morphing-mav for any "
            f"configuration)",
        )
    return {"d": d}


def config_option(ac, text: str | None, *, field: str = "--config") -> dict[str, float] | None:
    """The ``--config`` option of the analysis commands.

    Parameters
    ----------
    ac : flightdyn.aircraft.Aircraft
    text : str or None
        For the morphing MAV the four sweep angles MU1,MU2,MU3,MU4 [deg]
        (:func:`flightdyn.morphing.parse_config`); for another aircraft with configuration
        variables one value per variable, in the order it declares them (angles in deg by
        default).
    field : str, optional
        The option's name, for the error message.

    Returns
    -------
    dict of str to float or None
        The configuration (SI); None when not given.

    Raises
    ------
    flightdyn.errors.InputError
        (Exit code 2 on the command line.) For an aircraft without configuration variables
        or a value out of range.
    """
    if text is None:
        return None
    if is_morphing(ac):
        v = vehicle_of(ac) or _bundled()
        mu = parse_config(text, unit="deg", joint_range=v.joint_range, field=field)
        return config_for(ac, mu, field=field)
    specs = dict(getattr(ac, "configuration", {}) or {})
    if not specs:
        raise InputError(
            file="argument",
            field=field,
            value=text,
            expected=f"no value: {ac.name} has no configuration (morphing) variables",
        )
    from ..units import to_si

    items = [s.strip() for s in str(text).replace(";", ",").split(",")]
    if len(items) != len(specs):
        raise InputError(file="argument", field=field, value=text, expected=f"{len(specs)} values ({', '.join(specs)})")
    out = {}
    for (name, spec), item in zip(specs.items(), items):
        val = (
            to_si(item, "angle", field=f"{field} {name}", file="argument", default_unit="deg")
            if spec.unit == "rad"
            else to_si(item, "dimensionless", field=f"{field} {name}", file="argument")
        )
        if not spec.min - 1e-12 <= val <= spec.max + 1e-12:
            raise InputError(
                file="argument",
                field=f"{field} {name}",
                value=item,
                expected=f"a value within {spec.min:g} to {spec.max:g} {spec.unit}",
            )
        out[name] = val
    return out


# ----------------------------------------------------------------------------- the thesis's analyses
#: the representative asymmetric configuration of the thesis's Tables 3-2 to 3-6 (sec. 3.3.2.2)
REPRESENTATIVE = (0.0, 0.0, math.radians(15.0), math.radians(15.0))
#: Nelson's state set, the thesis's (its Tables 3-4 and 3-6): u, w [m/s], q [rad/s], theta
#: [rad], beta [rad], p, r [rad/s], phi [rad] (Nelson, *Flight Stability and Automatic
#: Control*, 2nd ed., ch. 4-5)
NELSON_STATES = ("u", "w", "q", "theta", "beta", "p", "r", "phi")


def thesis_trim(ac, config=REPRESENTATIVE, *, altitude: float = 50.0, thrust: float = THRUST):
    """The level trim at the thesis's constant thrust (2 N), its fast (front-side) solution.

    The speed where the drag is the thrust (:func:`flightdyn.analysis.trim.trim_constant_thrust`
    between 12 and 40 m/s), as the thesis trims each configuration (sec. 3.4.4.1, Fig. 3-29).

    Parameters
    ----------
    ac : flightdyn.aircraft.Aircraft
        A morphing MAV of :func:`build`.
    config : sequence of 4 float or mapping, optional
        mu1..mu4 [rad], mapped onto the aircraft's configuration variables by
        :func:`config_for`; the representative 0/0/15/15 by default.
    altitude : float, optional
        [m].
    thrust : float, optional
        [N].

    Returns
    -------
    flightdyn.analysis.trim.TrimResult

    Raises
    ------
    flightdyn.errors.TrimError
        If there is no front-side trim at that thrust between 12 and 40 m/s.
    """
    from ..analysis.trim import trim_constant_thrust

    res = trim_constant_thrust(
        ac, altitude, thrust=thrust, config=config_for(ac, config), speed_range=(12.0, 40.0), n_grid=15
    )
    if res.fast is None:
        from ..errors import TrimError

        raise TrimError(f"no front-side trim at {thrust:g} N between 12 and 40 m/s", constraint="thrust")
    return res.fast


def nelson_state_space(ss, trim, axes: str = "stability"):
    """The linear model ``ss`` (body velocities u, w, v with q, theta, p, r, phi; no heading)
    in Nelson's state set u, w, q, theta, beta, p, r, phi (Nelson, *Flight Stability and
    Automatic Control*, 2nd ed., ch. 4-5), a similarity transform z' = T z (A' = T A T^-1,
    B' = T B: the eigenvalues are unchanged, the eigenvectors are those of the new states):

    * beta = asin(v/V) replaces v: d beta = [(u0^2 + w0^2) dv - u0 v0 du - w0 v0 dw] /
      (V0^3 cos beta0) about the trim's air-relative velocity (u0, v0, w0);
    * ``axes="stability"`` (default; the thesis's linear models are in stability axes, x along
      the trim velocity: in its Table 3-4 the spiral-like mode has p = lambda phi, so
      theta0 = 0): the body axes turned about y by the trim angle of attack a0,
      u_s = u cos a0 + w sin a0,
      w_s = w cos a0 - u sin a0, p_s = p cos a0 + r sin a0, r_s = r cos a0 - p sin a0, and the
      roll angle of the stability frame d phi_s = cos a0 d phi (a small rotation (d phi -
      sin theta0 d psi, d theta, cos theta0 d psi) in body axes, turned by a0, with theta0 = a0
      in level flight); q, theta and beta are the same in both.  ``axes="body"``: no rotation.

    Parameters
    ----------
    ss : flightdyn.analysis.linearize.StateSpace
        With the states u, w, q, theta, v, p, r, phi (``linearize(..., velocity='body',
        heading=False)``).
    trim : flightdyn.analysis.trim.TrimResult
        Its operating point.
    axes : {'stability', 'body'}, optional

    Returns
    -------
    flightdyn.analysis.linearize.StateSpace
        In u, w, q, theta, beta, p, r, phi.

    Raises
    ------
    flightdyn.errors.InputError
        For other states or axes.
    """
    from dataclasses import replace as _replace

    if axes not in ("stability", "body"):
        raise InputError(field="axes", value=axes, expected="'stability' or 'body'")
    states = list(ss.states)
    want = ["u", "w", "q", "theta", "v", "p", "r", "phi"]
    if states != want:
        raise InputError(
            field="state space",
            value=states,
            expected=f"the states {', '.join(want)} (linearize(..., velocity='body', heading=False))",
        )
    u0, v0, w0 = (float(x) for x in np.asarray(trim.state, float)[3:6])
    V0 = math.sqrt(u0 * u0 + v0 * v0 + w0 * w0)
    cb = math.sqrt(max(1.0 - (v0 / V0) ** 2, 1e-300))
    ix = {n: k for k, n in enumerate(states)}
    Tb = np.eye(8)
    iv = ix["v"]
    Tb[iv, ix["u"]] = -u0 * v0 / (V0**3 * cb)
    Tb[iv, ix["w"]] = -w0 * v0 / (V0**3 * cb)
    Tb[iv, iv] = (u0 * u0 + w0 * w0) / (V0**3 * cb)
    Tr = np.eye(8)
    if axes == "stability":
        a0 = math.atan2(w0, u0)
        c, s = math.cos(a0), math.sin(a0)
        for x, z in (("u", "w"), ("p", "r")):
            Tr[ix[x], ix[x]], Tr[ix[x], ix[z]] = c, s
            Tr[ix[z], ix[x]], Tr[ix[z], ix[z]] = -s, c
        Tr[ix["phi"], ix["phi"]] = c
    T = Tr @ Tb
    Ti = np.linalg.inv(T)
    new = tuple("beta" if n == "v" else n for n in states)
    same = tuple(ss.outputs) == tuple(states)
    outputs = new if same else ss.outputs
    C = T @ ss.C @ Ti if same else ss.C @ Ti
    D = T @ ss.D if same else ss.D
    meta = dict(ss.meta or {})
    meta["axes"] = axes
    x0 = np.asarray(ss.x0, float)
    if x0.shape == (8,):  # the operating point in the new states (beta exactly)
        x0 = Tr @ x0
        x0[iv] = math.asin(v0 / V0)
    return _replace(ss, A=T @ ss.A @ Ti, B=T @ ss.B, C=C, D=D, states=new, outputs=outputs, x0=x0, meta=meta)


def thesis_modes(ac=None, config=REPRESENTATIVE, *, altitude: float = 50.0, thrust: float = THRUST):
    """The thesis's Tables 3-2 to 3-6: trim at 2 N, linearise in Nelson's states, find the modes.

    Parameters
    ----------
    ac : flightdyn.aircraft.Aircraft, optional
        :func:`build`'s default by default.
    config : sequence of 4 float or mapping, optional
        mu1..mu4 [rad]; the representative 0/0/15/15 by default.
    altitude : float, optional
        [m].
    thrust : float, optional
        [N].

    Returns
    -------
    trim : flightdyn.analysis.trim.TrimResult
        :func:`thesis_trim`.
    ss : flightdyn.analysis.linearize.StateSpace
        :func:`nelson_state_space` of the linear model.
    modes : flightdyn.analysis.modes.ModalAnalysis

    Examples
    --------
    >>> from flightdyn.morphing import thesis_modes
    >>> tr, ss, ma = thesis_modes()
    >>> ss.states
    ('u', 'w', 'q', 'theta', 'beta', 'p', 'r', 'phi')
    >>> round(tr.speed, 1), [m.name for m in ma.modes if not m.stable]
    (22.3, ['spiral'])
    """
    from ..analysis.linearize import linearize
    from ..analysis.modes import modes

    ac = ac or build()
    tr = thesis_trim(ac, config, altitude=altitude, thrust=thrust)
    ss = nelson_state_space(linearize(ac, tr, velocity="body", heading=False), tr)
    return tr, ss, modes(ss)
