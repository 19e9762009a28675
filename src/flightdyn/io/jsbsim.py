"""Export a derivatives-model aircraft as a JSBSim aircraft folder.

:func:`export_jsbsim` writes JSBSim's aircraft file (format 2.0: Berndt & the JSBSim team,
*JSBSim Reference Manual*) and an initial-conditions file at a trim: the metrics, the mass
balance, the derivative model's equations as JSBSim functions, the engines, the flight
controls and the landing gear, each as flightdyn computes it; :class:`X` and its helpers
build JSBSim's function expressions.  What is written and how it is checked against JSBSim
is in docs/realtime.md, "The JSBSim export".
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ..errors import InputError

FT = 0.3048
IN = 0.0254
LBF = 4.4482216152605
LB = 0.45359237
SLUG_FT2 = LB * 9.80665 / FT * FT * FT
RHO0 = 1.225  # ISA sea-level density [kg/m^3], flightdyn's propeller lapse (propulsion.py)
SLUG_FT3 = 515.3788184  # kg/m^3 per slug/ft^3

# ---------------------------------------------------------------------------- expressions


class X:
    """A JSBSim function expression (an element tree built from Python).

    Python's arithmetic builds JSBSim's ``sum``, ``difference``, ``product`` and ``quotient``
    elements; numbers become ``value`` elements.

    Parameters
    ----------
    tag : str
        The element's tag (``'property'``, ``'sin'``, ``'table'``, ...).
    *args : X
        Its children.
    text : str, optional
        Its text (a property name, a value).

    Examples
    --------
    >>> import xml.etree.ElementTree as ET
    >>> from flightdyn.io.jsbsim import P
    >>> ET.tostring((0.5 * P("aero/qbar-psf") + 1.0).xml(), encoding="unicode")
    '<sum><product><value> 0.5 </value><property> aero/qbar-psf </property></product><value> 1.0 </value></sum>'
    """

    def __init__(self, tag: str, *args, text: str | None = None):
        self.tag, self.args, self.text = tag, args, text

    def xml(self) -> ET.Element:
        """The expression as an :class:`xml.etree.ElementTree.Element`."""
        el = ET.Element(self.tag)
        if self.text is not None:
            el.text = f" {self.text} "
        for a in self.args:
            el.append(a.xml())
        return el

    # arithmetic sugar
    def __add__(self, o):
        return add(self, o)

    def __radd__(self, o):
        return add(o, self)

    def __sub__(self, o):
        return X("difference", _x(self), _x(o))

    def __rsub__(self, o):
        return X("difference", _x(o), _x(self))

    def __mul__(self, o):
        return mul(self, o)

    def __rmul__(self, o):
        return mul(o, self)

    def __truediv__(self, o):
        return X("quotient", _x(self), _x(o))

    def __neg__(self):
        return mul(-1.0, self)


def _num(v: float) -> str:
    return repr(float(v))


def _x(v) -> X:
    return v if isinstance(v, X) else X("value", text=_num(v))


def P(name: str) -> X:
    """A JSBSim property (``<property>``) by name."""
    return X("property", text=name)


def add(*terms) -> X:
    """The sum of terms (numbers or expressions), zeros left out."""
    t = [_x(a) for a in terms if not (isinstance(a, (int, float)) and a == 0.0)]
    if not t:
        return _x(0.0)
    return t[0] if len(t) == 1 else X("sum", *t)


def mul(*factors) -> X:
    """The product of factors (numbers or expressions)."""
    f = [_x(a) for a in factors]
    return f[0] if len(f) == 1 else X("product", *f)


def fn(tag: str, *args) -> X:
    """A JSBSim function element ``tag`` (``'sin'``, ``'atan2'``, ...) of its arguments."""
    return X(tag, *[_x(a) for a in args])


def lin(c0: float, terms) -> X:
    """A linear expression c0 + sum c_i x_i over the non-zero coefficients.

    Parameters
    ----------
    c0 : float
        The constant.
    terms : iterable of (float, X)
        The coefficients and their expressions.

    Returns
    -------
    X
    """
    parts = [c0] if c0 != 0.0 else []
    parts += [mul(c, x) if c != 1.0 else x for c, x in terms if c != 0.0]
    return add(*parts) if parts else _x(0.0)


# ---------------------------------------------------------------------------- the file


def _sub(parent: ET.Element, tag: str, text=None, **attrib) -> ET.Element:
    el = ET.SubElement(parent, tag, {k: str(v) for k, v in attrib.items()})
    if text is not None:
        el.text = f" {text} "
    return el


def _location(parent, name: str | None, body_xyz, unit="IN"):
    """A location in JSBSim's structural frame (x aft, y right, z up) from body axes [m]."""
    x, y, z = (float(v) for v in body_xyz)
    el = _sub(parent, "location", unit=unit, **({"name": name} if name else {}))
    scale = IN if unit == "IN" else FT
    for tag, v in zip("xyz", (-x, y, -z)):
        _sub(el, tag, _num(v / scale + 0.0))
    return el


