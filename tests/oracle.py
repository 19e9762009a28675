"""Independent test oracle: the 6-DOF state derivative of one state, written from the
documented equations, in plain numpy.  It imports nothing from flightdyn's physics; the only
flightdyn-aware function is the converter :meth:`OracleAircraft.from_flightdyn`, which reads
plain numbers out of an ``Aircraft``.

Sources of the equations (no flightdyn function is called):

* docs/conventions.md (frames, signs, air data, alpha-dot definition, load factors);
* docs/derivative-model.md (the stability-derivative model, stall blend); module docstrings
  of ``dynamics.py`` (equations of motion, exact alpha-dot), ``aero/base.py``
  (stability -> body rotation), ``propulsion.py`` (constant thrust, momentum propeller),
  ``mass.py`` (inertia tensor, I_dot term), ``atmosphere.py`` (ISA);
* Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed., 2016 (SLJ);
* Etkin & Reid, *Dynamics of Flight: Stability and Control*, 3rd ed., 1996 (E&R);
* Beard & McLain, *Small Unmanned Aircraft*, 2012 (B&M), eq. 4.10 (stall blend).

Stable API (the engine team's parity tests call it)
----------------------------------------------------
``OracleAircraft``      frozen dataclass of plain numbers (fields below).
``OracleEngine``        one engine: ``kind`` "constant" or "momentum", position, direction...
``OracleAircraft.from_flightdyn(ac, t=0.0, **readings)``
                        read the numbers out of a ``flightdyn.aircraft.Aircraft`` whose aero
                        model is a ``DerivativeModel`` and whose engines are ``ConstantThrust``
                        / ``MomentumPropeller``; the mass state is taken at time ``t``.
``xdot(aircraft, x, controls, wind_ned=(0, 0, 0)) -> (xdot, outputs)``
                        ``x``: the 13 states ``[north, east, down, u, v, w, p, q, r,
                        q0, q1, q2, q3]`` (inertial velocity in body axes, body rates,
                        scalar-first quaternion NED -> body); ``controls``: name -> value (rad,
                        throttle 0..1); ``wind_ned``: steady velocity of the air mass, NED.
                        Returns ``xdot`` (13,) and a dict ``outputs`` with the scalars
                        ``V alpha beta qbar mach rho nz ny nx thrust alpha_dot sigma`` and
                        the (3,) vectors ``force moment aero_force aero_moment thrust_force
                        thrust_moment`` (body axes; moments about the CG; ``force`` is aero +
                        thrust without gravity), ``coefficients`` (6,) ``CX CY CZ Cl Cm Cn``
                        about the moment reference point, ``engine_thrust`` (one per engine)
                        and ``slope`` (d implied-alpha-dot / d model-alpha-dot).
                        Needs an airspeed V > 0 and an altitude below 20 km.
``isa(h) -> (T, p, rho, a)``  textbook ISA, troposphere and the 11-20 km isothermal layer.
``READINGS_DOCUMENTED``, ``READINGS_PACKAGE_A11B176``
                        the two sets of values for the interpretation switches below.

Interpretation switches (fields of OracleAircraft)
--------------------------------------------------
Two places where flightdyn at commit a11b176 computes something other than the literal
documented equation.  The oracle's defaults are the documented reading; the package's
reading is available by name so that parity tests can pin both (see tests/test_oracle.py):

``stall_blend``
    "beard" (default, documented: "the sigmoid blend of Beard & McLain eq. 4.10"),
    sigma = (1 + e^-M(a - a+) + e^M(a - a-)) / ((1 + e^-M(a - a+)) (1 + e^M(a - a-))),
    i.e. sigma = up + dn - up dn with the two logistic sides up, dn;
    "clipped_sum": sigma = min(up + dn, 1) (what DerivativeModel.stall_blend computes).
    They differ by up*dn <= exp(-M (a+ - a-)), e.g. 3e-7 for M = 50, a+ - a- = 0.3 rad.
``induced_drag_lift``
    "static" (default, documented since the disagreement was resolved: k (CL0 + CLa a +
    sum CL_d d)^2, the rate and alpha-dot lift left out, which keeps the model affine in
    alpha-dot); "linear": the textbook k CL^2 with the whole linear CL, rate and alpha-dot
    terms included (the reading the documentation had before).

One ambiguity is resolved without a switch: the docstring's "rate and control terms are kept
after stall (scaled by 1 - sigma for lift)" does not say what happens to the drag control
terms; the oracle blends the whole linear CD (CD_d d included) with the flat plate, as the
package does.

Example::

    oa = OracleAircraft.from_flightdyn(ac, t=0.0, **READINGS_PACKAGE_A11B176)
    xd, out = xdot(oa, x, {"elevator": -0.02, "throttle": 0.6}, wind_ned=(3.0, 0.0, 0.0))

The stall blend centres a+ and a- are *solved* parameters (flightdyn moves them past the
linear stall angle so that the blended lift peaks at CLmax): the oracle takes them as input
numbers (``alpha_stall_pos``, ``alpha_stall_neg``), it does not re-solve them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

# ---------------------------------------------------------------- constants (textbook)
G0 = 9.80665  # m/s^2 standard gravity (ISA / USSA 1976)
R_AIR = 287.05287  # J/(kg K), USSA 1976 value quoted in atmosphere.py's documentation
GAMMA_AIR = 1.4
T_SL, P_SL, RHO_SL = 288.15, 101325.0, 1.225  # ISA sea level; RHO_SL is rho0 of the propeller lapse
LAPSE_TROPO = 0.0065  # K/m, temperature decreases with height up to the tropopause
H_TROPOPAUSE = 11000.0  # m
H_ISOTHERMAL_TOP = 20000.0

#: names of the (static and rate) derivatives the model knows; any missing one is zero
DERIVATIVES = (
    "CL0",
    "CLa",
    "CLad",
    "CLq",
    "CD0",
    "CDa",
    "k",
    "Cm0",
    "Cma",
    "Cmad",
    "Cmq",
    "CY0",
    "CYb",
    "CYp",
    "CYr",
    "Cl0",
    "Clb",
    "Clp",
    "Clr",
    "Cn0",
    "Cnb",
    "Cnp",
    "Cnr",
    # cross-coupling derivatives of an asymmetric airplane (AVL's full stability matrix)
    "CLb",
    "CLp",
    "CLr",
    "CYa",
    "CYq",
    "Cla",
    "Clq",
    "Cmb",
    "Cmp",
    "Cmr",
    "Cna",
    "Cnq",
)

READINGS_DOCUMENTED = {"stall_blend": "beard", "induced_drag_lift": "static"}
#: the readings that reproduced flightdyn at commit a11b176 (reported as disagreements, then
#: resolved: the stall blend became Beard & McLain's, the documentation of the polar was corrected)
READINGS_PACKAGE_A11B176 = {"stall_blend": "clipped_sum", "induced_drag_lift": "static"}


# ---------------------------------------------------------------- data
@dataclass(frozen=True)
class OracleEngine:
    """One engine as plain numbers.

    ``kind`` "constant": T = max_thrust * throttle.
    ``kind`` "momentum": actuator disc of ``diameter`` [m], ``rated_power`` [W], ``efficiency``
    (McCormick, *Aerodynamics, Aeronautics and Flight Mechanics*, 2nd ed., sec. 6.2).
    ``position`` [m] body axes (same origin as the CG), ``direction`` unit thrust line.
    """

    kind: str
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    direction: tuple[float, float, float] = (1.0, 0.0, 0.0)
    max_thrust: float = 0.0
    diameter: float = 0.0
    rated_power: float = 0.0
    efficiency: float = 0.8


@dataclass(frozen=True)
class OracleAircraft:
    """Everything the oracle needs, as plain numbers (SI, radians).

    ``derivatives``: name -> value for the names in :data:`DERIVATIVES` (missing = 0);
    ``control_derivatives``: control name -> {coefficient ("CL", "CD", "CY", "Cl", "Cm",
    "Cn") -> value per rad}; ``axes``: "stability" or "body"; reference area ``S``, span
    ``b``, chord ``c`` and moment reference point ``ref_point``; mass ``m``, ``cg``, inertia
    tensor ``inertia`` (3x3, positive convention of E&R eq. 4.5,6, products with a minus sign
    off the diagonal) and its rate ``inertia_rate``; ``engines``; ``control_names``;
    stall: ``CLmax`` (inf: no stall), ``CN90``, ``stall_sharpness`` M [1/rad] and the solved
    blend centres ``alpha_stall_pos``/``alpha_stall_neg`` (+/-inf: no stall); the two
    interpretation switches of the module docstring.
    """

    derivatives: Mapping[str, float]
    control_derivatives: Mapping[str, Mapping[str, float]]
    axes: str
    S: float
    b: float
    c: float
    ref_point: tuple[float, float, float]
    m: float
    cg: tuple[float, float, float]
    inertia: tuple
    inertia_rate: tuple = ((0.0,) * 3,) * 3
    engines: tuple[OracleEngine, ...] = ()
    control_names: tuple[str, ...] = ()
    CLmax: float = float("inf")
    CN90: float = 1.2
    stall_sharpness: float = 50.0
    alpha_stall_pos: float = float("inf")
    alpha_stall_neg: float = float("-inf")
    stall_blend: str = READINGS_DOCUMENTED["stall_blend"]
    induced_drag_lift: str = READINGS_DOCUMENTED["induced_drag_lift"]

    def D(self, name: str) -> float:
        """A derivative by name, zero when absent."""
        return float(self.derivatives.get(name, 0.0))

    @classmethod
    def from_flightdyn(cls, ac, t: float = 0.0, **readings) -> "OracleAircraft":
        """Read the plain numbers out of a flightdyn ``Aircraft`` (mass state at time ``t``).

        Reads attributes only (``ac.reference``, ``ac.mass.state(t)``, ``ac.aero.d``, the
        solved ``ac.aero.a_stall_pos/a_stall_neg``, ``ac.propulsion``, ``ac.controls``);
        ``readings`` override the interpretation switches (e.g. ``**READINGS_PACKAGE_A11B176``).
        """
        d = ac.aero.d
        ref = ac.reference
        ms = ac.mass.state(t)
        engines = []
        for e in ac.propulsion:
            pos = tuple(float(v) for v in np.asarray(e.position, dtype=float))
            dirn = tuple(float(v) for v in np.asarray(e.direction, dtype=float))
            if hasattr(e, "max_thrust"):
                engines.append(OracleEngine("constant", pos, dirn, max_thrust=float(e.max_thrust)))
            elif hasattr(e, "diameter"):
                engines.append(
                    OracleEngine(
                        "momentum",
                        pos,
                        dirn,
                        diameter=float(e.diameter),
                        rated_power=float(e.rated_power),
                        efficiency=float(e.efficiency),
                    )
                )
            else:
                raise TypeError(f"the oracle knows no engine of type {type(e).__name__}")
        as_tuple3x3 = lambda A: tuple(tuple(float(v) for v in row) for row in np.asarray(A, dtype=float))
        return cls(
            derivatives={n: float(getattr(d, n)) for n in DERIVATIVES},
            control_derivatives={k: {c: float(v) for c, v in dd.items()} for k, dd in d.controls.items()},
            axes=str(d.axes),
            S=float(ref.area),
            b=float(ref.span),
            c=float(ref.chord),
            ref_point=tuple(float(v) for v in ref.point),
            m=float(ms.mass),
            cg=tuple(float(v) for v in np.asarray(ms.cg, dtype=float)),
            inertia=as_tuple3x3(ms.inertia),
            inertia_rate=as_tuple3x3(ms.inertia_rate),
            engines=tuple(engines),
            control_names=tuple(ac.controls),
            CLmax=float(d.CLmax),
            CN90=float(d.CN90),
            stall_sharpness=float(d.stall_sharpness),
            alpha_stall_pos=float(ac.aero.a_stall_pos),
            alpha_stall_neg=float(ac.aero.a_stall_neg),
            **readings,
        )


# ---------------------------------------------------------------- atmosphere
def isa(h: float) -> tuple[float, float, float, float]:
    """ISA temperature [K], pressure [Pa], density [kg/m^3], speed of sound [m/s] at
    geopotential altitude ``h`` [m], for h below 20 km (ICAO Doc 7488; U.S. Standard
    Atmosphere 1976; e.g. Stevens, Lewis & Johnson, 3rd ed., sec. 2.6, or Etkin & Reid,
    App. A).

    Troposphere (h < 11 km): T = T0 - L h, p = p0 (T/T0)^(g0/(L R)) (hydrostatic equation
    with a linear temperature); isothermal layer (11..20 km): T = T11,
    p = p11 exp(-g0 (h - 11 km)/(R T11)).  rho = p/(R T), a = sqrt(gamma R T).
    """
    h = float(h)
    if h >= H_ISOTHERMAL_TOP:
        raise ValueError("the oracle's ISA covers the troposphere and the isothermal layer only")
    n = G0 / (LAPSE_TROPO * R_AIR)
    if h < H_TROPOPAUSE:
        T = T_SL - LAPSE_TROPO * h
        p = P_SL * (T / T_SL) ** n
    else:
        T = T_SL - LAPSE_TROPO * H_TROPOPAUSE
        p11 = P_SL * (T / T_SL) ** n
        p = p11 * np.exp(-G0 * (h - H_TROPOPAUSE) / (R_AIR * T))
    return T, p, p / (R_AIR * T), float(np.sqrt(GAMMA_AIR * R_AIR * T))


# ---------------------------------------------------------------- kinematics
def cross(a, b) -> np.ndarray:
    """Vector product a x b."""
    return np.cross(np.asarray(a, dtype=float), np.asarray(b, dtype=float))


def dcm_ned_to_body(q) -> np.ndarray:
    """Earth (NED) -> body direction-cosine matrix of the scalar-first quaternion ``q``
    (normalised first): C = (q0^2 - e.e) 1 + 2 e e^T - 2 q0 [e x], e = (q1, q2, q3)
    (Stevens, Lewis & Johnson, 3rd ed., sec. 1.8, the matrix of eq. 1.8-16 for the frame
    rotation; equal to the 3-2-1 Euler form of eq. 1.3-20).  v_body = C v_ned.
    """
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q)
    q0, e = q[0], q[1:]
    ex = np.array([[0.0, -e[2], e[1]], [e[2], 0.0, -e[0]], [-e[1], e[0], 0.0]])
    return (q0 * q0 - e @ e) * np.eye(3) + 2.0 * np.outer(e, e) - 2.0 * q0 * ex


def quat_product(a, b) -> np.ndarray:
    """Hamilton product a (x) b of scalar-first quaternions (Stevens, Lewis & Johnson,
    3rd ed., sec. 1.8)."""
    a0, av = a[0], np.asarray(a[1:], dtype=float)
    b0, bv = b[0], np.asarray(b[1:], dtype=float)
    return np.concatenate([[a0 * b0 - av @ bv], a0 * bv + b0 * av + np.cross(av, bv)])


def quaternion_rate(q, omega) -> np.ndarray:
    """q_dot = 1/2 q (x) (0, omega) for the NED -> body quaternion and body rates omega
    (Stevens, Lewis & Johnson, 3rd ed., eq. 1.8-15, q_dot = 1/2 Omega(omega) q)."""
    return 0.5 * quat_product(np.asarray(q, dtype=float), np.concatenate([[0.0], omega]))


def air_data(v_air) -> tuple[float, float, float]:
    """Airspeed, angle of attack alpha = atan2(w, u) and sideslip beta = asin(v/V) of the
    air-relative body velocity (docs/conventions.md; Stevens, Lewis & Johnson, 3rd ed.,
    sec. 2.3; Etkin & Reid ch. 4)."""
    u, v, w = v_air
    V = float(np.sqrt(u * u + v * v + w * w))
    return V, float(np.arctan2(w, u)), float(np.arcsin(np.clip(v / V, -1.0, 1.0)))


# ---------------------------------------------------------------- aerodynamics
def stall_blend(ac: OracleAircraft, alpha: float) -> float:
    """Stall blend sigma(alpha), 0 attached .. 1 stalled: Beard & McLain (2012) eq. 4.10,

        sigma = (1 + e^(-M (a - a+)) + e^(M (a - a-))) / ((1 + e^(-M (a - a+))) (1 + e^(M (a - a-))))

    with the two centres a+ (positive stall) and a- (negative stall) in place of B&M's
    +/-alpha0, written as up + dn - up*dn with up = 1/(1 + e^(-M (a - a+))) and
    dn = 1/(1 + e^(M (a - a-))) (the same expression, without overflow).
    ``ac.stall_blend == "clipped_sum"`` gives min(up + dn, 1) instead (module docstring).
    """
    if not (np.isfinite(ac.alpha_stall_pos) and np.isfinite(ac.alpha_stall_neg)):
        return 0.0
    M = ac.stall_sharpness
    with np.errstate(over="ignore"):
        up = 1.0 / (1.0 + np.exp(-M * (alpha - ac.alpha_stall_pos)))
        dn = 1.0 / (1.0 + np.exp(M * (alpha - ac.alpha_stall_neg)))
    if ac.stall_blend == "beard":
        return float(up + dn - up * dn)
    if ac.stall_blend == "clipped_sum":
        return float(min(up + dn, 1.0))
    raise ValueError(f"unknown stall_blend reading {ac.stall_blend!r}")


def aero_coefficients(ac: OracleAircraft, V, alpha, beta, p, q, r, alpha_dot, controls) -> dict:
    """Body-axis coefficients CX CY CZ Cl Cm Cn about the moment reference point, and the
    stall blend sigma, of the stability-derivative model (docs/derivative-model.md;
    Etkin & Reid ch. 5; Stevens, Lewis & Johnson, 3rd ed., sec. 2.3):

        CL_lin = CL0 + CLa a + CLad a' c/2V + CLq q c/2V + sum CL_d d
        CD_lin = CD0 + CDa a + k CL_lin^2 + sum CD_d d
        CY = CY0 + CYb b + CYp p b/2V + CYr r b/2V + sum CY_d d       (Cl, Cn likewise)
        Cm = Cm0 + Cma a + Cmad a' c/2V + Cmq q c/2V + sum Cm_d d

    In stability axes p and r are the stability-axis rates p_s = p cos a + r sin a,
    r_s = r cos a - p sin a, and Cl, Cn are rotated back: Cl = Cl_s cos a - Cn_s sin a,
    Cn = Cl_s sin a + Cn_s cos a (aero/base.py; SLJ sec. 2.3).  Stall (B&M eq. 4.10, flat
    plate after Hoerner): CN = CN90 sin a, CL = (1 - s) CL_lin + s CN cos a,
    CD = max((1 - s) CD_lin + s (CD0 + CN sin a), 0), and the static pitch term Cma a
    becomes Cma ((1 - s) a + s sin a) (docs/aircraft-files.md); all other rate and control
    terms are kept.  Lift and drag are perpendicular and parallel to the relative wind in
    the plane of symmetry: CX = -CD cos a + CL sin a, CZ = -CD sin a - CL cos a.
    """
    D = ac.D
    ca, sa = np.cos(alpha), np.sin(alpha)
    if ac.axes == "stability":
        p_used, r_used = p * ca + r * sa, r * ca - p * sa
    elif ac.axes == "body":
        p_used, r_used = p, r
    else:
        raise ValueError(ac.axes)
    p_hat = p_used * ac.b / (2.0 * V)
    r_hat = r_used * ac.b / (2.0 * V)
    q_hat = q * ac.c / (2.0 * V)
    ad_hat = alpha_dot * ac.c / (2.0 * V)

    ctrl = {name: 0.0 for name in ("CL", "CD", "CY", "Cl", "Cm", "Cn")}
    for control, derivs in ac.control_derivatives.items():
        if control not in controls:
            continue
        for coeff, value in derivs.items():
            ctrl[coeff] += value * float(controls[control])

    CL_static = D("CL0") + D("CLa") * alpha + ctrl["CL"]
    # rate, alpha-dot and (asymmetric airplane) sideslip and roll/yaw-rate lift
    CL_lin = CL_static + D("CLad") * ad_hat + D("CLq") * q_hat + D("CLb") * beta + D("CLp") * p_hat + D("CLr") * r_hat
    CL_polar = {"linear": CL_lin, "static": CL_static}[ac.induced_drag_lift]
    CD_lin = D("CD0") + D("CDa") * alpha + D("k") * CL_polar**2 + ctrl["CD"]
    # lateral-directional, with the coupling terms in alpha and q c/2V (AVL's matrix)
    CY = (
        D("CY0")
        + D("CYb") * beta
        + D("CYp") * p_hat
        + D("CYr") * r_hat
        + ctrl["CY"]
        + D("CYa") * alpha
        + D("CYq") * q_hat
    )
    Cl = (
        D("Cl0")
        + D("Clb") * beta
        + D("Clp") * p_hat
        + D("Clr") * r_hat
        + ctrl["Cl"]
        + D("Cla") * alpha
        + D("Clq") * q_hat
    )
    Cn = (
        D("Cn0")
        + D("Cnb") * beta
        + D("Cnp") * p_hat
        + D("Cnr") * r_hat
        + ctrl["Cn"]
        + D("Cna") * alpha
        + D("Cnq") * q_hat
    )

    s = stall_blend(ac, alpha)
    CN_plate = ac.CN90 * sa
    CL = (1.0 - s) * CL_lin + s * CN_plate * ca
    CD = max((1.0 - s) * CD_lin + s * (D("CD0") + CN_plate * sa), 0.0)
    Cm = (
        D("Cm0")
        + D("Cma") * ((1.0 - s) * alpha + s * sa)
        + D("Cmad") * ad_hat
        + D("Cmq") * q_hat
        + ctrl["Cm"]
        + D("Cmb") * beta
        + D("Cmp") * p_hat
        + D("Cmr") * r_hat
    )
    if ac.axes == "stability":
        Cl, Cn = Cl * ca - Cn * sa, Cl * sa + Cn * ca
    return {
        "CX": -CD * ca + CL * sa,
        "CY": CY,
        "CZ": -CD * sa - CL * ca,
        "Cl": Cl,
        "Cm": Cm,
        "Cn": Cn,
        "CL": CL,
        "CD": CD,
        "sigma": s,
    }


# ---------------------------------------------------------------- propulsion
def propeller_induced_velocity(V: float, K: float) -> float:
    """The positive root v of v (V + v)^2 = K (V >= 0, K >= 0): actuator-disc momentum
    theory, T = 2 rho A v (V + v) with ideal power T (V + v) = eta P (McCormick,
    *Aerodynamics, Aeronautics and Flight Mechanics*, 2nd ed., sec. 6.2; the thrust enters
    the equations of motion as in Etkin & Reid ch. 4).

    f(v) = v (V + v)^2 - K is increasing and convex for v >= 0, so Newton's method started
    at an upper bound of the root, min(K^(1/3), K/V^2) (v^3 <= f + K and v V^2 <= f + K),
    decreases monotonically onto it.
    """
    if K <= 0.0:
        return 0.0
    v = K ** (1.0 / 3.0)
    if V * V > 0.0:
        v = min(v, K / (V * V))
    for _ in range(200):
        f = v * (V + v) ** 2 - K
        step = f / ((V + v) * (V + 3.0 * v))
        v_new = v - step
        if v_new >= v or v_new <= 0.0:  # monotone from above: no further progress
            break
        v = v_new
    return v


def engine_thrust(engine: OracleEngine, v_air_body, rho: float, throttle: float) -> float:
    """Thrust [N] of one engine (propulsion.py docstring; the Navion report, eqs. 32-33).

    constant: T = T_max * throttle.  momentum: with V the air velocity along the thrust line
    clipped at 0, shaft power P = throttle+ * P_rated * rho/rho0 (density-ratio lapse of a
    piston engine), ideal power eta P, and T = 2 rho A v (V + v) where v solves
    2 rho A v (V + v)^2 = eta P (McCormick sec. 6.2).
    """
    if engine.kind == "constant":
        return engine.max_thrust * throttle
    if engine.kind == "momentum":
        V_axial = max(float(np.dot(v_air_body, engine.direction)), 0.0)
        area = np.pi * engine.diameter**2 / 4.0
        P_ideal = engine.efficiency * engine.rated_power * max(throttle, 0.0) * rho / RHO_SL
        v = propeller_induced_velocity(V_axial, P_ideal / (2.0 * rho * area))
        return 2.0 * rho * area * v * (V_axial + v)
    raise ValueError(f"unknown engine kind {engine.kind!r}")


# ---------------------------------------------------------------- rigid body
def rigid_body_derivatives(ac: OracleAircraft, x, C, F, M) -> np.ndarray:
    """The 13 state derivatives of a rigid body over a flat, non-rotating earth (Stevens,
    Lewis & Johnson, 3rd ed., sec. 1.7, with the time-varying inertia term of the mass.py
    docstring; Etkin & Reid ch. 4, inertia tensor of eq. 4.5,6):

        v_dot = F/m + C g_ned - omega x v
        I omega_dot = M - I_dot omega - omega x (I omega)      (M about the CG)
        pos_dot = C^T v,   q_dot = 1/2 q (x) (0, omega)

    with F the aero + thrust force (no gravity), g_ned = (0, 0, g0).
    """
    v_b, omega = x[3:6], x[6:9]
    I = np.asarray(ac.inertia, dtype=float)
    I_dot = np.asarray(ac.inertia_rate, dtype=float)
    v_dot = F / ac.m + C @ np.array([0.0, 0.0, G0]) - cross(omega, v_b)
    omega_dot = np.linalg.solve(I, M - I_dot @ omega - cross(omega, I @ omega))
    return np.concatenate([C.T @ v_b, v_dot, omega_dot, quaternion_rate(x[9:13], omega)])


def loads(ac: OracleAircraft, x, controls, wind_ned, alpha_dot) -> dict:
    """Aero and thrust forces (body axes) and moments about the CG at a given model
    alpha-dot: F_aero = qbar S (CX, CY, CZ), M_ref = qbar S (b Cl, c Cm, b Cn), moved to the
    CG with M_cg = M_ref + (r_ref - r_cg) x F_aero; each engine adds T d and
    (r_engine - r_cg) x T d (Etkin & Reid ch. 4; Stevens, Lewis & Johnson, 3rd ed., ch. 2).
    """
    C = dcm_ned_to_body(x[9:13])
    wind_b = C @ np.asarray(wind_ned, dtype=float)
    v_air = x[3:6] - wind_b
    V, alpha, beta = air_data(v_air)
    T_atm, p_atm, rho, a_sound = isa(-x[2])
    qbar = 0.5 * rho * V * V
    co = aero_coefficients(ac, V, alpha, beta, x[6], x[7], x[8], alpha_dot, controls)
    qS = qbar * ac.S
    F_aero = qS * np.array([co["CX"], co["CY"], co["CZ"]])
    M_ref = qS * np.array([ac.b * co["Cl"], ac.c * co["Cm"], ac.b * co["Cn"]])
    cg = np.asarray(ac.cg, dtype=float)
    M_aero = M_ref + cross(np.asarray(ac.ref_point, dtype=float) - cg, F_aero)
    throttle = float(controls.get("throttle", 0.0))
    F_T, M_T, T_each = np.zeros(3), np.zeros(3), []
    for e in ac.engines:
        T = engine_thrust(e, v_air, rho, throttle)
        f = T * np.asarray(e.direction, dtype=float)
        F_T, M_T = F_T + f, M_T + cross(np.asarray(e.position, dtype=float) - cg, f)
        T_each.append(T)
    return dict(
        C=C,
        wind_b=wind_b,
        v_air=v_air,
        V=V,
        alpha=alpha,
        beta=beta,
        rho=rho,
        mach=V / a_sound,
        qbar=qbar,
        co=co,
        F_aero=F_aero,
        M_aero=M_aero,
        F_T=F_T,
        M_T=M_T,
        T_each=T_each,
    )


def implied_alpha_dot(ac: OracleAircraft, x, L: dict) -> float:
    """The alpha-dot the aero model sees, implied by the accelerations that loads ``L``
    produce (docs/conventions.md): (u w_a' - w u_a')/V^2 = cos(beta)^2 d(alpha)/dt, with
    (u, v, w) air-relative and, in a steady wind, v_a' = v_dot + omega x wind_b
    (d/dt of C wind_ned with C_dot = -[omega x] C; Stevens, Lewis & Johnson, 3rd ed.,
    ch. 1 for the kinematics and sec. 2.3 for alpha-dot = (u w' - w u')/(u^2 + w^2)).
    """
    xd = rigid_body_derivatives(ac, x, L["C"], L["F_aero"] + L["F_T"], L["M_aero"] + L["M_T"])
    va_dot = xd[3:6] + cross(x[6:9], L["wind_b"])
    u, _, w = L["v_air"]
    return float((u * va_dot[2] - w * va_dot[0]) / L["V"] ** 2)


def solve_alpha_dot(ac: OracleAircraft, x, controls, wind_ned) -> tuple[float, float]:
    """The model alpha-dot a' that equals the alpha-dot it implies, a' = g(a') (dynamics.py
    docstring), and the slope g'(a').

    For the package's reading g is affine in a' and the first secant step from (0, 1) is the
    exact solution; with the documented polar (k CL^2 including the alpha-dot lift) g is
    quadratic, and the secant iteration converges onto the root next to the affine one.
    """
    g = lambda a: implied_alpha_dot(ac, x, loads(ac, x, controls, wind_ned, a))
    a0, a1 = 0.0, 1.0
    r0, r1 = g(a0) - a0, g(a1) - a1
    slope = (r1 - r0) / (a1 - a0) + 1.0
    for _ in range(60):
        a2 = a1 - r1 * (a1 - a0) / (r1 - r0)
        a0, r0 = a1, r1
        a1 = a2
        r1 = g(a1) - a1
        if abs(a1 - a0) <= 1e-15 * max(1.0, abs(a1)) or r1 == 0.0 or r1 == r0:
            break
        slope = (r1 - r0) / (a1 - a0) + 1.0
    return a1, slope


def xdot(
    aircraft: OracleAircraft,
    x,
    controls: Mapping[str, float] | None = None,
    wind_ned: Sequence[float] = (0.0, 0.0, 0.0),
) -> tuple[np.ndarray, dict]:
    """State derivative (13,) and outputs of one state ``x`` (module docstring for the API).

    Equations: rigid body of Stevens, Lewis & Johnson, 3rd ed., sec. 1.7 and Etkin & Reid
    ch. 4 (:func:`rigid_body_derivatives`); derivative aerodynamics of Etkin & Reid ch. 5 /
    SLJ sec. 2.3 (:func:`aero_coefficients`); the alpha-dot solved exactly
    (:func:`solve_alpha_dot`); load factors n = F/(m g0) along -z, +y, +x with F aero +
    thrust (docs/conventions.md).
    """
    ac = aircraft
    controls = dict(controls or {})
    x = np.asarray(x, dtype=float).reshape(13)
    ad, slope = solve_alpha_dot(ac, x, controls, wind_ned)
    L = loads(ac, x, controls, wind_ned, ad)
    F = L["F_aero"] + L["F_T"]
    M = L["M_aero"] + L["M_T"]
    xd = rigid_body_derivatives(ac, x, L["C"], F, M)
    W = ac.m * G0
    co = L["co"]
    out = dict(
        V=L["V"],
        alpha=L["alpha"],
        beta=L["beta"],
        qbar=L["qbar"],
        mach=L["mach"],
        rho=L["rho"],
        nz=-F[2] / W,
        ny=F[1] / W,
        nx=F[0] / W,
        thrust=float(sum(L["T_each"])),
        alpha_dot=ad,
        slope=slope,
        sigma=co["sigma"],
        force=F,
        moment=M,
        aero_force=L["F_aero"],
        aero_moment=L["M_aero"],
        thrust_force=L["F_T"],
        thrust_moment=L["M_T"],
        engine_thrust=np.array(L["T_each"]),
        coefficients=np.array([co[k] for k in ("CX", "CY", "CZ", "Cl", "Cm", "Cn")]),
        CL=co["CL"],
        CD=co["CD"],
    )
    return xd, out
