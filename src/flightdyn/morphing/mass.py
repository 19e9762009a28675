"""Mass model of the morphing MAV: Tables 3-7 and 3-8 of Grant, *Modeling and Dynamic
Analysis of a Multi-Joint Morphing Aircraft*, M.S. thesis, University of Florida, 2009, as a
:class:`flightdyn.mass.ConfigurationMass`.

Six fixed point masses at their Table 3-8 centroids, and each wing in two halves on its
inboard and outboard sections, with their own inertias, moved by the joint chains; the cg
held where it is in the unswept configuration (the thesis's assumption, pp. 66-67) unless
``cg_moves=True``.  The model, its values and the inertias it gives are in
docs/morphing.md, "Mass model".  SI throughout: kg, m, kg m^2, body axes (x forward, y
right, z down); positions relative to the reference point of Table 3-8 (the wing root
leading edge on the centreline).
"""

from __future__ import annotations


import numpy as np

from ..mass import ConfigurationMass, JointRotation, PointMass
from .data import FIXED, INCH, table_3_7, table_3_8
from .vehicle import CONFIG_NAMES, Vehicle, parse_config, vehicle as _bundled


def fixed_elements(v: Vehicle | None = None) -> list[tuple[str, PointMass]]:
    """The six fixed elements (battery, fuselage, motor, tail boom, vertical and horizontal tail) as point masses.

    Table 3-8's frame is AVL's (X aft, Y right, Z up): body axes are x = -X, y = Y, z = -Z.
    Every inertia cell of Table 3-8 is the point-mass value of its row about the table's
    origin, so the elements carry no inertia of their own.

    Parameters
    ----------
    v : flightdyn.morphing.vehicle.Vehicle, optional
        Unused (the elements are the thesis's); for a uniform call.

    Returns
    -------
    list of (str, flightdyn.mass.PointMass)
        Body axes [m], [kg].

    Examples
    --------
    >>> from flightdyn.morphing import fixed_elements
    >>> [(name, round(pm.mass, 3)) for name, pm in fixed_elements()][:2]
    [('battery', 0.13), ('fuselage', 0.295)]
    """
    m, pos = table_3_7(), table_3_8()
    out = []
    for name in FIXED:
        r = pos[name]
        out.append((name, PointMass(m[name], (-r["X"] * INCH, r["Y"] * INCH, -r["Z"] * INCH))))
    return out


def _plate_inertia(m: float, span: float, chord: float, spar_fraction: float) -> np.ndarray:
    """Inertia of a wing section about its mass centroid in the unswept body axes (x along
    the chord, y along the spar): a uniform thin plate span x chord carrying a share
    ``spar_fraction`` of the mass on its leading edge."""
    f = spar_fraction
    xc = 0.5 * (1 - f) * chord  # centroid aft of the spar
    Ic = m * ((1 - f) * (chord**2 / 12 + (0.5 * chord - xc) ** 2) + f * xc**2)  # about the spanwise axis
    Is = m * span**2 / 12  # about the chordwise axis
    return np.diag([Is, Ic, Is + Ic])


def wing_sections(v: Vehicle | None = None) -> list[tuple[str, PointMass]]:
    """The four moving wing halves with their joint chains.

    Each half sits at its section's mass centroid at mid-span of the section, with the
    inertia of that section about its centroid (a thin plate with the spar line); the inboard
    half turns with its shoulder angle, the outboard half with its elbow angle and then the
    shoulder angle (body axes: a rotation about +z by +mu sweeps the right wing back, about
    +z by -mu the left wing).

    Parameters
    ----------
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.

    Returns
    -------
    list of (str, flightdyn.mass.PointMass)
        Right inboard, right outboard, left inboard, left outboard.
    """
    v = v or _bundled()
    W, M = v.wing, v.mass
    z = -W.z
    xc = -W.mass_centroid * W.chord
    out = []
    for side, sg, (vin, vout) in (("right", 1.0, ("mu1", "mu2")), ("left", -1.0, ("mu3", "mu4"))):
        shoulder = (0.0, sg * W.shoulder_y, z)
        elbow = (0.0, sg * W.elbow_y, z)
        ax = (0.0, 0.0, 1.0)
        m_in = M.wing_mass * M.inboard_fraction
        m_out = M.wing_mass - m_in
        I_in = _plate_inertia(m_in, W.inboard_length, W.chord, W.spar_fraction)
        I_out = _plate_inertia(m_out, W.outboard_length, W.chord, W.spar_fraction)
        p_in = (xc, sg * (W.shoulder_y + 0.5 * W.inboard_length), z)
        p_out = (xc, sg * (W.elbow_y + 0.5 * W.outboard_length), z)
        out.append(
            (f"{side} inboard", PointMass(m_in, p_in, tuple(map(tuple, I_in)), (JointRotation(shoulder, ax, vin, sg),)))
        )
        out.append(
            (
                f"{side} outboard",
                PointMass(
                    m_out,
                    p_out,
                    tuple(map(tuple, I_out)),
                    (JointRotation(elbow, ax, vout, sg), JointRotation(shoulder, ax, vin, sg)),
                ),
            )
        )
    return out


