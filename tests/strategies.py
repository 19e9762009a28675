"""Hypothesis strategies: random but physically plausible flightdyn aircraft, flight states,
winds and control values, built in Python (no files).

    aircraft(axes=None, stall=None, alpha_dot=None, offset=None, propulsion=None, mass=None,
             asymmetric=None, symmetric=False)
        -> flightdyn.aircraft.Aircraft with a DerivativeModel, a ConstantMass (or a
           PrescribedInertia I(t) = I0 + t I_dot, valid for 0 <= t <= 1 s), engines and controls
           elevator, aileron, rudder [rad] and throttle ['1'].
    earth_to_body(quat) -> the NED -> body direction-cosine matrix (3, 3)
    zero_aero(ac) -> the same airframe (mass, engines, controls) with every aerodynamic
           coefficient zero.
    flight_states(ac, wind_ned=(0, 0, 0), max_altitude=10000.0) -> state x (13,)
    winds(ac) -> steady wind (3,) NED [m/s]
    control_values(ac) -> {name: value} inside the control limits

``None`` for an option means "either" (hypothesis picks).  The derivative ranges are those
of light airplanes and small UAVs (Etkin & Reid, *Dynamics of Flight*, 3rd ed., App. B;
Nelson, *Flight Stability and Automatic Control*, App. B; Beard & McLain, *Small Unmanned
Aircraft*, App. E): CLa 3..6.5 /rad, Cma -2..-0.2, Cmq -30..-2, Clp -0.7..-0.3,
Cnb 0.02..0.2...; spans 0.5..15 m and masses 0.3..2000 kg with a wing loading that grows
with size; inertia tensors from a random second-moment matrix J (I = tr(J) 1 - J), which
makes them positive definite and the principal moments obey the triangle inequality.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from hypothesis import assume
from hypothesis import strategies as st

from flightdyn.aero.base import Reference
from flightdyn.aero.derivatives import DerivativeModel, StabilityDerivatives
from flightdyn.aircraft import Aircraft, ControlSpec
from flightdyn.mass import ConstantMass, PrescribedInertia, inertia_tensor
from flightdyn.propulsion import ConstantThrust, MomentumPropeller, thrust_direction

G0 = 9.80665
RHO_SL = 1.225
DEG = np.pi / 180.0

#: control limits [rad] (throttle 0..1)
CONTROL_LIMITS = {
    "elevator": (-25 * DEG, 20 * DEG),
    "aileron": (-20 * DEG, 20 * DEG),
    "rudder": (-25 * DEG, 25 * DEG),
    "throttle": (0.0, 1.0),
}

PROPULSION_KINDS = ("none", "constant", "momentum", "twin", "mixed")
MASS_KINDS = ("constant", "prescribed")


def _f(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


def _log_f(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Log-uniform-ish float in [lo, hi]."""
    return _f(np.log(lo), np.log(hi)).map(np.exp)


def _pick(draw, value, choices):
    return draw(st.sampled_from(choices)) if value is None else value


def _rotation(rx: float, ry: float, rz: float) -> np.ndarray:
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    Rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    Ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    Rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


@st.composite
def second_moments(draw, mass: float, span: float, symmetric: bool = False) -> np.ndarray:
    """The second-moment matrix J = sum m r r^T [kg m^2] of a random mass distribution:
    spreads along x, y, z of about 0.08..0.22, 0.06..0.2 and 0.02..0.07 span, principal axes
    inclined up to 10 deg in pitch and 3 deg in roll and yaw (``symmetric``: in pitch only,
    a distribution mirror-symmetric about the x-z plane, Jxy = Jyz = 0)."""
    s = np.array([draw(_f(0.08, 0.22)), draw(_f(0.06, 0.20)), draw(_f(0.02, 0.07))]) * span
    rx, ry, rz = draw(_f(-3, 3)) * DEG, draw(_f(-10, 10)) * DEG, draw(_f(-3, 3)) * DEG
    if symmetric:
        rx = rz = 0.0
    R = _rotation(rx, ry, rz)
    return mass * R @ np.diag(s * s) @ R.T