def _function(parent, name: str, expr: X, description: str | None = None):
    el = _sub(parent, "function", name=name)
    if description:
        _sub(el, "description", description)
    el.append(expr.xml())
    return el


def jsbsim_name(aircraft) -> str:
    """A file-system and JSBSim friendly name of an aircraft.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft

    Returns
    -------
    str

    Examples
    --------
    >>> import flightdyn as fd
    >>> from flightdyn.io.jsbsim import jsbsim_name
    >>> jsbsim_name(fd.load_aircraft("navion"))
    'ryan_navion'
    """
    name = re.sub(r"[^A-Za-z0-9_-]+", "_", aircraft.name.strip()).strip("_").lower()
    return name or "aircraft"


def _control_prop(name: str, spec) -> str:
    return f"fcs/fd/{name}" + ("" if spec.unit == "1" else "-rad")


def export_jsbsim(
    aircraft,
    folder: str | Path,
    *,
    name: str | None = None,
    speed: float | None = None,
    altitude: float | None = None,
    gear=None,
    planet: str = "earth",
    trim_result=None,
) -> dict:
    """Write an aircraft (a derivatives model, constant mass) as a JSBSim aircraft under ``folder/NAME/``.

    ``NAME.xml`` and ``reset00.xml`` at the level trim (docs/realtime.md, "The JSBSim
    export"): metrics; mass balance (the products of inertia with
    ``negated_crossproduct_inertia="false"``: JSBSim's structural frame has x aft, y right,
    z up, so ixy = I[0,1], ixz = -I[0,2], iyz = I[1,2] of flightdyn's tensor); the equations
    of :func:`flightdyn.engine.models.derivative_coeffs` as JSBSim functions with the same
    coefficients, axes and rate normalisation; each engine as an external force along its
    thrust line; each surface ``fcs/fd/NAME-rad`` = ``fcs/fd/NAME-cmd-rad`` plus JSBSim's
    normalised pilot command with FlightGear's signs, the throttle ``fcs/fd/throttle-cmd``;
    the landing gear as BOGEY and STRUCTURE contacts.

    Parameters
    ----------
    aircraft : flightdyn.aircraft.Aircraft
        A stability-derivative model with a constant mass.
    folder : str or pathlib.Path
        Where the aircraft folder is made.
    name : str, optional
        Its name; :func:`jsbsim_name` by default.
    speed, altitude : float, optional
        The trim of the initial conditions [m/s, m]; the aircraft's default start
        (:func:`flightdyn.simulation.default_start`) by default.
    gear : flightdyn.realtime.gear.Gear, optional
        The landing gear; the tricycle estimate by default.
    planet : {'earth', 'flat'}, optional
        ``'flat'`` adds JSBSim's planet element for a flat, non-rotating earth like
        flightdyn's (radius 1e9 m, no rotation, GM = g0 R^2; select
        ``simulation/gravity-model = 0``), which the cross-check tests fly; ``'earth'`` is
        JSBSim's own rotating WGS84 earth, what FlightGear users fly.
    trim_result : flightdyn.analysis.trim.TrimResult, optional
        A trim made already.

    Returns
    -------
    dict
        ``name``, ``path`` (the aircraft file), ``reset`` (the initial conditions), ``trim``
        (its speed and controls).

    Raises
    ------
    flightdyn.errors.InputError
        For another aero model, a time-varying or morphing mass, another engine.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> import flightdyn as fd
    >>> from flightdyn.io.jsbsim import export_jsbsim
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     out = export_jsbsim(fd.load_aircraft("navion"), folder)
    ...     files = sorted(p.name for p in Path(out["path"]).parent.iterdir())
    >>> out["name"], files
    ('ryan_navion', ['reset00.xml', 'ryan_navion.xml'])
    """
    from ..aero.derivatives import DerivativeModel
    from ..engine import layout as L
    from ..engine.pack import PackContext
    from ..mass import mass_member
    from ..propulsion import ConstantThrust, MomentumPropeller
    from ..realtime.gear import estimate_gear

    if not isinstance(aircraft.aero, DerivativeModel):
        raise InputError(
            file=aircraft.source or aircraft.name,
            field="aerodynamics.model",
            value=type(aircraft.aero).__name__,
            expected="a stability-derivative model (model: derivatives): the JSBSim export writes "
            "its equations as JSBSim functions",
        )
    if mass_member(aircraft.mass, "time_varying") or getattr(aircraft, "configuration", None):
        raise InputError(
            file=aircraft.source or aircraft.name,
            field="mass",
            value=type(aircraft.mass).__name__,
            expected="a constant mass model (a time-varying or morphing mass has no JSBSim form here)",
        )
    if planet not in ("earth", "flat"):
        raise ValueError("planet: 'earth' or 'flat'")
    name = name or jsbsim_name(aircraft)
    out = Path(folder) / name
    out.mkdir(parents=True, exist_ok=True)
    names = tuple(aircraft.controls)
    ctx = PackContext(control_names=names)
    AF, _ = aircraft.aero.pack(ctx)
    D = AF[: L.ND]
    Dc = AF[L.ND :].reshape(len(names), L.NCO)
    ref = aircraft.reference
    ms = aircraft.mass.state(0.0)
    m, cg, I = float(ms.mass), np.asarray(ms.cg, float), np.asarray(ms.inertia, float)

    # the trim of the initial-conditions file
    if trim_result is None:
        from ..analysis.trim import trim as do_trim
        from ..simulation import trim_condition

        tc = trim_condition(aircraft, {k: v for k, v in (("speed", speed), ("altitude", altitude)) if v is not None})
        trim_result = do_trim(aircraft, tc["speed"], tc["altitude"])
    tr = trim_result
    base = aircraft.neutral_controls()
    base.update(tr.controls)

    root = ET.Element("fdm_config", name=name, version="2.0", release="ALPHA")
    root.append(
        ET.Comment(
            f" {aircraft.name}: exported by flightdyn from {aircraft.source or 'a model'} "
            f"(the stability-derivative model written as JSBSim functions) "
        )
    )
    hdr = _sub(root, "fileheader")
    _sub(hdr, "author", "flightdyn export")
    _sub(hdr, "description", f"{aircraft.name}, flightdyn's derivative model in JSBSim")
    if planet == "flat":
        pl = _sub(root, "planet", name="flat-non-rotating")
        _sub(pl, "equatorial_radius", "1.0e9", unit="M")
        _sub(pl, "polar_radius", "1.0e9", unit="M")
        _sub(pl, "rotation_rate", "0.0", unit="RAD/SEC")
        _sub(pl, "GM", _num(9.80665 * 1.0e18), unit="M3/SEC2")
    met = _sub(root, "metrics")
    _sub(met, "wingarea", _num(ref.area / FT**2), unit="FT2")
    _sub(met, "wingspan", _num(ref.span / FT), unit="FT")
    _sub(met, "chord", _num(ref.chord / FT), unit="FT")
    _location(met, "AERORP", ref.point)
    mb = _sub(root, "mass_balance", negated_crossproduct_inertia="false")
    for tag, v in (
        ("ixx", I[0, 0]),
        ("iyy", I[1, 1]),
        ("izz", I[2, 2]),
        ("ixy", I[0, 1]),
        ("ixz", -I[0, 2]),
        ("iyz", I[1, 2]),
    ):
        _sub(mb, tag, _num(v / SLUG_FT2 + 0.0), unit="SLUG*FT2")
    _sub(mb, "emptywt", _num(m / LB), unit="LBS")
    _location(mb, "CG", cg)

    # ground reactions
    gear = gear or estimate_gear(aircraft)
    gr = _sub(root, "ground_reactions")
    for c in gear.contacts:
        ct = _sub(
            gr, "contact", type="BOGEY" if c.kind == "wheel" else "STRUCTURE", name=c.name.upper().replace(" ", "_")
        )
        _location(ct, None, c.position)
        _sub(ct, "static_friction", _num(c.side))
        _sub(ct, "dynamic_friction", _num(c.side))
        _sub(ct, "rolling_friction", _num(c.rolling))
        _sub(ct, "spring_coeff", _num(c.stiffness * FT / LBF), unit="LBS/FT")
        _sub(ct, "damping_coeff", _num(c.damping * FT / LBF), unit="LBS/FT/SEC")
        _sub(ct, "max_steer", _num(math.degrees(gear.max_steer) if c.steerable else 0.0), unit="DEG")
        _sub(ct, "brake_group", {"left": "LEFT", "right": "RIGHT", "both": "CENTER"}.get(c.brake, "NONE"))
        _sub(ct, "retractable", "0")

    # flight controls: fcs/fd/NAME-rad = cmd + the pilot's normalised command on the range
    fcs = _sub(root, "flight_control", name="flightdyn")
    pilot = {
        "elevator": (1.0, ("fcs/elevator-cmd-norm", "fcs/pitch-trim-cmd-norm")),
        "aileron": (-1.0, ("fcs/aileron-cmd-norm", "fcs/roll-trim-cmd-norm")),
        "rudder": (-1.0, ("fcs/rudder-cmd-norm", "fcs/yaw-trim-cmd-norm")),
        "flap": (1.0, ("fcs/flap-cmd-norm",)),
    }
    ch = _sub(fcs, "channel", name="controls")
    for n in names:
        spec = aircraft.controls[n]
        prop = _control_prop(n, spec)
        cmd = f"fcs/fd/{n}-cmd" + ("" if spec.unit == "1" else "-rad")
        _sub(fcs, "property", cmd, value=_num(base.get(n, 0.0)))
        if n in pilot:
            sign, inputs = pilot[n]
            sm = _sub(ch, "summer", name=f"fd-{n}-norm")
            for i in inputs:
                _sub(sm, "input", ("-" if sign < 0 else "") + i)
            clip = _sub(sm, "clipto")
            _sub(clip, "min", "-1")
            _sub(clip, "max", "1")
            _sub(sm, "output", f"fcs/fd/{n}-norm")
            # -1 .. 0 .. 1 onto min .. 0 .. max, each side on its own (realtime/pilot.py's mapping)
            expr = add(P(cmd), _TableExpr(f"fcs/fd/{n}-norm", [(-1.0, spec.min), (0.0, 0.0), (1.0, spec.max)]))
        else:
            expr = add(P(cmd))
        ff = _sub(ch, "fcs_function", name=f"fd-{n}")
        fe = _sub(ff, "function")
        fe.append(expr.xml())
        clip = _sub(ff, "clipto")
        _sub(clip, "min", _num(spec.min))
        _sub(clip, "max", _num(spec.max))
        _sub(ff, "output", prop)

    # propulsion: external forces along the thrust lines
    ext = _sub(root, "external_reactions")
    throttle = {n: P(_control_prop(n, aircraft.controls[n])) for n in names}
    for k, e in enumerate(aircraft.propulsion):
        th = throttle.get("throttle", _x(0.0))
        own = getattr(e, "throttle_control", None)
        if own:
            th = mul(th, throttle[own])
        d = np.asarray(e.direction, float)
        if isinstance(e, ConstantThrust):
            T = mul(e.max_thrust / LBF, th)
            desc = f"constant thrust {e.max_thrust:.6g} N x throttle"
        elif isinstance(e, MomentumPropeller):
            T = _momentum_thrust(e, th, d)
            desc = (
                "momentum-theory propeller (the Navion report, eqs. 32-33): T = 2 rho A v (V + v), "
                "v (V + v)^2 = eta P throttle / (2 rho0 A), Cardano plus one Newton step"
            )
        else:
            raise InputError(
                field=f"propulsion[{k}]",
                value=type(e).__name__,
                expected="a constant thrust or a momentum-theory propeller",
            )
        f = _sub(ext, "force", name=f"engine-{k + 1}", frame="BODY")
        _function(f, f"propulsion/fd/thrust-{k + 1}-lbf", T, desc)
        _location(f, None, e.position)
        dr = _sub(f, "direction")
        for tag, v in zip("xyz", d):
            _sub(dr, tag, _num(v))

    aero = _sub(root, "aerodynamics")
    _aero_functions(aero, D, Dc, names, aircraft)

    ET.indent(root, "  ")
    path = out / f"{name}.xml"
    path.write_text('<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n", encoding="utf-8")
    reset = out / "reset00.xml"
    reset.write_text(_reset(tr), encoding="utf-8")
    return {
        "name": name,
        "path": str(path),
        "reset": str(reset),
        "trim": {
            "speed": float(tr.speed) if hasattr(tr, "speed") else None,
            "controls": {k: float(v) for k, v in base.items()},
        },
    }


class _TableExpr(X):
    """A 1-D JSBSim table of a property (linear interpolation, clamped at the ends)."""

    def __init__(self, prop: str, rows):
        super().__init__("table")
        self.prop, self.rows = prop, rows

    def xml(self) -> ET.Element:
        el = ET.Element("table")
        iv = ET.SubElement(el, "independentVar")
        iv.text = self.prop
        td = ET.SubElement(el, "tableData")
        td.text = "\n" + "\n".join(f"  {_num(a)}  {_num(b)}" for a, b in self.rows) + "\n"
        return el


def _momentum_thrust(e, th, d) -> X:
    """The momentum-theory thrust [lbf] as a JSBSim function (propulsion.py: the cubic
    v (V + v)^2 = K, K = eta P_rated throttle / (2 rho0 A): the density cancels)."""
    A = e.disc_area
    Kc = e.efficiency * e.rated_power / (2.0 * RHO0 * A)
    K = mul(Kc, fn("max", th, 0.0))
    V = fn(
        "max",
        mul(
            FT,
            add(
                mul(d[0], P("velocities/u-aero-fps")),
                mul(d[1], P("velocities/v-aero-fps")),
                mul(d[2], P("velocities/w-aero-fps")),
            ),
        ),
        0.0,
    )
    V2, V3 = mul(V, V), mul(V, V, V)
    half_q = add(mul(1.0 / 27.0, V3), mul(0.5, K))
    disc = fn("max", add(mul(half_q, half_q), mul(-1.0 / 729.0, V3, V3)), 0.0)
    Ac = fn("max", fn("pow", add(half_q, fn("pow", disc, 0.5)), 1.0 / 3.0), 1e-30)
    v0 = add(mul(1.0 / 3.0, V), Ac, X("quotient", V2, mul(9.0, Ac)), mul(-1.0, V))
    s0 = add(V, v0)
    f0 = add(mul(v0, s0, s0), mul(-1.0, K))
    df = fn("max", mul(s0, add(V, mul(3.0, v0))), 1e-30)
    v = fn("max", add(v0, mul(-1.0, X("quotient", f0, df))), 0.0)
    rho = mul(SLUG_FT3, P("atmosphere/rho-slugs_ft3"))
    return mul(2.0 * A / LBF, rho, v, add(V, v))


def _aero_functions(aero, D, Dc, names, aircraft):
    from ..engine import layout as L

    stab = D[L.AXES] == 0.0
    a, b = P("aero/alpha-rad"), P("aero/beta-rad")
    ca, sa = P("aero/fd/cos-alpha"), P("aero/fd/sin-alpha")
    _function(aero, "aero/fd/cos-alpha", fn("cos", a))
    _function(aero, "aero/fd/sin-alpha", fn("sin", a))
    p, q, r = P("velocities/p-aero-rad_sec"), P("velocities/q-aero-rad_sec"), P("velocities/r-aero-rad_sec")
    if stab:
        _function(
            aero,
            "aero/fd/p-hat",
            mul(P("aero/bi2vel"), add(mul(p, ca), mul(r, sa))),
            "stability-axis roll rate p b/2V, p_s = p cos(a) + r sin(a)",
        )
        _function(
            aero,
            "aero/fd/r-hat",
            mul(P("aero/bi2vel"), add(mul(r, ca), mul(-1.0, p, sa))),
            "stability-axis yaw rate r b/2V, r_s = r cos(a) - p sin(a)",
        )
    else:
        _function(aero, "aero/fd/p-hat", mul(P("aero/bi2vel"), p), "p b/2V")
        _function(aero, "aero/fd/r-hat", mul(P("aero/bi2vel"), r), "r b/2V")
    _function(aero, "aero/fd/q-hat", mul(P("aero/ci2vel"), q), "q c/2V")
    _function(aero, "aero/fd/alphadot-hat", mul(P("aero/ci2vel"), P("aero/alphadot-rad_sec")), "alpha-dot c/2V")
    ph, qh, rh, adh = P("aero/fd/p-hat"), P("aero/fd/q-hat"), P("aero/fd/r-hat"), P("aero/fd/alphadot-hat")
    # control increments
    deltas = [P(_control_prop(n, aircraft.controls[n])) for n in names]
    for k, co in enumerate(("CL", "CD", "CY", "Cl", "Cm", "Cn")):
        _function(
            aero,
            f"aero/fd/d{co}",
            lin(0.0, [(Dc[j, k], deltas[j]) for j in range(len(names))]),
            f"{co} of the controls",
        )
    dCL, dCD, dCY, dCl, dCm, dCn = (P(f"aero/fd/d{c}") for c in ("CL", "CD", "CY", "Cl", "Cm", "Cn"))
    if math.isfinite(D[L.A_STALL_POS]):
        M = D[L.STALL_SHARP]
        # the blend centres flightdyn solved so that the blended lift peaks at CLmax
        _sub(aero, "property", "aero/fd/stall-centre-pos-rad", value=_num(D[L.A_STALL_POS]))
        _sub(aero, "property", "aero/fd/stall-centre-neg-rad", value=_num(D[L.A_STALL_NEG]))
        up = X("quotient", _x(1.0), add(1.0, fn("exp", mul(-M, add(a, mul(-1.0, P("aero/fd/stall-centre-pos-rad")))))))
        dn = X("quotient", _x(1.0), add(1.0, fn("exp", mul(M, add(a, mul(-1.0, P("aero/fd/stall-centre-neg-rad")))))))
        _function(aero, "aero/fd/stall-up", up, f"1/(1 + exp(-{M:g} (a - a+)))")
        _function(aero, "aero/fd/stall-dn", dn, f"1/(1 + exp({M:g} (a - a-)))")
        su, sd = P("aero/fd/stall-up"), P("aero/fd/stall-dn")
        _function(
            aero,
            "aero/fd/sigma",
            add(su, sd, mul(-1.0, su, sd)),
            "stall blend sigma = up + dn - up dn (Beard & McLain, Small Unmanned Aircraft, eq. 4.10)",
        )
    else:
        _function(aero, "aero/fd/sigma", _x(0.0), "no stall")
    sg = P("aero/fd/sigma")
    one_m = add(1.0, mul(-1.0, sg))
    _function(aero, "aero/fd/one-minus-sigma", one_m)
    om = P("aero/fd/one-minus-sigma")
    _function(aero, "aero/fd/CN-flat-plate", mul(D[L.CN90], sa))
    CN = P("aero/fd/CN-flat-plate")
    _function(aero, "aero/fd/CL-att", add(lin(D[L.CL0], [(D[L.CLA], a)]), dCL), "CL0 + CLa alpha + controls")
    CLatt = P("aero/fd/CL-att")
    _function(
        aero,
        "aero/fd/CL",
        add(
            mul(
                om,
                add(
                    CLatt,
                    lin(
                        0.0, [(D[L.CLAD], adh), (D[L.CLQ], qh), (D[L.CLIFTB], b), (D[L.CLIFTP], ph), (D[L.CLIFTR], rh)]
                    ),
                ),
            ),
            mul(sg, CN, ca),
        ),
    )
    _function(
        aero,
        "aero/fd/CD",
        fn(
            "max",
            add(
                mul(om, lin(D[L.CD0], [(D[L.CDA], a), (D[L.K], mul(CLatt, CLatt))])),
                mul(sg, add(D[L.CD0], mul(CN, sa))),
                mul(dCD, om),
            ),
            0.0,
        ),
    )
    _function(
        aero,
        "aero/fd/CY",
        add(lin(D[L.CY0], [(D[L.CYB], b), (D[L.CYP], ph), (D[L.CYR], rh), (D[L.CYA], a), (D[L.CYQ], qh)]), dCY),
    )
    _function(
        aero,
        "aero/fd/Cl-s",
        add(lin(D[L.CROLL0], [(D[L.CLLB], b), (D[L.CLLP], ph), (D[L.CLLR], rh), (D[L.CLLA], a), (D[L.CLLQ], qh)]), dCl),
    )
    _function(
        aero,
        "aero/fd/Cn-s",
        add(lin(D[L.CN0], [(D[L.CNB], b), (D[L.CNP], ph), (D[L.CNR], rh), (D[L.CNA], a), (D[L.CNQ], qh)]), dCn),
    )
    _function(
        aero,
        "aero/fd/Cm",
        add(
            lin(
                D[L.CM0],
                [
                    (D[L.CMA], add(mul(om, a), mul(sg, sa))),
                    (D[L.CMAD], adh),
                    (D[L.CMQ], qh),
                    (D[L.CMB], b),
                    (D[L.CMP], ph),
                    (D[L.CMR], rh),
                ],
            ),
            dCm,
        ),
    )
    CL, CD, CY, Cls, Cns, Cm = (P(f"aero/fd/{c}") for c in ("CL", "CD", "CY", "Cl-s", "Cn-s", "Cm"))
    qS = mul(P("aero/qbar-psf"), P("metrics/Sw-sqft"))
    if stab:
        Cl = add(mul(Cls, ca), mul(-1.0, Cns, sa))
        Cn = add(mul(Cls, sa), mul(Cns, ca))
    else:
        Cl, Cn = Cls, Cns
    axes = {
        "X": (mul(qS, add(mul(CL, sa), mul(-1.0, CD, ca))), "qbar S CX, CX = -CD cos(a) + CL sin(a)"),
        "Y": (mul(qS, CY), "qbar S CY"),
        "Z": (mul(qS, -1.0, add(mul(CD, sa), mul(CL, ca))), "qbar S CZ, CZ = -CD sin(a) - CL cos(a)"),
        "ROLL": (mul(qS, P("metrics/bw-ft"), Cl), "qbar S b Cl (body axes)"),
        "PITCH": (mul(qS, P("metrics/cbarw-ft"), Cm), "qbar S c Cm"),
        "YAW": (mul(qS, P("metrics/bw-ft"), Cn), "qbar S b Cn (body axes)"),
    }
    for ax, (expr, desc) in axes.items():
        el = _sub(aero, "axis", name=ax)
        _function(el, f"aero/fd/force-or-moment-{ax.lower()}", expr, desc)


def _reset(tr) -> str:
    """JSBSim's initial-conditions file at the trim state (a level trim: no body rates)."""
    from ..frames import quat_to_euler

    x = tr.state
    phi, th, psi = (math.degrees(float(v)) for v in quat_to_euler(x[9:13]))
    rows = [
        ("ubody", x[3] / FT, "FT/SEC"),
        ("vbody", x[4] / FT, "FT/SEC"),
        ("wbody", x[5] / FT, "FT/SEC"),
        ("phi", phi, "DEG"),
        ("theta", th, "DEG"),
        ("psi", psi, "DEG"),
        ("altitude", -x[2] / FT, "FT"),
        ("latitude", 0.0, "DEG"),
        ("longitude", 0.0, "DEG"),
    ]
    body = "\n".join(f'  <{t} unit="{u}"> {_num(v + 0.0)} </{t}>' for t, v, u in rows)
    return (
        '<?xml version="1.0"?>\n<!-- the trim flightdyn solved (level flight); the controls are the '
        "defaults of fcs/fd/*-cmd* in the aircraft file -->\n"
        f'<initialize name="reset00">\n{body}\n</initialize>\n'
    )