def mass_model(v: Vehicle | None = None, cg_moves: bool = False) -> ConfigurationMass:
    """The vehicle's mass model: I(mu) and I_dot(mu, mu_dot) (docs/morphing.md, "Mass model").

    Parameters
    ----------
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    cg_moves : bool, optional
        Let the cg follow the wing masses.

    Returns
    -------
    flightdyn.mass.ConfigurationMass
        Configuration names mu1..mu4 [rad]; ``state(t, {"mu1": ...}, {"mu1": rate, ...})``.

    Examples
    --------
    >>> import math
    >>> from flightdyn.morphing import CONFIG_NAMES, mass_model
    >>> m = mass_model()
    >>> mu = [0.0, 0.0, math.radians(15), math.radians(15)]
    >>> s = m.state(0.0, dict(zip(CONFIG_NAMES, mu)), {"mu3": 0.2})
    >>> round(float(s.mass), 3), s.inertia_rate.shape
    (0.596, (3, 3))
    """
    v = v or _bundled()
    masses = tuple(pm for _, pm in fixed_elements(v)) + tuple(pm for _, pm in wing_sections(v))
    return ConfigurationMass(
        0.0,
        (0.0, 0.0, 0.0),
        np.zeros((3, 3)),
        masses,
        CONFIG_NAMES,
        cg_moves=cg_moves,
        reference_config={n: 0.0 for n in CONFIG_NAMES},
    )


def fixed_elements_model() -> ConfigurationMass:
    """The six fixed elements alone (no configuration dependence): for checks against the thesis's Table 3-8.

    Returns
    -------
    flightdyn.mass.ConfigurationMass
    """
    return ConfigurationMass(
        0.0, (0.0, 0.0, 0.0), np.zeros((3, 3)), tuple(pm for _, pm in fixed_elements()), CONFIG_NAMES
    )


def reference_cg(v: Vehicle | None = None, axes: str = "body") -> np.ndarray:
    """The fixed cg: the cg of the unswept configuration.

    Parameters
    ----------
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    axes : {'body', 'avl'}, optional
        Body axes (x forward, z down) or AVL's (x aft, z up).

    Returns
    -------
    ndarray
        (3,) [m] from the Table 3-8 origin.

    Examples
    --------
    >>> from flightdyn.morphing import reference_cg
    >>> cg = reference_cg(axes="avl")
    >>> round(float(cg[0]), 4), round(float(cg[2]), 4)          # 1.75 cm aft, 3.14 cm below the wing root
    (0.0175, -0.0314)
    """
    v = v or _bundled()
    cg = _cg0(id(v), v)
    return cg * np.array([-1.0, 1.0, -1.0]) if axes == "avl" else cg.copy()


_CG0: dict[int, tuple] = {}


def _cg0(key, v):
    if key not in _CG0 or _CG0[key][0] is not v:
        _CG0[key] = (v, mass_model(v).state(0.0, {n: 0.0 for n in CONFIG_NAMES}).cg)
    return _CG0[key][1]


def mass_properties(config, rates=None, v: Vehicle | None = None, cg_moves: bool = False) -> dict:
    """The mass properties of a configuration (what ``flightdyn mass`` prints).

    Parameters
    ----------
    config : sequence of 4 float or mapping
        mu1..mu4 [rad].
    rates : sequence of 4 float or mapping, optional
        The sweep rates [rad/s]; with them the inertia rate.
    v : flightdyn.morphing.vehicle.Vehicle, optional
        The bundled one by default.
    cg_moves : bool, optional
        Let the cg follow the wing masses.

    Returns
    -------
    dict
        ``mass`` [kg], ``cg`` [m, body axes from the Table 3-8 origin], ``inertia``
        [kg m^2] about the cg, ``moments`` (Ixx ... Iyz, products positive as
        sum m x y), ``principal``, and with ``rates`` the ``inertia_rate`` [kg m^2/s].

    Examples
    --------
    >>> from flightdyn.morphing import mass_properties
    >>> p = mass_properties([0.0, 0.0, 0.0, 0.0], rates=[0.0, 0.0, 0.35, 0.35])
    >>> round(p["mass"], 3), sorted(p)[:3]
    (0.596, ['cg', 'inertia', 'inertia_rate'])
    """
    v = v or _bundled()
    mu = parse_config(config, unit="rad", joint_range=v.joint_range, field="config")
    cfg = dict(zip(CONFIG_NAMES, mu))
    rate = None
    if rates is not None:
        from .vehicle import parse_rates

        rate = dict(zip(CONFIG_NAMES, parse_rates(rates, unit="rad/s", field="rates")))
    s = mass_model(v, cg_moves).state(0.0, cfg, rate)
    I = s.inertia
    out = {
        "mass": s.mass,
        "cg": s.cg,
        "inertia": I,
        "moments": {"Ixx": I[0, 0], "Iyy": I[1, 1], "Izz": I[2, 2], "Ixy": -I[0, 1], "Ixz": -I[0, 2], "Iyz": -I[1, 2]},
        "principal": np.linalg.eigvalsh(I),
    }
    if rates is not None:
        out["inertia_rate"] = s.inertia_rate
    return out