def inertia_from_second_moments(J) -> np.ndarray:
    """I = tr(J) 1 - J (Etkin & Reid eq. 4.5,6), assembled with
    :func:`flightdyn.mass.inertia_tensor` from its moments and products of inertia: positive
    definite with the triangle inequality whenever J is positive semi-definite of rank >= 2."""
    I = np.trace(J) * np.eye(3) - J
    return inertia_tensor(I[0, 0], I[1, 1], I[2, 2], Ixy=-I[0, 1], Ixz=-I[0, 2], Iyz=-I[1, 2])


def inertias(mass: float, span: float) -> st.SearchStrategy[np.ndarray]:
    """A body-axis inertia tensor [kg m^2] (E&R eq. 4.5,6 sign convention; Ixy, Iyz, Ixz
    from the inclined principal axes)."""
    return second_moments(mass, span).map(inertia_from_second_moments)


def sensible_speed(ac: Aircraft) -> float:
    """Level-flight speed at CL = 0.5 at sea level [m/s], the scale of flight_states."""
    m = ac.mass.state(0.0).mass
    return float(np.sqrt(2.0 * m * G0 / (RHO_SL * ac.reference.area * 0.5)))


@st.composite
def aircraft(
    draw,
    axes: str | None = None,
    stall: bool | None = None,
    alpha_dot: bool | None = None,
    offset: bool | None = None,
    propulsion: str | None = None,
    mass: str | None = None,
    asymmetric: bool | None = None,
    symmetric: bool = False,
) -> Aircraft:
    """A random light airplane or UAV (module docstring).

    ``axes`` "stability"/"body"; ``stall`` finite CLmax 1.0..1.8 (True) or none (False);
    ``alpha_dot`` non-zero CLad and Cmad; ``offset`` moment reference point away from the
    CG; ``propulsion`` one of :data:`PROPULSION_KINDS`; ``mass`` one of :data:`MASS_KINDS`;
    ``asymmetric`` the cross-coupling derivatives of an asymmetric airplane (CLb, Cmp, Clq...,
    of the size a one-sided wing sweep gives), else zero.  ``symmetric``: an airplane
    mirror-symmetric about its x-z plane (no cross-coupling derivatives, no side force,
    rolling or yawing moment at zero sideslip, rates and lateral controls, no drag of the rudder's
    deflection -- a linear term in it would be one-sided --, cg, reference point and engines on
    the plane of symmetry or in mirrored pairs, thrust lines without toe, inertia products
    Ixy = Iyz = 0 also in I_dot).
    """
    if symmetric:
        asymmetric = False
    axes = _pick(draw, axes, ("stability", "body"))
    stall = _pick(draw, stall, (True, False))
    alpha_dot = _pick(draw, alpha_dot, (True, False))
    offset = _pick(draw, offset, (True, False))
    propulsion = _pick(draw, propulsion, PROPULSION_KINDS)
    mass = _pick(draw, mass, MASS_KINDS)
    asymmetric = _pick(draw, asymmetric, (True, False))

    # ---- size and mass
    size = draw(st.sampled_from(((0.5, 2.0), (2.0, 6.0), (6.0, 15.0))))  # small UAV .. light airplane
    span = draw(_log_f(*size))
    AR = draw(_f(5.0, 12.0))
    S = span * span / AR
    chord = S / span
    wing_loading = 10.0 * (span / 0.5) ** 0.58 * draw(_log_f(0.6, 1.6))  # kg/m^2
    m = float(np.clip(wing_loading * S, 0.3, 2000.0))

    # ---- geometry: an arbitrary common origin, the CG, the moment reference point
    origin = np.array([draw(_f(-1, 1)), 0.0, draw(_f(-0.3, 0.3))]) * span
    cg = origin + np.array([draw(_f(-0.3, 0.3)) * chord, draw(_f(-0.01, 0.01)) * span, draw(_f(-0.1, 0.1)) * chord])
    if offset:
        ref_point = cg + np.array(
            [draw(_f(-0.4, 0.4)) * chord, draw(_f(-0.02, 0.02)) * span, draw(_f(-0.2, 0.2)) * chord]
        )
    else:
        ref_point = cg.copy()
    if symmetric:
        cg[1] = ref_point[1] = 0.0
    ref = Reference(area=S, span=span, chord=chord, point=tuple(float(v) for v in ref_point))

    # ---- derivatives (per rad)
    d = dict(
        CL0=draw(_f(0.0, 0.5)),
        CLa=draw(_f(3.0, 6.5)),
        CLq=draw(_f(0.0, 10.0)),
        CD0=draw(_f(0.015, 0.06)),
        CDa=draw(_f(0.0, 0.4)),
        k=draw(_f(0.03, 0.09)),
        Cm0=draw(_f(-0.1, 0.15)),
        Cma=draw(_f(-2.0, -0.2)),
        Cmq=draw(_f(-30.0, -2.0)),
        CY0=draw(_f(-0.01, 0.01)),
        CYb=draw(_f(-1.0, -0.2)),
        CYp=draw(_f(-0.2, 0.2)),
        CYr=draw(_f(0.0, 0.6)),
        Cl0=draw(_f(-0.005, 0.005)),
        Clb=draw(_f(-0.15, -0.01)),
        Clp=draw(_f(-0.7, -0.3)),
        Clr=draw(_f(0.02, 0.25)),
        Cn0=draw(_f(-0.005, 0.005)),
        Cnb=draw(_f(0.02, 0.2)),
        Cnp=draw(_f(-0.1, 0.02)),
        Cnr=draw(_f(-0.3, -0.05)),
    )
    if asymmetric:
        for name, size in (
            ("CLb", 0.3),
            ("CLp", 0.5),
            ("CLr", 0.3),
            ("CYa", 0.2),
            ("CYq", 0.5),
            ("Cla", 0.1),
            ("Clq", 0.3),
            ("Cmb", 0.1),
            ("Cmp", 0.5),
            ("Cmr", 0.3),
            ("Cna", 0.05),
            ("Cnq", 0.2),
        ):
            d[name] = draw(_f(-size, size))
    if symmetric:
        d.update(CY0=0.0, Cl0=0.0, Cn0=0.0)
    d["CLad"] = draw(_f(0.5, 3.0)) if alpha_dot else 0.0
    d["Cmad"] = draw(_f(-12.0, -1.0)) if alpha_dot else 0.0
    controls_d = {
        "elevator": {"CL": draw(_f(0.2, 0.5)), "CD": draw(_f(0.0, 0.1)), "Cm": draw(_f(-1.5, -0.4))},
        "aileron": {"Cl": draw(_f(-0.25, -0.05)), "Cn": draw(_f(-0.02, 0.02)), "CY": draw(_f(-0.02, 0.02))},
        "rudder": {
            "CY": draw(_f(0.05, 0.25)),
            "Cl": draw(_f(-0.02, 0.03)),
            "Cn": draw(_f(-0.12, -0.02)),
            "CD": draw(_f(0.0, 0.05)),
        },
    }
    if symmetric:
        controls_d["rudder"]["CD"] = 0.0
    options = dict(axes=axes)
    if stall:
        options.update(CLmax=draw(_f(1.0, 1.8)), CN90=draw(_f(1.0, 1.4)), stall_sharpness=draw(_f(30.0, 100.0)))
        assume(options["CLmax"] > d["CL0"] + 0.3)
    derivs = StabilityDerivatives(**d, controls=controls_d, **options)
    aero = DerivativeModel(derivs, ref)

    # ---- mass model
    J0 = draw(second_moments(m, span, symmetric))
    I0 = inertia_from_second_moments(J0)
    if mass == "constant":
        mass_model = ConstantMass(m, cg, I0)
    else:
        # a slowly morphing body, J(t) = L Q diag(1 + t c) Q^T L^T with J0 = L L^T and
        # |c| <= 5 %/s: J stays positive definite (t <= 1 s), so I(t) = I0 + t I_dot stays a
        # physically possible tensor
        L = np.linalg.cholesky(J0)
        angles = [draw(_f(-np.pi, np.pi)) for _ in range(3)]
        if symmetric:  # a rotation about y keeps J_dot (so I_dot) free of xy and yz products
            angles[0] = angles[2] = 0.0
        Q = _rotation(*angles)
        J_dot = L @ Q @ np.diag([draw(_f(-0.05, 0.05)) for _ in range(3)]) @ Q.T @ L.T
        I_dot = inertia_from_second_moments(J_dot)
        mass_model = PrescribedInertia(
            m, cg, lambda t, I0=I0, I_dot=I_dot: I0 + t * I_dot, inertia_rate=lambda t, I_dot=I_dot: I_dot
        )

    # ---- propulsion
    def engine(kind, y_side=0.0):
        pusher = draw(st.booleans())
        pos = cg + np.array(
            [(-1.0 if pusher else 1.0) * draw(_f(0.2, 0.6)) * chord * 3, y_side, draw(_f(-0.15, 0.15)) * chord]
        )
        direction = thrust_direction(draw(_f(-5, 5)) * DEG, 0.0 if symmetric else draw(_f(-3, 3)) * DEG)
        W = m * G0
        if kind == "constant":
            return ConstantThrust(max_thrust=W * draw(_f(0.2, 0.8)), position=pos, direction=direction)
        return MomentumPropeller(
            diameter=span * draw(_f(0.12, 0.3)),
            rated_power=W * draw(_f(8.0, 35.0)),
            efficiency=draw(_f(0.6, 0.9)),
            position=pos,
            direction=direction,
        )

    if propulsion == "none":
        engines = ()
    elif propulsion in ("constant", "momentum"):
        engines = (engine(propulsion),)
    elif propulsion == "twin":
        kind = draw(st.sampled_from(("constant", "momentum")))
        y = draw(_f(0.1, 0.3)) * span
        left = engine(kind, -y)
        if symmetric:  # its mirror image
            right = replace(left, position=left.position * np.array([1.0, -1.0, 1.0]))
        else:
            right = engine(kind, +y)
        engines = (left, right)
    elif symmetric:  # mixed: one of each kind, on the plane of symmetry
        engines = (engine("constant"), engine("momentum"))
    else:  # mixed: one of each kind, anywhere
        engines = (engine("constant", draw(_f(-0.3, 0.3)) * span), engine("momentum", draw(_f(-0.3, 0.3)) * span))

    controls = {n: ControlSpec(n, lo, hi, "1" if n == "throttle" else "rad") for n, (lo, hi) in CONTROL_LIMITS.items()}
    name = f"random {axes} {'stall' if stall else 'linear'} {propulsion} {mass}{' symmetric' if symmetric else ''}"
    return Aircraft(name=name, reference=ref, mass=mass_model, aero=aero, propulsion=engines, controls=controls)


def zero_aero(ac: Aircraft) -> Aircraft:
    """``ac`` with an all-zero derivative model (same reference, mass, engines and controls):
    no aerodynamic force or moment at any flow, so with the throttle at 0 the body moves
    under gravity alone."""
    return replace(ac, name=ac.name + " (no aerodynamics)", aero=DerivativeModel(StabilityDerivatives(), ac.reference))


def earth_to_body(quat) -> np.ndarray:
    """The earth (NED) -> body direction-cosine matrix of a unit quaternion, scalar first
    (Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed., sec. 1.8)."""
    q0, q1, q2, q3 = quat
    return np.array(
        [
            [q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 + q0 * q3), 2 * (q1 * q3 - q0 * q2)],
            [2 * (q1 * q2 - q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 + q0 * q1)],
            [2 * (q1 * q3 + q0 * q2), 2 * (q2 * q3 - q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3],
        ]
    )


@st.composite
def unit_quaternions(draw) -> np.ndarray:
    """A random unit quaternion (scalar first), any attitude."""
    q = np.array([draw(_f(-1.0, 1.0)) for _ in range(4)])
    n = np.linalg.norm(q)
    assume(n > 0.1)
    return q / n


@st.composite
def winds(draw, ac: Aircraft | None = None) -> np.ndarray:
    """A steady wind, NED [m/s]: calm, or up to 15 m/s horizontal and 3 m/s vertical,
    at most 0.4 times the aircraft's sensible speed."""
    if draw(st.booleans()):
        return np.zeros(3)
    w = np.array([draw(_f(-15, 15)), draw(_f(-15, 15)), draw(_f(-3, 3))])
    if ac is not None:
        cap = 0.4 * sensible_speed(ac)
        n = np.linalg.norm(w)
        if n > cap:
            w *= cap / n
    return w


@st.composite
def flight_states(
    draw, ac: Aircraft, wind_ned=(0.0, 0.0, 0.0), max_altitude: float = 10000.0, tail_slide: bool = False
) -> np.ndarray:
    """A random 13-state: altitude 10..max_altitude m, airspeed 0.7..3 x
    :func:`sensible_speed`, alpha in -10..20 deg, or (one time in four each) 15..80 deg or
    -80..-10 deg, sideslip up to 15 deg (45 at the high angles), nondimensional rates up to
    0.1 (p b/2V) and 0.05 (q c/2V, r b/2V), any attitude.  ``tail_slide``: |alpha| 90..180
    deg instead (the air comes from behind).  ``wind_ned`` is added to the air-relative
    velocity, so that the airspeed is the one drawn."""
    h = draw(_f(10.0, max_altitude))
    V = sensible_speed(ac) * draw(_f(0.7, 3.0))
    regime = "tail" if tail_slide else draw(st.sampled_from(("normal", "normal", "high", "negative")))
    alpha_range = {"normal": (-10.0, 20.0), "high": (15.0, 80.0), "negative": (-80.0, -10.0), "tail": (90.0, 180.0)}[
        regime
    ]
    alpha = draw(_f(*alpha_range)) * DEG
    if regime == "tail" and draw(st.booleans()):
        alpha = -alpha
    beta = draw(_f(-15.0, 15.0) if regime == "normal" else _f(-45.0, 45.0)) * DEG
    v_air = V * np.array([np.cos(alpha) * np.cos(beta), np.sin(beta), np.sin(alpha) * np.cos(beta)])
    b, c = ac.reference.span, ac.reference.chord
    p = draw(_f(-0.1, 0.1)) * 2 * V / b
    q = draw(_f(-0.05, 0.05)) * 2 * V / c
    r = draw(_f(-0.05, 0.05)) * 2 * V / b
    quat = draw(unit_quaternions())
    v_body = v_air + earth_to_body(quat) @ np.asarray(wind_ned, dtype=float)
    pos = [draw(_f(-1e4, 1e4)), draw(_f(-1e4, 1e4)), -h]
    return np.concatenate([pos, v_body, [p, q, r], quat])


@st.composite
def control_values(draw, ac: Aircraft) -> dict[str, float]:
    """Values for every control of ``ac`` inside its limits (throttle sometimes exactly at
    idle or full)."""
    out = {}
    for name, spec in ac.controls.items():
        if name == "throttle":
            out[name] = draw(st.one_of(st.just(spec.min), st.just(spec.max), _f(spec.min, spec.max)))
        else:
            out[name] = draw(_f(spec.min, spec.max))
    return out
